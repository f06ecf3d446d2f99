#!/usr/bin/env python3
"""Peer: vectorised NumPy (one thread), the baseline.

Per step: for each of the six spring families, the spring vectors of the whole family are one
array slice (no index lists), forces are added to both ends by slice, then symplectic Euler.
float64. Install: python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy
"""

import sys

import numpy as np

from common import DT, FAMILIES, G, K, KD, MASS, check_args, parser, rest_grid, run


class NumpyNet:
    def __init__(self, n):
        self.n = n
        x, y, z = rest_grid(n)
        self.X = np.stack([x, y, z])  # (3, j, i)
        self.V = np.zeros_like(self.X)
        self.F = np.zeros_like(self.X)
        self.free = np.ones((n, n))
        self.free[n - 1, :] = 0.0  # top row pinned
        self.inv_m = self.free / MASS
        self.g = np.array(G)[:, None, None] * self.free[None]
        self.fams = []
        for di, dj, L in FAMILIES:
            # source rows/cols p, far end q = p + (di, dj)
            jp = slice(max(0, -dj), n - max(0, dj))
            ip = slice(max(0, -di), n - max(0, di))
            jq = slice(max(0, dj), n - max(0, -dj))
            iq = slice(max(0, di), n - max(0, -di))
            h, w = jp.stop - jp.start, ip.stop - ip.start
            bufs = (np.empty((3, h, w)), np.empty((3, h, w)), np.empty((h, w)), np.empty((h, w)))
            self.fams.append(((slice(None), jp, ip), (slice(None), jq, iq), L, bufs))
        self.threads = 1
        self.version = f"numpy {np.__version__}"
        self.precision = "f64"
        self.model = "same springs, per-family slices, float64"

    def step(self, k):
        X, V, F = self.X, self.V, self.F
        for _ in range(k):
            F.fill(0.0)
            for p, q, L, (d, dv, l, e) in self.fams:
                np.subtract(X[q], X[p], out=d)
                np.multiply(d, d, out=dv)
                np.sum(dv, axis=0, out=l)
                np.sqrt(l, out=l)
                # e = K (l - L) / l  (l > 0 always here: particles never coincide)
                np.subtract(l, L, out=e)
                np.divide(e, l, out=e)
                e *= K
                d *= e
                np.subtract(V[q], V[p], out=dv)
                dv *= KD
                d += dv
                F[p] += d
                F[q] -= d
            F *= self.inv_m
            F += self.g
            F *= DT
            V += F
            np.multiply(V, DT, out=F)
            X += F

    def sync(self):
        pass

    def positions(self):
        return self.X[0].ravel(), self.X[1].ravel(), self.X[2].ravel()


def main():
    p = parser("numpy", __doc__)
    args = p.parse_args()
    check_args(p, args)
    run("numpy", args, NumpyNet(args.n), rate_guess=3e7, build=NumpyNet)


if __name__ == "__main__":
    sys.exit(main())
