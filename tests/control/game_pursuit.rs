//! Planar pursuit-evasion with simple motion against closed forms: pure pursuit of an evader on a straight line
//! perpendicular to the initial line of sight (capture time d·vP/(vP² − vE²) as r → 0, and the exact law behind
//! it), of an evader running perpendicular to the line of sight (distance falling at vP) and of one fleeing
//! directly away (at vP − vE; with vP ≤ vE never caught, the distance never decreasing).

use lagrange::integrate::EventIntegrator;
use std::f64::consts::FRAC_PI_2;

use lagrange::game::Strategy;
use lagrange::game::strategy;
use lagrange::integrate::Event;
use lagrange::integrate::EventSolution;
use lagrange::nalgebra::{Vector1, Vector4};
use lagrange::prelude::*;

control_system! {
    /// Simple motion in the plane: the pursuer at (xp, yp) with heading phi, the evader at (xe, ye) with heading
    /// psi, at constant speeds.
    pub struct Chase {
        states: [xp, yp, xe, ye],
        inputs: [pursuer: [phi], evader: [psi]],
        parameters: [vp = 1.0, ve = 0.5],
        dynamics: [vp * cos(phi), vp * sin(phi), ve * cos(psi), ve * sin(psi)],
    }
}

/// The direction of the line of sight from the pursuer to the evader.
fn line_of_sight(s: &Vector4<f64>) -> f64 {
    (s[3] - s[1]).atan2(s[2] - s[0])
}

fn distance(s: &Vector4<f64>) -> f64 {
    (s[2] - s[0]).hypot(s[3] - s[1])
}

/// Head at the evader.
fn pure_pursuit(_t: f64, s: &Vector4<f64>) -> Vector1<f64> {
    Vector1::new(line_of_sight(s))
}

/// The evader's strategies of the tests.
#[derive(Clone, Copy, Debug)]
enum Evasion {
    /// A straight line with this heading.
    Straight(f64),
    /// Perpendicular to the line of sight, turning left of it.
    Perpendicular,
    /// Directly away from the pursuer.
    Away,
}

impl Strategy<f64, 4, 1> for Evasion {
    fn control(&mut self, _t: f64, s: &Vector4<f64>) -> Vector1<f64> {
        Vector1::new(match *self {
            Evasion::Straight(heading) => heading,
            Evasion::Perpendicular => line_of_sight(s) + FRAC_PI_2,
            Evasion::Away => line_of_sight(s),
        })
    }
}

/// The pursuer at the origin, the evader at (d, 0).
fn start(d: f64) -> Vector4<f64> {
    Vector4::new(0.0, 0.0, d, 0.0)
}

fn chase(vp: f64, ve: f64, d: f64, r: f64, evasion: Evasion, limit: f64) -> EventSolution<f64, 4> {
    let game = Chase { vp, ve };
    let capture = Event::new(move |_t, s: &Vector4<f64>| distance(s) - r).falling().terminal().named("capture");
    DormandPrince::with_tolerances(1e-12, 1e-12)
        .integrate_with_events(&game, (0.0, limit), start(d), game.play(strategy(pure_pursuit), evasion), &[capture])
        .unwrap()
}

#[test]
fn pure_pursuit_of_a_straight_line_converges_to_the_closed_form() {
    // vP·ρ + vE·s falls at the constant rate vP² − vE², with s the projection of the line of sight on the evader's
    // velocity (d/dt: vP(vE cos α − vP) + vE(vE − vP cos α)). From s = 0, ρ = d it gives the capture time
    // T(r) = (vP(d − r) − vE·s_T)/(vP² − vE²), and T₀ = d·vP/(vP² − vE²) for r → 0.
    for (vp, ve, d) in [(1.0, 0.5, 1.0), (2.0, 1.5, 3.0), (1.0, 0.2, 2.0)] {
        let t0 = d * vp / (vp * vp - ve * ve);
        let radii = [0.1, 0.03, 0.01, 0.003, 0.001, 0.0003];
        let mut gaps = Vec::new();
        for r in radii {
            let solution = chase(vp, ve, d, r, Evasion::Straight(FRAC_PI_2), 10.0 * t0);
            let c = solution.terminal_crossing().unwrap();
            assert!((distance(&c.x) - r).abs() < 1e-12, "capture exactly at the radius");
            let s = c.x[3] - c.x[1];
            let law = (vp * (d - r) - ve * s) / (vp * vp - ve * ve);
            assert!((c.t - law).abs() < 1e-9, "vP = {vp}, vE = {ve}, r = {r}: {} vs {law}", c.t);
            // The evader ran straight on at vE.
            assert!((c.x[2] - d).abs() < 1e-12 && (c.x[3] - ve * c.t).abs() < 1e-9);
            gaps.push(t0 - c.t);
        }
        // T(r) → T₀ linearly: T₀ − T(r) lies between r/(vP + vE) and r/(vP − vE) (s_T is between 0 and r), and
        // tends to r/(vP − vE) as the chase ends tail-on.
        for (gap, r) in gaps.iter().zip(radii) {
            assert!(*gap >= r / (vp + ve) - 1e-9 && *gap <= r / (vp - ve) + 1e-9, "{gap} at r = {r}");
        }
        let slope = gaps.last().unwrap() / radii.last().unwrap() * (vp - ve);
        assert!((slope - 1.0).abs() < 1e-2, "(T₀ − T(r))(vP − vE)/r = {slope}");
        assert!(gaps.windows(2).all(|w| w[1] < w[0]), "{gaps:?}");
    }
}

