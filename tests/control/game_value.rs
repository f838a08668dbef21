//! The value of simple-motion pursuit-evasion, V(x) = (‖x‖ − r)/(vP − vE) in relative coordinates, checked
//! without the analytic gradient or saddle point: the Hamilton-Jacobi-Isaacs equation min over u₁ of max over u₂
//! of ∇V·f = −1 with ∇V by central differences and the min-max by brute force over sampled headings (whose
//! optimisers must be the analytic saddle point, both players heading along the line of sight), and in
//! simulation the saddle-point play taking exactly V while every unilateral deviation does no better for the
//! deviating player.

use crate::common;
use lagrange::integrate::EventIntegrator;
use lagrange::kinematic::ControlSystem;

use std::f64::consts::{PI, TAU};

use common::Rng;
use lagrange::game::Game;
use lagrange::integrate::Event;
use lagrange::nalgebra::{Vector1, Vector2};
use lagrange::prelude::*;

control_system! {
    /// Simple motion in relative coordinates: (x, y) is the evader's position minus the pursuer's; the pursuer
    /// heads at phi with speed vp, the evader at psi with speed ve.
    pub struct SimpleMotion {
        states: [x, y],
        inputs: [pursuer: [phi], evader: [psi]],
        parameters: [vp = 1.0, ve = 0.6],
        dynamics: [ve * cos(psi) - vp * cos(phi), ve * sin(psi) - vp * sin(phi)],
    }
}

const R: f64 = 0.1;

fn value(game: &SimpleMotion, z: &Vector2<f64>) -> f64 {
    (z.norm() - R) / (game.vp - game.ve)
}

/// ∇V by central differences.
fn gradient(game: &SimpleMotion, z: &Vector2<f64>) -> Vector2<f64> {
    let h = 1e-6;
    let d = |e: Vector2<f64>| (value(game, &(z + e * h)) - value(game, &(z - e * h))) / (2.0 * h);
    Vector2::new(d(Vector2::x()), d(Vector2::y()))
}

/// The joint input with the pursuer's heading `phi` and the evader's `psi`, placed by the game's players.
fn joint<S: Game<2, 2, 2>>(phi: f64, psi: f64) -> Vector2<f64> {
    let mut u = Vector2::zeros();
    u[S::PLAYERS[S::player("pursuer").unwrap()].inputs.start] = phi;
    u[S::PLAYERS[S::player("evader").unwrap()].inputs.start] = psi;
    u
}

/// min over the pursuer's headings of max over the evader's of ∇V·f, and the optimal headings, by brute force.
fn min_max(game: &SimpleMotion, z: &Vector2<f64>, headings: &[f64]) -> (f64, f64, f64) {
    let g = gradient(game, z);
    let hamiltonian = |phi: f64, psi: f64| g.dot(&game.dynamics(z, &joint::<SimpleMotion>(phi, psi)));
    let mut best = (f64::INFINITY, 0.0, 0.0);
    for &phi in headings {
        let (inner, psi) = headings
            .iter()
            .map(|&psi| (hamiltonian(phi, psi), psi))
            .fold((f64::NEG_INFINITY, 0.0), |a, b| if b.0 > a.0 { b } else { a });
        if inner < best.0 {
            best = (inner, phi, psi);
        }
    }
    best
}

