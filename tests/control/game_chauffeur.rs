//! The homicidal chauffeur (Isaacs) in the car's frame, against oracles that share none of its code: the
//! turn-then-straight path to a standing pedestrian (geometry by hand), the tail chase closing at w₁ − w₂, a
//! standing pedestrian inside the turning circle never reached, the same chases simulated in the world frame
//! (car position and heading, pedestrian position), and the mirror symmetry of the strategies.

use lagrange::integrate::EventIntegrator;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

use lagrange::error::DynamicsError;
use lagrange::integrate::Event;
use lagrange::integrate::EventSolution;
use lagrange::nalgebra::{SVector, Vector1, Vector2};
use lagrange::prelude::*;

control_system! {
    /// The homicidal chauffeur in the car's frame: (x, y) is the pedestrian's position, y along the car's velocity
    /// and x to its right; the car turns right at rate w₁·turn/R, the pedestrian runs at w₂ with heading psi from
    /// the car's heading towards its right.
    pub struct HomicidalChauffeur {
        states: [x, y],
        inputs: [car: [turn], pedestrian: [psi]],
        parameters: [w1 = 1.0, w2 = 0.5, turn_radius = 1.0],
        dynamics: [
            -w1 / turn_radius * turn * y + w2 * sin(psi),
            w1 / turn_radius * turn * x - w1 + w2 * cos(psi),
        ],
    }
}

const BETA: f64 = 0.3;

/// Pure pursuit within the turn limit, proportional within `band` radians of the line of sight.
fn pursuit(band: f64) -> impl FnMut(f64, &Vector2<f64>) -> Vector1<f64> + Copy {
    move |_t, x| Vector1::new((x[0].atan2(x[1]) / band).clamp(-1.0, 1.0))
}

/// Flee straight away; within `swerve`, run perpendicular to the car's heading, to the side one is on.
fn evasion(swerve: f64) -> impl FnMut(f64, &Vector2<f64>) -> Vector1<f64> + Copy {
    move |_t, x| Vector1::new(if x.norm() > swerve { x[0].atan2(x[1]) } else { FRAC_PI_2.copysign(x[0]) })
}

fn capture<'a>() -> Event<'a, f64, 2> {
    Event::new(|_t, x: &Vector2<f64>| x.norm() - BETA).falling().terminal()
}

fn method() -> DormandPrince<f64> {
    DormandPrince::with_tolerances(1e-10, 1e-10)
}

/// The chase in the car's frame, up to `limit`.
fn chase(gamma: f64, start: [f64; 2], band: f64, swerve: f64, limit: f64) -> EventSolution<f64, 2> {
    let game = HomicidalChauffeur { w2: gamma, ..HomicidalChauffeur::new() };
    let law = game.play(pursuit(band), evasion(swerve));
    method().integrate_with_events(&game, (0.0, limit), Vector2::from(start), law, &[capture()]).unwrap()
}

fn capture_time(gamma: f64, start: [f64; 2], band: f64, swerve: f64, limit: f64) -> Option<f64> {
    chase(gamma, start, band, swerve, limit).terminal_crossing().map(|c| c.t)
}

/// The car's path to a standing pedestrian at (x, y) by hand: turn at radius R = 1 towards it until the heading
/// points at it, then drive straight until the distance is β. Turning right (x > 0), the car is at
/// (1 − cos a, sin a) with heading (sin a, cos a) after turning through a; the turn ends at the first a where the
/// cross product of the heading and the line of sight vanishes with the pedestrian ahead.
fn turn_then_straight(x: f64, y: f64) -> f64 {
    // Turning left to a pedestrian on the left is the mirror image.
    let x = x.abs();
    let cross = |a: f64| a.sin() * (y - a.sin()) - a.cos() * (x - 1.0 + a.cos());
    let ahead = |a: f64| a.sin() * (x - 1.0 + a.cos()) + a.cos() * (y - a.sin()) > 0.0;
    let (mut lo, mut hi) = (0.0, 0.0);
    for k in 1..=100_000 {
        let a = TAU * f64::from(k) / 100_000.0;
        if cross(a) >= 0.0 && ahead(a) {
            (lo, hi) = (a - TAU / 100_000.0, a);
            break;
        }
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if cross(mid) >= 0.0 { hi = mid } else { lo = mid }
    }
    let a = 0.5 * (lo + hi);
    let straight = (x - 1.0 + a.cos()).hypot(y - a.sin());
    a + straight - BETA
}

#[test]
fn a_standing_pedestrian_is_reached_along_the_tangent_line() {
    // The proportional band delays the end of the turn slightly: about 1e-7 for a band of 0.01, below the
    // integration's tolerance for 0.001.
    for [x, y] in [[2.0, 2.0], [3.0, -1.0], [-2.5, 0.5], [0.5, -3.0], [-1.5, -2.5], [0.0, 3.0]] {
        let exact = if x == 0.0 { y - BETA } else { turn_then_straight(x, y) };
        let errors: Vec<f64> = [1e-2, 1e-3]
            .iter()
            .map(|&band| (capture_time(0.0, [x, y], band, 0.0, 20.0).unwrap() - exact).abs())
            .collect();
        assert!(errors[0] < 1e-6 && errors[1] < 1e-9, "({x}, {y}): {errors:?} from {exact}");
    }
}

