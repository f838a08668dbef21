//! Rigid bodies in 3D (issue 13): the generated forward dynamics of the quadrotor in z-y-x angles and of the
//! spatial three-joint arm against the hand-written references of `support/rigid_bodies.rs` (the quadrotor's
//! Newton-Euler equations mapped to Euler-angle accelerations by hand; the arm's recursive Newton-Euler plus a
//! Cholesky solve), all in one run so that their ratios share the machine's load.
//!
//! `cargo bench --features bench --bench rigid_bodies`; the ratios are recorded in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::nalgebra::{SVector, Vector3};
use lagrange::prelude::*;

#[path = "support/rigid_bodies.rs"]
mod rigid_bodies;

use rigid_bodies::{ArmModel, QuadrotorEuler, QuadrotorModel, SpatialArm};

fn bench(c: &mut Criterion) {
    let quad = QuadrotorEuler::new();
    let model = QuadrotorModel::of(&quad);
    let x = SVector::<f64, 12>::from_column_slice(&[0.1, -0.2, 1.0, 0.4, 0.2, -0.3, 0.5, 0.1, -0.2, 0.3, -0.4, 0.6]);
    let u = SVector::<f64, 4>::new(12.0, 0.01, -0.02, 0.005);
    let mut group = c.benchmark_group("quadrotor ẋ = f(x, u)");
    group.bench_function("generated", |b| b.iter(|| quad.rhs(0.0, black_box(&x), black_box(&u)).unwrap()));
    group.bench_function("hand-written Newton-Euler", |b| b.iter(|| model.rhs(black_box(&x), black_box(&u))));
    group.finish();

    let arm = SpatialArm::new();
    let reference = ArmModel::of(&arm);
    let (q, qd, tau) = (Vector3::new(0.3, -0.6, 1.1), Vector3::new(0.5, -0.4, 0.8), Vector3::new(1.0, -2.0, 0.5));
    let mut group = c.benchmark_group("spatial arm forward dynamics");
    group.bench_function("generated", |b| {
        b.iter(|| arm.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.bench_function("Newton-Euler + Cholesky", |b| {
        b.iter(|| reference.forward_dynamics(black_box(&q), black_box(&qd), black_box(&tau)).unwrap())
    });
    group.finish();

    let mut group = c.benchmark_group("spatial arm inverse dynamics");
    group.bench_function("generated", |b| {
        b.iter(|| arm.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&tau)))
    });
    group.bench_function("recursive Newton-Euler", |b| {
        b.iter(|| reference.inverse_dynamics(black_box(&q), black_box(&qd), black_box(&tau), 1.0))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
