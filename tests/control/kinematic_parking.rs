//! Parallel parking: following ε·g₁, ε·g₂, −ε·g₁, −ε·g₂ in turn moves the state by ε²[g₁, g₂] + O(ε³).
//!
//! Oracles: the unicycle's four arcs in closed form, and the power laws themselves (the displacement divided by
//! ε² tends to the emitted bracket with an error of order ε). The car's sideways motion needs the length-3 bracket
//! [g₁, [g₁, g₂]], reached by the commutator of g₁ with the four-move maneuver: nine moves, displacement ε³.

use crate::common;
use lagrange::kinematic::LieBrackets;

use std::f64::consts::PI;

use common::Rng;
use lagrange::kinematic::integrate_piecewise;
use lagrange::nalgebra::{SVector, Vector2, Vector3, Vector4};
use lagrange::prelude::*;

control_system! {
    /// The unicycle.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta), omega],
        brackets: 2,
    }
}

control_system! {
    /// The kinematic car with the steering angle as a state.
    pub struct Car {
        states: [x, y, theta, phi],
        inputs: [v, omega],
        parameters: [l = 2.5],
        dynamics: [v * cos(theta), v * sin(theta), v / l * tan(phi), omega],
        brackets: 3,
    }
}

/// The four moves ε·g₁, ε·g₂, −ε·g₁, −ε·g₂, as (input, signed duration).
fn four_moves(eps: f64) -> Vec<(usize, f64)> {
    vec![(0, eps), (1, eps), (0, -eps), (1, -eps)]
}

/// The commutator of ε·g₁ with the four moves: approximately the flow of ε³[g₁, [g₁, g₂]].
fn nine_moves(eps: f64) -> Vec<(usize, f64)> {
    let mut moves = vec![(0, eps)];
    moves.extend(four_moves(eps));
    moves.push((0, -eps));
    // The inverse of the four moves: the same moves backwards, each reversed.
    moves.extend(four_moves(eps).into_iter().rev().map(|(k, t)| (k, -t)));
    // Adjacent moves along the same field merge, as a driver would.
    let mut merged: Vec<(usize, f64)> = Vec::new();
    for (k, t) in moves {
        match merged.last_mut() {
            Some((j, s)) if *j == k => *s += t,
            _ => merged.push((k, t)),
        }
    }
    merged.retain(|(_, t)| *t != 0.0);
    merged
}

/// The state after the moves, each move "field k for signed time t" being input ±e_k for time |t|.
fn drive<S, const N: usize>(system: &S, x0: SVector<f64, N>, moves: &[(usize, f64)], eps: f64) -> SVector<f64, N>
where
    S: FirstOrderSystem<N, 2, Scalar = f64>,
{
    let pieces: Vec<(f64, Vector2<f64>)> = moves
        .iter()
        .map(|&(k, t)| {
            let mut u = Vector2::zeros();
            u[k] = t.signum();
            (t.abs(), u)
        })
        .collect();
    let trajectory = integrate_piecewise(&Rk4::new(eps / 64.0), system, 0.0, x0, &pieces).unwrap();
    *trajectory.final_state().unwrap()
}

/// The least-squares slope of log(y) against log(x).
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = xs.iter().zip(ys).map(|(x, y)| (x.ln(), y.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    cov / lx.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
}

const EPSILONS: [f64; 5] = [0.2, 0.1, 0.05, 0.025, 0.0125];

#[test]
fn the_unicycle_parks_sideways_by_epsilon_squared_times_the_bracket() {
    let system = Unicycle::new();
    let mut rng = Rng::new(21);
    for _ in 0..5 {
        let x0 = Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-PI, PI));
        let (s0, c0) = x0[2].sin_cos();
        let bracket = system.brackets(&x0).column(2).into_owned();
        let (mut sideways, mut residual) = (Vec::new(), Vec::new());
        for eps in EPSILONS {
            let d = drive(&system, x0, &four_moves(eps), eps) - x0;
            // By hand: forward ε along θ₀, turn ε, back ε along θ₀ + ε, turn back.
            let t1 = x0[2] + eps;
            let exact = Vector3::new(eps * (c0 - t1.cos()), eps * (s0 - t1.sin()), 0.0);
            assert!((d - exact).amax() < 1e-12, "ε = {eps}: {d} vs {exact}");
            // The left normal of the initial heading: the unicycle ends up on its right, by ε² to leading order.
            sideways.push(-(d[0] * -s0 + d[1] * c0));
            residual.push((d / (eps * eps) - bracket).norm());
        }
        assert!(sideways.iter().all(|&s| s > 0.0), "{sideways:?}");
        let p = slope(&EPSILONS, &sideways);
        assert!((p - 2.0).abs() < 0.01, "sideways displacement ∝ ε^{p}: {sideways:?}");
        let q = slope(&EPSILONS[2..], &residual[2..]);
        assert!((q - 1.0).abs() < 0.05, "|d/ε² − [g1, g2]| ∝ ε^{q}: {residual:?}");
        assert!(residual.last().unwrap() < &0.01, "{residual:?}");
    }
}

#[test]
fn the_car_turns_by_epsilon_squared_and_slides_by_epsilon_cubed() {
    let car = Car::new();
    let mut rng = Rng::new(22);
    for _ in 0..3 {
        let x0 =
            Vector4::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-PI, PI), rng.uniform(-0.5, 0.5));
        let b = car.brackets(&x0);
        let (turn, slide) = (b.column(2).into_owned(), b.column(3).into_owned());
        assert_eq!(Car::BRACKETS[2..4], ["[g1, g2]", "[g1, [g1, g2]]"]);
        let (s0, c0) = x0[2].sin_cos();
        let (mut turns, mut turn_residual, mut slides, mut slide_residual) = (vec![], vec![], vec![], vec![]);
        for eps in EPSILONS {
            let d = drive(&car, x0, &four_moves(eps), eps) - x0;
            turns.push(d[2].abs());
            turn_residual.push((d / (eps * eps) - turn).norm());
            let d = drive(&car, x0, &nine_moves(eps), eps) - x0;
            // The car ends with its heading and steering back and its position moved along the axle.
            slides.push((d[0] * -s0 + d[1] * c0).abs());
            slide_residual.push((d / eps.powi(3) - slide).norm());
        }
        // The residuals reach their asymptotic order once ε is small: fit the three smallest.
        let (p, q) = (slope(&EPSILONS, &turns), slope(&EPSILONS[2..], &turn_residual[2..]));
        assert!((p - 2.0).abs() < 0.03 && (q - 1.0).abs() < 0.1, "turn ∝ ε^{p}, residual ∝ ε^{q}");
        let (p, q) = (slope(&EPSILONS, &slides), slope(&EPSILONS[2..], &slide_residual[2..]));
        assert!((p - 3.0).abs() < 0.02, "slide ∝ ε^{p}: {slides:?}");
        assert!((q - 1.0).abs() < 0.1, "|d/ε³ − [g1, [g1, g2]]| ∝ ε^{q}: {slide_residual:?}");
        assert!(slide_residual.last().unwrap() / slide.norm() < 0.05, "{slide_residual:?} vs {slide}");
    }
    assert_eq!(
        nine_moves(1.0),
        [(0, 2.0), (1, 1.0), (0, -1.0), (1, -1.0), (0, -1.0), (1, 1.0), (0, 1.0), (1, -1.0), (0, -1.0)]
    );
}
