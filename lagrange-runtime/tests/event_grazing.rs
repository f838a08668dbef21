//! Event location that cannot miss a function crossed twice within one step, against closed forms: a state that
//! dips below a level for less than a step (y(t) = 5 (t − 0.4)² + 0.01 under a constant acceleration of 10, the level
//! 0.02, crossed at 0.4 ∓ √0.002), integrated in a single RK4 step of 1 (exact for this quadratic, as is the cubic
//! Hermite extension) and by Dormand-Prince. The ends alone miss the dip; interior samples find it when it lasts
//! h/n; a rate bound finds it whatever its length; a false bound, a gap below its tolerance, an undecidable
//! function and an unusable event are errors with their data.

use lagrange_runtime::FirstOrderSystem;
use lagrange_runtime::controller::ZeroInput;
use lagrange_runtime::error::{DynamicsError, IntegrationError};
use lagrange_runtime::integrate::IntegrationFailure;
use lagrange_runtime::integrate::{DormandPrince, Rk4};
use lagrange_runtime::integrate::{Event, EventIntegrator, EventSolution, MAX_CERTIFY_EVALUATIONS};
use nalgebra::{SVector, Vector2};

/// ẏ = v, v̇ = 10.
struct Pushed;

impl FirstOrderSystem<2, 0> for Pushed {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["y", "v"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(Vector2::new(x[1], 10.0))
    }
}

const LEVEL: f64 = 0.02;

/// The closed form y(t) = 5 (t − 0.4)² + 0.01.
fn exact(t: f64) -> f64 {
    5.0 * (t - 0.4) * (t - 0.4) + 0.01
}

/// The two crossings of the level, 0.4 ∓ √0.002.
fn crossings() -> [f64; 2] {
    [0.4 - 0.002f64.sqrt(), 0.4 + 0.002f64.sqrt()]
}

fn level() -> Event<'static, f64, 2> {
    Event::new(|_t, x: &Vector2<f64>| x[0] - LEVEL)
}

fn run(
    method: &impl EventIntegrator<f64>,
    event: Event<'_, f64, 2>,
) -> Result<EventSolution<f64, 2>, IntegrationFailure<f64, 2>> {
    method.integrate_with_events(&Pushed, (0.0, 1.0), Vector2::new(exact(0.0), -4.0), ZeroInput, &[event])
}

/// The crossing times of a solution, each checked to have been located on the level.
fn times(solution: &EventSolution<f64, 2>) -> Vec<f64> {
    solution
        .crossings
        .iter()
        .map(|c| {
            assert!((c.x[0] - LEVEL).abs() < 1e-13, "located off the level: {}", c.x[0]);
            c.t
        })
        .collect()
}

fn assert_both_found(found: &[f64], what: &str) {
    let expected = crossings();
    assert_eq!(found.len(), 2, "{what}: {found:?}");
    for (t, e) in found.iter().zip(expected) {
        assert!((t - e).abs() < 1e-12, "{what}: {t} vs {e}");
    }
}

#[test]
fn the_ends_alone_miss_a_dip_within_one_step() {
    let solution = run(&Rk4::new(1.0), level()).unwrap();
    assert_eq!(solution.trajectory.len(), 2, "one step");
    assert!(solution.crossings.is_empty());
    // Four evenly spaced points fall at 0.25, 0.5 and 0.75, all above the level: still missed, as documented.
    assert!(run(&Rk4::new(1.0), level().sampled(4)).unwrap().crossings.is_empty());
}

#[test]
fn samples_find_a_dip_that_lasts_a_sample_interval() {
    // The dip lasts 2√0.002 ≈ 0.0894 > 1/12.
    let solution = run(&Rk4::new(1.0), level().sampled(12)).unwrap();
    assert_both_found(&times(&solution), "12 samples");
    assert!(!solution.crossings[0].rising && solution.crossings[1].rising);
    // A falling event alone finds the first; a terminal one stops there.
    let solution = run(&Rk4::new(1.0), level().sampled(12).falling().terminal()).unwrap();
    assert_eq!(solution.stopped_by, Some(0));
    let (t, x) = solution.trajectory.last().unwrap();
    assert!((t - crossings()[0]).abs() < 1e-12 && (x[0] - LEVEL).abs() < 1e-13);
}

