#!/usr/bin/env bash
# The generated derivatives (issue 23) and Pinocchio's analytic ones side by side in one run: Pinocchio's harness
# (benches/pinocchio/run.sh builds it; PINOCCHIO_BUILD points at the binaries), then `cargo bench --bench derivatives`:
# the Panda, the UR5 and the Kinova on fixed bases, Solo-12 on a free flyer (`solo12+ff`).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${PINOCCHIO_BUILD:-${CARGO_TARGET_DIR:-$ROOT/target}/pinocchio-bench}"
# run.sh rebuilds the harness when bench.cpp changed, and rewrites benches/pinocchio/results.txt.
"$ROOT/benches/pinocchio/run.sh" >/dev/null
echo "# $(date -u +%Y-%m-%dT%H:%MZ), load average $(cut -d' ' -f1-3 /proc/loadavg)"
for build in lib header; do
    echo "# Pinocchio ($build)"
    "$BUILD/bench-$build" panda="$ROOT/robots/panda/panda.urdf" ur5="$ROOT/robots/ur5/ur5.urdf" \
        kinova="$ROOT/robots/kinova/kinova.urdf" solo12+ff="$ROOT/robots/solo12/solo12.urdf" |
        grep -E "robot|aba |rnea |d_rnea|d_aba|coriolis"
done
echo "# lagrange"
cd "$ROOT" && cargo bench -q --features bench --bench derivatives 2>/dev/null
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
