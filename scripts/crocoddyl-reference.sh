#!/usr/bin/env bash
# Makes the venv with the pinned Crocoddyl and Pinocchio, solves the three reference problems and records them into
# tests/data/crocoddyl/ (scripts/crocoddyl-reference.py says what each problem is). CI never runs this: the tests read
# the committed JSON.
#
#   scripts/crocoddyl-reference.sh             # record every problem (venv in /tmp/crocoddyl-venv or $CROCODDYL_VENV)
#   scripts/crocoddyl-reference.sh --timing    # time both sides in one go: Crocoddyl, then our solver
#                                              # (cargo run --release --example ocp_timing), same problems, same machine
#
# crocoddyl 3.2.1 must run with pin 4.0.0: with pin 4.1.0 its free-forward-dynamics model silently loses gravity.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${CROCODDYL_VENV:-/tmp/crocoddyl-venv}"
PYTHON="${PYTHON:-python3}"

# The versions the committed data was recorded with; change them only together with a re-recording.
PINS=(crocoddyl==3.2.1 pin==4.0.0 example-robot-data==5.0.0 numpy==2.4.6)

if [[ ! -x "$VENV/bin/python" ]]; then
    "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/python" -m pip install --quiet --disable-pip-version-check "${PINS[@]}"

cd "$ROOT"
if [[ "${1:-}" == "--timing" ]]; then
    shift
    "$VENV/bin/python" scripts/crocoddyl-reference.py --timing-only "$@"
    cargo run --quiet --release --example ocp_timing -- "$@"
else
    "$VENV/bin/python" scripts/crocoddyl-reference.py "$@"
    git -C "$ROOT" diff --stat -- tests/data/crocoddyl || true
fi
