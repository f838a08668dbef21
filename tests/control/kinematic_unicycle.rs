//! The unicycle: the textbook's worked example, the orders of Euler and RK4, the bracket and the rank, and the
//! no-slip constraint, each checked against an oracle independent of the generated code (closed forms by hand and
//! finite differences of computed trajectories).

use crate::common;
use lagrange::kinematic::ControlSystem;
use lagrange::kinematic::LieBrackets;

use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use common::Rng;
use lagrange::controller::ConstantInput;
use lagrange::kinematic::ControlAffine;
use lagrange::kinematic::{Controllability, integrate_piecewise};
use lagrange::nalgebra::{Vector2, Vector3};
use lagrange::prelude::*;

control_system! {
    /// The unicycle: it rolls along its heading and turns, but cannot slide sideways.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta), omega],
        brackets: 2,
    }
}

/// The unicycle under constant (v, ω) from (x₀, y₀, θ₀), integrated by hand: a circular arc of radius v/ω.
fn arc(x0: Vector3<f64>, v: f64, omega: f64, t: f64) -> Vector3<f64> {
    let theta = x0[2] + omega * t;
    Vector3::new(
        x0[0] + v / omega * (theta.sin() - x0[2].sin()),
        x0[1] - v / omega * (theta.cos() - x0[2].cos()),
        theta,
    )
}

/// The least-squares slope of log(y) against log(x): the order of a power law y ∝ xᵖ.
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = xs.iter().zip(ys).map(|(x, y)| (x.ln(), y.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    let var: f64 = lx.iter().map(|x| (x - mx).powi(2)).sum();
    cov / var
}

fn final_state<I: Integrator<f64>>(method: &I, x0: Vector3<f64>, u: Vector2<f64>, t: f64) -> Vector3<f64> {
    let trajectory = method.integrate(&Unicycle::new(), (0.0, t), x0, ConstantInput(u)).unwrap();
    *trajectory.final_state().unwrap()
}

#[test]
fn the_worked_example_reaches_four_over_pi() {
    // v = 1 and ω = π/4 for 2 s: a quarter circle of radius 4/π.
    let end = final_state(&Rk4::new(1e-3), Vector3::zeros(), Vector2::new(1.0, FRAC_PI_4), 2.0);
    let want = Vector3::new(4.0 / PI, 4.0 / PI, FRAC_PI_2);
    assert!((end - want).amax() < 1e-9, "{end} vs {want}");
    assert!((arc(Vector3::zeros(), 1.0, FRAC_PI_4, 2.0) - want).amax() < 1e-15);
}

#[test]
fn euler_is_first_order_and_rk4_fourth_order() {
    let (x0, u, want) = (Vector3::zeros(), Vector2::new(1.0, FRAC_PI_4), Vector3::new(4.0 / PI, 4.0 / PI, FRAC_PI_2));
    let steps = [0.02, 0.01, 0.005, 0.0025];
    let euler: Vec<f64> = steps.iter().map(|&h| (final_state(&Euler::new(h), x0, u, 2.0) - want).norm()).collect();
    let steps4 = [0.25, 0.125, 0.0625, 0.03125];
    let rk4: Vec<f64> = steps4.iter().map(|&h| (final_state(&Rk4::new(h), x0, u, 2.0) - want).norm()).collect();
    let (p1, p4) = (slope(&steps, &euler), slope(&steps4, &rk4));
    assert!((p1 - 1.0).abs() < 0.05, "Euler order {p1}: {euler:?}");
    assert!((p4 - 4.0).abs() < 0.1, "RK4 order {p4}: {rk4:?}");
    // Halving the step halves Euler's error and divides RK4's by 16, step by step.
    for w in euler.windows(2) {
        assert!((w[0] / w[1] - 2.0).abs() < 0.1, "{euler:?}");
    }
    for w in rk4.windows(2) {
        assert!((w[0] / w[1] - 16.0).abs() < 1.0, "{rk4:?}");
    }
}

#[test]
fn constant_inputs_follow_circular_arcs() {
    let mut rng = Rng::new(11);
    for _ in 0..20 {
        let x0: Vector3<f64> = rng.vector(-2.0, 2.0);
        let (v, omega) =
            (rng.uniform(-2.0, 2.0), rng.uniform(0.2, 2.0) * if rng.uniform(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 });
        let end = final_state(&Rk4::new(1e-3), x0, Vector2::new(v, omega), 1.5);
        let want = arc(x0, v, omega, 1.5);
        assert!((end - want).amax() < 1e-10, "{end} vs {want}");
    }
}

#[test]
fn the_bracket_is_the_sideways_direction_and_the_rank_is_three_everywhere() {
    let system = Unicycle::new();
    let mut rng = Rng::new(5);
    assert_eq!(Unicycle::BRACKETS, ["g1", "g2", "[g1, g2]"]);
    for _ in 0..100 {
        let x: Vector3<f64> = Vector3::new(rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-PI, PI));
        let (s, c) = x[2].sin_cos();
        let b = system.brackets(&x);
        // Generated code takes its sine and cosine from libm, which may round differently from std by an ulp.
        assert!((b.column(0) - Vector3::new(c, s, 0.0)).amax() <= 2.0 * f64::EPSILON, "{b}");
        assert_eq!(b.column(1).into_owned(), Vector3::new(0.0, 0.0, 1.0));
        // [g1, g2] = (∂g2/∂x) g1 − (∂g1/∂x) g2 = −∂g1/∂θ = (sin θ, −cos θ, 0), the sideways direction.
        assert!((b.column(2) - Vector3::new(s, -c, 0.0)).amax() < 1e-15, "{b}");
        let report = system.lie_algebra_rank(&x);
        assert_eq!((report.rank, report.dimension), (3, 3));
        assert_eq!(report.spanning_names, ["g1", "g2", "[g1, g2]"]);
        assert_eq!(report.rank_by_length, [2, 3]);
        assert_eq!(report.verdict, Controllability::SmallTimeLocallyControllable);
    }
}

