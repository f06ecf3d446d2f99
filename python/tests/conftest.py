"""What the tests share: the `deforma` binary they compare against.

The binary is $DEFORMA_BIN, else the repository's target/release/deforma, else `deforma` on
PATH. Without one, the tests that compare against it skip with a notice, and fail under
CI=true (CI builds it before it runs these tests).
"""

import json
import os
import shutil
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]


def _find_cli():
    env = os.environ.get("DEFORMA_BIN")
    if env:
        return env
    built = REPO / "target" / "release" / "deforma"
    if built.is_file():
        return str(built)
    return shutil.which("deforma")


@pytest.fixture(scope="session")
def cli():
    """Runs `deforma ARGS`, returning (exit status, stdout, stderr)."""
    exe = _find_cli()
    if exe is None:
        msg = "no deforma binary (set DEFORMA_BIN or run cargo build --release -p deforma-cli)"
        if os.environ.get("CI") == "true":
            pytest.fail(msg)
        pytest.skip(msg)

    def run(*args):
        p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=600)
        return p.returncode, p.stdout, p.stderr

    return run


@pytest.fixture(scope="session")
def cli_json(cli):
    """`deforma run ARGS --json`, parsed, with its raw text."""

    def run(*args):
        code, out, err = cli("run", *args, "--json")
        assert code == 0, err
        return json.loads(out), out.strip()

    return run
