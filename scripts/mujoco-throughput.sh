#!/usr/bin/env bash
# Makes a venv with MuJoCo's wheel and records MuJoCo's mass matrix, accelerations and throughput of the Panda and
# the double pendulum into tests/data/mujoco/ (issue 28). CI never runs this: tests/batch/mujoco.rs reads the
# committed JSON, and benches/batch-vs-mujoco.sh runs this and lagrange's bench side by side.
#
#   scripts/mujoco-throughput.sh                  # both models; venv in /tmp/venv-mujoco, or wherever MUJOCO_VENV says
#   scripts/mujoco-throughput.sh panda            # one of them
#
# The issue names MuJoCo 4.0; the data was recorded with what PyPI served then, 4.2.0, pinned here so that a
# re-recording measures the same library. Each JSON records the versions it was made with.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${MUJOCO_VENV:-/tmp/venv-mujoco}"
PYTHON="${PYTHON:-python3}"
PINS=(mujoco==4.2.0 numpy==2.4.6)

if [[ ! -x "$VENV/bin/python" ]]; then
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PINS[@]}"
cd "$ROOT"
"$VENV/bin/python" scripts/mujoco-throughput.py "$@"
