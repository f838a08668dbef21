#!/usr/bin/env bash
# Makes the venv with the pinned Pinocchio and example-robot-data, re-imports the robots' URDFs and records the
# Pinocchio reference data into tests/data/pinocchio/. CI never runs this: it reads the committed JSON.
#
#   scripts/pinocchio-reference.sh            # venv in /work/venv-robots, or wherever PINOCCHIO_VENV says
#
# `cmeel-eigen` is not needed here; it is pinned with the rest because benches/pinocchio/run.sh uses the same venv
# and needs Eigen's headers, which the `pin` wheel does not depend on at run time.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${PINOCCHIO_VENV:-/work/venv-robots}"
PYTHON="${PYTHON:-python3}"

# The versions the committed data was recorded with; change them only together with a re-recording.
PINS=(pin==4.1.0 example-robot-data==6.0.0 cmeel-eigen==3.4.1 numpy==2.4.6)

if [[ ! -x "$VENV/bin/python" ]]; then
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PINS[@]}"

cd "$ROOT"
# The URDFs first (a no-op while the package is unchanged: the script checks the files against it), then the data.
"$VENV/bin/python" robots/import.py
"$VENV/bin/python" scripts/pinocchio-reference.py "$@"
git -C "$ROOT" diff --stat -- robots tests/data/pinocchio || true
