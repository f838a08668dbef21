//! A ball bouncing on a paddle that moves as p(t) = A sin Ωt, with the guard y − p(t) and the impact reset
//! v⁺ − ṗ = −e (v⁻ − ṗ) written by hand: its bounces accumulate within a second, at intervals that do not shrink
//! geometrically. The run for 20 s never ends below the paddle: it settles onto it, with sticking as a mode entered
//! by the completion of the accumulation, or it fails; a crossing missed on purpose (one check per step) is a gap
//! violation with the time, the gap and the mode, never an `Ok`.
//!
//! The parameters A = 0.05 m, Ω = 4π rad/s, e = 0.5, dropped from rest at 0.5 m, reproduce the tunnelling: before
//! the fix the sixth bounce, at t ≈ 0.880 s, was the last, and `integrate` returned `Ok` with the ball at
//! y = −1791 m at t = 20 s. AΩ² = 7.9 m/s² is below g, so the paddle never pulls away from a ball resting on it.
//!
//! The oracle shares no code with the runtime: between bounces the ball flies on the parabola of its last bounce,
//! so each bounce time is the first root of y(t) − p(t) after it, found here by scanning the closed forms on a
//! fine grid and bisecting.

use lagrange::controller::ZeroInput;
use lagrange::error::DynamicsError;
use lagrange::error::IntegrationError;
use lagrange::hybrid::{HybridSystem, Transition, ZenoDetection};
use lagrange::integrate::Event;
use lagrange::nalgebra::{SVector, Vector2};
use lagrange::prelude::*;

const G: f64 = 9.81;
const A: f64 = 0.05;
const OMEGA: f64 = 4.0 * std::f64::consts::PI;
const E: f64 = 0.5;
const Y0: f64 = 0.5;
const END: f64 = 20.0;
/// The depth below the paddle that counts as inside it.
const TOLERANCE: f64 = 1e-9;

fn paddle(t: f64) -> f64 {
    A * (OMEGA * t).sin()
}

fn paddle_velocity(t: f64) -> f64 {
    A * OMEGA * (OMEGA * t).cos()
}

fn paddle_acceleration(t: f64) -> f64 {
    -A * OMEGA * OMEGA * (OMEGA * t).sin()
}

/// The ball's two modes on the same state (y, ẏ): flying under gravity, or stuck to the paddle.
#[derive(Clone, Copy, Debug)]
enum Ball {
    Flying,
    Stuck,
}

const FLYING: usize = 0;
const STUCK: usize = 1;

impl FirstOrderSystem<2, 0> for Ball {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["y", "v"];
    const INPUTS: [&'static str; 0] = [];

    fn rhs(&self, t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(match self {
            Ball::Flying => Vector2::new(x[1], -G),
            Ball::Stuck => Vector2::new(x[1], paddle_acceleration(t)),
        })
    }
}

/// The gap between the ball and the paddle, falling through zero at a bounce.
fn gap() -> Event<'static, f64, 2> {
    Event::new(|t, x: &Vector2<f64>| x[0] - paddle(t)).falling().named("paddle")
}

/// The impact: the velocity relative to the paddle reversed and scaled by e.
fn bounce(t: f64, x: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(x[0], paddle_velocity(t) - E * (x[1] - paddle_velocity(t)))
}

/// Sticking: the ball moves with the paddle.
fn stick(t: f64, _x: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(paddle(t), paddle_velocity(t))
}

/// The contact force per unit mass of the stuck ball, m (g + p̈) / m, falling through zero when the paddle would pull.
fn lift_off() -> Event<'static, f64, 2> {
    Event::new(|t, _x: &Vector2<f64>| G + paddle_acceleration(t)).falling().named("lift-off")
}

fn tight() -> DormandPrince<f64> {
    DormandPrince::with_tolerances(1e-12, 1e-12)
}

/// The first bounce after a bounce at `t0` that leaves the paddle with velocity `v0`, from the closed forms.
fn next_bounce(t0: f64, y0: f64, v0: f64) -> f64 {
    let gap = |t: f64| {
        let s = t - t0;
        y0 + v0 * s - G / 2.0 * s * s - paddle(t)
    };
    // The gap is positive just after the bounce; a grid of a thousandth of the flight's estimate, its relative
    // speed over half the relative gravity, resolves it.
    let flight = 2.0 * (v0 - paddle_velocity(t0)) / (G + paddle_acceleration(t0));
    let dt = flight.abs().max(1e-300) / 1000.0;
    let mut a = t0 + dt;
    while gap(a + dt) > 0.0 {
        a += dt;
    }
    let mut b = a + dt;
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if gap(m) > 0.0 { a = m } else { b = m }
    }
    0.5 * (a + b)
}

/// The lowest gap y − p(t) over every recorded point of the run.
fn lowest_gap(trajectory: &lagrange::hybrid::HybridTrajectory<f64, 2>) -> (f64, f64) {
    trajectory
        .segments
        .iter()
        .flat_map(|s| s.trajectory.times.iter().zip(&s.trajectory.states))
        .map(|(&t, x)| (t, x[0] - paddle(t)))
        .fold((0.0, f64::INFINITY), |low, p| if p.1 < low.1 { p } else { low })
}

