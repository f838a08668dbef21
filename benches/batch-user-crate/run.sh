#!/usr/bin/env bash
# Builds the user crate once per variant of flags, each in its own target directory, then times every variant
# pinned to one core, interleaved over ROUNDS rounds so that the machine's load moves every variant alike.
#
#   benches/batch-user-crate/run.sh                            # ROUNDS=3, every variant
#   VARIANTS="default native" benches/batch-user-crate/run.sh   # some of them
set -euo pipefail
HERE="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
cd "$HERE"
TARGETS="${TARGETS:-/tmp/lagrange-user-crate}"
ROUNDS="${ROUNDS:-3}"
declare -A FLAGS=(
    [default]=""
    [native]="-C target-cpu=native"
    [x86-64-v3]="-C target-cpu=x86-64-v3"
    [x86-64-v3-no-fma]="-C target-cpu=x86-64-v3 -C target-feature=-fma"
    [default-fma]="-C target-feature=+fma"
)
read -r -a VARIANTS <<< "${VARIANTS:-default default-cgu1 default-fma x86-64-v3-no-fma x86-64-v3 native}"
for variant in "${VARIANTS[@]}"; do
    if [[ "$variant" == default-cgu1 ]]; then
        # One codegen unit for the user crate alone (where the generated code is), default flags.
        RUSTFLAGS="" CARGO_TARGET_DIR="$TARGETS/$variant" cargo build -q --release \
            --config 'profile.release.package.lagrange-user-crate.codegen-units=1'
    else
        RUSTFLAGS="${FLAGS[$variant]}" CARGO_TARGET_DIR="$TARGETS/$variant" cargo build -q --release
    fi
done
echo "# $(date -u +%Y-%m-%dT%H:%MZ), load average $(cut -d' ' -f1-3 /proc/loadavg), $(rustc --version)"
for round in $(seq "$ROUNDS"); do
    for variant in "${VARIANTS[@]}"; do
        # One rayon thread: the rollouts' figures are the process's CPU time on one core.
        printf '%-18s %s\n' "$variant" "$(RAYON_NUM_THREADS=1 taskset -c 0 "$TARGETS/$variant/release/panda-timing")"
    done
done
