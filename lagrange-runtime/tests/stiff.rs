//! Radau IIA and the automatic stiffness switch against closed-form solutions of stiff linear problems: the
//! Prothero-Robinson equation, whose solution is a smooth function however stiff it is, and a linear system with
//! eigenvalues −1 and −10⁴, solved exactly by its eigenvectors.

use lagrange_runtime::FirstOrderSystem;
use lagrange_runtime::error::DynamicsError;
use lagrange_runtime::integrate::{AutoSwitch, DormandPrince, Integrator, Radau5};
use nalgebra::{SVector, Vector1, Vector2};

/// ẋ = λ(x − sin t) + cos t with x(0) = 0: x = sin t for every λ; stiff for λ ≪ −1.
struct ProtheroRobinson {
    lambda: f64,
}

impl FirstOrderSystem<1, 0> for ProtheroRobinson {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, t: f64, x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        Ok(Vector1::new(self.lambda * (x[0] - t.sin()) + t.cos()))
    }
}

/// ẋ = A x with A = P diag(−1, −10⁴) P⁻¹, P = [[1, 1], [1, −1]]: the slow mode x₁ + x₂ decays like e^(−t), the
/// fast one x₁ − x₂ like e^(−10⁴ t).
struct TwoScales;

const FAST: f64 = -1e4;

impl FirstOrderSystem<2, 0> for TwoScales {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["x1", "x2"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        let (slow, fast) = ((x[0] + x[1]) / 2.0, (x[0] - x[1]) / 2.0);
        let (slow, fast) = (-slow, FAST * fast);
        Ok(Vector2::new(slow + fast, slow - fast))
    }
}

fn two_scales_exact(t: f64, x0: &Vector2<f64>) -> Vector2<f64> {
    let (slow, fast) = ((x0[0] + x0[1]) / 2.0 * (-t).exp(), (x0[0] - x0[1]) / 2.0 * (FAST * t).exp());
    Vector2::new(slow + fast, slow - fast)
}

#[test]
fn radau_follows_the_smooth_solution_of_prothero_robinson() {
    for lambda in [-1e2, -1e4, -1e6] {
        let system = ProtheroRobinson { lambda };
        let run = Radau5::with_tolerances(1e-8, 1e-10).integrate_free(&system, (0.0, 10.0), Vector1::zeros()).unwrap();
        let worst = run.iter().map(|(t, x)| (x[0] - t.sin()).abs()).fold(0.0, f64::max);
        // The embedded estimate is filtered by (I − hγ₀J)⁻¹, so on a component this stiff it sees almost nothing,
        // and the error is that of the stage order 3 (Hairer & Wanner II, Sec. VI.1, order reduction): small, but
        // not proportional to the tolerance.
        assert!(worst < 1e-5, "λ = {lambda}: {worst:e}");
        // The step is set by the accuracy of sin t, not by λ: an explicit method would need |hλ| < 3.3.
        assert!(run.stats.accepted_steps < 200, "λ = {lambda}: {} steps", run.stats.accepted_steps);
    }
}

#[test]
fn radau_takes_few_steps_where_dormand_prince_is_held_by_stability() {
    let x0 = Vector2::new(1.0, 3.0);
    let span = (0.0, 5.0);
    let radau = Radau5::with_tolerances(1e-6, 1e-9).integrate_free(&TwoScales, span, x0).unwrap();
    let dp = DormandPrince::with_tolerances(1e-6, 1e-9).integrate_free(&TwoScales, span, x0).unwrap();
    let error = |x: &Vector2<f64>| (x - two_scales_exact(span.1, &x0)).amax();
    let (radau_error, dp_error) = (error(radau.final_state().unwrap()), error(dp.final_state().unwrap()));
    println!("radau {:?} error {radau_error:e}\ndp {:?} error {dp_error:e}", radau.stats, dp.stats);
    // Dormand-Prince's stability bound |hλ| ≲ 3.3 forces about 10⁴·5/3.3 steps; Radau needs tens.
    assert!(dp.stats.accepted_steps > 10_000, "{:?}", dp.stats);
    assert!(radau.stats.accepted_steps < 100, "{:?}", radau.stats);
    assert!(radau.stats.rhs_evaluations * 20 < dp.stats.rhs_evaluations);
    // Both meet the tolerance on the slow mode.
    assert!(radau_error < 1e-6 && dp_error < 1e-6, "{radau_error:e} {dp_error:e}");
    // Every point of the Radau trajectory, the fast transient included, is accurate.
    let worst = radau.iter().map(|(t, x)| (x - two_scales_exact(t, &x0)).amax()).fold(0.0, f64::max);
    assert!(worst < 1e-5, "{worst:e}");
}

