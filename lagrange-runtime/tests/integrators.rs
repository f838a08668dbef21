//! Every integrator against small test problems with analytic solutions: one harness runs every method.

use std::cell::Cell;

use lagrange_runtime::FirstOrderSystem;
use lagrange_runtime::error::{DynamicsError, IntegrationError};
use lagrange_runtime::integrate::IntegrationFailure;
use lagrange_runtime::integrate::PiControl;
use lagrange_runtime::integrate::Tolerances;
use lagrange_runtime::integrate::{DormandPrince, Euler, Integrator, Rk4, Stats, Trajectory};
use nalgebra::{SVector, Vector1, Vector2};

// ---------------------------------------------------------------------------------------------------------------
// Test problems: each is a system with its span, initial state, input law and analytic solution.
// ---------------------------------------------------------------------------------------------------------------

/// A test problem with an analytic solution.
trait Problem<const NX: usize, const NU: usize>: FirstOrderSystem<NX, NU, Scalar = f64> {
    /// A name for assertion messages.
    fn name(&self) -> &'static str;
    /// The time span.
    fn span(&self) -> (f64, f64);
    /// The input law u(t, x).
    fn input(&self, _t: f64, _x: &SVector<f64, NX>) -> SVector<f64, NU> {
        SVector::zeros()
    }
    /// The analytic solution.
    fn exact(&self, t: f64) -> SVector<f64, NX>;
    /// The initial state.
    fn x0(&self) -> SVector<f64, NX> {
        self.exact(self.span().0)
    }
}

/// ẋ = −λx, x = x₀e^(−λt).
struct Decay;

impl FirstOrderSystem<1, 0> for Decay {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        Ok(-0.7 * x)
    }
}

impl Problem<1, 0> for Decay {
    fn name(&self) -> &'static str {
        "exponential decay"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 2.0)
    }
    fn exact(&self, t: f64) -> Vector1<f64> {
        Vector1::new(1.5 * (-0.7 * t).exp())
    }
}

/// q̈ = −ω²q as ẋ = (q̇, −ω²q), q = q₀cos ωt + (q̇₀/ω) sin ωt.
struct Oscillator;

const OMEGA: f64 = 2.0;

impl FirstOrderSystem<2, 0> for Oscillator {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["q", "qd"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(Vector2::new(x[1], -OMEGA * OMEGA * x[0]))
    }
}

impl Problem<2, 0> for Oscillator {
    fn name(&self) -> &'static str {
        "harmonic oscillator"
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 5.0)
    }
    fn exact(&self, t: f64) -> Vector2<f64> {
        let (q0, v0) = (1.0, 0.5);
        let (s, c) = (OMEGA * t).sin_cos();
        Vector2::new(q0 * c + v0 / OMEGA * s, -q0 * OMEGA * s + v0 * c)
    }
}

/// ẋ = −x + u, forced by a closure: either u = sin t or the state feedback u = −k·x.
struct Lag {
    feedback_gain: Option<f64>,
}

impl FirstOrderSystem<1, 1> for Lag {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 1] = ["u"];
    fn rhs(&self, _t: f64, x: &Vector1<f64>, u: &Vector1<f64>) -> Result<Vector1<f64>, DynamicsError> {
        Ok(u - x)
    }
}

impl Problem<1, 1> for Lag {
    fn name(&self) -> &'static str {
        if self.feedback_gain.is_some() { "lag under state feedback" } else { "lag forced by sin t" }
    }
    fn span(&self) -> (f64, f64) {
        (0.0, 3.0)
    }
    fn input(&self, t: f64, x: &Vector1<f64>) -> Vector1<f64> {
        match self.feedback_gain {
            Some(k) => -k * x,
            None => Vector1::new(t.sin()),
        }
    }
    fn exact(&self, t: f64) -> Vector1<f64> {
        let x0 = 0.5;
        match self.feedback_gain {
            Some(k) => Vector1::new(x0 * (-(1.0 + k) * t).exp()),
            None => Vector1::new((x0 + 0.5) * (-t).exp() + 0.5 * (t.sin() - t.cos())),
        }
    }
}

