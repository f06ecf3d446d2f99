#!/usr/bin/env python3
"""Runs deforma and every peer on the same net, back to back, and prints the ratios.

    bench/peers/run_all.sh [--sizes 100,316,1000] [--steps S] [--warmup W] [--repeats R]
                           [--peers numpy,taichi,...] [--json-out FILE]

deforma is built first (cargo build --release -p deforma --example peer_net) and run as
crates/deforma/examples/peer_net.rs; --deforma-cmd replaces it with any command that prints
the same JSON line ({n}, {steps}, {warmup}, {repeats} are filled in; {steps} is left out when
--steps is not given). The peers run under --python (default /work/venv-peers/bin/python).
Each run prints one JSON line; this script takes the last line that starts with '{'.
"""

import argparse
import json
import os
import shlex
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))

# name -> (script, extra flags, largest N it runs at by default)
PEERS = {
    # deforma's own CLI benchmark (`deforma bench`, crates/deforma-cli/src/bench.rs) on this
    # problem through --set; it plucks the net (small z velocities) at the start and reports no
    # positions, so it has no check figures. Not a peer: a second way to time deforma.
    "deforma-bench": (None, [], None),
    # deforma itself with sim.precision = "f32" (the peer_net example with --f32), for the
    # comparison with the f32 peers in the same precision.
    "deforma-f32": ("@deforma", ["--f32"], None),
    "numpy": ("numpy_net.py", [], None),
    "taichi": ("taichi_net.py", [], None),
    "taichi-f32": ("taichi_net.py", ["--f32"], None),
    "warp": ("warp_net.py", [], None),
    "warp-f32": ("warp_net.py", ["--f32"], None),
    "newton": ("newton_net.py", [], None),
    "mujoco": ("mujoco_net.py", [], 100),
    "mujoco-flex": ("mujoco_net.py", ["--model", "flex"], 100),
}


def load():
    try:
        return " ".join(f"{x:.2f}" for x in os.getloadavg())
    except OSError:
        return "?"


def last_json(text):
    for line in reversed(text.splitlines()):
        line = line.strip()
        if line.startswith("{"):
            try:
                return json.loads(line)
            except json.JSONDecodeError:
                continue
    return None


