//! Stiff mechanical systems declared with `lagrangian!`: an elastic pendulum whose spring is 10⁶ times stiffer than
//! gravity, and a double pendulum with one stiff, damped joint. Radau IIA (with the symbolic Jacobian of
//! `Linearize` and with finite differences) and the automatic switch against Dormand-Prince at the same
//! tolerances: steps and evaluations, and the accuracy against a Dormand-Prince reference at tight tolerances.

use crate::common;

use common::systems::ElasticPendulum;
use lagrange::controller::ZeroInput;
use lagrange::integrate::{FiniteDifferences, JacobianSource, Stats};
use lagrange::integrate::{Linearized, Trajectory};
use lagrange::linearize::Linearize;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2};

lagrangian! {
    /// A double pendulum whose second joint is a stiff torsional spring with a damper, 10⁶ times stiffer than
    /// gravity (kj = 10⁶·m·g·l).
    pub struct StiffJointChain {
        coordinates: [th1, th2],
        parameters: [m = 1.0, l = 1.0, g = 9.81, kj = 9.81e6, cj = 200.0],
        let x1 = l * sin(th1);
        let y1 = -l * cos(th1);
        let x2 = x1 + l * sin(th2);
        let y2 = y1 - l * cos(th2);
        kinetic: m / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2) + dot(x2).powi(2) + dot(y2).powi(2)),
        potential: m * g * (y1 + y2) + kj / 2.0 * (th2 - th1).powi(2),
        dissipation: cj / 2.0 * (dot(th2) - dot(th1)).powi(2),
    }
}

/// Integrates with Dormand-Prince, Radau IIA (symbolic and finite-difference Jacobians) and the switch at the
/// tolerance `tol`, and returns each method's statistics and largest error at the end against `reference`.
fn compare<S>(system: &S, x0: SVector<f64, 4>, span: (f64, f64), tol: f64) -> [(Stats, f64); 4]
where
    S: Linearize<2, 4, 2, Scalar = f64>,
{
    let reference = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(system, span, x0).unwrap();
    let exact = *reference.final_state().unwrap();
    let score = |run: Trajectory<f64, 4>| {
        let end = run.final_state().unwrap();
        // Angles and lengths are compared as they are; velocities relative to the largest one.
        let scale = exact.fixed_rows::<2>(2).amax().max(1.0);
        let error = (end.fixed_rows::<2>(0) - exact.fixed_rows::<2>(0))
            .amax()
            .max((end.fixed_rows::<2>(2) - exact.fixed_rows::<2>(2)).amax() / scale);
        (run.stats, error)
    };
    let radau = Radau5::with_tolerances(tol, tol);
    [
        score(DormandPrince::with_tolerances(tol, tol).integrate_free(system, span, x0).unwrap()),
        score(radau.integrate_with(system, span, x0, ZeroInput, Linearized::new()).unwrap()),
        score(radau.integrate_with(system, span, x0, ZeroInput, FiniteDifferences).unwrap()),
        score(
            AutoSwitch::with_tolerances(tol, tol)
                .integrate_with(system, span, x0, ZeroInput, Linearized::new())
                .unwrap(),
        ),
    ]
}

/// The checks both systems pass: Radau IIA an order of magnitude cheaper than Dormand-Prince and as accurate
/// (global errors within a factor 30 of the tolerance), and the switch going stiff.
fn check(name: &str, results: &[(Stats, f64); 4], tol: f64) {
    let [(dp, dp_error), (symbolic, symbolic_error), (differences, differences_error), (auto, auto_error)] = *results;
    for (method, stats, error) in [
        ("Dormand-Prince", dp, dp_error),
        ("Radau IIA, symbolic Jacobian", symbolic, symbolic_error),
        ("Radau IIA, finite differences", differences, differences_error),
        ("automatic switch", auto, auto_error),
    ] {
        println!("{name}, {method}: error {error:.2e}, {stats:?}");
        assert!(error < 30.0 * tol, "{name}, {method}: error {error:e}");
    }
    assert!(symbolic.accepted_steps * 10 < dp.accepted_steps, "{name}: {symbolic:?} vs {dp:?}");
    assert!(symbolic.rhs_evaluations * 10 < dp.rhs_evaluations, "{name}: {symbolic:?} vs {dp:?}");
    // Finite differences cost 2·NX evaluations per Jacobian, counted with the others.
    assert!(differences.rhs_evaluations >= symbolic.rhs_evaluations + 8 * differences.jacobian_evaluations);
    assert!(auto.method_switches >= 1 && auto.stiff_steps > 0, "{name}: {auto:?}");
    assert!(auto.rhs_evaluations * 5 < dp.rhs_evaluations, "{name}: {auto:?} vs {dp:?}");
}

#[test]
fn stiff_elastic_pendulum_radau_against_dormand_prince() {
    let system = ElasticPendulum::new();
    // At the static stretch for θ = 0.5 at rest, so that the fast spring mode is barely excited.
    let stretch = system.m * system.g * 0.5f64.cos() / system.k;
    let x0 = ElasticPendulum::state(Vector2::new(system.l0 + stretch, 0.5), Vector2::zeros());
    let tol = 1e-6;
    check("elastic pendulum", &compare(&system, x0, (0.0, 3.0), tol), tol);
}

#[test]
fn chain_with_a_stiff_joint_radau_against_dormand_prince() {
    let system = StiffJointChain::new();
    let x0 = StiffJointChain::state(Vector2::new(0.8, 0.8), Vector2::zeros());
    let tol = 1e-6;
    check("stiff-joint chain", &compare(&system, x0, (0.0, 3.0), tol), tol);
}

#[test]
fn the_symbolic_jacobian_agrees_with_finite_differences() {
    let system = StiffJointChain::new();
    let x = StiffJointChain::state(Vector2::new(0.8, 0.7), Vector2::new(0.3, -0.2));
    let u = Vector2::zeros();
    let mut closed_loop = |y: &SVector<f64, 4>| system.rhs(0.0, y, &u);
    let symbolic = Linearized::new().jacobian(&system, 0.0, &x, &u, &mut closed_loop).unwrap();
    let differences = FiniteDifferences.jacobian(&system, 0.0, &x, &u, &mut closed_loop).unwrap();
    assert!((symbolic - differences).amax() < 1e-8 * symbolic.amax(), "{symbolic}\n{differences}");
}
