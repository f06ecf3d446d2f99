#!/usr/bin/env bash
# Runs deforma and every peer on the same net back to back and prints the ratios.
# Needs the peers' venv:
#   python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy taichi warp-lang mujoco newton
# Usage: bench/peers/run_all.sh [--sizes 100,316,1000] [--steps S] [--peers numpy,taichi,...] [--help]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
py="${PEERS_PYTHON:-/work/venv-peers/bin/python}"
if [ ! -x "$py" ]; then
  echo "run_all.sh: $py not found; create the venv first:" >&2
  echo "  python3 -m venv /work/venv-peers && /work/venv-peers/bin/pip install numpy taichi warp-lang mujoco newton" >&2
  exit 2
fi
exec "$py" "$here/run_all.py" --python "$py" "$@"
