#!/usr/bin/env python3
"""The source of the scratch crate of scripts/compile-times.sh: one system of a kind and size, and a main that calls
its forward dynamics. Usage: compile-times-gen.py chain|rods|ur5|panda N ROOT"""
import sys
kind, n, root = sys.argv[1], int(sys.argv[2]), sys.argv[3]
if kind in ("panda", "ur5"):
    decl = f'lagrange::robot! {{ pub struct Sys {{ urdf: "{root}/robots/{kind}/{kind}.urdf" }} }}'
elif kind == "chain":
    decl = f"lagrange::planar_chain! {{ pub struct Sys {{ links: {n} }} }}"
else:
    qs = [f"q{i}" for i in range(1, n+1)]
    lets = []
    for i in range(1, n+1):
        ang = lambda k: " + ".join(qs[:k])
        xs = " + ".join([f"l * sin({ang(k)})" for k in range(1, i)] + [f"l / 2.0 * sin({ang(i)})"])
        ys = " + ".join([f"-l * cos({ang(k)})" for k in range(1, i)] + [f"-l / 2.0 * cos({ang(i)})"])
        lets.append(f"let x{i} = {xs}; let y{i} = {ys};")
    trans = " + ".join(f"dot(x{i}).powi(2) + dot(y{i}).powi(2)" for i in range(1, n+1))
    rot = " + ".join("(" + " + ".join(f"dot({q})" for q in qs[:i]) + ").powi(2)" for i in range(1, n+1))
    pot = " + ".join(f"y{i}" for i in range(1, n+1))
    decl = f"""lagrange::lagrangian! {{ pub struct Sys {{
        coordinates: [{", ".join(qs)}],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        {" ".join(lets)}
        kinetic: m / 2.0 * ({trans}) + m * l.powi(2) / 24.0 * ({rot}),
        potential: m * g * ({pot}),
    }} }}"""
print(decl)
print(f"""
use lagrange::prelude::*;
fn main() {{
    let s = Sys::new();
    let q = lagrange::nalgebra::SVector::<f64, {n}>::repeat(0.1);
    let qdd = s.forward_dynamics(&q, &q, &q).unwrap();
    println!("{{}}", qdd[0]);
}}""")
