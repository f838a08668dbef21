#!/usr/bin/env bash
# lagrange's batch throughput and MuJoCo's side by side in one run, minutes apart on the same machine (issue 28):
# scripts/mujoco-throughput.sh re-records MuJoCo's figures into tests/data/mujoco/ (its single-thread part pins
# itself to one core), then benches/batch.rs prints lagrange's beside them: its single-thread part pinned to one
# core with taskset, its parallel part on every core.
#
#   benches/batch-vs-mujoco.sh                    # MUJOCO_VENV as in scripts/mujoco-throughput.sh
#   RUSTFLAGS="-C target-cpu=native" benches/batch-vs-mujoco.sh    # lagrange's side with the CPU's own features
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$ROOT"
echo "# $(date -u +%Y-%m-%dT%H:%MZ), load average $(cut -d' ' -f1-3 /proc/loadavg), $(nproc) cores," \
    "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(rustc --version), RUSTFLAGS='${RUSTFLAGS:-}'"
echo "# MuJoCo (scripts/mujoco-throughput.sh)"
scripts/mujoco-throughput.sh
# Built first, so that the compilation does not share the machine with the timings.
cargo bench -q --features bench,batch --bench batch --no-run 2>/dev/null
echo "# lagrange (benches/batch.rs), one thread pinned to core 0"
taskset -c 0 cargo bench -q --features bench,batch --bench batch -- single 2>/dev/null
echo "# lagrange, every core"
cargo bench -q --features bench,batch --bench batch -- parallel 2>/dev/null | tail -n +4
echo "# load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
