#!/usr/bin/env bash
# Times the generated functions of the reference systems (benches/interleaved/src/main.rs: the double pendulum,
# the quadrotor, the spatial arm, chains of 4 and 8 links, the Panda and the UR5) with lagrange at BASE and with the
# working tree, alternately, and prints each function's ns per call on both sides and the ratio new / old.
#
#   benches/interleaved.sh BASE [RUNS]      # RUNS alternations, 3 by default
#
# Both sides compile the same declarations, the working tree's, against their own lagrange, in their own target
# directory under /tmp/lagrange-interleaved/. Needs git, cargo and python3.
set -euo pipefail
base=${1:?usage: benches/interleaved.sh BASE [RUNS]}
runs=${2:-3}
root=$(cd "$(dirname "$0")/.." && pwd)
work=/tmp/lagrange-interleaved
mkdir -p "$work"
git -C "$root" worktree remove --force "$work/base" 2>/dev/null || true
git -C "$root" worktree add --detach "$work/base" "$base" >/dev/null

for side in old new; do
  tree=$root; [ "$side" = old ] && tree=$work/base
  mkdir -p "$work/$side"
  ln -sfn "$root/robots" "$work/$side/robots"
  cat > "$work/$side/Cargo.toml" <<TOML
[package]
name = "interleaved-$side"
version = "0.1.0"
edition = "2024"
publish = false

[[bin]]
name = "interleaved-$side"
path = "$root/benches/interleaved/src/main.rs"

[dependencies]
lagrange = { path = "$tree" }

[profile.release]
debug = false

[workspace]
TOML
  echo "building $side ($tree)" >&2
  CARGO_TARGET_DIR=$work/target-$side cargo build -q --release --manifest-path "$work/$side/Cargo.toml"
done

for r in $(seq "$runs"); do
  "$work/target-old/release/interleaved-old" 40 > "$work/old.$r"
  "$work/target-new/release/interleaved-new" 40 > "$work/new.$r"
done

python3 - "$work" "$runs" "$base" <<'PY'
import sys
work, runs, base = sys.argv[1], int(sys.argv[2]), sys.argv[3]
load = lambda p: dict((l.rsplit('\t', 1)[0], float(l.rsplit('\t', 1)[1])) for l in open(p) if '\t' in l)
old = [load(f'{work}/old.{r}') for r in range(1, runs + 1)]
new = [load(f'{work}/new.{r}') for r in range(1, runs + 1)]
print(f'| function | {base} (ns) | working tree (ns) | new / old | per run |')
print('|---|---:|---:|---:|---|')
for k in old[0]:
    o, n = min(d[k] for d in old), min(d[k] for d in new)
    per = ', '.join(f'{new[i][k] / old[i][k]:.2f}' for i in range(runs))
    print(f'| {k} | {o:.1f} | {n:.1f} | {n / o:.3f} | {per} |')
PY
git -C "$root" worktree remove --force "$work/base"