def run_one(name, cmd, timeout):
    t0 = time.time()
    try:
        p = subprocess.run(cmd, cwd=HERE, capture_output=True, text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        return {"peer": name, "skipped": f"timed out after {timeout} s"}
    r = last_json(p.stdout)
    if r is None:
        tail = (p.stderr or p.stdout).strip().splitlines()[-3:]
        return {"peer": name, "skipped": f"exit {p.returncode}, no JSON line: {' | '.join(tail)}"}
    if p.returncode != 0 and "skipped" not in r:
        r["failed"] = f"exit {p.returncode}: {p.stderr.strip().splitlines()[-1:]}"
    r["wall_s"] = round(time.time() - t0, 1)
    return r


BENCH_SETS = [
    "net.pinned=top", "gravity=[0.0,-9.81,0.0]", "net.spacing=[1.0,1.0]", "net.stiffness=100.0",
    "net.damping=0.05", "net.damping_mode=relative", "net.node_mass=0.1", "net.break_force=inf",
    "sim.dt=0.001", "sim.integrator=symplectic-euler", "sim.substeps=1", "ball.velocity=[0.0,0.0,0.0]",
]


def run_cli_bench(exe, n, steps, repeats, timeout):
    """`deforma bench` on the problem, converted to a row of the table."""
    springs = 2 * (n - 1) * n + 2 * (n - 1) * (n - 1) + 2 * (n - 2) * n
    steps = steps or int(min(20000, max(5, round(2e8 / springs))))
    cmd = [exe, "bench", "--layouts", "structural-shear-bend", "--particles", f"{n}x{n}",
           "--steps", str(steps), "--samples", str(repeats), "--json"]
    for kv in BENCH_SETS:
        cmd += ["--set", kv]
    r = run_one("deforma-bench", cmd, timeout)
    if "skipped" in r:
        return r
    try:
        c = r["cells"][0]
        t = c["time_per_step_s"]
        return {"peer": "deforma-bench", "n": n, "springs": c["springs"], "steps": c["steps_per_sample"],
                "seconds": t * c["steps_per_sample"], "spring_updates_per_s": c["spring_updates_per_s"],
                "min_seconds": c["min_time_per_step_s"] * c["steps_per_sample"], "threads": r["threads"],
                "version": f"deforma bench ({r['profile']})", "precision": r.get("precision", "f64"), "physics_ok": None,
                "model": "deforma bench --set ... (plucked start, no check)", "wall_s": r.get("wall_s")}
    except (KeyError, IndexError, TypeError) as e:
        return {"peer": "deforma-bench", "skipped": f"unexpected deforma bench JSON: {e!r}"}


def fmt(x):
    return f"{x:.3g}" if isinstance(x, float) else str(x)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--sizes", default="100,316,1000", help="comma-separated N (default 100,316,1000)")
    ap.add_argument("--steps", type=int, default=None, help="timed steps per repeat for all (default: each ~2 s)")
    ap.add_argument("--warmup", type=int, default=100, help="untimed steps first, then the check (default 100)")
    ap.add_argument("--repeats", type=int, default=3, help="timed repeats, median reported (default 3)")
    ap.add_argument("--peers", default=",".join(PEERS), help=f"comma-separated, from {','.join(PEERS)}")
    ap.add_argument("--all-sizes", action="store_true", help="run MuJoCo at every N too (slow to build)")
    ap.add_argument("--python", default="/work/venv-peers/bin/python", help="the peers' interpreter")
    ap.add_argument("--deforma-cmd", default=None, help="command printing deforma's JSON line (see above)")
    ap.add_argument("--no-build", action="store_true", help="do not run cargo build first")
    ap.add_argument("--timeout", type=int, default=1200, help="seconds per run (default 1200)")
    ap.add_argument("--rounds", type=int, default=1,
                    help="run deforma and the peers this many times in turn at each N; the table shows each "
                         "one's median round (default 1)")
    ap.add_argument("--json-out", default=None, help="also write every JSON line to this file")
    a = ap.parse_args()
    sizes = [int(s) for s in a.sizes.split(",") if s.strip()]
    if a.rounds < 1:
        ap.error(f"--rounds {a.rounds}: must be >= 1")
    peers = [p.strip() for p in a.peers.split(",") if p.strip()]
    for p in peers:
        if p not in PEERS:
            ap.error(f"--peers: unknown peer {p!r}; known: {', '.join(PEERS)}")
    if not os.path.exists(a.python):
        ap.error(f"--python {a.python} does not exist; create the venv: python3 -m venv /work/venv-peers && "
                 "/work/venv-peers/bin/pip install numpy taichi warp-lang mujoco newton")
    target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
    cli = os.path.join(target, "release", "deforma")
    if a.deforma_cmd is None or "deforma-bench" in peers:
        if not a.no_build:
            # Two commands: a target flag (--example) would apply to every -p of one command.
            for cmd in (["cargo", "build", "--release", "-p", "deforma-cli"],
                        ["cargo", "build", "--release", "-p", "deforma", "--example", "peer_net"]):
                print("building: " + " ".join(cmd), file=sys.stderr)
                subprocess.run(cmd, cwd=ROOT, check=True)
    if a.deforma_cmd is None:
        exe = os.path.join(target, "release", "examples", "peer_net")
        if not os.path.exists(exe):
            ap.error(f"{exe} does not exist: build it (drop --no-build) or set CARGO_TARGET_DIR to where it was built")
        template = shlex.quote(exe) + " --n {n} --warmup {warmup} --repeats {repeats}" + \
            (" --steps {steps}" if a.steps else "")
    else:
        template = a.deforma_cmd

    # deforma's own self-check: the same 8 x 8, 200-step comparison with the independent
    # reference that every peer script makes (common.reference), run through the same command.
    sys.path.insert(0, HERE)
    import common as C

    cmd = template.format(n=C.SELF_N, steps=1, warmup=C.SELF_STEPS, repeats=1)
    if "{steps}" not in template:
        cmd += " --steps 1"
    r = run_one("deforma", ["bash", "-c", cmd], a.timeout)
    want = C.reference(C.SELF_N, C.SELF_STEPS)
    if "check" not in r:
        print(f"deforma self-check could not run: {r}", file=sys.stderr)
        return 1
    dev = sc_deforma = max(abs(r["check"][k] - want[k]) for k in want)
    print(f"deforma self-check ({C.SELF_N} x {C.SELF_N}, {C.SELF_STEPS} steps, against the reference): "
          f"largest difference {dev:.1e} (tolerance 1e-9)", file=sys.stderr)
    if dev > 1e-9:
        print("FAILED: deforma's figures differ from the reference", file=sys.stderr)
        return 1

    common = lambda n: ["--n", str(n), "--warmup", str(a.warmup), "--repeats", str(a.repeats)] + \
        (["--steps", str(a.steps)] if a.steps else [])
    results = []
    out = open(a.json_out, "w") if a.json_out else None
    for n in sizes:
        print(f"== N = {n}  (load average {load()})", file=sys.stderr)
        cmd = template.format(n=n, steps=a.steps, warmup=a.warmup, repeats=a.repeats)
        rounds = []  # every round runs deforma and every peer once, in turn
        for rnd in range(a.rounds):
            row = [run_one("deforma", ["bash", "-c", cmd], a.timeout)]
            for name in peers:
                script, extra, max_n = PEERS[name]
                if script == "@deforma":
                    if a.deforma_cmd is None:
                        row.append(run_one(name, ["bash", "-c", cmd + " " + " ".join(extra)], a.timeout))
                    else:
                        row.append({"peer": name, "skipped": "needs the default deforma command (no --deforma-cmd)"})
                    continue
                if script is None:
                    if os.path.exists(cli):
                        row.append(run_cli_bench(cli, n, a.steps, a.repeats, a.timeout))
                    else:
                        row.append({"peer": name, "skipped": f"{cli} not built"})
                    continue
                if max_n is not None and n > max_n and not a.all_sizes:
                    row.append({"peer": name, "skipped": f"only run at N <= {max_n} (--all-sizes to force)"})
                    continue
                row.append(run_one(name, [a.python, script] + extra + common(n), a.timeout))
            for r in row:
                r.setdefault("n", n)
                r["round"] = rnd
                r["load_after"] = load()
                print(json.dumps(r), file=sys.stderr)
                if out:
                    out.write(json.dumps(r) + "\n")
                    out.flush()
            rounds.append(row)
        # Each peer's row in the table: its median round by rate (a failed or skipped round wins,
        # so that it is seen).
        row = []
        for k in range(len(rounds[0])):
            runs = [rd[k] for rd in rounds]
            bad = [r for r in runs if "skipped" in r or r.get("failed") or r.get("physics_ok") is False]
            if bad:
                row.append(bad[0])
                continue
            runs.sort(key=lambda r: r["spring_updates_per_s"])
            pick = dict(runs[len(runs) // 2])
            pick["rounds_rates"] = [r["spring_updates_per_s"] for r in runs]
            row.append(pick)
        results.append((n, row))
    if out:
        out.close()

    print()
    print("| N | peer | prec | threads | steps | seconds | spring updates/s | deforma / peer | cores used | "
          "updates per CPU-s | check Δ vs deforma | self-check Δ | version |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n, row in results:
        d = row[0]
        d_rate = d.get("spring_updates_per_s")
        for r in row:
            if "skipped" in r:
                print(f"| {n} | {r['peer']} | | | | | skipped: {r['skipped']} | | | | | | |")
                continue
            rate = r["spring_updates_per_s"]
            ratio = f"{d_rate / rate:.2f}" if d_rate else "?"
            dev = "?"
            if "check" in d and "check" in r and r["check"]:
                dev = f"{max(abs(r['check'][k] - d['check'][k]) for k in d['check']):.1e}"
            ok = r.get("physics_ok")
            flag = "" if ok else (" (no check)" if ok is None else " PHYSICS FAILED")
            sc = r.get("self_check")
            sc = f"{sc['largest_difference']:.1e} ({sc['damping']})" if sc else (
                f"{sc_deforma:.1e} (relative)" if r["peer"] == "deforma" else "")
            cpu = r.get("cpu_seconds")
            cores = f"{cpu / r['seconds']:.2f}" if cpu else "?"
            per_cpu = f"{r['springs'] * r['steps'] / cpu:.3e}" if cpu else "?"
            print(f"| {n} | {r['peer']} | {r.get('precision', '')} | {r.get('threads', '')} | {r['steps']} | "
                  f"{r['seconds']:.3f} | {rate:.3e}{flag} | {ratio} | {cores} | {per_cpu} | {dev} | {sc} | "
                  f"{r.get('version', '')} |")
    print()
    print("check Δ: largest difference of the lowest y, mean y and mean y of the row below the pinned one")
    print(f"after the {a.warmup} warm-up steps, against deforma (same model in f64: ~1e-12; axial damping or")
    print("f32: ~1e-5; MuJoCo's flex membrane is another model). cores used: the process's CPU time over")
    print("the wall time of a repeat (below its thread count when the machine is shared). Load average at")
    print("the end:", load())
    if a.rounds > 1:
        print(f"rounds: {a.rounds}; each row is that peer's median round by spring updates/s (every round's rate")
        print("is in the JSON lines and, as rounds_rates, in the picked row).")
    print(f"self-check Δ: the peer's own code on an {C.SELF_N} x {C.SELF_N} net for {C.SELF_STEPS} steps against an independent")
    print("NumPy reference with the damping named (tolerance 1e-9 in f64, 1e-5 in f32; relative vs axial damping")
    print("differ there by 1.1e-4, a stiffness 1 % off by 1.0e-3).")
    bad = [f"N={n} {r['peer']}" for n, row in results for r in row
           if ("skipped" not in r and r.get("physics_ok") is False) or r.get("failed")
           or (r["peer"] == "deforma" and "skipped" in r)]
    if bad:
        print("FAILED: " + ", ".join(bad), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