#[test]
fn a_tail_chase_closes_at_the_difference_of_the_speeds() {
    // Dead ahead and fleeing straight away (never swerving), the pedestrian stays on the car's axis.
    for gamma in [0.3, 0.6, 0.9] {
        let solution = chase(gamma, [0.0, 2.0], 1e-2, 0.0, 100.0);
        let c = solution.terminal_crossing().unwrap();
        let exact = (2.0 - BETA) / (1.0 - gamma);
        assert!((c.t - exact).abs() < 1e-8, "γ = {gamma}: {} vs {exact}", c.t);
        assert!(c.x[0] == 0.0 && (c.x[1] - BETA).abs() < 1e-12, "{:?}", c.x);
    }
}

#[test]
fn inside_the_turning_circle_a_standing_pedestrian_is_never_reached() {
    // At (1, 0.2), 0.2 from the centre of the right turning circle: the car circles it forever, at distances
    // from 0.8 to 1.2, coming back to the same relative position every 2π.
    let solution = chase(0.0, [1.0, 0.2], 1e-2, 0.0, 4.0 * PI);
    assert!(solution.crossings.is_empty());
    let distances: Vec<f64> = solution.trajectory.states.iter().map(|s| s.norm()).collect();
    let (near, far) = distances.iter().fold((f64::MAX, 0.0f64), |(lo, hi), &d| (lo.min(d), hi.max(d)));
    assert!(near > 0.8 - 1e-6 && far < 1.2 + 1e-6 && near < 0.81 && far > 1.19, "{near} {far}");
    let game = HomicidalChauffeur { w2: 0.0, ..HomicidalChauffeur::new() };
    let law = game.play(pursuit(1e-2), evasion(0.0));
    let x0 = Vector2::new(1.0, 0.2);
    let after = method().integrate_dense(&game, (0.0, TAU), x0, law, &[TAU]).unwrap();
    assert!((after.states[0] - x0).norm() < 1e-8, "{}", after.states[0]);
}

/// The chase in the world frame: the car at (xp, yp) with heading θ, the pedestrian at (xe, ye).
struct World {
    w1: f64,
    w2: f64,
}

/// The pedestrian's position in the car's frame: right of the car and ahead of it.
fn body(s: &SVector<f64, 5>) -> Vector2<f64> {
    let (dx, dy, theta) = (s[3] - s[0], s[4] - s[1], s[2]);
    Vector2::new(dx * theta.sin() - dy * theta.cos(), dx * theta.cos() + dy * theta.sin())
}

impl FirstOrderSystem<5, 2> for World {
    type Scalar = f64;
    const STATES: [&'static str; 5] = ["xp", "yp", "theta", "xe", "ye"];
    const INPUTS: [&'static str; 2] = ["turn", "psi"];
    fn rhs(&self, _t: f64, s: &SVector<f64, 5>, u: &Vector2<f64>) -> Result<SVector<f64, 5>, DynamicsError> {
        let theta = s[2];
        let (heading, right) = (Vector2::new(theta.cos(), theta.sin()), Vector2::new(theta.sin(), -theta.cos()));
        let pedestrian = (right * u[1].sin() + heading * u[1].cos()) * self.w2;
        Ok(SVector::from([self.w1 * heading[0], self.w1 * heading[1], -self.w1 * u[0], pedestrian[0], pedestrian[1]]))
    }
}

fn world_capture_time(gamma: f64, start: [f64; 2], band: f64, swerve: f64, limit: f64) -> Option<f64> {
    let (mut car, mut pedestrian) = (pursuit(band), evasion(swerve));
    let law = move |t: f64, s: &SVector<f64, 5>| {
        let x = body(s);
        Vector2::new(car(t, &x)[0], pedestrian(t, &x)[0])
    };
    let s0 = SVector::from([0.0, 0.0, FRAC_PI_2, start[0], start[1]]);
    let distance = Event::new(|_t, s: &SVector<f64, 5>| (s[3] - s[0]).hypot(s[4] - s[1]) - BETA).falling().terminal();
    let world = World { w1: 1.0, w2: gamma };
    let solution = method().integrate_with_events(&world, (0.0, limit), s0, law, &[distance]).unwrap();
    solution.terminal_crossing().map(|c| c.t)
}

#[test]
fn the_table_is_the_same_in_the_world_frame() {
    // A corner of the example's table: capture times over speed ratios and initial positions, with swerving.
    for gamma in [0.0, 0.5, 0.8] {
        let swerve = 0.5 * (BETA + gamma);
        for start in [[0.0, 3.0], [2.5, 1.0], [1.0, 0.5], [-0.5, 1.5], [2.0, -2.0]] {
            let (framed, world) =
                (capture_time(gamma, start, 0.02, swerve, 30.0), world_capture_time(gamma, start, 0.02, swerve, 30.0));
            match (framed, world) {
                (Some(a), Some(b)) => assert!((a - b).abs() < 1e-6, "γ = {gamma}, {start:?}: {a} vs {b}"),
                (None, None) => {}
                _ => panic!("γ = {gamma}, {start:?}: {framed:?} vs {world:?}"),
            }
        }
    }
}

#[test]
fn mirror_images_are_captured_at_the_same_time() {
    for gamma in [0.4, 0.7] {
        let swerve = 0.5 * (BETA + gamma);
        for [x, y] in [[1.5, 2.0], [0.7, -1.0], [3.0, 0.2]] {
            let (right, left) =
                (capture_time(gamma, [x, y], 0.02, swerve, 40.0), capture_time(gamma, [-x, y], 0.02, swerve, 40.0));
            assert_eq!(right, left, "γ = {gamma}, ({x}, {y})");
            assert!(right.is_some());
        }
    }
}
