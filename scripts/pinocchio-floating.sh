#!/usr/bin/env bash
# Records Pinocchio 4.1 dynamics of the floating-base robots (Solo-12, ANYmal) into tests/data/pinocchio/ (issue 24),
# in the venv of scripts/pinocchio-reference.sh. CI never runs this: it reads the committed JSON.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${PINOCCHIO_VENV:-/work/venv-robots}"
PINS=(pin==4.1.0 example-robot-data==6.0.0 numpy==2.4.6)
if [[ ! -x "$VENV/bin/python" ]]; then
    "${PYTHON:-python3}" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PINS[@]}"
cd "$ROOT"
"$VENV/bin/python" scripts/pinocchio-floating.py "$@"
