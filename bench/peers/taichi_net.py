#!/usr/bin/env python3
"""Peer: Taichi, CPU backend, all cores, a gather kernel.

Kernel 1 (parallel over particles): each particle sums the forces of its 12 neighbours
(bounds-checked offsets, no index lists) and writes its new velocity v + a dt to a second
buffer; kernel 2: v = v_new, x += v dt. Two launches per step, no atomics.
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

    n = args.n
    x = ti.Vector.field(3, dtype=real, shape=(n, n))  # [j, i]
    v = ti.Vector.field(3, dtype=real, shape=(n, n))
    vn = ti.Vector.field(3, dtype=real, shape=(n, n))
    npdt = np.float32 if args.f32 else np.float64
    rx, ry, rz = rest_grid(n, npdt)
    x.from_numpy(np.stack([rx, ry, rz], axis=-1))
    v.fill(0.0)
    vn.fill(0.0)
    nb = NEIGHBOURS

    @ti.kernel
    def forces():
        for j, i in x:
            if j < n - 1:  # the top row is pinned: its velocity stays 0
                xp = x[j, i]
                vp = v[j, i]
                f = ti.Vector([0.0, 0.0, 0.0], dt=real)
                for t in ti.static(range(12)):
                    jq = j + nb[t][1]
                    iq = i + nb[t][0]
                    if 0 <= jq < n and 0 <= iq < n:
                        d = x[jq, iq] - xp
                        l = d.norm()
                        inv_l = 1.0 / l if l > 0.0 else 0.0
                        f += (K * (l - nb[t][2]) * inv_l) * d + KD * (v[jq, iq] - vp)
                vn[j, i] = vp + DT * (f * (1.0 / MASS) + ti.Vector([G[0], G[1], G[2]], dt=real))

    @ti.kernel
    def advance():
        for j, i in x:
            v[j, i] = vn[j, i]
            x[j, i] += DT * vn[j, i]

    class Sim:

        def step(self, k):
            for _ in range(k):
                forces()
                advance()

        def sync(self):
            ti.sync()

        def positions(self):
            a = x.to_numpy().astype(np.float64)
            return a[..., 0].ravel(), a[..., 1].ravel(), a[..., 2].ravel()

    s = Sim()
    s.threads = threads
    s.version = f"taichi {ti.__version__[0]}.{ti.__version__[1]}.{ti.__version__[2]}" \
        if isinstance(ti.__version__, tuple) else f"taichi {ti.__version__}"
    s.precision = "f32" if args.f32 else "f64"
    s.model = "same springs, 12-neighbour gather kernel + advance kernel per step"
    run(peer, args, s, rate_guess=1e8)


if __name__ == "__main__":
    sys.exit(main())
