//! Planar n-link chains, n = 1..10: generated dynamics against the recursive Newton-Euler + Cholesky path, and M, C
//! and g alone.
//!
//! `cargo bench --features bench --bench chain`; the ratios and the crossover are recorded in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main, measurement::WallTime};
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;
use lagrange_test_support::PlanarChain;

lagrange::planar_chain! { pub struct Chain1 { links: 1 } }
lagrange::planar_chain! { pub struct Chain2 { links: 2 } }
lagrange::planar_chain! { pub struct Chain3 { links: 3 } }
lagrange::planar_chain! { pub struct Chain4 { links: 4 } }
lagrange::planar_chain! { pub struct Chain5 { links: 5 } }
lagrange::planar_chain! { pub struct Chain6 { links: 6 } }
lagrange::planar_chain! { pub struct Chain7 { links: 7 } }
lagrange::planar_chain! { pub struct Chain8 { links: 8 } }
lagrange::planar_chain! { pub struct Chain9 { links: 9 } }
lagrange::planar_chain! { pub struct Chain10 { links: 10 } }

/// A state that is not special: distinct angles and velocities.
fn state<const N: usize>() -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
    (
        SVector::from_fn(|i, _| 0.3 + 0.37 * i as f64),
        SVector::from_fn(|i, _| 0.5 - 0.11 * i as f64),
        SVector::from_fn(|i, _| 0.1 * (i as f64 - 2.0)),
    )
}

fn forward<S: Lagrangian<N, Scalar = f64>, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, generated: &S) {
    let recursive = PlanarChain::<f64, N>::new([1.0; N], [1.0; N], 9.81);
    let (q, qd, tau) = state::<N>();
    group.bench_function(format!("n={N:02} generated"), |b| {
        b.iter(|| generated.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.bench_function(format!("n={N:02} Newton-Euler + Cholesky"), |b| {
        b.iter(|| recursive.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
}

fn fused<S: Lagrangian<N, Scalar = f64>, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, generated: &S) {
    let recursive = PlanarChain::<f64, N>::new([1.0; N], [1.0; N], 9.81);
    let (q, qd, _) = state::<N>();
    group.bench_function(format!("n={N:02} generated"), |b| {
        b.iter(|| generated.mass_matrix_and_bias(black_box(&q), black_box(&qd)))
    });
    group.bench_function(format!("n={N:02} Newton-Euler"), |b| {
        b.iter(|| recursive.mass_matrix_and_bias(black_box(&q), black_box(&qd)))
    });
}

/// The bias C q̇ + g alone: the generated Coriolis vector and gravity against the recursive Newton-Euler pass with
/// q̈ = 0, which is O(n) (prefix sums over the links) where the expanded bias has a term per pair of links.
fn bias<S: Lagrangian<N, Scalar = f64>, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, generated: &S) {
    let recursive = PlanarChain::<f64, N>::new([1.0; N], [1.0; N], 9.81);
    let (q, qd, _) = state::<N>();
    group.bench_function(format!("n={N:02} generated"), |b| {
        b.iter(|| generated.coriolis_vector(black_box(&q), black_box(&qd)) + generated.gravity(black_box(&q)))
    });
    group
        .bench_function(format!("n={N:02} Newton-Euler"), |b| b.iter(|| recursive.bias(black_box(&q), black_box(&qd))));
}

fn coriolis<S: Lagrangian<N, Scalar = f64>, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, generated: &S) {
    let (q, qd, _) = state::<N>();
    group.bench_function(format!("n={N:02} generated"), |b| {
        b.iter(|| generated.coriolis_matrix(black_box(&q), black_box(&qd)))
    });
}

fn mass<S: Lagrangian<N, Scalar = f64>, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, generated: &S) {
    let recursive = PlanarChain::<f64, N>::new([1.0; N], [1.0; N], 9.81);
    let (q, _, _) = state::<N>();
    group.bench_function(format!("n={N:02} generated"), |b| b.iter(|| generated.mass_matrix(black_box(&q))));
    group.bench_function(format!("n={N:02} composite rigid body"), |b| b.iter(|| recursive.mass_matrix(black_box(&q))));
}

fn gravity<S: Lagrangian<N, Scalar = f64>, const N: usize>(group: &mut BenchmarkGroup<'_, WallTime>, generated: &S) {
    let recursive = PlanarChain::<f64, N>::new([1.0; N], [1.0; N], 9.81);
    let (q, _, _) = state::<N>();
    group.bench_function(format!("n={N:02} generated"), |b| b.iter(|| generated.gravity(black_box(&q))));
    group.bench_function(format!("n={N:02} Newton-Euler"), |b| b.iter(|| recursive.gravity(black_box(&q))));
}

/// Runs one measurement for every chain length.
macro_rules! every_chain {
    ($c:expr, $name:literal, $f:ident) => {{
        let mut group = $c.benchmark_group($name);
        $f(&mut group, &Chain1::new());
        $f(&mut group, &Chain2::new());
        $f(&mut group, &Chain3::new());
        $f(&mut group, &Chain4::new());
        $f(&mut group, &Chain5::new());
        $f(&mut group, &Chain6::new());
        $f(&mut group, &Chain7::new());
        $f(&mut group, &Chain8::new());
        $f(&mut group, &Chain9::new());
        $f(&mut group, &Chain10::new());
        group.finish();
    }};
}

fn bench(c: &mut Criterion) {
    every_chain!(c, "chain forward dynamics", forward);
    every_chain!(c, "chain M and C q̇ + g", fused);
    every_chain!(c, "chain C q̇ + g", bias);
    every_chain!(c, "chain Coriolis matrix", coriolis);
    every_chain!(c, "chain mass matrix", mass);
    every_chain!(c, "chain gravity", gravity);
}

criterion_group!(benches, bench);
criterion_main!(benches);
