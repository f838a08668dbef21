#!/usr/bin/env bash
# Expands robot! on serial chains of 10 to 100 revolute links (generated URDF files, axes x, y, z in turn) with
# lagrange-expand and prints each one's macro time, peak memory and operation counts: BENCHMARKS.md, "Long serial
# chains in robot!". Usage: scripts/long-chains.sh [N...]
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
DIR="$(mktemp -d)"
trap 'rm -rf "$DIR"' EXIT
cd "$ROOT"
cargo build -q -p lagrange-expand
for n in "${@:-10 20 40 60 100}"; do
    for k in $n; do
        {
            echo '<?xml version="1.0"?>'
            echo "<robot name=\"chain$k\"><link name=\"l0\"/>"
            for i in $(seq 1 "$k"); do
                axis=("1 0 0" "0 1 0" "0 0 1")
                echo "<link name=\"l$i\"><inertial><origin xyz=\"0 0 0.05\" rpy=\"0 0 0\"/><mass value=\"0.5\"/><inertia ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.0005\"/></inertial></link>"
                echo "<joint name=\"j$i\" type=\"revolute\"><parent link=\"l$((i - 1))\"/><child link=\"l$i\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/><axis xyz=\"${axis[$((i % 3))]}\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"5\"/></joint>"
            done
            echo '</robot>'
        } > "$DIR/chain$k.urdf"
        echo "robot! { pub struct Chain$k { urdf: \"$DIR/chain$k.urdf\" } }" > "$DIR/chain$k.rs"
        echo "== $k links"
        /usr/bin/time -f "macro time %e s, peak memory %M KB" target/debug/lagrange-expand --no-code "$DIR/chain$k.rs" |
            grep -E "mass_matrix |coriolis_matrix|inverse_dynamics|kinetic_energy"
    done
done
