#!/usr/bin/env bash
# robot!'s generated dynamics and Pinocchio's C++ side by side in one run, on the same machine minutes apart:
# Pinocchio's harness (benches/pinocchio/run.sh builds it; PINOCCHIO_BUILD points at the built binaries), then
# `cargo bench --features bench --bench robots`, whose first table is measured the way the harness measures (fastest of 31 repeats).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${PINOCCHIO_BUILD:-${CARGO_TARGET_DIR:-$ROOT/target}/pinocchio-bench}"
if [[ ! -x "$BUILD/bench-lib" ]]; then
    "$ROOT/benches/pinocchio/run.sh" >/dev/null
fi
echo "# $(date -u +%Y-%m-%dT%H:%MZ), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# Pinocchio (the wheel's compiled library)"
"$BUILD/bench-lib" panda="$ROOT/robots/panda/panda.urdf" ur5="$ROOT/robots/ur5/ur5.urdf" \
    solo12+ff="$ROOT/robots/solo12/solo12.urdf:FL_FOOT,FR_FOOT,HL_FOOT,HR_FOOT" \
    anymal+ff="$ROOT/robots/anymal/anymal.urdf:LF_FOOT,RF_FOOT,LH_FOOT,RH_FOOT" \
    g1+ff="$ROOT/robots/g1/g1.urdf:left_ankle_roll_link,right_ankle_roll_link"
echo "# robot!"
cd "$ROOT" && cargo bench -q --features bench --bench robots -- --warm-up-time 1 --measurement-time 2 2>/dev/null | sed -n '/^robot!/,/^$/p' | head -26
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
