//! The integrators side by side in one run: work-precision tables (the error at the end against the evaluations of
//! the dynamics) of every method on the double pendulum (also in Cartesian coordinates with two rod constraints,
//! by RATTLE) and on the stiff elastic pendulum, with the peer crate
//! `ode_solvers` (its `Dopri5`) on the same problems, then criterion's cost of a fixed amount of integration.
//!
//! `cargo bench --features bench --bench integrators`; the tables print first. The figures are recorded in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::controller::ZeroInput;
use lagrange::integrate::{FiniteDifferences, Rattle, Stats};
use lagrange::integrate::{GeneralizedLeapfrog, Linearized, Tolerances, Trajectory};
use lagrange::nalgebra::{SVector, Vector2};
use lagrange::prelude::*;

#[path = "../tests/common/systems.rs"]
mod systems;

use systems::{DoublePendulum, ElasticPendulum};

lagrange::lagrangian! {
    /// The double pendulum of `systems::DoublePendulum` in the Cartesian coordinates of its two bobs, its rods held
    /// by two holonomic constraints.
    pub struct CartesianDoublePendulum {
        coordinates: [x1, y1, x2, y2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
        constraints: [x1.powi(2) + y1.powi(2) - l1.powi(2), (x2 - x1).powi(2) + (y2 - y1).powi(2) - l2.powi(2)],
    }
}

/// The Cartesian state of the double pendulum at the absolute angles and rates `x` = (θ₁, θ₂, θ̇₁, θ̇₂).
fn to_cartesian(p: &CartesianDoublePendulum, x: &SVector<f64, 4>) -> SVector<f64, 8> {
    let ((s1, c1), (s2, c2)) = (x[0].sin_cos(), x[1].sin_cos());
    let (v1, v2) = (p.l1 * x[2], p.l2 * x[3]);
    SVector::<f64, 8>::from_column_slice(&[
        p.l1 * s1,
        -p.l1 * c1,
        p.l1 * s1 + p.l2 * s2,
        -p.l1 * c1 - p.l2 * c2,
        v1 * c1,
        v1 * s1,
        v1 * c1 + v2 * c2,
        v1 * s1 + v2 * s2,
    ])
}

/// The absolute angles and rates of a Cartesian state of the double pendulum (θ from the downward vertical).
fn to_angles(x: &SVector<f64, 8>) -> SVector<f64, 4> {
    let link = |dx: f64, dy: f64, dvx: f64, dvy: f64| (dx.atan2(-dy), (dx * dvy - dy * dvx) / (dx * dx + dy * dy));
    let (th1, w1) = link(x[0], x[1], x[4], x[5]);
    let (th2, w2) = link(x[2] - x[0], x[3] - x[1], x[6] - x[4], x[7] - x[5]);
    SVector::<f64, 4>::new(th1, th2, w1, w2)
}

/// A system seen by `ode_solvers`, whose states are its own nalgebra's vectors.
struct Peer<'a, S>(&'a S);

type PeerState = ode_solvers::SVector<f64, 4>;

impl<S: FirstOrderSystem<4, 2, Scalar = f64>> ode_solvers::System<f64, PeerState> for Peer<'_, S> {
    fn system(&self, t: f64, y: &PeerState, dy: &mut PeerState) {
        let x = SVector::<f64, 4>::from_iterator(y.iter().copied());
        let f = self.0.rhs(t, &x, &Vector2::zeros()).expect("the peer's states stay in the domain");
        for i in 0..4 {
            dy[i] = f[i];
        }
    }
}

/// `ode_solvers`' Dopri5 at the tolerance `tol`: its evaluations and final state.
fn peer<S: FirstOrderSystem<4, 2, Scalar = f64>>(
    system: &S,
    span: (f64, f64),
    x0: SVector<f64, 4>,
    tol: f64,
) -> (Stats, SVector<f64, 4>) {
    let y0 = PeerState::from_iterator(x0.iter().copied());
    let mut solver = ode_solvers::Dopri5::from_param(
        Peer(system),
        span.0,
        span.1,
        span.1 - span.0,
        y0,
        tol,
        tol,
        0.9,
        0.04,
        0.2,
        10.0,
        span.1 - span.0,
        0.0,
        10_000_000,
        // Its stiffness test would stop the stiff pendulum with `StiffnessDetected` (at t = 0.87 s for 1e-6);
        // testing never lets it run to the end like our Dormand-Prince.
        u32::MAX,
        ode_solvers::dop_shared::OutputType::Sparse,
    );
    let stats = solver.integrate().expect("ode_solvers' Dopri5 completes");
    let end = solver.y_out().last().expect("a final state");
    let stats = Stats {
        rhs_evaluations: stats.num_eval as usize,
        accepted_steps: stats.accepted_steps as usize,
        rejected_steps: stats.rejected_steps as usize,
        ..Stats::default()
    };
    (stats, SVector::from_iterator(end.iter().copied()))
}

