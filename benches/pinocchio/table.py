#!/usr/bin/env python3
"""Prints benches/pinocchio/results.txt as the Markdown tables of BENCHMARKS.md's Pinocchio section."""

import pathlib

NAMES = {"panda": "Panda", "ur5": "UR5", "kinova": "Kinova"}
FUNCTIONS = {"aba": "aba", "aba_world": "aba (world)", "crba": "crba", "crba_world": "crba (world)", "rnea": "rnea",
             "coriolis": "computeCoriolisMatrix", "gravity": "computeGeneralizedGravity"}

rows, build = {}, None
for line in (pathlib.Path(__file__).parent / "results.txt").read_text().splitlines():
    if line.startswith("# build "):
        build = line.split()[2].rstrip(":")
    elif line and not line.startswith(("#", "robot")):
        robot, nv, function, median, fastest = line.split()
        rows[(build, robot, function)] = (int(nv), float(median), float(fastest))

print("| robot | nv | function | lib median | lib min | header median | header min |")
print("|---|---:|---|---:|---:|---:|---:|")
for robot, name in NAMES.items():
    for i, (function, label) in enumerate(FUNCTIONS.items()):
        nv, lm, lf = rows[("lib", robot, function)]
        _, hm, hf = rows[("header", robot, function)]
        lead = f"| {name} | {nv} |" if i == 0 else "| | |"
        print(f"{lead} {label} | {lm:.0f} | {lf:.0f} | {hm:.0f} | {hf:.0f} |")
print()
chains = sorted({int(r[1:][0][5:]) for r in rows if r[1].startswith("chain")})
print("| n | " + " | ".join(str(n) for n in chains) + " |")
print("|---|" + "---:|" * len(chains))
for function in ("aba", "rnea"):
    print(f"| {function} | " + " | ".join(f"{rows[('lib', f'chain{n}', function)][2]:.0f}" for n in chains) + " |")
