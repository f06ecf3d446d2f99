"""The examples run as the README shows them."""

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def run(name, *args, cwd=None):
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / name), *args],
        capture_output=True, text=True, timeout=300, cwd=cwd,
    )
    assert p.returncode == 0, p.stderr
    return p.stdout


def test_the_sweep_runs_and_tells_caught_from_passed_through(tmp_path):
    out = run("sweep.py", "--out", str(tmp_path / "sweep.png"))
    lines = out.splitlines()
    assert lines[0].split() == ["speed", "max", "deflection", "broken", "outcome"]
    outcomes = [line.split()[-1] for line in lines[1:9]]
    # Slow balls are caught, fast ones tear through (the base net's break force is 200).
    assert outcomes[0] == "caught" and outcomes[-1] == "passed_through"
    deflections = [float(line.split()[1]) for line in lines[1:9]]
    assert deflections == sorted(deflections)
    assert (tmp_path / "sweep.png").is_file() or "matplotlib is not installed" in out


def test_the_driven_net_rises_with_the_wind():
    out = run("drive_net.py")
    rows = [line.split() for line in out.splitlines()[1:11]]
    mean_z = [float(r[2]) for r in rows]
    assert mean_z[0] == 0.0 and mean_z == sorted(mean_z) and mean_z[-1] > 5.0
    assert "springs broken" in out.splitlines()[-1]
