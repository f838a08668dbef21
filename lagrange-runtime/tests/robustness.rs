//! Robustness of the runtime: no public function panics for any `f64` input, and every failure names its cause.
//!
//! Property tests feed NaN, ±∞, the extremes, subnormals, zeros of both signs and negative values to the Cholesky
//! solve, the finiteness checks, every integrator (driving a hand-written system that grows, blows up in finite
//! time, leaves its domain or returns NaN), the trajectory's CSV export, the controllers and the step-size
//! controller. Each property is one function with [`CASES`] cases; a panic anywhere fails it.

use std::cell::Cell;

use lagrange_runtime::FirstOrderSystem;
use lagrange_runtime::controller::{ConstantInput, Controller, ZeroInput, feedback};
use lagrange_runtime::error::{DynamicsError, IntegrationError};
use lagrange_runtime::integrate::IntegrationFailure;
use lagrange_runtime::integrate::Tolerances;
use lagrange_runtime::integrate::{DormandPrince, Euler, Integrator, Rk4, Stats, Trajectory};
use lagrange_runtime::integrate::{PiControl, StepDecision, StepSizeController};
use lagrange_runtime::linalg::{check_finite, check_output, cholesky_solve};
use nalgebra::{Matrix2, Matrix3, SVector, Vector1, Vector2, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{RngSeed, TestCaseError};

/// The number of cases of every property.
const CASES: u32 = 256;

/// The configuration of every property: [`CASES`] cases from a fixed seed, so that every run checks the same
/// inputs, and no regression files (a failure prints its minimal input).
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        rng_seed: RngSeed::Fixed(0x1a9_7a49e),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// The values that break numerical code: zeros of both signs, infinities, NaN, the extremes and subnormals.
static SPECIAL: [f64; 17] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e300,
    -1e300,
    1e-300,
    -1e-300,
];

/// Any `f64`: mostly moderate, often one of [`SPECIAL`], sometimes from every class of floating-point number.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -10.0..10.0,
        2 => prop::sample::select(&SPECIAL[..]),
        1 => prop::num::f64::ANY,
    ]
}

/// A vector of [`real`] components.
fn vector<const D: usize>() -> impl Strategy<Value = SVector<f64, D>> {
    prop::array::uniform::<_, D>(real()).prop_map(SVector::from)
}

/// A step size: mostly a sensible positive one, sometimes a special or negative value.
fn step() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (-4.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(&SPECIAL[..]),
        1 => -1.0..0.0,
    ]
}

/// A tolerance: mostly a sensible positive one, sometimes a special value.
fn tolerance() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (-12.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(&SPECIAL[..]),
    ]
}

/// A positive finite step: mostly a sensible one, sometimes from the extremes.
fn positive_step() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (-4.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(&[f64::MAX, f64::MIN_POSITIVE, 5e-324, 1e300, 1e-300][..]),
        1 => prop::num::f64::POSITIVE | prop::num::f64::NORMAL | prop::num::f64::SUBNORMAL,
    ]
}

/// A time span: moderate, special, empty, or a short one far from t = 0 where the times are coarse.
fn span() -> impl Strategy<Value = (f64, f64)> {
    let time = || prop_oneof![4 => -5.0..5.0, 1 => prop::sample::select(&SPECIAL[..])];
    prop_oneof![
        4 => (time(), time()),
        1 => time().prop_map(|t| (t, t)),
        1 => (prop::sample::select(&[1e9, -1e9, 1e15, 1e17, -1e17][..]), -100.0..100.0)
            .prop_map(|(t0, d)| (t0, t0 + d)),
    ]
}

/// Equal as bit patterns, or both NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// [`same`] for every component.
fn same_vector<const D: usize>(a: &SVector<f64, D>, b: &SVector<f64, D>) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| same(*x, *y))
}

/// The first non-finite component and its value.
fn first_non_finite<const D: usize>(x: &SVector<f64, D>) -> Option<(usize, f64)> {
    x.iter().position(|v| !v.is_finite()).map(|i| (i, x[i]))
}

// ---------------------------------------------------------------------------------------------------------------
// Linear algebra and checks.
// ---------------------------------------------------------------------------------------------------------------

