"""Shared parts of the peer benchmarks: the problem, the flags, the timing and the JSON line.

The problem (identical for deforma and every peer, see README.md): an N x N grid, particle
(i, j) = index j * N + i at rest position ((i - (N-1)/2), (j - (N-1)/2), 0) (spacing [1, 1]),
springs to the 12 neighbours of offsets +-(1,0), +-(0,1), +-(1,1), +-(1,-1), +-(2,0), +-(0,2)
(structural + shear + bend), stiffness K, relative damping KD (force on a:
K (l - L) u + KD (v_b - v_a), u the unit vector a -> b), node mass MASS, symplectic Euler
(v += a dt, then x += v dt) at DT, gravity G, the top row (j = N - 1) pinned, no tearing.
"""

import argparse
import json
import math
import os
import statistics
import sys
import time

import numpy as np

T_START = time.perf_counter()  # setup_seconds counts from here (the peer's import included)

K = 100.0
KD = 0.05
MASS = 0.1
DT = 1e-3
G = (0.0, -9.81, 0.0)
SPACING = 1.0
# (di, dj, rest length): the six families; every spring joins (i, j) to (i + di, j + dj).
FAMILIES = [
    (1, 0, 1.0),
    (0, 1, 1.0),
    (1, 1, math.sqrt(2.0)),
    (1, -1, math.sqrt(2.0)),
    (2, 0, 2.0),
    (0, 2, 2.0),
]
# The 12 neighbours a particle gathers from: each family forward and backward.
NEIGHBOURS = [(di, dj, L) for (di, dj, L) in FAMILIES] + [(-di, -dj, L) for (di, dj, L) in FAMILIES]


def spring_count(n):
    """SPEC.md's closed form for structural-shear-bend on an n x n grid."""
    return 2 * (n - 1) * n + 2 * (n - 1) * (n - 1) + 2 * (n - 2) * n


def rest_grid(n, dtype=np.float64):
    """Rest positions as three arrays of shape (n, n) indexed [j, i]."""
    c = np.arange(n, dtype=np.float64) - (n - 1) * 0.5
    x = np.broadcast_to(c[None, :], (n, n)).astype(dtype)
    y = np.broadcast_to(c[:, None], (n, n)).astype(dtype)
    z = np.zeros((n, n), dtype=dtype)
    return x, y, z


def default_steps(springs, rate_guess, seconds=2.0, lo=5, hi=20000):
    """Timed steps per repeat so that one repeat takes about `seconds` at `rate_guess`."""
    return int(min(hi, max(lo, round(rate_guess * seconds / springs))))


def parser(peer, doc):
    p = argparse.ArgumentParser(prog=f"{peer}_net.py", description=doc)
    p.add_argument("--n", type=int, default=100, help="particles per side (>= 3; default 100)")
    p.add_argument("--steps", type=int, default=None, help="timed steps per repeat (default: about 2 s)")
    p.add_argument("--warmup", type=int, default=100,
                   help="untimed steps first, after which the check figures are taken (default 100)")
    p.add_argument("--repeats", type=int, default=3, help="timed repeats; the median is reported (default 3)")
    return p


def check_args(p, args):
    if args.n < 3:
        p.error(f"--n = {args.n}: must be >= 3")
    if args.steps is not None and args.steps < 1:
        p.error(f"--steps = {args.steps}: must be >= 1")
    if args.warmup < 0:
        p.error(f"--warmup = {args.warmup}: must be >= 0")
    if args.repeats < 1:
        p.error(f"--repeats = {args.repeats}: must be >= 1")


def skip(peer, reason):
    """Prints the skip notice (stderr) and a JSON line saying why, and exits 0."""
    print(f"{peer}: SKIPPED: {reason}", file=sys.stderr)
    print(json.dumps({"peer": peer, "skipped": reason}))
    sys.exit(0)


def figures(x, y, z, n):
    """Check figures from positions (flat arrays, index j * n + i)."""
    y = np.asarray(y, dtype=np.float64).reshape(n, n)
    return {
        "lowest_y": float(y.min()),
        "mean_y": float(y.mean()),
        "row_below_top_y": float(y[n - 2].mean()),
    }


SELF_N = 8  # the self-check's net: 8 x 8, SELF_STEPS steps
SELF_STEPS = 200


