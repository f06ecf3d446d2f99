#!/usr/bin/env python3
"""Peer: Newton (newton-physics, built on Warp), SolverSemiImplicit, on the CPU.

The net is built with ModelBuilder.add_particle / add_spring: the same particles, the same
springs (one add_spring per spring of the six families), pinned particles have mass 0.
Differences from deforma that Newton imposes: float32 only, and its spring damping is axial,
kd ((v_a - v_b) . u) u, instead of the relative kd (v_b - v_a) (so the check figures agree
only roughly); its spring kernel is a scatter over an index list with atomic adds. Each step
is clear_forces + solver.step (springs, then the other force passes, which are empty here:
no triangles, no bodies, particle grid off, no contacts) + a state swap. Device "cpu" (one
thread: Warp runs a CPU launch on one thread).
Install: python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy newton
"""

import sys

from common import DT, FAMILIES, G, K, KD, MASS, check_args, parser, rest_grid, run, skip


def main():
    p = parser("newton", __doc__)
    args = p.parse_args()
    check_args(p, args)
    try:
        import numpy as np
        import warp as wp

        wp.config.quiet = True
        import newton
    except Exception as e:  # pragma: no cover
        skip("newton", f"newton does not import: {e!r}")
    device = "cpu"

    def build(n):
        try:
            b = newton.ModelBuilder(up_axis=newton.Axis.Y, gravity=G)
            rx, ry, rz = rest_grid(n)
            pos = list(zip(rx.ravel().tolist(), ry.ravel().tolist(), rz.ravel().tolist()))
            mass = [0.0 if j == n - 1 else MASS for j in range(n) for _ in range(n)]
            b.add_particles(pos=pos, vel=[(0.0, 0.0, 0.0)] * (n * n), mass=mass, radius=[0.1] * (n * n))
            count = 0
            for di, dj, _L in FAMILIES:
                for j in range(max(0, -dj), n - max(0, dj)):
                    for i in range(max(0, -di), n - max(0, di)):
                        # add_spring takes the rest length from the current positions (the rest shape).
                        b.add_spring(j * n + i, (j + dj) * n + i + di, K, KD, 0.0)
                        count += 1
            model = b.finalize(device=device)
            model.particle_grid = None  # no particle-particle contact pass
            solver = newton.solvers.SolverSemiImplicit(model, enable_tri_contact=False)
            s0 = model.state()
            s1 = model.state()
            control = model.control()
        except Exception as e:  # pragma: no cover
            skip("newton", f"could not build the model on the CPU: {e!r}")

        class Sim:
            def __init__(self):
                self.springs = count
                self.model_springs = int(model.spring_count)
                self.a, self.b = s0, s1

            def step(self, k):
                for _ in range(k):
                    self.a.clear_forces()
                    solver.step(self.a, self.b, control, None, DT)
                    self.a, self.b = self.b, self.a

            def sync(self):
                wp.synchronize_device(device)

            def positions(self):
                q = self.a.particle_q.numpy().astype(np.float64)
                return q[:, 0], q[:, 1], q[:, 2]

        sim = Sim()
        sim.threads = 1
        sim.version = f"newton {newton.__version__} (warp-lang {wp.__version__})"
        sim.precision = "f32"
        sim.model = "same springs via add_spring; axial damping; float32; atomic scatter kernel"
        return sim

    sim = build(args.n)
    run("newton", args, sim, rate_guess=3e7, springs=sim.springs, build=build, damping="axial", tol=1e-5,
        extra={"spring_count_model": sim.model_springs})


if __name__ == "__main__":
    sys.exit(main())
