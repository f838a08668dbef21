//! A bouncing ball with restitution e as a hybrid system, against its closed form: the bounce times tₖ, the apex
//! heights hₖ = e²ᵏ h₀, the kinetic energy lost at each bounce (the fraction 1 − e²), and the Zeno accumulation time
//! t∞ = t₁ + 2 e v₁ / (g (1 − e)) reported as an error, never a hang; the jump limit, mode switches and the errors
//! of bad arguments and failing resets; the same bounces with fixed-step RK4.
//!
//! Between bounces the motion is a parabola, which Dormand-Prince integrates exactly up to rounding (its order is
//! above 2), so the bounce times are located on the dense output to a few ulps.

use lagrange::controller::ZeroInput;
use lagrange::error::IntegrationError;
use lagrange::hybrid::{Contact, HybridSystem, Impact, Transition, contact};
use lagrange::hybrid::{HybridFailure, Identity};
use lagrange::integrate::Event;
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

const H0: f64 = 1.0;
const G: f64 = 9.81;

/// The time of the first bounce from rest at H0, and the speed at it.
fn first_bounce() -> (f64, f64) {
    let t1 = (2.0 * H0 / G).sqrt();
    (t1, G * t1)
}

/// The closed-form time of bounce k (1-based): t₁ + Σᵢ₌₁ᵏ⁻¹ 2 eⁱ v₁ / g.
fn bounce_time(e: f64, k: usize) -> f64 {
    let (t1, v1) = first_bounce();
    t1 + (1..k).map(|i| 2.0 * e.powi(i as i32) * v1 / G).sum::<f64>()
}

/// The accumulation time of the bounces.
fn accumulation_time(e: f64) -> f64 {
    let (t1, v1) = first_bounce();
    t1 + 2.0 * e * v1 / (G * (1.0 - e))
}

/// The ball bouncing by `impact`, with an observed apex (ẏ falling through zero).
fn bouncing<'a>(
    ball: &'a Ball,
    impact: &'a Impact<'a, Ball, impl Contact<f64, 1, 1>, f64, 1, 1>,
) -> HybridSystem<'a, Ball, f64, 2> {
    HybridSystem::new([*ball])
        .transition(Transition::new(0, 0, impact.guard(0), impact))
        .observe(Event::new(|_t, x: &Vector2<f64>| x[1]).falling().named("apex"))
}

/// The impact of the ball on the ground y = 0 with restitution `e`.
fn with_restitution(ball: &Ball, e: f64) -> Impact<'_, Ball, impl Contact<f64, 1, 1>, f64, 1, 1> {
    let floor = contact(|q: &Vector1<f64>| *q, |_q: &Vector1<f64>| Matrix1::new(1.0));
    Impact::new(ball, floor, e).unwrap()
}

fn tight() -> DormandPrince<f64> {
    DormandPrince::with_tolerances(1e-12, 1e-12)
}

