#!/usr/bin/env python3
"""Peer: MuJoCo, a composite of springs (default) or a flex membrane (--model flex).

--model springs (default): every free particle is a body (mass 0.1) with three slide joints
  (x, y, z) hanging from the world; a pinned particle is a site on the world body. Every spring
  of the six families is a spatial tendon between two sites with stiffness 100, springlength =
  its rest length and damping 0.05, so the springs, masses, pins, gravity and dt are deforma's.
  Differences MuJoCo imposes: tendon damping is axial (kd times the rate of change of the
  length, along the spring) instead of relative, and each step runs MuJoCo's whole pipeline
  (kinematics, tendon lengths and sparse Jacobians, mass matrix and its factorisation) on one
  thread. The integrator is MuJoCo's "Euler", semi-implicit Euler (new velocity, then new
  position); it takes only joint damping implicitly, and there is none here, so the tendon
  damping is explicit as in deforma (checked: a tendon with kd dt / m = 10 blows up under
  "Euler" and not under "implicitfast"). Contacts and constraints are disabled.
--model flex: a flexcomp grid (dim 2, triangles: structural + one diagonal per cell) with the
  <elasticity elastic2d="stretch"> membrane (MuJoCo 4 allows edge stiffness only on dim-1
  flexes), a continuum (FEM) model, not these springs; "springs" then counts the flex's
  edges. Young's modulus is chosen so a strip's stretch stiffness is about k = 100; only a
  rough peer.
float64. Install: python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy mujoco
"""

import sys

from common import DT, FAMILIES, G, K, KD, MASS, check_args, parser, rest_grid, run, skip


def memory_mb(n, springs):
    # MuJoCo's arena (mjData's dynamic memory) is sized by <size memory>; the default is too
    # small for tens of thousands of tendons. What is below was found to be enough.
    # 64 MB plus 16 kB per spring and 24 kB per particle (about 1.2 GB at N = 100).
    return 64 + (4 * springs + 6 * n * n) // 256


def springs_xml(n):
    rx, ry, rz = rest_grid(n)
    bodies, world_sites, tendons = [], [], []

    def site(i, j):
        return f"s{j}_{i}"

    for j in range(n):
        for i in range(n):
            x, y = float(rx[j, i]), float(ry[j, i])
            if j == n - 1:
                world_sites.append(f'<site name="{site(i, j)}" pos="{x} {y} 0"/>')
            else:
                bodies.append(
                    f'<body name="b{j}_{i}" pos="{x} {y} 0">'
                    f'<inertial pos="0 0 0" mass="{MASS}" diaginertia="1e-6 1e-6 1e-6"/>'
                    f'<joint type="slide" axis="1 0 0"/><joint type="slide" axis="0 1 0"/>'
                    f'<joint type="slide" axis="0 0 1"/><site name="{site(i, j)}"/></body>')
    count = 0
    for di, dj, L in FAMILIES:
        for j in range(max(0, -dj), n - max(0, dj)):
            for i in range(max(0, -di), n - max(0, di)):
                tendons.append(
                    f'<spatial stiffness="{K}" damping="{KD}" springlength="{L!r}">'
                    f'<site site="{site(i, j)}"/><site site="{site(i + di, j + dj)}"/></spatial>')
                count += 1
    xml = (
        '<mujoco model="peer-net">'
        f'<option timestep="{DT}" integrator="Euler" gravity="{G[0]} {G[1]} {G[2]}">'
        '<flag contact="disable" constraint="disable"/></option>'
        f'<size memory="{memory_mb(n, count)}M"/>'
        '<worldbody>' + "".join(world_sites) + "".join(bodies) + '</worldbody>'
        '<tendon>' + "".join(tendons) + '</tendon></mujoco>')
    return xml, count


def flex_xml(n):
    # Membrane stiffness: a strip of width 1 and thickness t stretched along x has stiffness
    # E t (for spacing 1); E t = K gives about the structural springs' k.
    t = 0.01
    young = K / t
    xml = (
        '<mujoco model="peer-net-flex">'
        f'<option timestep="{DT}" integrator="Euler" gravity="{G[0]} {G[1]} {G[2]}">'
        '<flag contact="disable"/></option>'
        '<worldbody>'
        f'<flexcomp name="net" type="grid" count="{n} {n} 1" spacing="1 1 1" dim="2" '
        f'radius="0.01" mass="{MASS * n * n}">'
        f'<pin gridrange="0 {n - 1} {n - 1} {n - 1}"/>'
        '<contact selfcollide="none" contype="0" conaffinity="0"/>'
        f'<elasticity young="{young}" poisson="0" thickness="{t}" damping="{KD}" elastic2d="stretch"/>'
        '</flexcomp></worldbody></mujoco>')
    return xml


def main():
    p = parser("mujoco", __doc__)
    p.add_argument("--model", choices=["springs", "flex"], default="springs",
                   help="springs: tendon composite of the same springs (default); flex: flexcomp membrane")
    args = p.parse_args()
    check_args(p, args)
    peer = "mujoco" if args.model == "springs" else "mujoco-flex"
    try:
        import mujoco
        import numpy as np
    except Exception as e:  # pragma: no cover
        skip(peer, f"mujoco does not import: {e!r}")
    def build(n):
        try:
            if args.model == "springs":
                xml, count = springs_xml(n)
            else:
                xml, count = flex_xml(n), None
            m = mujoco.MjModel.from_xml_string(xml)
            d = mujoco.MjData(m)
            mujoco.mj_forward(m, d)
        except Exception as e:
            skip(peer, f"model does not compile: {e!r}")
        if count is None:
            count = int(m.nflexedge)

        if args.model == "springs":
            site_id = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"s{j}_{i}")
                                for j in range(n) for i in range(n)])

            def positions():
                mujoco.mj_kinematics(m, d)
                s = d.site_xpos[site_id]
                return s[:, 0].copy(), s[:, 1].copy(), s[:, 2].copy()
        else:
            def positions():
                # flexcomp grid vertex order is x-major (i slowest); reorder to j * n + i.
                mujoco.mj_kinematics(m, d)
                mujoco.mj_flex(m, d)
                v = d.flexvert_xpos.reshape(n, n, 3).transpose(1, 0, 2).reshape(n * n, 3)
                return v[:, 0].copy(), v[:, 1].copy(), v[:, 2].copy()

        class Sim:
            def step(self, k):
                mujoco.mj_step(m, d, nstep=k)

            def sync(self):
                pass

        sim = Sim()
        sim.m = m
        sim.springs = count
        sim.positions = positions
        sim.threads = 1
        sim.version = f"mujoco {mujoco.__version__}"
        sim.precision = "f64"
        sim.model = ("tendon composite of the same springs (axial damping), slide-joint bodies, Euler"
                     if args.model == "springs" else
                     "flexcomp membrane (FEM triangles, structural + one diagonal), not the same springs")
        return sim

    sim = build(args.n)
    m = sim.m
    # The springs composite is checked against the axial-damping reference; the flex membrane
    # is another model and has no reference.
    run(peer, args, sim, rate_guess=3e6, springs=sim.springs,
        build=build if args.model == "springs" else None, damping="axial", tol=1e-9,
        extra={"nv": int(m.nv), "ntendon": int(m.ntendon), "nflexedge": int(m.nflexedge)})


if __name__ == "__main__":
    sys.exit(main())