/// q̈ = −q as ẋ = (q̇, −q): not stiff, q = cos t.
struct Oscillator;

impl FirstOrderSystem<2, 0> for Oscillator {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["q", "qd"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(Vector2::new(x[1], -x[0]))
    }
}

#[test]
fn radau_error_decreases_with_the_tolerance() {
    let x0 = Vector2::new(1.0, 3.0);
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let oscillator =
            Radau5::with_tolerances(tol, tol).integrate_free(&Oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0));
        let oscillator = oscillator.unwrap();
        let worst = oscillator.iter().map(|(t, x)| (x[0] - t.cos()).abs()).fold(0.0, f64::max);
        // RADAU5's tolerances mean about the accuracy they say, within a factor 30 either way.
        assert!(worst < 30.0 * tol && worst > tol / 1000.0, "oscillator, tol {tol:e}: {worst:e}");
        let stiff = Radau5::with_tolerances(tol, tol).integrate_free(&TwoScales, (0.0, 5.0), x0).unwrap();
        let worst = stiff.iter().map(|(t, x)| (x - two_scales_exact(t, &x0)).amax()).fold(0.0, f64::max);
        assert!(worst < 30.0 * tol, "two scales, tol {tol:e}: {worst:e}");
    }
}

/// Prothero-Robinson with a stiffness that rises and falls: λ(t) = −1 − 10⁵·e^(−(t − 5)²), stiff around t = 5
/// only; the solution is still x = sin t.
struct Pulse;

impl FirstOrderSystem<1, 0> for Pulse {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, t: f64, x: &Vector1<f64>, _u: &SVector<f64, 0>) -> Result<Vector1<f64>, DynamicsError> {
        let lambda = -1.0 - 1e5 * (-(t - 5.0).powi(2)).exp();
        Ok(Vector1::new(lambda * (x[0] - t.sin()) + t.cos()))
    }
}

#[test]
fn the_automatic_switch_goes_stiff_and_back() {
    let span = (0.0, 10.0);
    let auto = AutoSwitch::with_tolerances(1e-8, 1e-10).integrate_free(&Pulse, span, Vector1::zeros()).unwrap();
    let dp = DormandPrince::with_tolerances(1e-8, 1e-10).integrate_free(&Pulse, span, Vector1::zeros()).unwrap();
    let error = |run: &lagrange_runtime::integrate::Trajectory<f64, 1>| {
        run.iter().map(|(t, x)| (x[0] - t.sin()).abs()).fold(0.0, f64::max)
    };
    let (stats, dp_stats) = (auto.stats, dp.stats);
    // Dormand-Prince to the stiff region, Radau IIA through it, Dormand-Prince after it.
    assert_eq!(stats.method_switches, 2, "{stats:?}");
    assert!(stats.stiff_steps > 0 && stats.stiff_steps < stats.accepted_steps, "{stats:?}");
    assert!(stats.rhs_evaluations * 5 < dp_stats.rhs_evaluations, "{stats:?} vs {dp_stats:?}");
    assert!(error(&auto) < 1e-6 && error(&dp) < 1e-6, "{:e} {:e}", error(&auto), error(&dp));
    // The trajectory is one sequence of increasing times from t₀ to t₁.
    assert!(auto.times.windows(2).all(|w| w[0] < w[1]));
    assert_eq!((auto.times[0], *auto.times.last().unwrap()), span);
    // A problem that is never stiff never switches.
    let calm =
        AutoSwitch::with_tolerances(1e-8, 1e-10).integrate_free(&Oscillator, (0.0, 10.0), Vector2::new(1.0, 0.0));
    assert_eq!(calm.unwrap().stats.method_switches, 0);
}