/// ẋ = 1 whose dynamics fail for t > 1, as a model leaving its domain would.
struct Cliff;

impl FirstOrderSystem<1, 0> for Cliff {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, t: f64, _x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        if t > 1.0 {
            Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot: 0, coordinate: "x", value: -1.0 })
        } else {
            Ok(Vector1::new(1.0))
        }
    }
}

/// ẋ = x², x₀ = 1: x = 1/(1 − t) blows up at t = 1.
struct BlowUp;

impl FirstOrderSystem<1, 0> for BlowUp {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        Ok(Vector1::new(x[0] * x[0]))
    }
}

/// ẋ = √(1 − t), which is NaN for t > 1 although the model returns `Ok`.
struct SquareRoot;

impl FirstOrderSystem<1, 0> for SquareRoot {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, t: f64, _x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        Ok(Vector1::new((1.0 - t).sqrt()))
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The harness.
// ---------------------------------------------------------------------------------------------------------------

/// Integrates `problem` with `method` over the problem's span, with the problem's input law as the controller.
fn solve<I, P, const NX: usize, const NU: usize>(
    method: &I,
    problem: &P,
) -> Result<Trajectory<f64, NX>, IntegrationFailure<f64, NX>>
where
    I: Integrator<f64>,
    P: Problem<NX, NU>,
{
    method.integrate(problem, problem.span(), problem.x0(), |t, x: &SVector<f64, NX>| problem.input(t, x))
}

/// The largest error, in the max norm, over every point of `trajectory`.
fn max_error<P: Problem<NX, NU>, const NX: usize, const NU: usize>(
    problem: &P,
    trajectory: &Trajectory<f64, NX>,
) -> f64 {
    trajectory.iter().map(|(t, x)| (x - problem.exact(t)).amax()).fold(0.0, f64::max)
}

/// How the statistics of a method relate to the number of points.
#[derive(Clone, Copy, Debug)]
enum Cost {
    /// A fixed-step method with this many evaluations per step.
    Fixed(usize),
    /// DOPRI5 with automatic (`true`) or given initial step.
    Adaptive { automatic_initial_step: bool },
}

/// Checks the invariants of a successful trajectory: it starts at x₀, ends exactly on t₁, moves monotonically in
/// the direction of integration, and its statistics match the method's cost exactly.
fn check_trajectory<const NX: usize>(name: &str, trajectory: &Trajectory<f64, NX>, span: (f64, f64), cost: Cost) {
    let Stats { rhs_evaluations, accepted_steps, rejected_steps, .. } = trajectory.stats;
    assert_eq!(trajectory.times.len(), trajectory.states.len(), "{name}");
    assert_eq!(trajectory.times[0], span.0, "{name}: first time");
    assert_eq!(trajectory.last().unwrap().0, span.1, "{name}: the last time must be t1 exactly");
    let dir = (span.1 - span.0).signum();
    assert!(trajectory.times.windows(2).all(|w| (w[1] - w[0]) * dir > 0.0), "{name}: times not monotonic");
    assert_eq!(accepted_steps, trajectory.len() - 1, "{name}: accepted steps");
    match cost {
        Cost::Fixed(stages) => {
            assert_eq!(rejected_steps, 0, "{name}");
            assert_eq!(rhs_evaluations, stages * accepted_steps, "{name}: evaluations");
        }
        Cost::Adaptive { automatic_initial_step } => {
            let expected = 6 * (accepted_steps + rejected_steps) + 1 + usize::from(automatic_initial_step);
            assert_eq!(rhs_evaluations, expected, "{name}: evaluations");
        }
    }
}

/// Runs every method on `problem`: each must succeed, satisfy the trajectory invariants, call the controller once
/// per evaluation, and be as accurate as its step or tolerance promises.
fn check_every_method<P: Problem<NX, NU>, const NX: usize, const NU: usize>(problem: &P) {
    let span = problem.span();
    let cases: [(&str, f64, Cost); 3] = [
        ("euler h=1e-4", 5e-3, Cost::Fixed(1)),
        ("rk4 h=1e-2", 1e-7, Cost::Fixed(4)),
        ("dopri5 tol=1e-10", 1e-9, Cost::Adaptive { automatic_initial_step: true }),
    ];
    for (method, tolerance, cost) in cases {
        let calls = Cell::new(0);
        let controller = |t, x: &SVector<f64, NX>| {
            calls.set(calls.get() + 1);
            problem.input(t, x)
        };
        let result = match method {
            "euler h=1e-4" => Euler::new(1e-4).integrate(problem, span, problem.x0(), controller),
            "rk4 h=1e-2" => Rk4::new(1e-2).integrate(problem, span, problem.x0(), controller),
            _ => DormandPrince::with_tolerances(1e-10, 1e-10).integrate(problem, span, problem.x0(), controller),
        };
        let name = format!("{}, {method}", problem.name());
        let trajectory = result.unwrap_or_else(|e| panic!("{name}: {e}: {}", e.error));
        check_trajectory(&name, &trajectory, span, cost);
        assert_eq!(calls.get(), trajectory.stats.rhs_evaluations, "{name}: one controller call per evaluation");
        let error = max_error(problem, &trajectory);
        assert!(error < tolerance, "{name}: error {error:e} >= {tolerance:e}");
    }
}

/// The measured order of convergence log₂(e(h)/e(h/2)) of the fixed-step method `make(h)` on `problem`.
fn measured_order<I, P, const NX: usize, const NU: usize>(make: impl Fn(f64) -> I, h: f64, problem: &P) -> f64
where
    I: Integrator<f64>,
    P: Problem<NX, NU>,
{
    let error = |h| max_error(problem, &solve(&make(h), problem).unwrap());
    (error(h) / error(h / 2.0)).log2()
}

/// Checks that Euler converges with order 1 and RK4 with order 4 on `problem`, within 10%.
fn check_orders<P: Problem<NX, NU>, const NX: usize, const NU: usize>(problem: &P) {
    let euler = measured_order(Euler::new, 0.01, problem);
    let rk4 = measured_order(Rk4::new, 0.1, problem);
    eprintln!("{}: Euler order {euler:.4}, RK4 order {rk4:.4}", problem.name());
    assert!((euler - 1.0).abs() < 0.1, "{}: Euler order {euler}", problem.name());
    assert!((rk4 - 4.0).abs() < 0.4, "{}: RK4 order {rk4}", problem.name());
}

// ---------------------------------------------------------------------------------------------------------------
// Accuracy, convergence and cost.
// ---------------------------------------------------------------------------------------------------------------

#[test]
fn every_method_solves_exponential_decay() {
    check_every_method(&Decay);
}

#[test]
fn every_method_solves_the_harmonic_oscillator() {
    check_every_method(&Oscillator);
}

#[test]
fn every_method_solves_the_lag_forced_by_a_closure() {
    check_every_method(&Lag { feedback_gain: None });
}

#[test]
fn every_method_solves_the_lag_under_state_feedback() {
    check_every_method(&Lag { feedback_gain: Some(1.5) });
}

#[test]
fn euler_has_order_1_and_rk4_order_4() {
    check_orders(&Decay);
    check_orders(&Oscillator);
    check_orders(&Lag { feedback_gain: None });
    // Under state feedback RK4 keeps order 4 only if the controller sees every stage's state.
    check_orders(&Lag { feedback_gain: Some(1.5) });
}

#[test]
fn dopri5_error_follows_the_tolerance() {
    // Tighter tolerances give proportionally smaller errors, and the default tolerances are met loosely.
    let mut previous = f64::INFINITY;
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let trajectory = solve(&DormandPrince::with_tolerances(tol, tol), &Oscillator).unwrap();
        let error = max_error(&Oscillator, &trajectory);
        eprintln!("dopri5 tol {tol:e}: error {error:e}, {} steps", trajectory.stats.accepted_steps);
        assert!(error < 50.0 * tol, "tol {tol:e}: error {error:e}");
        assert!(error < previous);
        previous = error;
    }
    let default = solve(&DormandPrince::default(), &Decay).unwrap();
    assert!(max_error(&Decay, &default) < 1e-3);
}