/// max over the evader's headings of min over the pursuer's.
fn max_min(game: &SimpleMotion, z: &Vector2<f64>, headings: &[f64]) -> f64 {
    let g = gradient(game, z);
    let hamiltonian = |phi: f64, psi: f64| g.dot(&game.dynamics(z, &joint::<SimpleMotion>(phi, psi)));
    headings
        .iter()
        .map(|&psi| headings.iter().map(|&phi| hamiltonian(phi, psi)).fold(f64::INFINITY, f64::min))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The distance between two headings, modulo 2π.
fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

#[test]
fn the_value_satisfies_the_isaacs_equation_at_the_analytic_saddle_point() {
    let game = SimpleMotion::new();
    let mut rng = Rng::new(7);
    for n in [90, 360] {
        // A grid offset at random, so that the line of sight is never on it.
        let offset = rng.uniform(0.0, TAU / n as f64);
        let headings: Vec<f64> = (0..n).map(|k| offset + TAU * k as f64 / n as f64 - PI).collect();
        let spacing = TAU / n as f64;
        for _ in 0..6 {
            let z = Vector2::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
            if z.norm() < 2.0 * R {
                continue;
            }
            let (h, phi, psi) = min_max(&game, &z, &headings);
            let theta = z[1].atan2(z[0]);
            // On a grid, each optimiser misses θ by at most half a spacing, so H = −cos ε ≥ −1.
            assert!((h + 1.0).abs() <= spacing * spacing / 8.0 + 1e-8, "n = {n}, z = {z}: H = {h}");
            assert!(angle_gap(phi, theta) <= spacing / 2.0 + 1e-12, "the pursuer heads at the evader");
            assert!(angle_gap(psi, theta) <= spacing / 2.0 + 1e-12, "the evader flees along the line of sight");
            // Isaacs' condition: the order of min and max does not matter (f is separable in the players).
            assert!((max_min(&game, &z, &headings) - h).abs() < 1e-12);
            // At the analytic saddle point itself the equation holds to the finite differences' accuracy.
            let g = gradient(&game, &z);
            let at_saddle = g.dot(&game.dynamics(&z, &joint::<SimpleMotion>(theta, theta)));
            assert!((at_saddle + 1.0).abs() < 1e-8, "{at_saddle}");
        }
    }
}

type Law = Box<dyn FnMut(f64, &Vector2<f64>) -> Vector1<f64>>;

fn line_of_sight(z: &Vector2<f64>) -> f64 {
    z[1].atan2(z[0])
}

fn saddle() -> Law {
    Box::new(|_t, z: &Vector2<f64>| Vector1::new(line_of_sight(z)))
}

fn offset(delta: f64) -> Law {
    Box::new(move |_t, z: &Vector2<f64>| Vector1::new(line_of_sight(z) + delta))
}

fn wiggle(amplitude: f64, frequency: f64) -> Law {
    Box::new(move |t, z: &Vector2<f64>| Vector1::new(line_of_sight(z) + amplitude * (frequency * t).sin()))
}

fn constant(heading: f64) -> Law {
    Box::new(move |_t, _z: &Vector2<f64>| Vector1::new(heading))
}

fn capture_time(game: &SimpleMotion, z0: Vector2<f64>, pursuer: Law, evader: Law) -> Option<f64> {
    let capture = Event::new(|_t, z: &Vector2<f64>| z.norm() - R).falling().terminal();
    let solution = DormandPrince::with_tolerances(1e-11, 1e-11)
        .integrate_with_events(game, (0.0, 100.0), z0, game.play(pursuer, evader), &[capture])
        .unwrap();
    solution.terminal_crossing().map(|c| c.t)
}

#[test]
fn unilateral_deviations_do_no_better() {
    let game = SimpleMotion::new();
    let mut rng = Rng::new(11);
    for _ in 0..4 {
        let z0 = Vector2::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0));
        let best = capture_time(&game, z0, saddle(), saddle()).unwrap();
        assert!((best - value(&game, &z0)).abs() < 1e-9, "saddle play takes V(x₀): {best}");
        let theta0 = line_of_sight(&z0);
        // The pursuer deviating against the fleeing evader captures later, or never.
        let pursuer_deviations: Vec<(&str, Law)> = vec![
            ("off by 0.2", offset(0.2)),
            ("off by 0.5", offset(-0.5)),
            ("off by 1.0", offset(1.0)),
            ("wiggling", wiggle(0.8, 2.0)),
            ("straight at the start", constant(theta0)),
        ];
        for (name, law) in pursuer_deviations {
            let t = capture_time(&game, z0, law, saddle());
            assert!(t.is_none_or(|t| t >= best - 1e-9), "pursuer {name}: {t:?} < {best}");
        }
        // The evader deviating against pure pursuit is captured sooner.
        let heading = rng.uniform(-PI, PI);
        let evader_deviations: Vec<(&str, Law)> = vec![
            ("perpendicular", offset(PI / 2.0)),
            ("off by 0.3", offset(0.3)),
            ("off by 2.5", offset(-2.5)),
            ("wiggling", wiggle(1.2, 3.0)),
            ("straight", constant(heading)),
        ];
        for (name, law) in evader_deviations {
            let t = capture_time(&game, z0, saddle(), law).unwrap();
            assert!(t <= best + 1e-9, "evader {name}: {t} > {best}");
        }
    }
}
