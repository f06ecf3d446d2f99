"""Two benchmarks of the Python package (not tests: timings depend on the machine).

1. The GIL: one simulation stepped alone, then two simulations stepped at once in two Python
   threads. step() releases the GIL, so on two free cores the pair takes about the wall time
   of one (ratio ~1.0); holding the GIL would make it ~2.0. Each simulation steps on one
   thread (RAYON_NUM_THREADS=1, set below before deforma is imported), so the two threads
   are the only parallelism.
2. Reading the state: sim.positions at a 20 x 20 and a 1000 x 1000 net. A view costs the
   same at both sizes; a copy (np.array(sim.positions)) grows with the state.

    python bench/gil_and_views.py [--nodes 150] [--steps 300] [--repeats 3]
"""

import argparse
import os
import threading
import time

os.environ.setdefault("RAYON_NUM_THREADS", "1")

import numpy as np  # noqa: E402

import deforma  # noqa: E402


def new_sim(nodes):
    sim = deforma.Simulation(deforma.Scene("goal", set={"net.nodes": [nodes, nodes]}))
    sim.step(1)
    return sim


def one(nodes, steps):
    sim = new_sim(nodes)
    t0 = time.perf_counter()
    sim.step(steps)
    return time.perf_counter() - t0


def two(nodes, steps):
    sims = [new_sim(nodes), new_sim(nodes)]
    barrier = threading.Barrier(3)
    threads = [
        threading.Thread(target=lambda s=s: (barrier.wait(), s.step(steps))) for s in sims
    ]
    for t in threads:
        t.start()
    barrier.wait()
    t0 = time.perf_counter()
    for t in threads:
        t.join()
    return time.perf_counter() - t0


def read_cost(nodes, reads=2000):
    sim = new_sim(nodes)
    view = []
    for _ in range(5):
        t0 = time.perf_counter()
        for _ in range(reads):
            sim.positions
        view.append((time.perf_counter() - t0) / reads)
    copy = []
    for _ in range(5):
        t0 = time.perf_counter()
        np.array(sim.positions)
        copy.append(time.perf_counter() - t0)
    return min(view), min(copy), sim.positions.nbytes


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--nodes", type=int, default=150, help="net of NODES x NODES")
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--repeats", type=int, default=3)
    a = ap.parse_args()
    print(f"cores: {os.cpu_count()}, load average: {os.getloadavg()[0]:.2f}, "
          f"RAYON_NUM_THREADS={os.environ['RAYON_NUM_THREADS']}")
    t1 = min(one(a.nodes, a.steps) for _ in range(a.repeats))
    t2 = min(two(a.nodes, a.steps) for _ in range(a.repeats))
    print(f"GIL: {a.steps} steps of a {a.nodes}x{a.nodes} net: one simulation {t1:.3f} s, "
          f"two in two threads {t2:.3f} s (ratio {t2 / t1:.2f}; 1.0 = fully parallel, 2.0 = serial)")
    for n in (20, 1000):
        v, c, b = read_cost(n)
        print(f"read sim.positions at {n}x{n} ({b / 1e6:.2f} MB): view {v * 1e6:.2f} us, "
              f"copy {c * 1e6:.1f} us")


if __name__ == "__main__":
    main()