def reference(n, steps, damping="relative"):
    """An independent, plain implementation of the problem (an explicit list of springs,
    forces scattered with np.add.at), float64: the figures after `steps` steps from rest.
    damping "axial" replaces kd (v_b - v_a) by kd ((v_b - v_a) . u) u, as Newton and MuJoCo do."""
    a_idx, b_idx, rest = [], [], []
    for di, dj, L in FAMILIES:
        for j in range(n):
            for i in range(n):
                if 0 <= i + di < n and 0 <= j + dj < n:
                    a_idx.append(j * n + i)
                    b_idx.append((j + dj) * n + i + di)
                    rest.append(L)
    a_idx, b_idx, rest = np.array(a_idx), np.array(b_idx), np.array(rest)
    assert len(rest) == spring_count(n)
    rx, ry, rz = rest_grid(n)
    x = np.stack([rx.ravel(), ry.ravel(), rz.ravel()], axis=1)
    v = np.zeros_like(x)
    free = np.ones(n * n)
    free[(n - 1) * n:] = 0.0
    for _ in range(steps):
        d = x[b_idx] - x[a_idx]
        l = np.linalg.norm(d, axis=1)
        u = d / l[:, None]
        dv = v[b_idx] - v[a_idx]
        if damping == "axial":
            damp = KD * np.sum(dv * u, axis=1)[:, None] * u
        else:
            damp = KD * dv
        f = K * (l - rest)[:, None] * u + damp
        F = np.zeros_like(x)
        np.add.at(F, a_idx, f)
        np.add.at(F, b_idx, -f)
        v += DT * (F / MASS + np.array(G)[None, :]) * free[:, None]
        x += DT * v
    return figures(x[:, 0], x[:, 1], x[:, 2], n)


def self_check(build, damping, tol):
    """Runs the peer's own code on the 8 x 8 net for SELF_STEPS steps and compares its figures
    with reference(); returns (ok, largest difference)."""
    sim = build(SELF_N)
    sim.step(SELF_STEPS)
    sim.sync()
    got = figures(*sim.positions(), SELF_N)
    want = reference(SELF_N, SELF_STEPS, damping)
    dev = max(abs(got[k] - want[k]) for k in want)
    return dev <= tol, dev


def run(peer, args, sim, rate_guess, springs=None, extra=None, build=None, damping="relative", tol=1e-9):
    """Self-checks, warms up, times, checks and prints the JSON line.

    `sim` has: step(k) (k steps, may return before the work is done), sync(), positions() ->
    (x, y, z) flat float64 arrays indexed j * n + i, and attributes threads, version,
    precision, model. `build(n)` makes such a sim for an n x n net: with it, the peer's own
    code is first run on a small net and compared with reference(damping) to within `tol`
    (its figures then differ only by rounding: below 1e-12 in f64, below 1e-6 in f32, so
    the tolerances are 1e-9 and 1e-5; on this 8 x 8 net after 200 steps, relative against
    axial damping differ by 1.1e-4, no damping by 5.9e-4, a stiffness 1 % off by 1.0e-3).
    """
    n = args.n
    sc_ok, sc_dev = (self_check(build, damping, tol) if build is not None else (None, None))
    springs = spring_count(n) if springs is None else springs
    steps = args.steps if args.steps is not None else default_steps(springs, rate_guess)
    x0, y0, z0 = (np.array(a, dtype=np.float64) for a in sim.positions())
    top = slice((n - 1) * n, n * n)
    t_build = time.perf_counter()
    setup_s = t_build - T_START
    sim.step(args.warmup)
    sim.sync()
    warm_s = time.perf_counter() - t_build
    check = figures(*sim.positions(), n)
    times, cpus = [], []
    for _ in range(args.repeats):
        c0 = time.process_time()
        t0 = time.perf_counter()
        sim.step(steps)
        sim.sync()
        times.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
    seconds = statistics.median(times)
    cpu_s = statistics.median(cpus)
    x, y, z = (np.asarray(a, dtype=np.float64) for a in sim.positions())
    moved = float(np.sqrt((x[top] - x0[top]) ** 2 + (y[top] - y0[top]) ** 2 + (z[top] - z0[top]) ** 2).max())
    lowest = float(y.min())
    finite = bool(np.isfinite(x).all() and np.isfinite(y).all() and np.isfinite(z).all())
    ok = finite and moved == 0.0 and lowest < float(y0.min()) and sc_ok is not False
    out = {
        "peer": peer,
        "n": n,
        "springs": springs,
        "steps": steps,
        "seconds": round(seconds, 6),
        "spring_updates_per_s": springs * steps / seconds,
        "threads": sim.threads,
        "version": sim.version,
        "precision": sim.precision,
        "repeats": [round(t, 6) for t in times],
        "min_seconds": round(min(times), 6),
        # CPU time of the whole process (every thread) over a repeat, median: on a loaded
        # machine cpu_seconds / seconds shows how many cores the run really had.
        "cpu_seconds": round(cpu_s, 6),
        "warmup": args.warmup,
        "setup_seconds": round(setup_s, 3),
        "warmup_seconds": round(warm_s, 3),
        "check": check,
        "final_lowest_y": lowest,
        "pinned_moved": moved,
        "self_check": None if sc_ok is None else {
            "n": SELF_N, "steps": SELF_STEPS, "damping": damping, "largest_difference": sc_dev, "tolerance": tol,
            "ok": sc_ok},
        "physics_ok": ok,
        "model": sim.model,
    }
    if extra:
        out.update(extra)
    print(json.dumps(out))
    if not ok:
        print(f"{peer}: PHYSICS CHECK FAILED: finite={finite} pinned_moved={moved} lowest_y={lowest} "
              f"self_check_difference={sc_dev} (tolerance {tol})",
              file=sys.stderr)
        sys.exit(1)


def cpu_count():
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:
        return os.cpu_count() or 1