#[test]
fn bounce_times_and_heights_match_the_closed_form() {
    let ball = Ball::new();
    for e in [0.5, 0.8, 0.9] {
        let impact = with_restitution(&ball, e);
        // Twelve bounces and their apexes, ending before the accumulation time: no Zeno error.
        let end = bounce_time(e, 12) + 0.75 * (bounce_time(e, 13) - bounce_time(e, 12));
        let solution =
            bouncing(&ball, &impact).integrate(&tight(), (0.0, end), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap();
        let times = solution.jump_times();
        assert_eq!(times.len(), 12, "e = {e}");
        let mut worst = 0.0f64;
        for (k, t) in times.iter().enumerate() {
            let exact = bounce_time(e, k + 1);
            let error = (t - exact).abs() / exact;
            worst = worst.max(error);
            assert!(error < 1e-12, "e = {e}, bounce {}: {t} vs {exact} ({error:e})", k + 1);
        }
        let apexes: Vec<_> = solution.observations_of(0).collect();
        assert_eq!(apexes.len(), times.len(), "one apex after each bounce");
        // A height is measured from the state located on the ground, whose time carries the rounding ε·t of the
        // time variable, so its absolute error is about ε·t·vₖ: relative 1e-12 while hₖ ≥ 1e-5 h₀, and that bound
        // below.
        let mut worst_height = 0.0f64;
        for (k, apex) in apexes.iter().enumerate() {
            let exact = e.powi(2 * (k as i32 + 1)) * H0;
            let error = (apex.crossing.x[0] - exact).abs() / exact;
            let speed = (2.0 * G * exact).sqrt();
            let resolution = 8.0 * f64::EPSILON * apex.crossing.t * speed / exact;
            if exact >= 1e-5 * H0 {
                worst_height = worst_height.max(error);
            }
            let bound = if exact >= 1e-5 * H0 { 1e-12 } else { resolution };
            assert!(error < bound, "e = {e}, apex {}: {} vs {exact} ({error:e})", k + 1, apex.crossing.x[0]);
        }
        println!("e = {e}: {} bounces, worst time error {worst:e}, worst height error {worst_height:e}", times.len());
        assert_eq!(solution.mode_sequence(), vec![0; times.len() + 1]);
        assert_eq!(solution.last().unwrap().0, end);
    }
}

#[test]
fn each_bounce_keeps_the_fraction_e_squared_of_the_kinetic_energy() {
    let ball = Ball::new();
    let e = 0.7;
    let impact = with_restitution(&ball, e);
    let end = accumulation_time(e) - 0.1;
    let solution =
        bouncing(&ball, &impact).integrate(&tight(), (0.0, end), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap();
    let energy = |x: &Vector2<f64>| ball.total_energy(&Vector1::new(x[0]), &Vector1::new(x[1]));
    for jump in &solution.jumps {
        let (before, after) = (Ball::split_state(&jump.before), Ball::split_state(&jump.after));
        assert_eq!(before.0, after.0, "an impact leaves the configuration");
        let lost = 1.0 - ball.kinetic_energy(&after.0, &after.1) / ball.kinetic_energy(&before.0, &before.1);
        assert!((lost - (1.0 - e * e)).abs() < 1e-12, "lost {lost}");
    }
    // Between bounces the energy is conserved.
    for segment in &solution.segments {
        let e0 = energy(&segment.trajectory.states[0]);
        for x in &segment.trajectory.states {
            assert!((energy(x) - e0).abs() < 1e-12 * e0.abs().max(1.0));
        }
    }
}

#[test]
fn zeno_accumulation_is_an_error_with_its_time() {
    let ball = Ball::new();
    for e in [0.3, 0.5, 0.8, 0.95] {
        let impact = with_restitution(&ball, e);
        let failure: HybridFailure<f64, 2> = bouncing(&ball, &impact)
            .integrate(&tight(), (0.0, 100.0), 0, Vector2::new(H0, 0.0), ZeroInput)
            .unwrap_err();
        let IntegrationError::Zeno { t, mode, jumps, accumulation } = failure.error else {
            panic!("e = {e}: {}", failure.error)
        };
        let exact = accumulation_time(e);
        println!("e = {e}: Zeno after {jumps} jumps at t = {t}, t∞ ≈ {accumulation} (exact {exact})");
        assert!((accumulation - exact).abs() < 1e-6 * exact, "e = {e}: {accumulation} vs {exact}");
        assert!(t < accumulation && mode == 0 && jumps == failure.partial.jumps.len());
        assert_eq!(failure.error.time(), Some(t));
    }
}

#[test]
fn an_elastic_ball_bounces_forever_within_the_jump_limit() {
    let ball = Ball::new();
    let impact = with_restitution(&ball, 1.0);
    let (t1, _) = first_bounce();
    // Elastic bounces every 2 t₁: no Zeno, and the jump limit ends a long run.
    let system = bouncing(&ball, &impact).max_jumps(5);
    let solution = system.integrate(&tight(), (0.0, 8.5 * t1), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap();
    for (k, t) in solution.jump_times().iter().enumerate() {
        let exact = (2 * k + 1) as f64 * t1;
        assert!((t - exact).abs() < 1e-12 * exact, "{t} vs {exact}");
    }
    assert_eq!(solution.jumps.len(), 4);
    let failure = system.integrate(&tight(), (0.0, 100.0), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap_err();
    assert!(matches!(failure.error, IntegrationError::TooManyJumps { jumps: 5, mode: 0, .. }), "{}", failure.error);
    assert_eq!(failure.partial.jumps.len(), 6);
}

#[test]
fn modes_switch_and_the_sequence_is_recorded() {
    // Earth's gravity above y = 0.5, the Moon's below; bounces on the ground in mode 1 only.
    let (earth, moon) = (Ball::new(), Ball { g: 1.62, ..Ball::new() });
    let impact = with_restitution(&moon, 0.5);
    let half = Event::new(|_t, x: &Vector2<f64>| x[0] - 0.5).falling();
    let up = Event::new(|_t, x: &Vector2<f64>| x[0] - 0.5).rising();
    let system = HybridSystem::new([earth, moon])
        .transition(Transition::new(0, 1, half, Identity))
        .transition(Transition::new(1, 1, impact.guard(0), &impact))
        .transition(Transition::new(1, 0, up, Identity));
    let solution = system.integrate(&tight(), (0.0, 3.0), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap();
    let t_half = (2.0 * 0.5 / G).sqrt();
    assert!((solution.jumps[0].t - t_half).abs() < 1e-14);
    let v = G * t_half;
    // On the Moon from y = 0.5 falling at v: y = 0.5 − v t − 1.62 t²/2 reaches 0.
    let t_ground = t_half + (-v + (v * v + 2.0 * 1.62 * 0.5).sqrt()) / 1.62;
    assert!((solution.jumps[1].t - t_ground).abs() < 1e-13, "{} vs {t_ground}", solution.jumps[1].t);
    let sequence = solution.mode_sequence();
    assert_eq!(&sequence[..3], &[0, 1, 1]);
    for (jump, pair) in solution.jumps.iter().zip(sequence.windows(2)) {
        assert_eq!((jump.from, jump.to), (pair[0], pair[1]));
    }
    assert!(solution.jumps.iter().any(|j| j.transition == 2), "the ball rises above 0.5 again: {sequence:?}");
}

#[test]
fn bad_arguments_and_failing_resets_are_errors() {
    let ball = Ball::new();
    let floor = contact(|q: &Vector1<f64>| *q, |_q: &Vector1<f64>| Matrix1::new(1.0));
    assert!(matches!(Impact::new(&ball, floor, 1.5), Err(IntegrationError::InvalidArgument { .. })));
    let impact = with_restitution(&ball, 0.5);
    let system = bouncing(&ball, &impact);
    let failure = system.integrate(&tight(), (0.0, 1.0), 3, Vector2::new(H0, 0.0), ZeroInput).unwrap_err();
    let missing = IntegrationError::MissingMode { mode: 3, modes: 1, transition: None };
    assert!(failure.error == missing && failure.partial.segments.is_empty(), "{}", failure.error);
    let nan = |_t: f64, x: &Vector2<f64>| Vector2::new(x[0], f64::NAN);
    let system = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(0), nan));
    let failure = system.integrate(&tight(), (0.0, 2.0), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap_err();
    let IntegrationError::Reset { t, mode: 0, transition: 0, .. } = failure.error else { panic!("{}", failure.error) };
    assert!((t - first_bounce().0).abs() < 1e-14);
    assert_eq!(failure.partial.segments.len(), 1);
}

#[test]
fn fixed_step_rk4_locates_the_bounces_on_its_hermite_interpolant() {
    // RK4 and its cubic Hermite interpolant are exact on a parabola too, so its bounce times are as accurate.
    let ball = Ball::new();
    let e = 0.8;
    let impact = with_restitution(&ball, e);
    let end = bounce_time(e, 8) + 0.5 * (bounce_time(e, 9) - bounce_time(e, 8));
    let rk4 = Rk4::new(0.01);
    let solution = bouncing(&ball, &impact).integrate(&rk4, (0.0, end), 0, Vector2::new(H0, 0.0), ZeroInput).unwrap();
    let times = solution.jump_times();
    assert_eq!(times.len(), 8);
    for (k, t) in times.iter().enumerate() {
        let exact = bounce_time(e, k + 1);
        assert!((t - exact).abs() < 1e-12 * exact, "bounce {}: {t} vs {exact}", k + 1);
    }
}
