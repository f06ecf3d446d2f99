#!/usr/bin/env python3
"""Peer: Taichi, CPU backend, all cores, a gather kernel.

One kernel per step, parallel over particles: each particle sums the forces of its 12
neighbours (bounds-checked offsets, no index lists) from state copy A and writes its new
velocity and position to copy B (the copies swap every step): one pass, no atomics.
float64 by default (as deforma); --f32 for single precision.
Install: python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy taichi
"""

import os
import sys

from common import DT, G, K, KD, MASS, NEIGHBOURS, check_args, cpu_count, parser, rest_grid, run, skip


def main():
    p = parser("taichi", __doc__)
    p.add_argument("--threads", type=int, default=None, help="CPU threads (default: all cores)")
    p.add_argument("--f32", action="store_true", help="single precision instead of float64")
    args = p.parse_args()
    check_args(p, args)
    threads = args.threads or cpu_count()
    peer = "taichi-f32" if args.f32 else "taichi"
    try:
        import numpy as np
        import taichi as ti
    except Exception as e:  # pragma: no cover - depends on the install
        skip(peer, f"taichi does not import: {e!r}")
    real = ti.f32 if args.f32 else ti.f64
    try:
        ti.init(arch=ti.cpu, default_fp=real, cpu_max_num_threads=threads, offline_cache=True,
                log_level=ti.WARN)
    except Exception as e:  # pragma: no cover
        skip(peer, f"taichi CPU backend does not start: {e!r}")

    def build(n):
        # Two copies of the state, ping-ponged: a step reads (x, v) of one and writes the other's.
        xs = [ti.Vector.field(3, dtype=real, shape=(n, n)) for _ in range(2)]  # [j, i]
        vs = [ti.Vector.field(3, dtype=real, shape=(n, n)) for _ in range(2)]
        npdt = np.float32 if args.f32 else np.float64
        rx, ry, rz = rest_grid(n, npdt)
        for f in xs:
            f.from_numpy(np.stack([rx, ry, rz], axis=-1))
        for f in vs:
            f.fill(0.0)
        nb = NEIGHBOURS

        @ti.kernel
        def step(x: ti.template(), v: ti.template(), xo: ti.template(), vo: ti.template()):
            for j, i in x:
                xp = x[j, i]
                vp = v[j, i]
                if j < n - 1:  # the top row is pinned: its velocity stays 0
                    f = ti.Vector([0.0, 0.0, 0.0], dt=real)
                    for t in ti.static(range(12)):
                        jq = j + nb[t][1]
                        iq = i + nb[t][0]
                        if 0 <= jq < n and 0 <= iq < n:
                            d = x[jq, iq] - xp
                            l = d.norm()
                            inv_l = 1.0 / l if l > 0.0 else 0.0
                            f += (K * (l - nb[t][2]) * inv_l) * d + KD * (v[jq, iq] - vp)
                    vp += DT * (f * (1.0 / MASS) + ti.Vector([G[0], G[1], G[2]], dt=real))
                vo[j, i] = vp
                xo[j, i] = xp + DT * vp

        class Sim:
            cur = 0

            def step(self, k):
                for _ in range(k):
                    a, b = self.cur, 1 - self.cur
                    step(xs[a], vs[a], xs[b], vs[b])
                    self.cur = b

            def sync(self):
                ti.sync()

            def positions(self):
                a = xs[self.cur].to_numpy().astype(np.float64)
                return a[..., 0].ravel(), a[..., 1].ravel(), a[..., 2].ravel()

        s = Sim()
        s.threads = threads
        s.version = f"taichi {ti.__version__[0]}.{ti.__version__[1]}.{ti.__version__[2]}" \
            if isinstance(ti.__version__, tuple) else f"taichi {ti.__version__}"
        s.precision = "f32" if args.f32 else "f64"
        s.model = "same springs, one fused gather + integrate kernel per step, ping-pong state"
        return s

    run(peer, args, build(args.n), rate_guess=1e8, build=build, tol=1e-9 if not args.f32 else 1e-5)


if __name__ == "__main__":
    sys.exit(main())
