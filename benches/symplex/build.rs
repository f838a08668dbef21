//! Derives the double pendulum and the planar chains n = 2..10 with symplex, as a symplex user does in a build
//! script, and writes the generated functions into `OUT_DIR/symplex_generated.rs`; writes the lagrange declarations
//! of the same systems into `OUT_DIR/lagrange_declarations.rs`.

use std::fmt::Write as _;
use std::path::PathBuf;

#[path = "src/numbers.rs"]
mod numbers;
// The derivation bench uses `derive_chain_mcg`, the build script only `derive_chain`.
#[allow(dead_code)]
#[path = "src/symplex_model.rs"]
mod symplex_model;

use numbers::{GRAVITY_HUNDREDTHS, length_hundredths, mass_hundredths};
use symplex_model::{Parameters, derive_chain};

/// The chains compared, besides the double pendulum.
const CHAINS: std::ops::RangeInclusive<usize> = 2..=10;

/// A number in hundredths as a decimal literal, exactly the rational that symplex was given.
fn decimal(hundredths: i64) -> String {
    format!("{}.{:02}", hundredths / 100, hundredths % 100)
}

/// The arguments `q[0], …` (and `qd[0], …`) and the parameters `self.p[0], …` of one generated call.
fn call(name: &str, n: usize, velocities: bool, parameters: Parameters) -> String {
    let mut args: Vec<String> = (0..n).map(|i| format!("q[{i}]")).collect();
    if velocities {
        args.extend((0..n).map(|i| format!("qd[{i}]")));
    }
    if parameters == Parameters::Symbols {
        args.extend((0..2 * n + 1).map(|i| format!("self.p[{i}]")));
    }
    format!("{name}({})", args.join(", "))
}

/// One module `name` holding symplex's four functions and the `System` that adapts them to nalgebra.
fn symplex_module(out: &mut String, name: &str, n: usize, coordinate: &str, parameters: Parameters) {
    let generated =
        derive_chain(n, coordinate, parameters).unwrap_or_else(|e| panic!("symplex failed to derive {name}: {e}"));
    let system = match parameters {
        Parameters::Symbols => format!(
            "/// The system with its parameters `[m1…m{n}, l1…l{n}, g]` passed to every generated function.\n\
             #[derive(Clone, Copy, Debug)]\npub struct System {{ /// `[m1…m{n}, l1…l{n}, g]`.\n pub p: [f64; {}] }}",
            2 * n + 1
        ),
        Parameters::Numbers => {
            "/// The system with its parameters folded into the generated code.\n#[derive(Clone, Copy, Debug)]\n\
             pub struct System;"
                .to_string()
        }
    };
    let (mass, coriolis) = (call("mass", n, false, parameters), call("coriolis", n, true, parameters));
    let (gravity, bias) = (call("gravity", n, false, parameters), call("bias", n, true, parameters));
    writeln!(
        out,
        "/// symplex's code for {name}.\npub mod {name} {{\n#![allow(clippy::all, clippy::pedantic, unused)]\n\
         use nalgebra::{{SMatrix, SVector}};\n{}\n{}\n{}\n{}\n{system}\n\
         impl crate::SymplexSystem<{n}> for System {{\n\
         type Square = [f64; {nn}];\ntype Column = [f64; {n}];\n\
         #[inline] fn mass_raw(&self, q: &SVector<f64, {n}>) -> [f64; {nn}] {{ {mass} }}\n\
         #[inline] fn coriolis_raw(&self, q: &SVector<f64, {n}>, qd: &SVector<f64, {n}>) -> [f64; {nn}] {{ {coriolis} }}\n\
         #[inline] fn gravity_raw(&self, q: &SVector<f64, {n}>) -> [f64; {n}] {{ {gravity} }}\n\
         #[inline] fn bias_raw(&self, q: &SVector<f64, {n}>, qd: &SVector<f64, {n}>) -> [f64; {n}] {{ {bias} }}\n\
         #[inline] fn mass(&self, q: &SVector<f64, {n}>) -> SMatrix<f64, {n}, {n}> {{ SMatrix::from_row_slice(&{mass}) }}\n\
         #[inline] fn coriolis(&self, q: &SVector<f64, {n}>, qd: &SVector<f64, {n}>) -> SMatrix<f64, {n}, {n}> {{ SMatrix::from_row_slice(&{coriolis}) }}\n\
         #[inline] fn gravity(&self, q: &SVector<f64, {n}>) -> SVector<f64, {n}> {{ SVector::from_row_slice(&{gravity}) }}\n\
         #[inline] fn bias(&self, q: &SVector<f64, {n}>, qd: &SVector<f64, {n}>) -> SVector<f64, {n}> {{ SVector::from_row_slice(&{bias}) }}\n\
         }}\n}}",
        generated.mass,
        generated.coriolis,
        generated.gravity,
        generated.bias,
        nn = n * n,
    )
    .unwrap();
}