#[test]
fn a_rate_bound_finds_the_dip_whatever_its_length() {
    // |d/dt (y − 0.02)| = |10 t − 4| ≤ 6 on [0, 1].
    for samples in [1, 3] {
        assert_both_found(&times(&run(&Rk4::new(1.0), level().sampled(samples).rate_bound(6.0)).unwrap()), "RK4");
        let dopri = DormandPrince::default();
        let plain = run(&dopri, level().sampled(samples)).unwrap();
        let bounded = run(&dopri, level().sampled(samples).rate_bound(6.0)).unwrap();
        assert!(
            plain.trajectory.len() <= 4,
            "Dormand-Prince takes long steps on a parabola: {}",
            plain.trajectory.len()
        );
        assert_both_found(&times(&bounded), "Dormand-Prince");
    }
    // A shallower, shorter dip: the level 0.01 + 1e-8, crossed at 0.4 ∓ √2e-9 (a dip 9e-5 long).
    let shallow = Event::new(|_t, x: &Vector2<f64>| x[0] - 0.01 - 1e-8).rate_bound(6.0);
    let solution = run(&Rk4::new(1.0), shallow).unwrap();
    let found: Vec<f64> = solution.crossings.iter().map(|c| c.t).collect();
    let half = 2e-9f64.sqrt();
    assert!(
        found.len() == 2 && (found[0] - (0.4 - half)).abs() < 1e-11 && (found[1] - (0.4 + half)).abs() < 1e-11,
        "{found:?}"
    );
}

#[test]
fn a_false_rate_bound_is_an_error_not_a_miss() {
    // g rises by 1 over the step: no bound below 1 holds.
    let failure = run(&Rk4::new(1.0), level().rate_bound(0.5)).unwrap_err();
    let IntegrationError::InvalidEvent { event: 0, reason } = &failure.error else { panic!("{}", failure.error) };
    assert!(reason.contains("rate bound 0.5 is exceeded"), "{reason}");
}

#[test]
fn a_unilateral_gap_below_its_tolerance_is_an_error_with_time_and_gap() {
    let gap = level().falling().unilateral(1e-3).rate_bound(6.0);
    let failure = run(&Rk4::new(1.0), gap).unwrap_err();
    let IntegrationError::GapViolated { t, event: 0, gap, tolerance, mode: None } = failure.error else {
        panic!("{}", failure.error)
    };
    assert_eq!(tolerance, 1e-3);
    // A checked point inside the part of the dip deeper than the tolerance, with the gap there.
    assert!((t - 0.4).abs() < (0.009f64 / 5.0).sqrt(), "{t}");
    assert!((gap - (exact(t) - LEVEL)).abs() < 1e-14 && gap < -1e-3, "{gap} at {t}");
    assert!(failure.error.to_string().contains("below its tolerance"), "{}", failure.error);
    // Stopping at the first crossing, the dip is never entered: no violation.
    let stop = level().falling().terminal().unilateral(1e-3).rate_bound(6.0);
    assert_eq!(run(&Rk4::new(1.0), stop).unwrap().stopped_by, Some(0));
    // Inside the obstacle from the start.
    let inside = Event::new(|_t, x: &Vector2<f64>| x[0] - 1.0).unilateral(0.0);
    let failure = run(&Rk4::new(1.0), inside).unwrap_err();
    assert!(
        matches!(failure.error, IntegrationError::GapViolated { t: 0.0, gap, .. } if (gap - (exact(0.0) - 1.0)).abs() < 1e-15),
        "{}",
        failure.error
    );
}

#[test]
fn a_function_that_stays_within_reach_of_zero_is_unresolved() {
    let flat = Event::new(|_t, _x: &Vector2<f64>| 1e-300).rate_bound(1.0);
    let failure = run(&Rk4::new(1.0), flat).unwrap_err();
    assert!(
        matches!(failure.error, IntegrationError::EventUnresolved { t: 0.0, event: 0, evaluations } if evaluations == MAX_CERTIFY_EVALUATIONS + 1),
        "{}",
        failure.error
    );
}

#[test]
fn unusable_events_are_rejected_before_the_first_step() {
    for (event, expected) in [
        (level().sampled(0), "at least one point"),
        (level().rate_bound(-1.0), "rate bound must be positive"),
        (level().unilateral(f64::NAN), "tolerance of a unilateral event"),
    ] {
        let failure = run(&Rk4::new(1.0), event).unwrap_err();
        assert!(failure.partial.is_empty());
        let IntegrationError::InvalidEvent { event: 0, reason } = &failure.error else { panic!("{}", failure.error) };
        assert!(reason.contains(expected), "{reason}");
    }
}