/// One row of a work-precision table.
fn row(method: &str, setting: &str, stats: Stats, end: &SVector<f64, 4>, exact: &SVector<f64, 4>) {
    println!(
        "| {method} | {setting} | {} | {} | {} | {:.2e} |",
        stats.accepted_steps,
        stats.rhs_evaluations,
        stats.jacobian_evaluations,
        (end - exact).amax()
    );
}

fn header(title: &str) {
    println!("\n{title}\n\n| method | step or tolerance | steps | evaluations | Jacobians | error at the end |");
    println!("|---|---|---:|---:|---:|---:|");
}

fn work_precision() {
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let span = (0.0, 10.0);
    let tight = DormandPrince::from(Tolerances::new(1e-13, 1e-13).with_max_steps(10_000_000));
    let exact = *tight.integrate_free(&system, span, x0).unwrap().final_state().unwrap();
    header(
        "Double pendulum from (1.0, 0.5) at rest over 10 s, largest state error at t = 10 against Dormand-Prince at 1e-13",
    );
    let end = |run: Trajectory<f64, 4>| (run.stats, *run.final_state().unwrap());
    for h in [1e-3, 1e-4] {
        let (stats, x) = end(Euler::new(h).integrate_free(&system, span, x0).unwrap());
        row("Euler", &format!("h = {h:e}"), stats, &x, &exact);
    }
    for h in [1e-2, 5e-3, 2.5e-3, 1e-3] {
        let (stats, x) = end(Rk4::new(h).integrate_free(&system, span, x0).unwrap());
        row("RK4", &format!("h = {h:e}"), stats, &x, &exact);
    }
    for h in [1e-2, 5e-3, 2.5e-3, 1e-3] {
        let (stats, x) = end(Variational::new(h).integrate_free(&system, span, x0).unwrap());
        row("variational (finite-difference derivatives)", &format!("h = {h:e}"), stats, &x, &exact);
    }
    for h in [1e-2, 5e-3, 2.5e-3, 1e-3] {
        let (stats, x) = end(GeneralizedLeapfrog::new(h).integrate_free(&system, span, x0).unwrap());
        row("generalized leapfrog (finite differences)", &format!("h = {h:e}"), stats, &x, &exact);
    }
    let cartesian = CartesianDoublePendulum::new();
    for h in [1e-2, 5e-3, 2.5e-3, 1e-3] {
        let run = Rattle::new(h).integrate_free(&cartesian, span, to_cartesian(&cartesian, &x0)).unwrap();
        let x = to_angles(run.final_state().unwrap());
        row(
            "RATTLE (Cartesian, 2 rod constraints; finite-difference Newton matrix)",
            &format!("h = {h:e}"),
            run.stats,
            &x,
            &exact,
        );
    }
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let (stats, x) = end(DormandPrince::with_tolerances(tol, tol).integrate_free(&system, span, x0).unwrap());
        row("Dormand-Prince", &format!("tol = {tol:e}"), stats, &x, &exact);
        let (stats, x) = peer(&system, span, x0, tol);
        row("ode_solvers Dopri5", &format!("tol = {tol:e}"), stats, &x, &exact);
        let radau = Radau5::with_tolerances(tol, tol);
        let (stats, x) = end(radau.integrate_with(&system, span, x0, ZeroInput, Linearized::new()).unwrap());
        row("Radau IIA (symbolic Jacobian)", &format!("tol = {tol:e}"), stats, &x, &exact);
    }

    let system = ElasticPendulum::new();
    let stretch = system.m * system.g * 0.5f64.cos() / system.k;
    let x0 = ElasticPendulum::state(Vector2::new(system.l0 + stretch, 0.5), Vector2::zeros());
    let span = (0.0, 1.0);
    let exact = *tight.integrate_free(&system, span, x0).unwrap().final_state().unwrap();
    header("Stiff elastic pendulum (k·l0/(m·g) = 10⁶) over 1 s, against Dormand-Prince at 1e-13");
    for tol in [1e-4, 1e-6, 1e-8] {
        let (stats, x) = end(DormandPrince::with_tolerances(tol, tol).integrate_free(&system, span, x0).unwrap());
        row("Dormand-Prince", &format!("tol = {tol:e}"), stats, &x, &exact);
        let (stats, x) = peer(&system, span, x0, tol);
        row("ode_solvers Dopri5", &format!("tol = {tol:e}"), stats, &x, &exact);
        let radau = Radau5::with_tolerances(tol, tol);
        let (stats, x) = end(radau.integrate_with(&system, span, x0, ZeroInput, Linearized::new()).unwrap());
        row("Radau IIA (symbolic Jacobian)", &format!("tol = {tol:e}"), stats, &x, &exact);
        let (stats, x) = end(radau.integrate_with(&system, span, x0, ZeroInput, FiniteDifferences).unwrap());
        row("Radau IIA (finite differences)", &format!("tol = {tol:e}"), stats, &x, &exact);
        let auto = AutoSwitch::with_tolerances(tol, tol);
        let (stats, x) = end(auto.integrate_with(&system, span, x0, ZeroInput, Linearized::new()).unwrap());
        row("automatic switch", &format!("tol = {tol:e}"), stats, &x, &exact);
    }
    println!();
}