/// The `lagrangian!` declaration of the chain with the numbers of the folded variant written into T and V, in the
/// form of `lagrange_compiler`'s `chain_body`.
fn lagrange_numbers(out: &mut String, name: &str, n: usize, coordinate: &str) {
    let q: Vec<String> = (1..=n).map(|i| format!("{coordinate}{i}")).collect();
    let mut lets = String::new();
    for i in 1..=n {
        let (l, qi) = (decimal(length_hundredths(i)), &q[i - 1]);
        if i == 1 {
            write!(lets, "let x1 = {l} * sin({qi}); let y1 = -{l} * cos({qi}); ").unwrap();
        } else {
            let p = i - 1;
            write!(lets, "let x{i} = x{p} + {l} * sin({qi}); let y{i} = y{p} - {l} * cos({qi}); ").unwrap();
        }
    }
    let kinetic: Vec<String> = (1..=n)
        .map(|i| format!("{} / 2.0 * (dot(x{i}).powi(2) + dot(y{i}).powi(2))", decimal(mass_hundredths(i))))
        .collect();
    let potential: Vec<String> = (1..=n).map(|i| format!("{} * y{i}", decimal(mass_hundredths(i)))).collect();
    writeln!(
        out,
        "lagrange::lagrangian! {{\n/// {name}: the chain of {n} links with its numbers written into T and V.\n\
         pub struct {name} {{\ncoordinates: [{}],\n{lets}\nkinetic: {},\npotential: {} * ({}),\n}}\n}}",
        q.join(", "),
        kinetic.join(" + "),
        decimal(GRAVITY_HUNDREDTHS),
        potential.join(" + "),
    )
    .unwrap();
}

/// `planar_chain!` of `n` links and its constructor from `[m1…mn, l1…ln, g]`.
fn lagrange_chain(out: &mut String, n: usize) {
    let fields: Vec<String> = (1..=n)
        .map(|i| format!("m{i}: p[{}]", i - 1))
        .chain((1..=n).map(|i| format!("l{i}: p[{}]", n + i - 1)))
        .chain([format!("g: p[{}]", 2 * n)])
        .collect();
    writeln!(
        out,
        "lagrange::planar_chain! {{ pub struct Chain{n:02} {{ links: {n} }} }}\n\
         /// The {n}-link chain with the parameters `[m1…m{n}, l1…l{n}, g]`.\n\
         #[must_use]\npub fn chain{n:02}(p: &[f64; {}]) -> Chain{n:02} {{ Chain{n:02} {{ {} }} }}",
        2 * n + 1,
        fields.join(", "),
    )
    .unwrap();
}

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rerun-if-changed=src/symplex_model.rs");
    let out_dir = PathBuf::from(std::env::var_os("OUT_DIR").expect("cargo sets OUT_DIR"));

    let mut symplex = String::new();
    let mut lagrange = String::new();
    for (variant, parameters) in [("symbols", Parameters::Symbols), ("numbers", Parameters::Numbers)] {
        symplex_module(&mut symplex, &format!("dp_{variant}"), 2, "th", parameters);
        for n in CHAINS {
            symplex_module(&mut symplex, &format!("chain{n:02}_{variant}"), n, "q", parameters);
        }
    }
    lagrange_numbers(&mut lagrange, "DoublePendulumNumbers", 2, "th");
    for n in CHAINS {
        lagrange_chain(&mut lagrange, n);
        lagrange_numbers(&mut lagrange, &format!("Chain{n:02}Numbers"), n, "q");
    }
    std::fs::write(out_dir.join("symplex_generated.rs"), symplex).expect("OUT_DIR is writable");
    std::fs::write(out_dir.join("lagrange_declarations.rs"), lagrange).expect("OUT_DIR is writable");
}
