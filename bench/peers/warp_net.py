#!/usr/bin/env python3
"""Peer: NVIDIA Warp, CPU backend (device "cpu").

The same kernel as taichi_net.py (each particle sums its 12 neighbours from state copy A and
writes its new velocity and position to copy B; the copies swap every step), device "cpu".
Warp runs a CPU launch on one thread, so this peer uses one core. float64 by default (as
deforma); --f32 for single precision.
Install: python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy warp-lang
"""

import sys

from common import DT, G, K, KD, MASS, NEIGHBOURS, check_args, parser, rest_grid, run, skip


def main():
    p = parser("warp", __doc__)
    p.add_argument("--f32", action="store_true", help="single precision instead of float64")
    args = p.parse_args()
    check_args(p, args)
    peer = "warp-f32" if args.f32 else "warp"
    try:
        import numpy as np
        import warp as wp

        wp.config.quiet = True
        wp.init()
    except Exception as e:  # pragma: no cover
        skip(peer, f"warp does not import or start: {e!r}")
    device = "cpu"
    scal = wp.float32 if args.f32 else wp.float64
    vec = wp.vec3f if args.f32 else wp.vec3d
    npdt = np.float32 if args.f32 else np.float64
    # Offsets and rest lengths as kernel constants (unrolled by wp.static).
    nb = [(int(di), int(dj), float(L)) for di, dj, L in NEIGHBOURS]
    k_ = scal(K)
    kd_ = scal(KD)
    inv_m = scal(1.0 / MASS)
    dt_ = scal(DT)
    g_ = vec(G[0], G[1], G[2])
    zero = scal(0.0)
    one = scal(1.0)

    @wp.kernel(module="unique")
    def step(x: wp.array2d(dtype=vec), v: wp.array2d(dtype=vec), xo: wp.array2d(dtype=vec),
             vo: wp.array2d(dtype=vec), n: int):
        j, i = wp.tid()
        xp = x[j, i]
        vp = v[j, i]
        if j < n - 1:  # the top row is pinned: its velocity stays 0
            f = vec()
            for t in range(wp.static(len(nb))):
                jq = j + wp.static(nb[t][1])
                iq = i + wp.static(nb[t][0])
                if jq >= 0 and jq < n and iq >= 0 and iq < n:
                    d = x[jq, iq] - xp
                    l = wp.length(d)
                    inv_l = zero
                    if l > zero:
                        inv_l = one / l
                    f += (k_ * (l - scal(wp.static(nb[t][2]))) * inv_l) * d + kd_ * (v[jq, iq] - vp)
            vp = vp + dt_ * (f * inv_m + g_)
        vo[j, i] = vp
        xo[j, i] = xp + dt_ * vp

    def build(n):
        rx, ry, rz = rest_grid(n, npdt)
        x0 = np.stack([rx, ry, rz], axis=-1)
        xs = [wp.array(x0, dtype=vec, device=device) for _ in range(2)]
        vs = [wp.zeros((n, n), dtype=vec, device=device) for _ in range(2)]

        class Sim:
            cur = 0

            def step(self, k):
                for _ in range(k):
                    a, b = self.cur, 1 - self.cur
                    wp.launch(step, dim=(n, n), inputs=[xs[a], vs[a], xs[b], vs[b], n], device=device)
                    self.cur = b

            def sync(self):
                wp.synchronize_device(device)

            def positions(self):
                a = xs[self.cur].numpy().astype(np.float64)
                return a[..., 0].ravel(), a[..., 1].ravel(), a[..., 2].ravel()

        s = Sim()
        s.threads = 1
        s.version = f"warp-lang {wp.__version__}"
        s.precision = "f32" if args.f32 else "f64"
        s.model = "same springs, one fused gather + integrate kernel per step, ping-pong state, device cpu"
        return s

    run(peer, args, build(args.n), rate_guess=5e7, build=build, tol=1e-9 if not args.f32 else 1e-5)


if __name__ == "__main__":
    sys.exit(main())
