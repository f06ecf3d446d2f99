#!/usr/bin/env python3
"""A fixed sample of the physics core's force-law and contact mutants, which CI runs.

Each mutant of scripts/mutants-sample.toml is a one-line change of the library (the text
`from`, which must occur exactly once in `file`, becomes `to`), of the kind cargo-mutants
makes. For each, the library's tests that guard the force laws are built and run with the
change in place; the mutant must make them fail. The file is restored after each, whatever
happens (a failed build, Ctrl-C).

    python3 scripts/mutants-sample.py            # every mutant of the sample
    python3 scripts/mutants-sample.py --list     # what the sample holds
    python3 scripts/mutants-sample.py NAME...    # only these

Exit 0 when every mutant is caught; 1 when one survives, does not build (the sample must be
kept viable), or its `from` text is not found once (the code moved: update the sample).
The whole core's mutation run is scripts/mutants.sh (cargo-mutants, hours); this is the
few-minute guard CI can afford.
"""
import os
import signal
import subprocess
import sys
import time
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SAMPLE = ROOT / "scripts" / "mutants-sample.toml"


def cpu_flags():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("flags"):
                return set(line.split(":", 1)[1].split())
    except OSError:
        pass
    return set()


def cargo_test(tests, no_run):
    cmd = ["cargo", "test", "--release", "-p", "deforma", "-q"]
    for t in tests:
        cmd += ["--lib"] if t == "lib" else ["--test", t]
    if no_run:
        cmd.append("--no-run")
    # Incremental compilation: a mutant changes one line of one crate, which then rebuilds in
    # a fraction of a full release build (dependencies are never built incrementally).
    env = dict(os.environ, CARGO_INCREMENTAL="1")
    return subprocess.run(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)


def main(argv):
    sample = tomllib.loads(SAMPLE.read_text())
    default_tests = sample["tests"]
    mutants = sample["mutant"]
    if "--list" in argv:
        for m in mutants:
            print(f"{m['name']}: {m['file']}: {m['why']}")
        return 0
    if argv:
        unknown = [a for a in argv if a not in {m["name"] for m in mutants}]
        if unknown:
            print(f"unknown mutants {unknown}; see --list", file=sys.stderr)
            return 2
        mutants = [m for m in mutants if m["name"] in argv]

    # The unmutated tests must pass first, or a "caught" means nothing.
    print(f"== baseline: {' '.join(default_tests)}", flush=True)
    r = cargo_test(default_tests, no_run=False)
    if r.returncode != 0:
        print("the library's tests fail without any mutant:\n" + r.stderr[-3000:], file=sys.stderr)
        return 1

    results = []
    for m in mutants:
        path = ROOT / m["file"]
        original = path.read_text()
        count = original.count(m["from"])
        if count != 1:
            results.append((m["name"], f"NOT FOUND ({count} matches of its text: update the sample)"))
            continue
        need = m.get("needs")
        if need and need not in cpu_flags():
            # The AVX-512 loop is compiled only where the CPU has it (target-cpu=native).
            results.append((m["name"], f"skipped (this CPU has no {need})"))
            print(f"{m['name']}: skipped, this CPU has no {need}", flush=True)
            continue
        tests = m.get("tests", default_tests)
        start = time.monotonic()
        old = signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            path.write_text(original.replace(m["from"], m["to"]))
            built = cargo_test(tests, no_run=True)
            if built.returncode != 0:
                verdict = "UNVIABLE (does not build: fix the sample)"
            else:
                ran = cargo_test(tests, no_run=False)
                verdict = "caught" if ran.returncode != 0 else "SURVIVED"
        finally:
            path.write_text(original)
            signal.signal(signal.SIGINT, old)
        results.append((m["name"], f"{verdict} ({time.monotonic() - start:.0f} s)"))
        print(f"{m['name']}: {results[-1][1]}  [{m['why']}]", flush=True)

    bad = [r for r in results if not r[1].startswith(("caught", "skipped"))]
    caught = sum(r[1].startswith("caught") for r in results)
    print(f"== {caught} of {len(results)} mutants caught, {len(results) - caught - len(bad)} skipped")
    for name, verdict in bad:
        print(f"   {name}: {verdict}", file=sys.stderr)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