/// Random piecewise-constant controls: `pieces` pieces of `duration`, inputs uniform in [−1, 1] × [−2, 2].
fn random_controls(rng: &mut Rng, pieces: usize, duration: f64) -> Vec<(f64, Vector2<f64>)> {
    (0..pieces).map(|_| (duration, Vector2::new(rng.uniform(-1.0, 1.0), rng.uniform(-2.0, 2.0)))).collect()
}

#[test]
fn no_slip_holds_along_every_trajectory() {
    // The velocity comes from central differences of the computed trajectory, not from the dynamics, inside each
    // piece (a difference across a switch would mix two velocities).
    let (h, pieces, duration) = (1e-3, 8, 0.25);
    let mut rng = Rng::new(3);
    let system = Unicycle::new();
    let mut worst: f64 = 0.0;
    for _ in 0..10 {
        let x0 = Vector3::new(rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0), rng.uniform(-PI, PI));
        let controls = random_controls(&mut rng, pieces, duration);
        let trajectory = integrate_piecewise(&Rk4::new(h), &system, 0.0, x0, &controls).unwrap();
        let per_piece = (duration / h).round() as usize;
        assert_eq!(trajectory.len(), pieces * per_piece + 1);
        let states = &trajectory.states;
        for piece in 0..pieces {
            for k in piece * per_piece + 1..(piece + 1) * per_piece {
                let (xd, yd) = (
                    (states[k + 1][0] - states[k - 1][0]) / (2.0 * h),
                    (states[k + 1][1] - states[k - 1][1]) / (2.0 * h),
                );
                let theta = states[k][2];
                worst = worst.max((xd * theta.sin() - yd * theta.cos()).abs());
            }
        }
        // Yet the unicycle does move sideways overall: its final position is off the initial heading's line.
        let end = states.last().unwrap();
        let lateral = ((end[0] - x0[0]) * x0[2].sin() - (end[1] - x0[1]) * x0[2].cos()).abs();
        assert!(lateral > 1e-3, "{lateral}");
        // The dynamics themselves satisfy it to rounding at every point, under the input applied there.
        for (k, x) in states.iter().enumerate() {
            let u = controls[k.saturating_sub(1) / per_piece].1;
            let f = system.dynamics(x, &u);
            assert!((f[0] * x[2].sin() - f[1] * x[2].cos()).abs() < 1e-15);
        }
    }
    // Central differences are accurate to O(h²) ≈ 1e-6 times the third derivative, at most |v| ω² = 4 here.
    assert!(worst < 1e-6, "{worst}");
}

#[test]
fn jacobians_match_finite_differences() {
    let system = Unicycle::new();
    let mut rng = Rng::new(8);
    let h = 1e-6;
    for _ in 0..20 {
        let (x, u): (Vector3<f64>, Vector2<f64>) = (rng.vector(-3.0, 3.0), rng.vector(-2.0, 2.0));
        let (a, b) = (system.state_jacobian(&x, &u), system.input_jacobian(&x, &u));
        for j in 0..3 {
            let mut e = Vector3::zeros();
            e[j] = h;
            let d = (system.dynamics(&(x + e), &u) - system.dynamics(&(x - e), &u)) / (2.0 * h);
            assert!((a.column(j) - d).amax() < 1e-8, "∂f/∂x{j}: {a} vs {d}");
        }
        for k in 0..2 {
            let mut e = Vector2::zeros();
            e[k] = h;
            let d = (system.dynamics(&x, &(u + e)) - system.dynamics(&x, &(u - e))) / (2.0 * h);
            assert!((b.column(k) - d).amax() < 1e-8, "∂f/∂u{k}: {b} vs {d}");
        }
        // Affine: f = f₀ + G u, with G = ∂f/∂u.
        assert_eq!(system.input_fields(&x), b);
        assert!((system.drift(&x) + system.input_fields(&x) * u - system.dynamics(&x, &u)).amax() < 1e-15);
    }
    const { assert!(<Unicycle as ControlAffine<3, 2>>::DRIFTLESS) };
}

#[test]
fn other_scalar_types_compute_the_same() {
    let (x, u) = (Vector3::new(0.5f32, -0.25, 1.0), Vector2::new(0.75f32, -0.5));
    let f32s = Unicycle::<f32>::default().dynamics(&x, &u);
    let f64s = Unicycle::new().dynamics(&x.cast(), &u.cast());
    assert!((f32s.cast::<f64>() - f64s).amax() < 1e-6);
}