#[test]
fn perpendicular_to_the_line_of_sight_the_distance_falls_at_the_pursuer_speed() {
    // The evader's velocity has no component along the line of sight, so ρ̇ = −vP: T = (d − r)/vP.
    let (vp, ve, d, r) = (1.0, 0.6, 2.0, 0.05);
    let solution = chase(vp, ve, d, r, Evasion::Perpendicular, 10.0);
    let c = solution.terminal_crossing().unwrap();
    assert!((c.t - (d - r) / vp).abs() < 1e-9, "{}", c.t);
    for (t, s) in solution.trajectory.iter() {
        assert!((distance(s) - (d - vp * t)).abs() < 1e-9, "ρ({t}) = {}", distance(s));
    }
}

#[test]
fn fleeing_directly_away_is_caught_at_the_closing_speed() {
    let (d, r) = (3.0, 0.1);
    for (vp, ve) in [(1.0, 0.5), (1.0, 0.9), (2.0, 0.5)] {
        let c = chase(vp, ve, d, r, Evasion::Away, 100.0).terminal_crossing().cloned().unwrap();
        assert!((c.t - (d - r) / (vp - ve)).abs() < 1e-9, "{vp}, {ve}: {}", c.t);
    }
}

#[test]
fn a_pursuer_no_faster_than_the_evader_never_catches_one_fleeing_away() {
    let (d, r) = (1.0, 0.1);
    for (vp, ve) in [(1.0, 1.0), (0.8, 1.0), (0.5, 1.5)] {
        let solution = chase(vp, ve, d, r, Evasion::Away, 50.0);
        assert!(solution.crossings.is_empty() && solution.stopped_by.is_none());
        assert_eq!(solution.trajectory.last().unwrap().0, 50.0);
        let distances: Vec<f64> = solution.trajectory.states.iter().map(distance).collect();
        assert!(distances.windows(2).all(|w| w[1] >= w[0] - 1e-12), "the distance never decreases");
        // It grows at exactly vE − vP along the line of sight.
        for (t, s) in solution.trajectory.iter() {
            assert!((distance(s) - (d + (ve - vp) * t)).abs() < 1e-9);
        }
    }
}

#[test]
fn fixed_steps_locate_the_capture_too() {
    // The same chase with RK4 events: the capture time converges at fourth order to Dormand-Prince's.
    let (vp, ve, d, r) = (1.0, 0.5, 1.0, 0.05);
    let reference = chase(vp, ve, d, r, Evasion::Straight(FRAC_PI_2), 10.0).terminal_crossing().unwrap().t;
    let game = Chase { vp, ve };
    let errors: Vec<f64> = [0.02, 0.01, 0.005]
        .iter()
        .map(|&h| {
            let capture = Event::new(move |_t, s: &Vector4<f64>| distance(s) - r).falling().terminal();
            let law = game.play(strategy(pure_pursuit), Evasion::Straight(FRAC_PI_2));
            let solution = Rk4::new(h).integrate_with_events(&game, (0.0, 10.0), start(d), law, &[capture]).unwrap();
            let c = solution.terminal_crossing().unwrap();
            assert!((distance(&c.x) - r).abs() < 1e-14);
            (c.t - reference).abs()
        })
        .collect();
    let orders: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    assert!(orders.iter().all(|p| (3.5..4.6).contains(p)), "{errors:?}: orders {orders:?}");
}
