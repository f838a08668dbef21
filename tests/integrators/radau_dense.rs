//! Radau IIA's dense output (the collocation polynomial of each step, `RADAU5`'s `CONTR5`) against closed forms: a
//! stiff linear system x' = A x between the steps, the order of the interpolant in the step size on an oscillator,
//! and events located by Radau IIA on the stiff system and on the Prothero-Robinson problem.

use lagrange::controller::ZeroInput;
use lagrange::error::{DynamicsError, IntegrationError};
use lagrange::integrate::Event;
use lagrange::integrate::EventIntegrator;
use lagrange::integrate::Tolerances;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector1, Vector2};

/// x₁' = −1000 x₁ + 999 x₂, x₂' = −x₂: eigenvalues −1000 and −1. From x(0) = (2, 1) the solution is
/// x₁ = e^(−1000t) + e^(−t), x₂ = e^(−t).
struct StiffLinear;

impl FirstOrderSystem<2, 0> for StiffLinear {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["x1", "x2"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(Vector2::new(-1000.0 * x[0] + 999.0 * x[1], -x[1]))
    }
}

/// The closed-form solution of [`StiffLinear`] from (2, 1).
fn stiff_exact(t: f64) -> Vector2<f64> {
    Vector2::new((-1000.0 * t).exp() + (-t).exp(), (-t).exp())
}

/// The harmonic oscillator x₁' = x₂, x₂' = −x₁: from (1, 0) the solution is (cos t, −sin t).
struct Oscillator;

impl FirstOrderSystem<2, 0> for Oscillator {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["x", "v"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(Vector2::new(x[1], -x[0]))
    }
}

/// The Prothero-Robinson problem x' = −k(x − cos t) − sin t with k = 10⁴: from x(0) = 2 the solution is
/// x = cos t + e^(−kt), a fast transient onto the slow cos t.
struct ProtheroRobinson;

impl FirstOrderSystem<1, 0> for ProtheroRobinson {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, t: f64, x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        Ok(Vector1::new(-1e4 * (x[0] - t.cos()) - t.sin()))
    }
}

/// The tolerance to which Radau IIA controls the local error of a step for a user's tolerance `tol`: like `RADAU5`,
/// rtol′ = 0.1·tol^(2/3). The step ends are more accurate than that (the method is of order 5 there, and the local
/// error estimate is of order 3), the collocation polynomial between them is accurate to about rtol′ (its local
/// error is O(h⁴)).
fn internal_tolerance(tol: f64) -> f64 {
    0.1 * tol.powf(2.0 / 3.0)
}

/// Evenly spaced sample times over `span`, both ends included.
fn samples(span: (f64, f64), count: usize) -> Vec<f64> {
    (0..=count).map(|i| span.0 + (span.1 - span.0) * i as f64 / count as f64).collect()
}

#[test]
fn interpolant_between_steps_is_as_accurate_as_the_steps_on_a_stiff_linear_system() {
    let span = (0.0, 3.0);
    let x0 = Vector2::new(2.0, 1.0);
    for tol in [1e-5, 1e-8, 1e-11] {
        let radau = Radau5::with_tolerances(tol, tol);
        let steps = radau.integrate_free(&StiffLinear, span, x0).unwrap();
        let at_steps = steps.iter().map(|(t, x)| (x - stiff_exact(t)).amax()).fold(0.0, f64::max);
        // 3001 samples, nearly all strictly between the ends of a step: the transient takes tens of steps, the
        // slow part a few dozen more.
        let times = samples(span, 3000);
        let dense = radau.integrate_dense(&StiffLinear, span, x0, ZeroInput, &times).unwrap();
        assert_eq!(dense.len(), times.len());
        assert_eq!(dense.times, times);
        // The dense run takes the very same steps and evaluations.
        assert_eq!(dense.stats, steps.stats);
        let between = dense.iter().map(|(t, x)| (x - stiff_exact(t)).amax()).fold(0.0, f64::max);
        println!("tol {tol:e}: {} steps, error at the steps {at_steps:.2e}, between {between:.2e}", steps.len() - 1);
        // The steps are at the user's tolerance, the interpolant at the tolerance of the local error, which is
        // coarser: 4.6·10⁻⁵ for 10⁻⁵, 4.6·10⁻⁷ for 10⁻⁸.
        assert!(at_steps < 20.0 * tol, "tol {tol:e}: {at_steps:e} at the steps");
        assert!(between < internal_tolerance(tol), "tol {tol:e}: {between:e} against {at_steps:e} at the steps");
        // The last sample is the end of the last step, exactly.
        assert_eq!(dense.final_state(), steps.final_state());
    }
}

