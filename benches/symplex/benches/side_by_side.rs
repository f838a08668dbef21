//! lagrange against symplex 0.57 in one criterion run: M, C, g and forward dynamics of the double pendulum (and the
//! careful hand-written version) and of the planar chains n = 2..10, each with the parameters as struct fields or
//! arguments and with the numbers folded into both codes; then both derivations, the double pendulum and n = 8.
//!
//! `cargo bench --manifest-path benches/symplex/Cargo.toml`; `benches/symplex/README.md` has the table.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::nalgebra::{SVector, Vector2};
use lagrange::prelude::*;
use lagrange_vs_symplex::lagrange_common::DoublePendulum;
use lagrange_vs_symplex::{
    SymplexSystem, folded_parameters, forward_dynamics_cholesky, forward_dynamics_cramer, handwritten,
    lagrange_systems as ls, symplex_generated as sg,
};

// The derivation bench runs the same symplex derivation as the build script (`derive_chain_mcg` only).
#[allow(dead_code)]
#[path = "../src/numbers.rs"]
mod numbers;
#[allow(dead_code)]
#[path = "../src/symplex_model.rs"]
mod symplex_model;

/// A state that is not special: distinct angles, velocities and torques.
fn state<const N: usize>() -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
    (
        SVector::from_fn(|i, _| 0.3 + 0.37 * i as f64),
        SVector::from_fn(|i, _| 0.5 - 0.11 * i as f64),
        SVector::from_fn(|i, _| 0.1 * (i as f64 - 2.0)),
    )
}

/// How symplex's forward dynamics is solved: Cramer's rule for two coordinates, nalgebra's Cholesky above.
trait Solve<const N: usize>: SymplexSystem<N> {
    fn forward(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>, tau: &SVector<f64, N>) -> Option<SVector<f64, N>>;
}

macro_rules! solve {
    (cramer: $($system:ty),*) => {$(
        impl Solve<2> for $system {
            #[inline]
            fn forward(&self, q: &Vector2<f64>, qd: &Vector2<f64>, tau: &Vector2<f64>) -> Option<Vector2<f64>> {
                forward_dynamics_cramer(self, q, qd, tau)
            }
        }
    )*};
    (cholesky $n:literal: $($system:ty),*) => {$(
        impl Solve<$n> for $system {
            #[inline]
            fn forward(&self, q: &SVector<f64, $n>, qd: &SVector<f64, $n>, tau: &SVector<f64, $n>) -> Option<SVector<f64, $n>> {
                forward_dynamics_cholesky(self, q, qd, tau)
            }
        }
    )*};
}

solve!(cramer: sg::dp_symbols::System, sg::dp_numbers::System, sg::chain02_symbols::System, sg::chain02_numbers::System);
solve!(cholesky 3: sg::chain03_symbols::System, sg::chain03_numbers::System);
solve!(cholesky 4: sg::chain04_symbols::System, sg::chain04_numbers::System);
solve!(cholesky 5: sg::chain05_symbols::System, sg::chain05_numbers::System);
solve!(cholesky 6: sg::chain06_symbols::System, sg::chain06_numbers::System);
solve!(cholesky 7: sg::chain07_symbols::System, sg::chain07_numbers::System);
solve!(cholesky 8: sg::chain08_symbols::System, sg::chain08_numbers::System);
solve!(cholesky 9: sg::chain09_symbols::System, sg::chain09_numbers::System);
solve!(cholesky 10: sg::chain10_symbols::System, sg::chain10_numbers::System);