fn bench(c: &mut Criterion) {
    work_precision();
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let span = (0.0, 1.0);
    let mut group = c.benchmark_group("double pendulum, 100 steps of 0.01 s");
    group.sample_size(20);
    group.bench_function("Euler", |b| b.iter(|| Euler::new(0.01).integrate_free(&system, span, black_box(x0))));
    group.bench_function("RK4", |b| b.iter(|| Rk4::new(0.01).integrate_free(&system, span, black_box(x0))));
    group.bench_function("variational", |b| {
        b.iter(|| Variational::new(0.01).integrate_free(&system, span, black_box(x0)))
    });
    group.bench_function("generalized leapfrog", |b| {
        b.iter(|| GeneralizedLeapfrog::new(0.01).integrate_free(&system, span, black_box(x0)))
    });
    group.finish();

    let mut group = c.benchmark_group("double pendulum, 1 s adaptive at tol 1e-6");
    group.sample_size(20);
    let tol = 1e-6;
    group.bench_function("Dormand-Prince", |b| {
        b.iter(|| DormandPrince::with_tolerances(tol, tol).integrate_free(&system, span, black_box(x0)))
    });
    group.bench_function("ode_solvers Dopri5", |b| b.iter(|| peer(&system, span, black_box(x0), tol)));
    group.bench_function("Radau IIA (symbolic Jacobian)", |b| {
        b.iter(|| {
            Radau5::with_tolerances(tol, tol).integrate_with(&system, span, black_box(x0), ZeroInput, Linearized::new())
        })
    });
    group.finish();

    let system = ElasticPendulum::new();
    let stretch = system.m * system.g * 0.5f64.cos() / system.k;
    let x0 = ElasticPendulum::state(Vector2::new(system.l0 + stretch, 0.5), Vector2::zeros());
    let mut group = c.benchmark_group("stiff elastic pendulum, 1 s at tol 1e-6");
    group.sample_size(20);
    group.bench_function("Dormand-Prince", |b| {
        b.iter(|| DormandPrince::with_tolerances(tol, tol).integrate_free(&system, span, black_box(x0)))
    });
    group.bench_function("ode_solvers Dopri5", |b| b.iter(|| peer(&system, span, black_box(x0), tol)));
    group.bench_function("Radau IIA (symbolic Jacobian)", |b| {
        b.iter(|| {
            Radau5::with_tolerances(tol, tol).integrate_with(&system, span, black_box(x0), ZeroInput, Linearized::new())
        })
    });
    group.bench_function("Radau IIA (finite differences)", |b| {
        b.iter(|| Radau5::with_tolerances(tol, tol).integrate_free(&system, span, black_box(x0)))
    });
    group.bench_function("automatic switch", |b| {
        b.iter(|| {
            AutoSwitch::with_tolerances(tol, tol).integrate_with(
                &system,
                span,
                black_box(x0),
                ZeroInput,
                Linearized::new(),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
