#!/usr/bin/env bash
# Runs OMPL 2.0.1's control planners on the three planning problems and records the results into
# tests/data/ompl/planning.json (scripts/ompl-planning.py). Installs OMPL from its wheel into a venv under /tmp.
# Takes about 30 minutes: 3 problems × 2 planners × 20 seeds, up to 10 s each.
set -euo pipefail
cd "$(dirname "$0")/.."

venv=/tmp/lagrange-ompl-venv
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
# The wheel exists for CPython 3.11 on x86_64 Linux; `pip download --no-deps ompl==2.0.1` tells whether it can be had.
"$venv/bin/pip" install --quiet ompl==2.0.1
"$venv/bin/python" scripts/ompl-planning.py tests/data/ompl/planning.json "$@"