#[test]
fn dopri5_counts_rejections_exactly() {
    // A first step of 1 s on an oscillator of period π is far too large, so the first attempts are rejected.
    let method = DormandPrince::from(Tolerances::new(1e-8, 1e-8).with_initial_step(1.0));
    let trajectory = solve(&method, &Oscillator).unwrap();
    assert!(trajectory.stats.rejected_steps >= 1, "{:?}", trajectory.stats);
    check_trajectory(
        "given initial step",
        &trajectory,
        Oscillator.span(),
        Cost::Adaptive { automatic_initial_step: false },
    );
    assert!(max_error(&Oscillator, &trajectory) < 1e-6);
}

#[test]
fn dopri5_respects_max_step() {
    let method = DormandPrince::from(Tolerances::new(1e-3, 1e-6).with_max_step(0.05));
    let trajectory = solve(&method, &Decay).unwrap();
    assert!(trajectory.times.windows(2).all(|w| w[1] - w[0] <= 0.05 + 1e-15));
    assert!(trajectory.len() > 40);
}

#[test]
fn fixed_steps_end_on_t1_without_a_tiny_last_step() {
    // 0.7 / 0.1 is 6.999… in binary: seven steps of 0.1, not seven and a sliver.
    let trajectory = Rk4::new(0.1).integrate_free(&Decay, (0.0, 0.7), Decay.x0()).unwrap();
    assert_eq!(trajectory.len(), 8);
    assert!(trajectory.times.windows(2).all(|w| (w[1] - w[0] - 0.1).abs() < 1e-12));
    // A step that does not divide the span ends with a shorter step.
    let trajectory = Euler::new(0.3).integrate_free(&Decay, (0.0, 1.0), Decay.x0()).unwrap();
    assert_eq!(trajectory.times.len(), 5);
    assert_eq!(trajectory.times[4], 1.0);
    assert!((trajectory.times[4] - trajectory.times[3] - 0.1).abs() < 1e-12);
}

