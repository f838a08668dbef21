//! Errors of hybrid integrations that used to panic or say too little: the guard of a contact row the contact
//! does not have, a transition to a mode that does not exist, and failures whose message drops their cause.

use lagrange::controller::ZeroInput;
use lagrange::error::IntegrationError;
use lagrange::hybrid::{Contact, HybridSystem, Impact, Transition, contact};
use lagrange::nalgebra::{Matrix1, Vector1, Vector2};
use lagrange::prelude::*;

lagrangian! {
    /// A ball of mass `m` at height `y` above the ground under gravity `g`.
    pub struct Ball {
        coordinates: [y],
        parameters: [m = 0.5, g = 9.81],
        kinetic: m / 2.0 * dot(y).powi(2),
        potential: m * g * y,
    }
}

fn floor() -> impl Contact<f64, 1, 1> {
    contact(|q: &Vector1<f64>| *q, |_q: &Vector1<f64>| Matrix1::new(1.0))
}

#[test]
fn the_guard_of_a_missing_contact_row_is_an_error_before_the_first_step() {
    let ball = Ball::new();
    let impact = Impact::new(&ball, floor(), 0.5).unwrap();
    let system = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(1), &impact));
    let failure = system.integrate(&DormandPrince::default(), (0.0, 2.0), 0, Vector2::new(1.0, 0.0), ZeroInput);
    let failure = failure.unwrap_err();
    let expected = IntegrationError::InvalidEvent {
        event: 0,
        reason: "contact row 1 does not exist: the contact has 1 rows".to_owned(),
    };
    assert_eq!(failure.error, expected, "{}", failure.error);
    assert!(failure.partial.jumps.is_empty() && failure.partial.segments.iter().all(|s| s.trajectory.is_empty()));
    // The same guard, evaluated by hand, is NaN rather than a panic.
    assert!(impact.guard::<2>(1).value(0.0, &Vector2::new(1.0, 0.0)).is_nan());
}

#[test]
fn a_transition_to_a_missing_mode_names_the_mode() {
    let ball = Ball::new();
    let impact = Impact::new(&ball, floor(), 0.5).unwrap();
    let system = HybridSystem::new([ball])
        .transition(Transition::new(0, 0, impact.guard(0), &impact))
        .transition(Transition::new(0, 4, impact.guard(0), &impact));
    let failure = system.integrate(&DormandPrince::default(), (0.0, 2.0), 0, Vector2::new(1.0, 0.0), ZeroInput);
    let failure = failure.unwrap_err();
    assert_eq!(failure.error, IntegrationError::MissingMode { mode: 4, modes: 1, transition: Some(1) });
    assert_eq!(failure.error.to_string(), "mode 4 does not exist: the automaton has 1 modes (named by transition 1)");
    let failure = HybridSystem::new([ball])
        .complete_zeno(0, 2, |_t: f64, x: &Vector2<f64>| *x)
        .integrate(&DormandPrince::default(), (0.0, 2.0), 0, Vector2::new(1.0, 0.0), ZeroInput)
        .unwrap_err();
    // A completion is numbered after the transitions, here none.
    assert_eq!(failure.error, IntegrationError::MissingMode { mode: 2, modes: 1, transition: Some(0) });
}

#[test]
fn failures_say_why_down_to_the_cause() {
    // A negative mass: the mass matrix is not positive definite, so the first evaluation fails.
    let heavy = Ball { m: -0.5, ..Ball::new() };
    let failure = DormandPrince::default().integrate_free(&heavy, (0.0, 1.0), Vector2::new(1.0, 0.0)).unwrap_err();
    let shown = failure.to_string();
    assert!(
        shown.starts_with("integration failed after 0 accepted steps: the dynamics failed at t = 0: mass matrix is not positive definite"),
        "{shown}"
    );
    assert!(failure.error.to_string().contains("Cholesky pivot 0 is -0.5"), "{}", failure.error);
    // A reset returning NaN: the hybrid failure names the reset's cause.
    let ball = Ball::new();
    let impact = Impact::new(&ball, floor(), 0.5).unwrap();
    let nan = |_t: f64, x: &Vector2<f64>| Vector2::new(x[0], f64::NAN);
    let system = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(0), nan));
    let failure =
        system.integrate(&DormandPrince::default(), (0.0, 2.0), 0, Vector2::new(1.0, 0.0), ZeroInput).unwrap_err();
    let shown = failure.to_string();
    assert!(
        shown.starts_with(
            "hybrid integration failed in mode 0 after 0 jumps: the reset map of transition 0 failed at t = 0.45"
        ),
        "{shown}"
    );
    assert!(shown.ends_with(": non-finite result: component 1 is NaN"), "{shown}");
    // The cause stays the source, for reporters that walk the chain.
    let source = std::error::Error::source(&failure.error).unwrap();
    assert_eq!(source.to_string(), "non-finite result: component 1 is NaN");
}

#[test]
fn a_plastic_impact_that_leaves_the_ball_resting_is_an_error_never_a_pass_through_the_ground() {
    // After the first bounce with e = 0 the ball rests on the ground with gravity pushing it in. With RK4 the
    // guard fires again at the same instant, which is Zeno there; Dormand-Prince's first step from a state at
    // rounding level underflows first. Neither passes through the ground.
    let ball = Ball::new();
    let impact = Impact::new(&ball, floor(), 0.0).unwrap();
    let system = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(0), &impact));
    let landing = (2.0f64 / 9.81).sqrt();
    let start = Vector2::new(1.0, 0.0);
    let failure = system.integrate(&Rk4::new(0.01), (0.0, 2.0), 0, start, ZeroInput).unwrap_err();
    let IntegrationError::Zeno { t, accumulation, jumps, .. } = failure.error else { panic!("{failure}") };
    // The jumps after the first are within rounding of it: two when the located state is below the ground by its
    // rounding, a few when above.
    assert!((t - landing).abs() < 1e-6 && accumulation == t && (2..=6).contains(&jumps), "{failure}");
    assert!(failure.partial.jumps.iter().all(|j| (j.t - landing).abs() < 1e-6));
    for method in [DormandPrince::default(), DormandPrince::with_tolerances(1e-12, 1e-12)] {
        let failure = system.integrate(&method, (0.0, 2.0), 0, start, ZeroInput).unwrap_err();
        assert!(
            matches!(failure.error, IntegrationError::Zeno { .. } | IntegrationError::StepSizeUnderflow { .. }),
            "{failure}"
        );
        let t = failure.error.time().unwrap();
        assert!((t - landing).abs() < 1e-6, "{failure}");
        let states = failure.partial.segments.iter().flat_map(|s| &s.trajectory.states);
        let lowest = states.map(|x| x[0]).fold(f64::INFINITY, f64::min);
        assert!(lowest > -1e-12, "{lowest}");
    }
}
