#!/usr/bin/env python3
"""The README's table from criterion's saved estimates of the side_by_side bench.

Usage: python3 table.py CRITERION_DIR BASELINE [BASELINE ...]
Times (criterion's mean, ns per call) are those of the first baseline; each baseline adds its own ratios.
"""
import json
import os
import sys


def load(root, baseline):
    """{(group, function): mean ns} of one saved baseline."""
    out = {}
    for dirpath, _, files in os.walk(root):
        if os.path.basename(dirpath) != baseline or "estimates.json" not in files:
            continue
        with open(os.path.join(dirpath, "benchmark.json")) as f:
            bench = json.load(f)
        with open(os.path.join(dirpath, "estimates.json")) as f:
            mean = json.load(f)["mean"]["point_estimate"]
        out[(bench["group_id"], bench["function_id"])] = mean
    return out


def fmt(ns):
    if ns is None:
        return "—"
    return f"{ns / 1e6:.2f} ms" if ns >= 1e5 else f"{ns:.1f}"


def ratio(a, b):
    return "—" if a is None or b is None else f"{a / b:.2f}"


def main():
    root, baselines = sys.argv[1], sys.argv[2:]
    runs = [load(root, b) for b in baselines]
    systems = ["dp"] + [f"chain{n:02}" for n in range(2, 11)]
    functions = ["M", "C", "g", "forward dynamics"]
    print("| system | function | lagrange, fields | symplex, arguments | ratio (runs) "
          "| lagrange, numbers | symplex, numbers | ratio (runs) | hand-written | lagrange/hand-written (runs) |")
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for system in systems:
        for function in functions:
            group = f"{system} {function}"
            get = lambda run, f: run.get((group, f))
            hand = lambda run: run.get(("dp hand-written", function)) if system == "dp" else None
            first = runs[0]
            cells = [
                system, function,
                fmt(get(first, "lagrange fields")), fmt(get(first, "symplex arguments")),
                " / ".join(ratio(get(r, "lagrange fields"), get(r, "symplex arguments")) for r in runs),
                fmt(get(first, "lagrange numbers")), fmt(get(first, "symplex numbers")),
                " / ".join(ratio(get(r, "lagrange numbers"), get(r, "symplex numbers")) for r in runs),
                fmt(hand(first)),
                " / ".join(ratio(get(r, "lagrange fields"), hand(r)) for r in runs) if system == "dp" else "—",
            ]
            print("| " + " | ".join(cells) + " |")
    print()
    print("| derivation | symplex | lagrange | lagrange/symplex (runs) |")
    print("|---|---:|---:|---:|")
    for system in ["dp", "chain08"]:
        get = lambda run, who: run.get(("derivation", f"{system} {who}"))
        print(f"| {system} | {fmt(get(runs[0], 'symplex'))} | {fmt(get(runs[0], 'lagrange'))} | "
              + " / ".join(ratio(get(r, "lagrange"), get(r, "symplex")) for r in runs) + " |")


if __name__ == "__main__":
    main()