// ---------------------------------------------------------------------------------------------------------------
// Dense output.
// ---------------------------------------------------------------------------------------------------------------

#[test]
fn dense_output_matches_the_analytic_solution_between_steps() {
    let tol = 1e-8;
    let method = DormandPrince::with_tolerances(tol, tol);
    let (t0, t1) = Oscillator.span();
    let t_eval: Vec<f64> = (0..=200).map(|i| t0 + (t1 - t0) * f64::from(i) / 200.0).collect();
    let dense = method.integrate_dense(&Oscillator, (t0, t1), Oscillator.x0(), |_, _: &_| SVector::zeros(), &t_eval);
    let dense = dense.unwrap();
    let steps = solve(&method, &Oscillator).unwrap();
    assert_eq!(dense.times, t_eval);
    // Sampling changes neither the steps nor their cost.
    assert_eq!(dense.stats, steps.stats);
    let dense_error = max_error(&Oscillator, &dense);
    let step_error = max_error(&Oscillator, &steps);
    eprintln!("dense output: error {dense_error:e} at 201 samples, {step_error:e} at {} steps", steps.len());
    assert!(dense_error < 50.0 * tol, "dense error {dense_error:e}");
    assert!(dense_error < 3.0 * step_error.max(tol), "dense {dense_error:e} vs steps {step_error:e}");
}

#[test]
fn dense_output_at_step_ends_is_the_step_solution() {
    let method = DormandPrince::default();
    let steps = solve(&method, &Oscillator).unwrap();
    let dense = method.integrate_dense(
        &Oscillator,
        Oscillator.span(),
        Oscillator.x0(),
        |_, _: &_| SVector::zeros(),
        &steps.times,
    );
    assert_eq!(dense.unwrap().states, steps.states);
}