#[test]
fn without_a_completion_the_run_fails_and_never_ends_below_the_paddle() {
    let system = HybridSystem::new([Ball::Flying]).transition(Transition::new(FLYING, FLYING, gap(), bounce));
    for method in [DormandPrince::default(), tight()] {
        let result = system.integrate(&method, (0.0, END), FLYING, Vector2::new(Y0, 0.0), ZeroInput);
        let failure = match result {
            Ok(solution) => {
                panic!("the bounces accumulate, yet Ok: {:?}, lowest gap {:?}", solution.last(), lowest_gap(&solution))
            }
            Err(failure) => failure,
        };
        let (t, gap) = lowest_gap(&failure.partial);
        assert!(gap > -TOLERANCE, "below the paddle at t = {t}: {gap}");
        assert!(matches!(failure.error, IntegrationError::Zeno { .. }), "{failure}");
        assert!(failure.partial.jumps.len() > 6, "{failure}");
    }
}

/// The paddle with sticking as a mode, entered by the completion of the accumulated bounces.
fn settling(zeno: ZenoDetection<f64>) -> HybridSystem<'static, Ball, f64, 2> {
    HybridSystem::new([Ball::Flying, Ball::Stuck])
        .transition(Transition::new(FLYING, FLYING, gap().unilateral(TOLERANCE), bounce))
        .transition(Transition::new(STUCK, FLYING, lift_off(), lagrange::hybrid::Identity))
        .complete_zeno(FLYING, STUCK, stick)
        .zeno(zeno)
}

#[test]
fn the_ball_settles_onto_the_paddle_as_a_mode() {
    // The default detection, and one whose geometric rule cannot fire (a window of a million ratios), so that
    // the accumulation is caught by the density of the jumps or the resolution of the time alone.
    let without_geometric = ZenoDetection { window: 1_000_000, ..ZenoDetection::default() };
    for zeno in [ZenoDetection::default(), without_geometric] {
        let solution =
            settling(zeno).integrate(&tight(), (0.0, END), FLYING, Vector2::new(Y0, 0.0), ZeroInput).unwrap();
        let (t, mode, y) = solution.last().map(|(t, mode, x)| (t, mode, *x)).unwrap();
        assert_eq!((t, mode), (END, STUCK));
        assert!((y[0] - paddle(END)).abs() < 1e-9 && (y[1] - paddle_velocity(END)).abs() < 1e-8, "{y} at {t}");
        let (t, low) = lowest_gap(&solution);
        assert!(low > -TOLERANCE, "below the paddle at t = {t}: {low}");
        // Bounces, then one completion into the stuck mode, never left: the paddle never pulls (AΩ² < g).
        let jumps = &solution.jumps;
        let last = jumps.last().unwrap();
        assert_eq!((last.transition, last.from, last.to), (2, FLYING, STUCK));
        assert!(jumps[..jumps.len() - 1].iter().all(|j| j.transition == 0), "{jumps:?}");
        assert!(last.t < 0.9 && jumps.len() > 6, "settled at {} after {} jumps", last.t, jumps.len());
        println!("settled at t = {} after {} bounces", last.t, jumps.len() - 1);
        // The completion moves the ball by no more than the height of its last flight.
        assert!((last.after[0] - last.before[0]).abs() < 1e-9, "{last:?}");
        // Every bounce after a flight well above the rounding of the positions (a relative speed above 1e-4 m/s,
        // a flight 5e-10 m high), against the closed forms from the bounce before it.
        let mut previous = (0.0, Y0, 0.0);
        let mut compared = 0;
        for jump in &jumps[..jumps.len() - 1] {
            if (previous.2 - paddle_velocity(previous.0)).abs() < 1e-4 && previous.0 > 0.0 {
                break;
            }
            let exact = next_bounce(previous.0, previous.1, previous.2);
            assert!((jump.t - exact).abs() < 1e-10, "bounce {compared} at {} vs {exact}", jump.t);
            previous = (jump.t, jump.after[0], jump.after[1]);
            compared += 1;
        }
        assert!(compared >= 9, "{compared} bounces compared");
    }
}

#[test]
fn a_ball_inside_the_paddle_is_a_gap_violation_with_time_gap_and_mode() {
    let start = Vector2::new(-0.01, 0.0);
    let failure =
        settling(ZenoDetection::default()).integrate(&tight(), (0.0, END), FLYING, start, ZeroInput).unwrap_err();
    let expected =
        IntegrationError::GapViolated { t: 0.0, event: 0, gap: -0.01, tolerance: TOLERANCE, mode: Some(FLYING) };
    assert_eq!(failure.error, expected, "{}", failure.error);
    assert!(failure.to_string().contains("is -1e-2 at t = 0 in mode 0"), "{failure}");
}