/// Outcomes of two solves are the same: both `Ok` with the same bits, or both `Err` at the same pivot.
fn same_solve(
    a: &Result<Vector3<f64>, lagrange_runtime::linalg::NotPositiveDefinite>,
    b: &Result<Vector3<f64>, lagrange_runtime::linalg::NotPositiveDefinite>,
) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => same_vector(x, y),
        (Err(e), Err(f)) => e.pivot == f.pivot && same(e.value, f.value),
        _ => false,
    }
}

proptest! {
    #![proptest_config(config())]

    /// `cholesky_solve` never panics; an `Err` names a pivot in range whose value is not above 12·ε·|m_jj| (the
    /// rounding level of a 3×3 pivot), a diagonal entry that is not positive fails at or before its pivot, and the
    /// strict upper triangle is never read.
    #[test]
    fn cholesky_rejects_only_rounding_level_pivots(m in vector::<9>(), b in vector::<3>()) {
        let m = Matrix3::from_column_slice(m.as_slice());
        let result = cholesky_solve(&m, &b);
        if let Err(e) = result {
            prop_assert!(e.pivot < 3);
            let bound = 12.0 * f64::EPSILON * m[(e.pivot, e.pivot)].abs();
            prop_assert!(e.value <= bound || e.value.is_nan(), "pivot {} is {} > {bound:e}", e.pivot, e.value);
            let names = ["a", "b"];
            let expected = names.get(e.pivot).copied().unwrap_or("");
            let error = e.into_error(&names);
            prop_assert!(
                matches!(error, DynamicsError::MassMatrixNotPositiveDefinite { pivot, coordinate, value }
                    if pivot == e.pivot && coordinate == expected && same(value, e.value)),
                "{error:?}"
            );
        }
        if let Some(j) = (0..3).find(|&j| m[(j, j)] <= 0.0 || m[(j, j)].is_nan()) {
            prop_assert!(matches!(result, Err(e) if e.pivot <= j), "m[{j}][{j}] = {}: {result:?}", m[(j, j)]);
        }
        let mut junk = m;
        junk[(0, 1)] = f64::NAN;
        junk[(0, 2)] = f64::INFINITY;
        junk[(1, 2)] = -1e300;
        prop_assert!(same_solve(&cholesky_solve(&junk, &b), &result));
    }

    /// `cholesky_solve` solves a well-conditioned symmetric positive definite system A·Aᵀ + δ·I to rounding.
    #[test]
    fn cholesky_solves_positive_definite_systems(
        a in prop::array::uniform::<_, 9>(-10.0..10.0f64),
        delta in 0.1..10.0f64,
        b in prop::array::uniform::<_, 3>(-10.0..10.0f64),
    ) {
        let a = Matrix3::from_column_slice(&a);
        let m = a * a.transpose() + Matrix3::identity() * delta;
        let b = Vector3::from(b);
        let x = cholesky_solve(&m, &b).map_err(|e| TestCaseError::fail(format!("{e:?} for {m}")))?;
        let residual = (m * x - b).amax();
        prop_assert!(residual <= 1e-9 * (m.amax() * x.amax() + b.amax()), "residual {residual:e}");
    }

    /// A rank-one matrix s·v·vᵀ, singular although none of its entries is zero, is rejected rather than solved.
    #[test]
    fn cholesky_rejects_rank_one_matrices(
        v in prop::array::uniform::<_, 3>(prop_oneof![0.1..10.0f64, -10.0..-0.1f64]),
        scale in prop_oneof![Just(1.0), Just(1e-300), Just(1e300), 1e-3..1e3f64],
        b in prop::array::uniform::<_, 3>(-10.0..10.0f64),
    ) {
        let v = Vector3::from(v);
        let m = v * v.transpose() * scale;
        let result = cholesky_solve(&m, &Vector3::from(b));
        prop_assert!(matches!(result, Err(e) if e.pivot >= 1), "{result:?} for {m}");
    }

    /// `check_finite` and `check_output` accept exactly the finite vectors and otherwise name the first non-finite
    /// component, its index and its value.
    #[test]
    fn checks_name_the_first_non_finite_component(x in vector::<4>()) {
        match first_non_finite(&x) {
            None => {
                prop_assert_eq!(check_finite("q", &x), Ok(()));
                prop_assert_eq!(check_output(&x), Ok(()));
            }
            Some((i, v)) => {
                let input = check_finite("qd", &x);
                prop_assert!(
                    matches!(input, Err(DynamicsError::NonFiniteInput { argument: "qd", index, value })
                        if index == i && same(value, v)),
                    "{input:?}"
                );
                let output = check_output(&x);
                prop_assert!(
                    matches!(output, Err(DynamicsError::NonFiniteOutput { index, value })
                        if index == i && same(value, v)),
                    "{output:?}"
                );
                // The messages print any value, NaN and infinities included.
                prop_assert!(input.unwrap_err().to_string().contains("`qd["));
                prop_assert!(!output.unwrap_err().to_string().is_empty());
            }
        }
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Integrators.
// ---------------------------------------------------------------------------------------------------------------

/// ẋ = A·x + c·(x∘x) + B·u with arbitrary coefficients: growth, oscillation, finite-time blow-up and overflow.
///
/// Beyond the radius `domain` (max norm) the model fails, as a model leaving its domain does, and after the time
/// `nan_after` it returns `Ok` with NaN, as a careless model might. It counts its evaluations.
#[derive(Debug)]
struct Wild {
    a: Matrix2<f64>,
    c: f64,
    b: Vector2<f64>,
    domain: f64,
    nan_after: f64,
    calls: Cell<usize>,
}

impl FirstOrderSystem<2, 1> for Wild {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["x", "y"];
    const INPUTS: [&'static str; 1] = ["u"];

    fn rhs(&self, t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, DynamicsError> {
        self.calls.set(self.calls.get() + 1);
        if x.amax() > self.domain {
            return Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot: 0, coordinate: "x", value: -1.0 });
        }
        if t > self.nan_after {
            return Ok(Vector2::repeat(f64::NAN));
        }
        Ok(self.a * x + x.component_mul(x) * self.c + self.b * u[0])
    }
}

/// The system with no state at all: nothing to integrate, but the time still has to reach t₁.
#[derive(Debug, Default)]
struct Nothing {
    calls: Cell<usize>,
}

impl FirstOrderSystem<0, 0> for Nothing {
    type Scalar = f64;
    const STATES: [&'static str; 0] = [];
    const INPUTS: [&'static str; 0] = [];

    fn rhs(&self, _t: f64, _x: &SVector<f64, 0>, _u: &SVector<f64, 0>) -> Result<SVector<f64, 0>, DynamicsError> {
        self.calls.set(self.calls.get() + 1);
        Ok(SVector::zeros())
    }
}

fn wild() -> impl Strategy<Value = Wild> {
    (
        vector::<4>(),
        real(),
        vector::<2>(),
        prop_oneof![3 => Just(f64::INFINITY), 1 => 0.0..10.0],
        prop::option::of(real()),
    )
        .prop_map(|(a, c, b, domain, nan_after)| Wild {
            a: Matrix2::from_column_slice(a.as_slice()),
            c,
            b,
            domain,
            nan_after: nan_after.unwrap_or(f64::INFINITY),
            calls: Cell::new(0),
        })
}

/// The input law of an integration, as data so that proptest can print it.
#[derive(Clone, Copy, Debug)]
enum Input {
    Zero,
    Constant(f64),
    Feedback(f64),
    Oscillating(f64),
}

fn input() -> impl Strategy<Value = Input> {
    prop_oneof![
        Just(Input::Zero),
        real().prop_map(Input::Constant),
        real().prop_map(Input::Feedback),
        real().prop_map(Input::Oscillating),
    ]
}

/// The controller of `input`.
fn law(input: Input) -> impl FnMut(f64, &Vector2<f64>) -> Vector1<f64> {
    feedback(move |t: f64, x: &Vector2<f64>| match input {
        Input::Zero => Vector1::zeros(),
        Input::Constant(u) => Vector1::new(u),
        Input::Feedback(k) => Vector1::new(-k * x[0]),
        Input::Oscillating(omega) => Vector1::new((omega * t).sin()),
    })
}

/// A method with its options, sometimes invalid ones.
#[derive(Clone, Debug)]
enum Method {
    Euler(Euler<f64>),
    Rk4(Rk4<f64>),
    DormandPrince(DormandPrince<f64>),
    /// Dense output at the span's fractions `samples` (mapped into the span); reversed when the flag is set.
    Dense(DormandPrince<f64>, Vec<f64>, bool),
}

/// Step-control parameters within their documented ranges.
fn valid_pi_control() -> impl Strategy<Value = PiControl> {
    (0.01..=1.0, 0.01..=1.0, 1.0..20.0, 0.0..=0.2).prop_map(|(safety, min_factor, max_factor, beta)| PiControl {
        safety,
        min_factor,
        max_factor,
        beta,
    })
}

/// Step-control parameters: mostly the defaults, sometimes any valid ones, sometimes arbitrary ones.
fn pi_control() -> impl Strategy<Value = PiControl> {
    prop_oneof![
        6 => Just(PiControl::default()),
        2 => valid_pi_control(),
        1 => (real(), real(), real(), real()).prop_map(|(safety, min_factor, max_factor, beta)| PiControl {
            safety,
            min_factor,
            max_factor,
            beta,
        }),
    ]
}

fn dormand_prince() -> impl Strategy<Value = DormandPrince<f64>> {
    let option = || prop::option::weighted(0.3, step());
    (tolerance(), tolerance(), option(), option(), 0..40usize, pi_control()).prop_map(
        |(rtol, atol, initial_step, max_step, max_steps, step_control)| DormandPrince {
            tolerances: Tolerances { rtol, atol, initial_step, max_step, max_steps },
            step_control,
        },
    )
}

fn method() -> impl Strategy<Value = Method> {
    prop_oneof![
        (step(), 0..40usize).prop_map(|(h, n)| Method::Euler(Euler::new(h).with_max_steps(n))),
        (step(), 0..40usize).prop_map(|(h, n)| Method::Rk4(Rk4::new(h).with_max_steps(n))),
        dormand_prince().prop_map(Method::DormandPrince),
        (
            dormand_prince(),
            prop::collection::vec(prop_oneof![19 => 0.0..=1.0, 1 => real()], 0..6),
            prop::bool::weighted(0.1)
        )
            .prop_map(|(dp, samples, reverse)| Method::Dense(dp, samples, reverse)),
    ]
}

/// The sample times of [`Method::Dense`]: the fractions in increasing order mapped into the span.
fn sample_times((t0, t1): (f64, f64), fractions: &[f64], reverse: bool) -> Vec<f64> {
    let mut fractions = fractions.to_vec();
    fractions.sort_by(f64::total_cmp);
    let (low, high) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    let mut times: Vec<f64> = fractions.iter().map(|f| (t0 + f * (t1 - t0)).max(low).min(high)).collect();
    if reverse {
        times.reverse();
    }
    times
}

/// Whether Dormand-Prince's tolerances are within `f64`'s precision at `x0`, as the documentation of
/// [`IntegrationError::ToleranceBelowPrecision`] defines it: atol + rtol·s ≥ ε·s for s = ‖x₀‖∞.
fn resolvable<const NX: usize>(dp: &DormandPrince<f64>, x0: &SVector<f64, NX>) -> bool {
    let scale = x0.amax();
    (dp.tolerances.atol + dp.tolerances.rtol * scale).partial_cmp(&(f64::EPSILON * scale))
        != Some(std::cmp::Ordering::Less)
}

/// What an integration was asked to do, to judge its outcome by.
struct Request<'a, const NX: usize> {
    span: (f64, f64),
    x0: SVector<f64, NX>,
    /// Whether the span and the options are valid, as the documentation defines it.
    valid: bool,
    /// Whether the tolerances, if any, are within the scalar's precision at `x0`.
    resolvable: bool,
    /// The step limit.
    max_steps: usize,
    /// The evaluations one attempted step may cost.
    per_step: usize,
    /// The evaluations before the first step.
    extra: usize,
    /// The requested sample times of dense output.
    samples: Option<&'a [f64]>,
}

/// Whether a fixed-step method accepts this span and step.
fn fixed_step_valid((t0, t1): (f64, f64), step: f64) -> bool {
    t0.is_finite() && t1.is_finite() && step > 0.0 && step.is_finite()
}

/// Whether Dormand-Prince accepts this span and these options.
fn dormand_prince_valid((t0, t1): (f64, f64), dp: &DormandPrince<f64>) -> bool {
    let c = &dp.step_control;
    t0.is_finite()
        && t1.is_finite()
        && dp.tolerances.rtol >= 0.0
        && dp.tolerances.rtol.is_finite()
        && dp.tolerances.atol > 0.0
        && dp.tolerances.atol.is_finite()
        && dp.tolerances.initial_step.is_none_or(|h| h > 0.0 && h.is_finite())
        && dp.tolerances.max_step.is_none_or(|h| h > 0.0)
        && c.safety > 0.0
        && c.safety <= 1.0
        && c.min_factor > 0.0
        && c.min_factor <= 1.0
        && c.max_factor >= 1.0
        && c.max_factor.is_finite()
        && (0.0..=0.2).contains(&c.beta)
}

/// Whether dense output accepts these sample times: within the span and ordered in its direction.
fn samples_valid((t0, t1): (f64, f64), samples: &[f64]) -> bool {
    let (low, high) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    let dir = if t1 < t0 { -1.0 } else { 1.0 };
    samples.iter().all(|&t| t >= low && t <= high) && samples.windows(2).all(|w| (w[1] - w[0]) * dir >= 0.0)
}

/// Checks the outcome of an integration against its request, given the number of evaluations the system counted.
///
/// `Ok`: valid request, finite x₀, finite states from (t₀, x₀) to t₁ exactly (or exactly the sample times).
/// `Err`: `InvalidArgument` exactly for an invalid request, `NonFiniteState` at t₀ for a non-finite x₀, both with an
/// empty trajectory; otherwise a time within the span not before the partial trajectory's last time, and a partial
/// trajectory that starts at (t₀, x₀), is finite and strictly monotone. Every time the work is within the step limit.
fn check_outcome<const NX: usize>(
    request: &Request<'_, NX>,
    result: &Result<Trajectory<f64, NX>, IntegrationFailure<f64, NX>>,
    calls: usize,
) -> Result<(), TestCaseError> {
    let (t0, t1) = request.span;
    let dir = if t1 < t0 { -1.0 } else { 1.0 };
    let (trajectory, error) = match result {
        Ok(trajectory) => (trajectory, None),
        Err(failure) => {
            // The messages print any value.
            prop_assert!(!failure.to_string().is_empty() && !failure.error.to_string().is_empty());
            (&failure.partial, Some(&failure.error))
        }
    };
    let Stats { rhs_evaluations, accepted_steps, rejected_steps, .. } = trajectory.stats;
    prop_assert_eq!(rhs_evaluations, calls, "the statistics count every evaluation");
    prop_assert!(accepted_steps + rejected_steps <= request.max_steps);
    prop_assert!(calls <= request.extra + request.per_step * request.max_steps, "{calls} evaluations");
    prop_assert_eq!(trajectory.times.len(), trajectory.states.len());
    for (t, x) in trajectory.iter() {
        prop_assert!(first_non_finite(x).is_none(), "non-finite state {x} at t = {t}");
    }
    // Steps always advance the time; requested samples may repeat.
    for w in trajectory.times.windows(2) {
        let advance = (w[1] - w[0]) * dir;
        let monotone = if request.samples.is_some() { advance >= 0.0 } else { advance > 0.0 };
        prop_assert!(monotone, "times {} then {} (span {t0} to {t1})", w[0], w[1]);
    }
    match request.samples {
        None if !trajectory.is_empty() => {
            prop_assert_eq!(trajectory.times[0].to_bits(), t0.to_bits());
            prop_assert!(same_vector(&trajectory.states[0], &request.x0));
            prop_assert_eq!(trajectory.len(), accepted_steps + 1);
        }
        None => {}
        Some(samples) => prop_assert!(samples.starts_with(&trajectory.times), "samples out of order"),
    }
    let x0_finite = first_non_finite(&request.x0).is_none();
    let Some(error) = error else {
        prop_assert!(request.valid && x0_finite && request.resolvable);
        match request.samples {
            // Equal as numbers: for t₀ = −0 and t₁ = +0 the span is empty and the one point is at t₀.
            None => prop_assert_eq!(trajectory.last().map(|(t, _)| t), Some(t1)),
            Some(samples) => prop_assert_eq!(&trajectory.times[..], samples),
        }
        return Ok(());
    };
    if !request.valid {
        prop_assert!(matches!(error, IntegrationError::InvalidArgument { .. }), "{error:?}");
        prop_assert!(trajectory.is_empty() && calls == 0);
        return Ok(());
    }
    if let Some((index, value)) = first_non_finite(&request.x0) {
        prop_assert!(
            matches!(*error, IntegrationError::NonFiniteState { t, index: i, value: v }
                if t.to_bits() == t0.to_bits() && i == index && same(v, value)),
            "{error:?}"
        );
        prop_assert!(trajectory.is_empty() && calls == 0);
        return Ok(());
    }
    if !request.resolvable {
        prop_assert!(matches!(error, IntegrationError::ToleranceBelowPrecision { .. }), "{error:?}");
        prop_assert!(trajectory.is_empty() && calls == 0);
        return Ok(());
    }
    prop_assert!(t0 != t1, "an empty span succeeds: {error:?}");
    let Some(t) = error.time() else {
        return Err(TestCaseError::fail(format!("a valid request failed without a time: {error:?}")));
    };
    let (low, high) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    prop_assert!(t >= low && t <= high, "error time {t} outside the span {t0} to {t1}");
    if let Some(&last) = trajectory.times.last() {
        prop_assert!((t - last) * dir >= 0.0, "error time {t} before the last point {last}");
    }
    if request.samples.is_none() {
        prop_assert!(!trajectory.is_empty(), "the partial trajectory starts at x0");
    }
    match *error {
        IntegrationError::TooManySteps { t: at, steps } => {
            prop_assert_eq!(steps, request.max_steps);
            prop_assert_eq!(accepted_steps + rejected_steps, request.max_steps);
            if request.samples.is_none() {
                prop_assert_eq!(Some(at), trajectory.times.last().copied());
            }
        }
        IntegrationError::StepSizeUnderflow { t: at, step } => {
            prop_assert!(
                step < 10.0 * f64::EPSILON * at.abs().max(1.0) || step.is_nan(),
                "step {step:e} at {at} is resolved"
            );
            if request.samples.is_none() {
                prop_assert_eq!(Some(at), trajectory.times.last().copied());
            }
        }
        IntegrationError::NonFiniteState { value, .. } => prop_assert!(!value.is_finite()),
        _ => {}
    }
    Ok(())
}

/// Integrates `system` from `x0` with `method` and checks the outcome.
fn run<S, C, const NX: usize, const NU: usize>(
    method: &Method,
    system: &S,
    calls: &Cell<usize>,
    span: (f64, f64),
    x0: SVector<f64, NX>,
    controller: C,
) -> Result<(), TestCaseError>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
    C: Controller<f64, NX, NU>,
{
    calls.set(0);
    let mut request =
        Request { span, x0, valid: false, resolvable: true, max_steps: 0, per_step: 0, extra: 0, samples: None };
    let samples;
    let result = match method {
        Method::Euler(euler) => {
            (request.valid, request.max_steps, request.per_step) =
                (fixed_step_valid(span, euler.step), euler.max_steps, 1);
            euler.integrate(system, span, x0, controller)
        }
        Method::Rk4(rk4) => {
            (request.valid, request.max_steps, request.per_step) = (fixed_step_valid(span, rk4.step), rk4.max_steps, 4);
            rk4.integrate(system, span, x0, controller)
        }
        Method::DormandPrince(dp) => {
            (request.valid, request.max_steps, request.per_step, request.extra) =
                (dormand_prince_valid(span, dp), dp.tolerances.max_steps, 6, 2);
            request.resolvable = resolvable(dp, &x0);
            dp.integrate(system, span, x0, controller)
        }
        Method::Dense(dp, fractions, reverse) => {
            samples = sample_times(span, fractions, *reverse);
            request.valid = dormand_prince_valid(span, dp) && samples_valid(span, &samples);
            (request.max_steps, request.per_step, request.extra, request.samples) =
                (dp.tolerances.max_steps, 6, 2, Some(&samples[..]));
            request.resolvable = resolvable(dp, &x0);
            dp.integrate_dense(system, span, x0, controller, &samples)
        }
    };
    check_outcome(&request, &result, calls.get())
}

proptest! {
    #![proptest_config(config())]

    /// Every integrator, for any x₀, span, step, tolerances, options and input law, either reaches t₁ with finite
    /// states or fails with an error naming the cause and the trajectory up to it (see [`check_outcome`]).
    #[test]
    fn integrations_reach_t1_or_fail_with_the_trajectory_so_far(
        method in method(),
        system in wild(),
        span in span(),
        x0 in vector::<2>(),
        input in input(),
    ) {
        run(&method, &system, &system.calls, span, x0, law(input))?;
        let nothing = Nothing::default();
        run(&method, &nothing, &nothing.calls, span, SVector::<f64, 0>::zeros(), ZeroInput)?;
    }

    /// A finite-time blow-up ẋ = x² from x₀ > 0 (x = x₀/(1 − x₀t), singular at 1/x₀) fails cleanly for every
    /// method and option.
    #[test]
    fn blow_up_fails_cleanly_for_every_method(x0 in 0.5..4.0f64, method in method()) {
        let system = blow_up();
        run(&method, &system, &system.calls, (0.0, 4.0), Vector2::new(x0, 0.0), ZeroInput)?;
    }

    /// With sensible tolerances, Dormand-Prince does not integrate through the blow-up of ẋ = x²: it fails near
    /// 1/x₀ (within 1%) with a step-size underflow or a non-finite state, and its partial trajectory stops there.
    #[test]
    fn blow_up_is_reported_at_the_singularity(
        x0 in 0.5..4.0f64,
        rtol in (-10.0..-3.0f64).prop_map(|e| 10f64.powf(e)),
        atol in (-12.0..-6.0f64).prop_map(|e| 10f64.powf(e)),
    ) {
        let system = blow_up();
        let method = DormandPrince::from(Tolerances::new(rtol, atol).with_max_steps(10_000));
        let failure = method
            .integrate(&system, (0.0, 4.0), Vector2::new(x0, 0.0), ZeroInput)
            .err()
            .ok_or_else(|| TestCaseError::fail("integrated through the singularity"))?;
        prop_assert!(
            matches!(
                failure.error,
                IntegrationError::StepSizeUnderflow { .. } | IntegrationError::NonFiniteState { .. }
            ),
            "{:?}", failure.error
        );
        let t = failure.error.time().unwrap_or(f64::NAN);
        let singularity = 1.0 / x0;
        prop_assert!((t - singularity).abs() <= 0.01 * singularity, "{:?}", failure.error);
        prop_assert_eq!(failure.partial.last().map(|(last, _)| last), Some(t));
    }
}

/// ẋ = x², y ignored.
fn blow_up() -> Wild {
    Wild {
        a: Matrix2::zeros(),
        c: 1.0,
        b: Vector2::zeros(),
        domain: f64::INFINITY,
        nan_after: f64::INFINITY,
        calls: Cell::new(0),
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Trajectories, controllers and step-size control.
// ---------------------------------------------------------------------------------------------------------------

/// Parses RFC 4180 CSV whose records end in `\n`: fields separated by commas, quoted fields with `""` for a quote.
fn parse_csv(text: &str) -> Option<Vec<Vec<String>>> {
    let mut records = Vec::new();
    let (mut record, mut field) = (Vec::new(), String::new());
    let mut chars = text.chars().peekable();
    let mut quoted = false;
    while let Some(c) = chars.next() {
        match (quoted, c) {
            (true, '"') if chars.peek() == Some(&'"') => {
                chars.next();
                field.push('"');
            }
            (true, '"') => quoted = false,
            (true, c) => field.push(c),
            (false, '"') if field.is_empty() => quoted = true,
            (false, ',') => record.push(std::mem::take(&mut field)),
            (false, '\n') => {
                record.push(std::mem::take(&mut field));
                records.push(std::mem::take(&mut record));
            }
            (false, c) => field.push(c),
        }
    }
    (!quoted && field.is_empty() && record.is_empty()).then_some(records)
}

fn header_name() -> impl Strategy<Value = String> {
    prop_oneof!["[a-z_()]{1,6}", "[a-z,\"\r\n ]{0,6}", any::<String>()]
}

proptest! {
    #![proptest_config(config())]

    /// `Trajectory::to_csv` never panics, even for mismatched public fields; it writes one header and one record
    /// per point, its header names come back through a CSV parser, and every value parses back to the same `f64`.
    #[test]
    fn csv_round_trips_any_values_and_names(
        times in prop::collection::vec(real(), 0..6),
        states in prop::collection::vec(vector::<2>(), 0..6),
        names in prop::collection::vec(header_name(), 0..4),
    ) {
        let names: Vec<&str> = names.iter().map(String::as_str).collect();
        let trajectory = Trajectory { times: times.clone(), states: states.clone(), stats: Stats::default() };
        let points = times.len().min(states.len());
        prop_assert_eq!(trajectory.iter().count(), points);
        prop_assert_eq!(trajectory.last().is_some(), points > 0);
        prop_assert_eq!(trajectory.final_state().is_some(), !states.is_empty());
        if let (Some(a), Some(b)) = (trajectory.final_state(), states.last()) {
            prop_assert!(same_vector(a, b));
        }
        let csv = trajectory.to_csv(&names);
        let records = parse_csv(&csv).ok_or_else(|| TestCaseError::fail(format!("malformed CSV {csv:?}")))?;
        prop_assert_eq!(records.len(), points + 1);
        let header: Vec<String> = ["t".to_owned()]
            .into_iter()
            .chain((0..2).map(|i| names.get(i).map_or_else(|| format!("x{i}"), |n| (*n).to_owned())))
            .collect();
        prop_assert_eq!(&records[0], &header);
        for (record, (t, x)) in records[1..].iter().zip(trajectory.iter()) {
            let values: Vec<f64> = record.iter().filter_map(|v| v.parse().ok()).collect();
            prop_assert_eq!(values.len(), 3, "{:?}", record);
            prop_assert!(same(values[0], t) && same(values[1], x[0]) && same(values[2], x[1]), "{record:?}");
        }
    }

    /// The controllers return their input for any time and state: zero, the constant, or the law's value.
    #[test]
    fn controllers_return_their_input(t in real(), x in vector::<2>(), u in vector::<1>(), k in real()) {
        let zero: Vector1<f64> = ZeroInput.input(t, &x);
        prop_assert_eq!(zero, Vector1::zeros());
        prop_assert!(same_vector(&Controller::<f64, 2, 1>::input(&mut ConstantInput(u), t, &x), &u));
        let mut law = feedback(|_t: f64, x: &Vector2<f64>| Vector1::new(-k * x[0]));
        prop_assert!(same(Controller::input(&mut law, t, &x)[0], -k * x[0]));
    }

    /// `PiControl::validate` accepts exactly its documented ranges, and `StepSizeController::new` also needs a
    /// positive order whose exponent 1/(order + 1) − 0.75·beta is positive.
    #[test]
    fn step_control_accepts_exactly_its_documented_ranges(control in pi_control(), order in 0..12usize) {
        let valid = control.safety > 0.0
            && control.safety <= 1.0
            && control.min_factor > 0.0
            && control.min_factor <= 1.0
            && control.max_factor >= 1.0
            && control.max_factor.is_finite()
            && (0.0..=0.2).contains(&control.beta);
        prop_assert_eq!(control.validate().is_ok(), valid);
        let alpha = 1.0 / (order as f64 + 1.0) - 0.75 * control.beta;
        let controller = StepSizeController::<f64>::new(&control, order);
        prop_assert_eq!(controller.is_ok(), valid && order > 0 && alpha > 0.0);
        if let Err(error) = controller {
            prop_assert!(matches!(error, IntegrationError::InvalidArgument { .. }), "{error:?}");
        }
    }

    /// For any errors (NaN, infinite, negative included) and positive steps, the controller accepts exactly the
    /// finite errors ≤ 1, never grows a step by more than `max_factor` (nor at all right after a rejection), and never
    /// shrinks one by more than `min_factor`; a rejection never grows the step.
    #[test]
    fn step_size_decisions_stay_within_their_factors(
        control in valid_pi_control(),
        order in 1..8usize,
        attempts in prop::collection::vec((real(), positive_step()), 1..12),
    ) {
        let Ok(mut controller) = StepSizeController::<f64>::new(&control, order) else {
            return Ok(());
        };
        let mut after_rejection = false;
        for (error, step) in attempts {
            let lowest = step * control.min_factor;
            match controller.decide(error, step) {
                StepDecision::Accept { next_step } => {
                    prop_assert!(error.is_finite() && error <= 1.0, "accepted error {error}");
                    let highest = if after_rejection { step } else { step * control.max_factor };
                    prop_assert!(next_step >= lowest && next_step <= highest, "{step} -> {next_step}");
                    after_rejection = false;
                }
                StepDecision::Reject { next_step } => {
                    prop_assert!(!(error.is_finite() && error <= 1.0), "rejected error {error}");
                    prop_assert!(next_step >= lowest && next_step <= step, "{step} -> {next_step}");
                    after_rejection = true;
                }
            }
        }
        prop_assert_eq!(controller.reject(1.0), control.min_factor);
    }
}

#[test]
fn write_csv_reports_an_unwritable_path() {
    let trajectory = Trajectory { times: vec![0.0], states: vec![Vector1::new(f64::NAN)], stats: Stats::default() };
    let path = std::env::temp_dir().join("lagrange-no-such-directory").join("sub").join("t.csv");
    assert!(trajectory.write_csv(&path, &["x"]).is_err());
}