#[test]
fn dense_output_rejects_bad_sample_times() {
    let method = DormandPrince::default();
    for t_eval in [vec![3.0], vec![-1.0], vec![1.0, 0.5], vec![f64::NAN]] {
        let failure = method.integrate_dense(&Decay, (0.0, 2.0), Decay.x0(), |_, _: &_| SVector::zeros(), &t_eval);
        let failure = failure.unwrap_err();
        assert!(matches!(failure.error, IntegrationError::InvalidArgument { .. }), "{t_eval:?}: {}", failure.error);
        assert!(failure.partial.is_empty());
        assert_eq!(failure.partial.stats, Stats::default());
    }
}

#[test]
fn dense_output_backwards() {
    let t_eval = [2.0, 1.5, 1.0, 0.25, 0.0];
    let method = DormandPrince::with_tolerances(1e-9, 1e-12);
    let dense = method.integrate_dense(&Decay, (2.0, 0.0), Decay.exact(2.0), |_, _: &_| SVector::zeros(), &t_eval);
    let dense = dense.unwrap();
    assert_eq!(dense.times, t_eval);
    assert!(max_error(&Decay, &dense) < 1e-8, "{}", max_error(&Decay, &dense));
}

// ---------------------------------------------------------------------------------------------------------------
// Spans.
// ---------------------------------------------------------------------------------------------------------------

#[test]
fn every_method_integrates_backwards() {
    let span = (2.0, 0.0);
    let x0 = Decay.exact(2.0);
    let euler = Euler::new(1e-4).integrate_free(&Decay, span, x0).unwrap();
    let rk4 = Rk4::new(1e-2).integrate_free(&Decay, span, x0).unwrap();
    let dopri = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&Decay, span, x0).unwrap();
    for (name, trajectory, cost, tolerance) in [
        ("euler", &euler, Cost::Fixed(1), 1e-3),
        ("rk4", &rk4, Cost::Fixed(4), 1e-8),
        ("dopri5", &dopri, Cost::Adaptive { automatic_initial_step: true }, 1e-9),
    ] {
        check_trajectory(name, trajectory, span, cost);
        let error = max_error(&Decay, trajectory);
        assert!(error < tolerance, "{name} backwards: error {error:e}");
    }
}