#[test]
fn interpolant_error_shrinks_as_the_fourth_power_of_the_step() {
    // A loose tolerance, so that `max_step` sets every step and the interpolation error (local O(h⁴), the
    // collocation polynomial is of degree 3) dominates the error of the step ends (O(h⁵)).
    let span = (0.0, 4.0);
    let times = samples(span, 4000);
    let errors: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| {
            let radau = Radau5::from(Tolerances::new(1e-2, 1e-2).with_max_step(h).with_initial_step(h));
            let run = radau.integrate_dense(&Oscillator, span, Vector2::new(1.0, 0.0), ZeroInput, &times).unwrap();
            assert!(run.stats.accepted_steps >= (4.0 / h) as usize, "h = {h}: {:?}", run.stats);
            run.iter().map(|(t, x)| (x - Vector2::new(t.cos(), -t.sin())).amax()).fold(0.0, f64::max)
        })
        .collect();
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        println!("errors {:.3e} → {:.3e}: order {order:.2}", pair[0], pair[1]);
        assert!((3.6..4.6).contains(&order), "observed order {order:.2} from {errors:?}");
    }
}

#[test]
fn events_are_located_on_the_collocation_polynomial() {
    // x₁ = e^(−1000t) + e^(−t) falls through 1/2 at t = ln 2 (the transient is e^(−693) there, nothing in f64).
    let half = Event::new(|_t, x: &Vector2<f64>| x[0] - 0.5).falling().terminal();
    let radau = Radau5::with_tolerances(1e-10, 1e-10);
    let run =
        radau.integrate_with_events(&StiffLinear, (0.0, 5.0), Vector2::new(2.0, 1.0), ZeroInput, &[half]).unwrap();
    let crossing = run.terminal_crossing().expect("x₁ falls through 1/2");
    let want = core::f64::consts::LN_2;
    assert!(
        (crossing.t - want).abs() < internal_tolerance(1e-10),
        "t = {} against ln 2, off by {:e}",
        crossing.t,
        crossing.t - want
    );
    assert!((crossing.x[0] - 0.5).abs() < 1e-14, "{}", crossing.x);
    assert_eq!(run.trajectory.times.last(), Some(&crossing.t));

    // Prothero-Robinson: cos t + e^(−10⁴t) crosses zero at π/2 and 3π/2. The error estimate of a step is filtered
    // by the Newton matrix, so on the slow manifold of a stiff problem it lets the steps grow to seconds (2.4 s at
    // tol = 10⁻⁶, with the step ends still within 2·10⁻⁵): the ends stay accurate but the cubic between them does
    // not (10⁻² over such a step). Capping the step at 0.1 s, still 1000 times the transient, puts the located
    // times at the accuracy of the solution.
    for tol in [1e-6, 1e-9] {
        let zero = Event::new(|_t, x: &Vector1<f64>| x[0]);
        let radau = Radau5::from(Tolerances::new(tol, tol).with_max_step(0.1));
        let run = radau.integrate_with_events(&ProtheroRobinson, (0.0, 6.0), Vector1::new(2.0), ZeroInput, &[zero]);
        let run = run.unwrap();
        let times: Vec<f64> = run.crossings.iter().map(|c| c.t).collect();
        assert_eq!(times.len(), 2, "{times:?}");
        let pi = core::f64::consts::PI;
        let worst = (times[0] - pi / 2.0).abs().max((times[1] - 1.5 * pi).abs());
        println!("tol {tol:e}: {} steps, crossings off by {worst:.2e}", run.trajectory.stats.accepted_steps);
        assert!(worst < internal_tolerance(tol), "tol {tol:e}: {times:?} off by {worst:e}");
        assert!(run.trajectory.stats.accepted_steps < 400, "{:?}", run.trajectory.stats);
    }
}

#[test]
fn bad_sample_times_are_errors_before_any_step() {
    let radau = Radau5::<f64>::new();
    let x0 = Vector2::new(2.0, 1.0);
    for bad in [vec![0.5, 0.2], vec![-0.1], vec![f64::NAN]] {
        let failure = radau.integrate_dense(&StiffLinear, (0.0, 1.0), x0, ZeroInput, &bad).unwrap_err();
        assert!(matches!(failure.error, IntegrationError::InvalidArgument { .. }), "{bad:?}: {:?}", failure.error);
        assert!(failure.partial.is_empty());
        assert_eq!(failure.partial.stats.rhs_evaluations, 0);
    }
    // Backwards in time the samples run backwards too, and follow the closed form there as well.
    let exact = |t: f64| Vector2::new(t.cos(), -t.sin());
    let times = samples((1.0, -0.5), 150);
    let back =
        Radau5::with_tolerances(1e-10, 1e-10).integrate_dense(&Oscillator, (1.0, -0.5), exact(1.0), ZeroInput, &times);
    let back = back.unwrap();
    assert_eq!(back.times, times);
    let worst = back.iter().map(|(t, x)| (x - exact(t)).amax()).fold(0.0, f64::max);
    assert!(worst < 1e-8, "{worst:e}");
}