/// The four functions of one system: lagrange and symplex with the parameters as fields and arguments, then with
/// the numbers folded into both.
fn system<LF, SF, LN, SN, const N: usize>(c: &mut Criterion, name: &str, lf: &LF, sf: &SF, ln: &LN, sn: &SN)
where
    LF: Lagrangian<N, Scalar = f64>,
    LN: Lagrangian<N, Scalar = f64>,
    SF: Solve<N>,
    SN: Solve<N>,
{
    let (q, qd, tau) = state::<N>();
    let mut group = c.benchmark_group(format!("{name} M"));
    group.bench_function("lagrange fields", |b| b.iter(|| lf.mass_matrix(black_box(&q))));
    group.bench_function("symplex arguments", |b| b.iter(|| sf.mass_raw(black_box(&q))));
    group.bench_function("lagrange numbers", |b| b.iter(|| ln.mass_matrix(black_box(&q))));
    group.bench_function("symplex numbers", |b| b.iter(|| sn.mass_raw(black_box(&q))));
    group.finish();

    let mut group = c.benchmark_group(format!("{name} C"));
    group.bench_function("lagrange fields", |b| b.iter(|| lf.coriolis_matrix(black_box(&q), black_box(&qd))));
    group.bench_function("symplex arguments", |b| b.iter(|| sf.coriolis_raw(black_box(&q), black_box(&qd))));
    group.bench_function("lagrange numbers", |b| b.iter(|| ln.coriolis_matrix(black_box(&q), black_box(&qd))));
    group.bench_function("symplex numbers", |b| b.iter(|| sn.coriolis_raw(black_box(&q), black_box(&qd))));
    group.finish();

    let mut group = c.benchmark_group(format!("{name} g"));
    group.bench_function("lagrange fields", |b| b.iter(|| lf.gravity(black_box(&q))));
    group.bench_function("symplex arguments", |b| b.iter(|| sf.gravity_raw(black_box(&q))));
    group.bench_function("lagrange numbers", |b| b.iter(|| ln.gravity(black_box(&q))));
    group.bench_function("symplex numbers", |b| b.iter(|| sn.gravity_raw(black_box(&q))));
    group.finish();

    let mut group = c.benchmark_group(format!("{name} forward dynamics"));
    group.bench_function("lagrange fields", |b| {
        b.iter(|| lf.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.bench_function("symplex arguments", |b| {
        b.iter(|| sf.forward(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.bench_function("lagrange numbers", |b| {
        b.iter(|| ln.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.bench_function("symplex numbers", |b| {
        b.iter(|| sn.forward(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.finish();
}

/// The double pendulum: both generated codes and the careful hand-written version, parameters as fields.
fn double_pendulum(c: &mut Criterion) {
    let p = folded_parameters::<5>();
    let lagrange = DoublePendulum { m1: p[0], m2: p[1], l1: p[2], l2: p[3], g: p[4] };
    let hand = handwritten::Params { m1: p[0], m2: p[1], l1: p[2], l2: p[3], g: p[4] };
    let symplex = sg::dp_symbols::System { p };
    system(c, "dp", &lagrange, &symplex, &ls::DoublePendulumNumbers::new(), &sg::dp_numbers::System);

    let (q, qd, tau) = state::<2>();
    let mut group = c.benchmark_group("dp hand-written");
    group.bench_function("M", |b| b.iter(|| handwritten::mass_matrix(black_box(&hand), black_box(&q))));
    group.bench_function("C", |b| {
        b.iter(|| handwritten::coriolis_matrix(black_box(&hand), black_box(&q), black_box(&qd)))
    });
    group.bench_function("g", |b| b.iter(|| handwritten::gravity(black_box(&hand), black_box(&q))));
    group.bench_function("forward dynamics", |b| {
        b.iter(|| {
            handwritten::forward_dynamics_checked(black_box(&hand), black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap()
        })
    });
    group.finish();
}

fn chains(c: &mut Criterion) {
    macro_rules! chain {
        ($n:literal, $name:literal, $symbols:ident, $numbers:ident, $ctor:ident, $lagrange_numbers:ident) => {{
            let p = folded_parameters();
            let symplex = sg::$symbols::System { p };
            system::<_, _, _, _, $n>(
                c,
                $name,
                &ls::$ctor(&p),
                &symplex,
                &ls::$lagrange_numbers::new(),
                &sg::$numbers::System,
            );
        }};
    }
    chain!(2, "chain02", chain02_symbols, chain02_numbers, chain02, Chain02Numbers);
    chain!(3, "chain03", chain03_symbols, chain03_numbers, chain03, Chain03Numbers);
    chain!(4, "chain04", chain04_symbols, chain04_numbers, chain04, Chain04Numbers);
    chain!(5, "chain05", chain05_symbols, chain05_numbers, chain05, Chain05Numbers);
    chain!(6, "chain06", chain06_symbols, chain06_numbers, chain06, Chain06Numbers);
    chain!(7, "chain07", chain07_symbols, chain07_numbers, chain07, Chain07Numbers);
    chain!(8, "chain08", chain08_symbols, chain08_numbers, chain08, Chain08Numbers);
    chain!(9, "chain09", chain09_symbols, chain09_numbers, chain09, Chain09Numbers);
    chain!(10, "chain10", chain10_symbols, chain10_numbers, chain10, Chain10Numbers);
}

/// symplex's `manipulator_equation` and `to_rust_fn` of M, C and g against `lagrange_compiler::lagrangian` on the
/// chain's declaration (which emits every trait, not only M, C and g), the parameters as symbols on both sides.
fn derivation(c: &mut Criterion) {
    let mut group = c.benchmark_group("derivation");
    group.sample_size(10);
    for (n, name, coordinate) in [(2, "dp", "th"), (8, "chain08", "q")] {
        group.bench_function(format!("{name} symplex"), |b| {
            b.iter(|| {
                symplex_model::derive_chain_mcg(black_box(n), coordinate, symplex_model::Parameters::Symbols).unwrap()
            })
        });
        let input = lagrange_compiler::chain_declaration(&quote::format_ident!("Chain{}", n), n);
        group.bench_function(format!("{name} lagrange"), |b| {
            b.iter(|| lagrange_compiler::lagrangian(black_box(input.clone())))
        });
    }
    group.finish();
}

criterion_group!(benches, double_pendulum, chains, derivation);
criterion_main!(benches);