#[test]
fn an_empty_span_returns_the_initial_point_without_evaluating() {
    let x0 = Vector2::new(1.0, 2.0);
    let results = [
        Euler::new(0.1).integrate_free(&Oscillator, (1.0, 1.0), x0),
        Rk4::new(0.1).integrate_free(&Oscillator, (1.0, 1.0), x0),
        DormandPrince::default().integrate_free(&Oscillator, (1.0, 1.0), x0),
    ];
    for result in results {
        let trajectory = result.unwrap();
        assert_eq!(trajectory.times, [1.0]);
        assert_eq!(trajectory.states, [x0]);
        assert_eq!(trajectory.stats, Stats::default());
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Failures: each returns the error with its time and the trajectory up to it.
// ---------------------------------------------------------------------------------------------------------------

/// Checks a failure of the `Cliff` model: the dynamics error at a time past 1, after a correct partial trajectory.
fn check_cliff(name: &str, failure: &IntegrationFailure<f64, 1>, max_overshoot: f64) {
    let IntegrationError::Dynamics { t, ref source } = failure.error else {
        panic!("{name}: expected a dynamics error, got {}", failure.error);
    };
    assert_eq!(*source, DynamicsError::MassMatrixNotPositiveDefinite { pivot: 0, coordinate: "x", value: -1.0 });
    let (t_last, x_last) = failure.partial.last().unwrap();
    // Euler evaluates only at the start of a step, so it fails at an accepted point; the others inside a step.
    assert!(t > 1.0 && t >= t_last && t <= t_last + max_overshoot, "{name}: failed at {t} after {t_last}");
    assert_eq!(failure.partial.times[0], 0.0);
    for (t, x) in failure.partial.iter() {
        assert!((x[0] - t).abs() < 1e-12, "{name}: x({t}) = {}", x[0]);
    }
    assert!(x_last[0] > 0.5, "{name}: the partial trajectory stops early at {t_last}");
    assert_eq!(failure.partial.stats.accepted_steps, failure.partial.len() - 1);
}

#[test]
fn a_failing_model_returns_the_partial_trajectory_and_the_time() {
    let x0 = Vector1::new(0.0);
    let euler = Euler::new(0.3).integrate_free(&Cliff, (0.0, 2.0), x0).unwrap_err();
    check_cliff("euler", &euler, 0.3);
    // Euler evaluates at the start of a step only, so it accepts the step to 1.2 and fails there.
    assert_eq!(euler.partial.last().unwrap().0, 1.2);
    let rk4 = Rk4::new(0.3).integrate_free(&Cliff, (0.0, 2.0), x0).unwrap_err();
    check_cliff("rk4", &rk4, 0.3);
    let dopri = DormandPrince::default().integrate_free(&Cliff, (0.0, 2.0), x0).unwrap_err();
    check_cliff("dopri5", &dopri, 2.0);
    // DOPRI5 retries smaller steps until it pins down where the dynamics stop being defined.
    let (t_last, _) = dopri.partial.last().unwrap();
    let t = dopri.error.time().unwrap();
    eprintln!("cliff: dopri5 failed at 1 + {:e} after 1 - {:e}, {:?}", t - 1.0, 1.0 - t_last, dopri.partial.stats);
    assert!(t_last > 1.0 - 1e-12 && t - 1.0 < 1e-12, "dopri5 failed at {t} after {t_last}");
}

#[test]
fn dopri5_reports_a_blow_up_near_its_time() {
    // The numerical blow-up comes a little early, by about the accumulated relative error.
    for (method, accuracy) in [(DormandPrince::default(), 1e-3), (DormandPrince::with_tolerances(1e-10, 1e-10), 1e-8)] {
        let failure = method.integrate_free(&BlowUp, (0.0, 2.0), Vector1::new(1.0)).unwrap_err();
        let t = match failure.error {
            IntegrationError::StepSizeUnderflow { t, step } => {
                assert!(step < 1e-12, "step {step}");
                t
            }
            IntegrationError::NonFiniteState { t, .. } => t,
            ref other => panic!("unexpected error {other}"),
        };
        let (t_last, x_last) = failure.partial.last().unwrap();
        eprintln!(
            "blow-up: {} at t = 1 − {:e}, x = {:e}, {:?}",
            failure.error,
            1.0 - t,
            x_last[0],
            failure.partial.stats
        );
        assert!((t - 1.0).abs() < accuracy, "reported at t = {t}");
        assert_eq!(t, t_last);
        assert!(x_last[0] > 1e6 && x_last[0].is_finite());
    }
}

#[test]
fn fixed_step_methods_report_a_blow_up_as_a_non_finite_state() {
    let x0 = Vector1::new(1.0);
    for failure in [
        Euler::new(0.01).integrate_free(&BlowUp, (0.0, 2.0), x0).unwrap_err(),
        Rk4::new(0.01).integrate_free(&BlowUp, (0.0, 2.0), x0).unwrap_err(),
    ] {
        let IntegrationError::NonFiniteState { t, index: 0, value } = failure.error else {
            panic!("unexpected error {}", failure.error);
        };
        assert!(!value.is_finite());
        assert!(t > 0.99 && t < 2.0, "t = {t}");
        assert!(failure.partial.states.iter().all(|x| x[0].is_finite()));
    }
}

#[test]
fn a_model_returning_nan_is_caught() {
    let x0 = Vector1::new(0.0);
    for failure in [
        Euler::new(0.1).integrate_free(&SquareRoot, (0.0, 2.0), x0).unwrap_err(),
        Rk4::new(0.1).integrate_free(&SquareRoot, (0.0, 2.0), x0).unwrap_err(),
    ] {
        let IntegrationError::NonFiniteState { t, .. } = failure.error else {
            panic!("unexpected error {}", failure.error);
        };
        assert!(t > 1.0 && t <= 1.2 + 1e-12, "t = {t}");
    }
    // DOPRI5 rejects every step whose stages see NaN, so it creeps up to t = 1 and stops there.
    let failure = DormandPrince::default().integrate_free(&SquareRoot, (0.0, 2.0), x0).unwrap_err();
    let IntegrationError::StepSizeUnderflow { t, .. } = failure.error else {
        panic!("unexpected error {}", failure.error);
    };
    assert!(t <= 1.0 && t > 1.0 - 1e-6, "t = {t}");
    let (_, x) = failure.partial.last().unwrap();
    assert!((x[0] - 2.0 / 3.0).abs() < 1e-3, "x = {}", x[0]);
}

#[test]
fn max_steps_exceeded_is_too_many_steps() {
    let failure = Euler::new(0.01).with_max_steps(10).integrate_free(&Decay, (0.0, 1.0), Decay.x0()).unwrap_err();
    let IntegrationError::TooManySteps { t, steps: 10 } = failure.error else {
        panic!("unexpected error {}", failure.error);
    };
    assert!((t - 0.1).abs() < 1e-15);
    assert_eq!(failure.partial.len(), 11);
    assert_eq!(failure.partial.last().unwrap().0, t);

    let failure = Rk4::new(0.01).with_max_steps(0).integrate_free(&Decay, (0.0, 1.0), Decay.x0()).unwrap_err();
    assert_eq!(failure.error, IntegrationError::TooManySteps { t: 0.0, steps: 0 });
    assert_eq!(failure.partial.len(), 1);

    let method = DormandPrince::from(Tolerances::new(1e-10, 1e-10).with_max_steps(5));
    let failure = method.integrate_free(&Oscillator, Oscillator.span(), Oscillator.x0()).unwrap_err();
    let IntegrationError::TooManySteps { t, steps: 5 } = failure.error else {
        panic!("unexpected error {}", failure.error);
    };
    let stats = failure.partial.stats;
    assert_eq!(stats.accepted_steps + stats.rejected_steps, 5);
    assert_eq!(failure.partial.last().unwrap().0, t);
    assert!(t > 0.0 && t < 5.0);
}

#[test]
fn invalid_arguments_are_errors_not_panics() {
    let x0 = Decay.x0();
    let check = |name: &str, result: Result<Trajectory<f64, 1>, IntegrationFailure<f64, 1>>| {
        let failure = result.expect_err(name);
        assert!(matches!(failure.error, IntegrationError::InvalidArgument { .. }), "{name}: {}", failure.error);
        assert!(failure.partial.is_empty(), "{name}");
        assert_eq!(failure.partial.stats, Stats::default(), "{name}");
        assert_eq!(failure.error.time(), None);
    };
    for span in [(f64::NAN, 1.0), (0.0, f64::NAN), (0.0, f64::INFINITY), (f64::NEG_INFINITY, 0.0)] {
        check("euler span", Euler::new(0.1).integrate_free(&Decay, span, x0));
        check("rk4 span", Rk4::new(0.1).integrate_free(&Decay, span, x0));
        check("dopri5 span", DormandPrince::default().integrate_free(&Decay, span, x0));
    }
    for step in [0.0, -0.1, f64::NAN, f64::INFINITY, -0.0] {
        check("euler step", Euler::new(step).integrate_free(&Decay, (0.0, 1.0), x0));
        check("rk4 step", Rk4::new(step).integrate_free(&Decay, (0.0, 1.0), x0));
    }
    let default = DormandPrince::<f64>::default();
    for method in [
        DormandPrince { tolerances: Tolerances { rtol: -1e-3, ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { rtol: f64::NAN, ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { rtol: f64::INFINITY, ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { atol: 0.0, ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { atol: -1e-6, ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { atol: f64::NAN, ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { initial_step: Some(0.0), ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { initial_step: Some(f64::NAN), ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { initial_step: Some(-1.0), ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { initial_step: Some(f64::INFINITY), ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { max_step: Some(0.0), ..default.tolerances }, ..default },
        DormandPrince { tolerances: Tolerances { max_step: Some(f64::NAN), ..default.tolerances }, ..default },
        DormandPrince { step_control: PiControl { safety: 2.0, ..PiControl::default() }, ..default },
    ] {
        check("dopri5 options", method.integrate_free(&Decay, (0.0, 1.0), x0));
    }
}

#[test]
fn a_non_finite_initial_state_is_reported_at_t0() {
    let x0 = Vector2::new(0.0, f64::NAN);
    for failure in [
        Euler::new(0.1).integrate_free(&Oscillator, (0.5, 1.0), x0).unwrap_err(),
        Rk4::new(0.1).integrate_free(&Oscillator, (0.5, 1.0), x0).unwrap_err(),
        DormandPrince::default().integrate_free(&Oscillator, (0.5, 1.0), x0).unwrap_err(),
    ] {
        assert!(
            matches!(failure.error, IntegrationError::NonFiniteState { t: 0.5, index: 1, .. }),
            "{}",
            failure.error
        );
        assert!(failure.partial.is_empty());
    }
}

#[test]
fn failures_are_std_errors_with_the_reason_as_source() {
    let failure = Rk4::new(0.3).integrate_free(&Cliff, (0.0, 2.0), Vector1::new(0.0)).unwrap_err();
    // The failure says why, down to the cause of the cause, and keeps the chain for reporters.
    let shown = failure.to_string();
    assert!(shown.starts_with("integration failed after 3 accepted steps: the dynamics failed at t = 1.0"), "{shown}");
    assert!(shown.contains(": mass matrix is not positive definite"), "{shown}");
    let source = std::error::Error::source(&failure).unwrap();
    assert_eq!(source.to_string(), failure.error.to_string());
    // The failing stage is the second of the step from 0.9, at 0.9 + 0.3/2.
    assert!((failure.error.time().unwrap() - 1.05).abs() < 1e-12);
    assert!(source.to_string().starts_with("the dynamics failed at t = 1.0"), "{source}");
    let cause = source.source().unwrap();
    assert!(cause.to_string().starts_with("mass matrix is not positive definite"), "{cause}");
    let error: IntegrationError = failure.into();
    assert!(matches!(error, IntegrationError::Dynamics { .. }));
}

// ---------------------------------------------------------------------------------------------------------------
// Scalar types and inference.
// ---------------------------------------------------------------------------------------------------------------

/// Exponential decay in `f32`.
struct DecayF32;

impl FirstOrderSystem<1, 0> for DecayF32 {
    type Scalar = f32;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f32, x: &Vector1<f32>, _u: &SVector<f32, 0>) -> Result<Vector1<f32>, DynamicsError> {
        Ok(-x)
    }
}

#[test]
fn integrators_are_generic_over_the_scalar() {
    let x0 = Vector1::new(1.0f32);
    let exact = (-1.0f32).exp();
    let rk4 = Rk4::new(0.01f32).integrate_free(&DecayF32, (0.0, 1.0), x0).unwrap();
    let dopri = DormandPrince::<f32>::default().integrate_free(&DecayF32, (0.0, 1.0), x0).unwrap();
    for trajectory in [rk4, dopri] {
        let (t, x) = trajectory.last().unwrap();
        assert_eq!(t, 1.0);
        assert!((x[0] - exact).abs() < 1e-4, "{}", x[0]);
    }
}

#[test]
fn integrate_free_infers_the_number_of_inputs() {
    // No turbofish: NU = 0 comes from the only `FirstOrderSystem` impl of `Decay`.
    let trajectory = Rk4::new(0.1).integrate_free(&Decay, (0.0, 1.0), Vector1::new(1.0)).unwrap();
    assert_eq!(trajectory.len(), 11);
    let csv = trajectory.to_csv(&Decay::STATES);
    assert!(csv.starts_with("t,x\n0,1\n0.1,"), "{csv}");
}
