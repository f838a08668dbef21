#!/usr/bin/env python3
"""Runs the criterion benches of two commits side by side and prints each benchmark's ratio, new over old.

    benches/compare.py BASE [--rounds R] [--bench NAME ...] [--filter REGEX] [--copy FILE ...] [--out FILE]

BASE is a commit (say `main` or a hash); the other side is the working tree. Each side's bench binaries are built in
a worktree of its own with a target directory of its own (under /tmp/lagrange-compare/), then the binaries run
alternately, old then new, R rounds (default 2), with `--measurement-time 2 --warm-up-time 1`. The machine is shared
and noisy, so a ratio is taken from the two sides' fastest round of the same benchmark, and every round's ratio is
printed too. Benchmarks present on one side only are listed apart. `--copy benches/chain.rs` puts the working
tree's version of a file into the old side's worktree before building, so that a benchmark added since BASE measures
the old compiler too. This is how BENCHMARKS.md's "before and after"
tables are made.
"""

import argparse
import json
import os
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
WORK = Path("/tmp/lagrange-compare")
DEFAULT_BENCHES = ["double_pendulum", "chain", "rigid_bodies", "robots"]
TIME = re.compile(r"^(?P<name>\S.*?)\s*\n?\s*time:\s+\[(?P<lo>[\d.]+) (?P<ulo>\S+) (?P<mid>[\d.]+) (?P<umid>\S+)", re.M)
SCALE = {"ps": 1e-3, "ns": 1.0, "µs": 1e3, "us": 1e3, "ms": 1e6, "s": 1e9}


def run(cmd, cwd, env=None):
    return subprocess.run(cmd, cwd=cwd, env=env, check=True, capture_output=True, text=True).stdout


def build(source: Path, target: Path, benches):
    """The bench binaries of the tree at `source`, by bench name."""
    env = dict(os.environ, CARGO_TARGET_DIR=str(target))
    cmd = ["cargo", "bench", "--features", "bench", "--no-run", "--message-format=json"]
    for b in benches:
        cmd += ["--bench", b]
    out = run(cmd, source, env)
    binaries = {}
    for line in out.splitlines():
        try:
            msg = json.loads(line)
        except json.JSONDecodeError:
            continue
        if msg.get("reason") == "compiler-artifact" and msg.get("executable") and "bench" in msg["target"]["kind"]:
            binaries[msg["target"]["name"]] = msg["executable"]
    return binaries


def measure(binary, filt):
    """Criterion's point estimate per benchmark, in ns."""
    cmd = [binary, "--bench", "--measurement-time", "2", "--warm-up-time", "1"]
    if filt:
        cmd.append(filt)
    out = run(cmd, ROOT)
    return {m["name"].strip(): float(m["mid"]) * SCALE[m["umid"]] for m in TIME.finditer(out)}


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("base")
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--bench", action="append")
    parser.add_argument("--filter")
    parser.add_argument("--copy", action="append", default=[])
    parser.add_argument("--out")
    args = parser.parse_args()
    benches = args.bench or DEFAULT_BENCHES

    WORK.mkdir(exist_ok=True)
    base_tree = WORK / "base"
    if base_tree.exists():
        run(["git", "worktree", "remove", "--force", str(base_tree)], ROOT)
    run(["git", "worktree", "add", "--detach", str(base_tree), args.base], ROOT)
    base_commit = run(["git", "rev-parse", "--short", "HEAD"], base_tree).strip()
    for path in args.copy:
        (base_tree / path).write_bytes((ROOT / path).read_bytes())
    new_commit = run(["git", "rev-parse", "--short", "HEAD"], ROOT).strip()
    dirty = run(["git", "status", "--porcelain", "--untracked-files=no"], ROOT).strip()
    print(f"old: {args.base} ({base_commit}); new: the working tree at {new_commit}{' with changes' if dirty else ''}",
          file=sys.stderr)
    old_bins = build(base_tree, WORK / "target-base", benches)
    new_bins = build(ROOT, WORK / "target-new", benches)

    copied = f"; copied from the new side: {', '.join(args.copy)}" if args.copy else ""
    lines = [f"# {args.base} ({base_commit}) against {new_commit}{' + changes' if dirty else ''}, "
             f"{args.rounds} alternated rounds{copied}; `uptime`: {run(['uptime'], ROOT).strip()}", ""]
    lines.append("| bench | benchmark | old (ns) | new (ns) | new / old | per round |")
    lines.append("|---|---|---:|---:|---:|---|")
    for bench in benches:
        if bench not in old_bins or bench not in new_bins:
            lines.append(f"| {bench} | (missing on one side) | | | | |")
            continue
        rounds = []
        for _ in range(args.rounds):
            rounds.append((measure(old_bins[bench], args.filter), measure(new_bins[bench], args.filter)))
        names = [n for n in rounds[0][1] if n in rounds[0][0]]
        for name in names:
            old = min(r[0][name] for r in rounds if name in r[0])
            new = min(r[1][name] for r in rounds if name in r[1])
            per = ", ".join(f"{r[1][name] / r[0][name]:.2f}" for r in rounds if name in r[0] and name in r[1])
            lines.append(f"| {bench} | {name} | {old:.1f} | {new:.1f} | {new / old:.2f} | {per} |")
        only = sorted(set(rounds[0][0]) ^ set(rounds[0][1]))
        for name in only:
            side = "old" if name in rounds[0][0] else "new"
            lines.append(f"| {bench} | {name} ({side} only) | | | | |")
        print(f"{bench}: done", file=sys.stderr)
    text = "\n".join(lines) + "\n"
    print(text)
    if args.out:
        Path(args.out).write_text(text)
    run(["git", "worktree", "remove", "--force", str(base_tree)], ROOT)


if __name__ == "__main__":
    main()
