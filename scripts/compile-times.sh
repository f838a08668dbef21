#!/usr/bin/env bash
# Compile time by size (BENCHMARKS.md, "Compile time by size"): a scratch crate depending on this workspace declares
# one system and calls its forward dynamics; for each size the crate's debug and release build times and the
# macro's expansion time (rustc's expand_crate pass) are printed as a Markdown table row.
#
#   scripts/compile-times.sh            # chains 2..30, rod arms 4..12, the UR5 and the Panda
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
WORK="${COMPILE_TIMES_DIR:-$(mktemp -d)}"
mkdir -p "$WORK/src"
cat > "$WORK/Cargo.toml" <<TOML
[package]
name = "compile-times"
version = "0.1.0"
edition = "2024"

[dependencies]
lagrange = { path = "$ROOT" }

[workspace]
TOML
cd "$WORK"
measure() {
    python3 "$ROOT/scripts/compile-times-gen.py" "$1" "$2" "$ROOT" > src/main.rs
    local d r e
    d=$( { /usr/bin/time -f "%e" env CARGO_TARGET_DIR="$WORK/target" cargo build -q 2>&1 >/dev/null; } 2>&1 | tail -1 )
    r=$( { /usr/bin/time -f "%e" env CARGO_TARGET_DIR="$WORK/target" cargo build -q --release 2>&1 >/dev/null; } 2>&1 | tail -1 )
    # A separate target directory: RUSTC_BOOTSTRAP would invalidate the other builds' dependencies.
    e=$(CARGO_TARGET_DIR="$WORK/target-z" RUSTC_BOOTSTRAP=1 cargo rustc -q --release -- -Z time-passes 2>&1 \
        | grep -E "^time: .*expand_crate" | awk '{print $2}' | head -1)
    echo "| $1 | $2 | ${d} s | ${r} s | ${e%;} s |"
}
measure chain 2 > /dev/null  # builds the dependencies
echo "| system | n | debug build | release build | macro (release) |"
echo "|---|---:|---:|---:|---:|"
for n in 2 4 8 12 20 30; do measure chain "$n"; done
for n in 4 6 8 10 12; do measure rods "$n"; done
measure ur5 6
measure panda 7
