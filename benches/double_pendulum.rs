//! Generated double pendulum against the hand-written one, side by side in one run.
//!
//! `cargo bench --features bench --bench double_pendulum`; the ratios are recorded in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::nalgebra::Vector2;
use lagrange::prelude::*;

#[path = "support/handwritten.rs"]
mod handwritten;
#[path = "../tests/common/systems.rs"]
mod systems;

use systems::DoublePendulum;

fn bench(c: &mut Criterion) {
    let generated = DoublePendulum::new();
    let p = handwritten::Params::default();
    let (q, qd, tau) = (Vector2::new(0.7, -1.3), Vector2::new(0.4, 2.1), Vector2::new(0.3, -0.2));

    let mut group = c.benchmark_group("double pendulum forward dynamics");
    group.bench_function("generated", |b| {
        b.iter(|| generated.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.bench_function("hand-written, Cramer's rule with a determinant test", |b| {
        b.iter(|| {
            handwritten::forward_dynamics_checked(black_box(&p), black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap()
        })
    });
    group.bench_function("hand-written, Cramer's rule with a determinant test, libm's sincos", |b| {
        b.iter(|| {
            handwritten::forward_dynamics_checked_libm(black_box(&p), black_box(&q), black_box(&qd), black_box(&tau))
                .unwrap()
        })
    });
    group.bench_function("hand-written, nalgebra Cholesky", |b| {
        b.iter(|| handwritten::forward_dynamics_nalgebra(black_box(&p), black_box(&q), black_box(&qd), black_box(&tau)))
    });
    group.finish();

    let mut group = c.benchmark_group("double pendulum mass matrix");
    group.bench_function("generated", |b| b.iter(|| generated.mass_matrix(black_box(&q))));
    group.bench_function("hand-written", |b| b.iter(|| handwritten::mass_matrix(black_box(&p), black_box(&q))));
    group.finish();

    let mut group = c.benchmark_group("double pendulum Coriolis matrix");
    group.bench_function("generated", |b| b.iter(|| generated.coriolis_matrix(black_box(&q), black_box(&qd))));
    group.bench_function("hand-written", |b| {
        b.iter(|| handwritten::coriolis_matrix(black_box(&p), black_box(&q), black_box(&qd)))
    });
    group.finish();

    let mut group = c.benchmark_group("double pendulum gravity");
    group.bench_function("generated", |b| b.iter(|| generated.gravity(black_box(&q))));
    group.bench_function("hand-written", |b| b.iter(|| handwritten::gravity(black_box(&p), black_box(&q))));
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
