#!/bin/bash
# Builds the fuzz targets with libFuzzer's coverage instrumentation (stable `-C` flags only, no sanitizer: what
# `cargo fuzz build -s none` passes) and runs each for a bounded time, one at a time, with a timeout and a memory
# limit per input. Usage, from anywhere: fuzz/run.sh [SECONDS_PER_TARGET] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")"
secs=${1:-120}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(macros bodies urdf sections expand)
export CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target}
export RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 \
-Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table \
-Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing -Cdebug-assertions -Coverflow-checks"
host=$(rustc -vV | sed -n 's/^host: //p')
# The explicit target keeps the flags off build scripts and proc macros, as cargo-fuzz does.
cargo build --release --target "$host" --bins
for t in "${targets[@]}"; do
    mkdir -p "corpus/$t" "artifacts/$t"
    echo "=== $t: $secs s"
    # Fork mode with the ignore flags goes on after a finding; every finding is still written to artifacts/.
    "$CARGO_TARGET_DIR/$host/release/$t" "corpus/$t" "seeds/$t" -fork=1 -ignore_crashes=1 -ignore_timeouts=1 \
        -ignore_ooms=1 -max_total_time="$secs" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
        -artifact_prefix="artifacts/$t/"
done
ls artifacts/*/ 2>/dev/null
