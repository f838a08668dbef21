#!/usr/bin/env bash
# Expands robot! on serial chains of 10 to 100 revolute links (generated URDF files, axes x, y, z in turn) and prints
# each one's macro time, peak memory and operation counts (lagrange-expand), the size of its expansion (tokens and
# text, the largest functions: the chain_sizes example), and with --build the time, peak memory and load of building
# a small user crate calling forward_dynamics and inverse_dynamics once, in debug and in release with default flags:
# BENCHMARKS.md, "Long serial chains in robot!". Usage: scripts/long-chains.sh [--build] [N...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD=0
if [ "${1:-}" = "--build" ]; then
    BUILD=1
    shift
fi
DIR="$(mktemp -d)"
trap 'rm -rf "$DIR"' EXIT
cd "$ROOT"
TARGET="${CARGO_TARGET_DIR:-$ROOT/target}"
cargo build -q -p lagrange-expand
cargo build -q -p lagrange-compiler --example chain_sizes

# The chain of $1 links as a URDF file.
chain() {
    local k=$1
    echo '<?xml version="1.0"?>'
    echo "<robot name=\"chain$k\"><link name=\"l0\"/>"
    local axis=("1 0 0" "0 1 0" "0 0 1")
    for i in $(seq 1 "$k"); do
        echo "<link name=\"l$i\"><inertial><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><mass value=\"0.5\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.0005\"/></inertial></link>"
        echo "<joint name=\"j$i\" type=\"revolute\"><parent link=\"l$((i - 1))\"/><child link=\"l$i\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"${axis[$((i % 3))]}\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint>"
    done
    echo '</robot>'
}

# A user crate in its own directory and target, depending on the facade by path: one robot, one call each of
# forward_dynamics and inverse_dynamics. LONG_CHAINS_TARGET keeps its target directory between runs.
if [ "$BUILD" = 1 ]; then
    USER_CRATE="$DIR/user"
    USER_TARGET="${LONG_CHAINS_TARGET:-$DIR/user-target}"
    mkdir -p "$USER_CRATE/src"
    cat > "$USER_CRATE/Cargo.toml" <<TOML
[package]
name = "chain-user"
version = "0.1.0"
edition = "2024"
publish = false

[dependencies]
lagrange = { path = "$ROOT" }

[workspace]
TOML
    user_main() {
        local k=$1
        cat > "$USER_CRATE/src/main.rs" <<RUST
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! { pub struct Chain { urdf: "chain.urdf" } }

fn main() {
    let chain = Chain::new();
    let q = SVector::<f64, $k>::from_fn(|i, _| 0.01 * i as f64);
    let zero = SVector::<f64, $k>::zeros();
    let qdd = chain.forward_dynamics(&q, &zero, &zero).expect("M is positive definite");
    let tau = chain.inverse_dynamics(&q, &zero, &qdd);
    println!("{}", tau.norm());
}
RUST
    }
    # The dependencies first, so that each measurement is the user crate's build alone.
    chain 2 > "$USER_CRATE/chain.urdf"
    user_main 2
    (cd "$USER_CRATE" && CARGO_TARGET_DIR="$USER_TARGET" cargo build -q && CARGO_TARGET_DIR="$USER_TARGET" cargo build -q --release)
fi

for n in "${@:-10 20 40 60 100}"; do
    for k in $n; do
        chain "$k" > "$DIR/chain$k.urdf"
        echo "robot! { pub struct Chain$k { urdf: \"$DIR/chain$k.urdf\" } }" > "$DIR/chain$k.rs"
        echo "== $k links ($(uptime | sed 's/.*load average: //'))"
        /usr/bin/time -f "macro time %e s, peak memory %M KB" "$TARGET/debug/lagrange-expand" --no-code "$DIR/chain$k.rs" |
            grep -E "error|mass_matrix |coriolis_matrix|inverse_dynamics|kinetic_energy" || true
        "$TARGET/debug/examples/chain_sizes" "$DIR/chain$k.urdf" > "$DIR/sizes"
        head -6 "$DIR/sizes"
        if [ "$BUILD" = 1 ]; then
            cp "$DIR/chain$k.urdf" "$USER_CRATE/chain.urdf"
            user_main "$k"
            for profile in dev release; do
                flag=""
                [ "$profile" = release ] && flag="--release"
                load="$(uptime | sed 's/.*load average: //' | cut -d, -f1)"
                if (cd "$USER_CRATE" && CARGO_TARGET_DIR="$USER_TARGET" /usr/bin/time -f "%e %M" -o "$DIR/time" \
                    cargo build -q $flag 2> "$DIR/build.log"); then
                    read -r wall rss < "$DIR/time"
                    echo "build $profile: $wall s, peak $((rss / 1024)) MB, load $load"
                else
                    echo "build $profile: failed (load $load): $(grep -m1 -E '^error' "$DIR/build.log" || tail -1 "$DIR/build.log")"
                fi
            done
        fi
    done
done
