//! The rollout of systems driven through their generalized force (`Rollout::run_actuated`): a damped oscillator
//! under a prescribed force f₀ cos(ω t) against its closed-form solution (so the stage times reach the force,
//! from a start other than zero), a Coulomb-friction cart under open-loop pushes against a bare loop over
//! `generalized_force` and `forward_dynamics` bit for bit, and the inputs' length checked per input.

use super::nonsmooth_lanes::CoulombCart;
use lagrange::actuated::Actuated;
use lagrange::batch::{BatchError, Progress, Rollout};
use lagrange::prelude::*;
use nalgebra::{SVector, Vector1, Vector2};

lagrangian! {
    /// A damped oscillator driven by f₀ cos(ω t); its input is a generalized force on top.
    pub struct Driven {
        coordinates: [x],
        parameters: [m = 1.0, k = 4.0, c = 0.3, f0 = 0.5, w = 1.7],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: c / 2.0 * dot(x).powi(2),
        forces: [f0 * cos(w * t)],
    }
}

/// x(t) of m ẍ + c ẋ + k x = f₀ cos(ω t) from x(t0) = x0, ẋ(t0) = v0: the steady oscillation plus the
/// underdamped transient that meets the initial state.
fn driven_closed_form(s: &Driven, (t0, x0, v0): (f64, f64, f64), t: f64) -> f64 {
    let (m, k, c, f0, w) = (s.m, s.k, s.c, s.f0, s.w);
    // Steady state A cos ωt + B sin ωt.
    let (p, r) = (k - m * w * w, c * w);
    let d = p * p + r * r;
    let (a, b) = (f0 * p / d, f0 * r / d);
    let steady = |t: f64| (a * (w * t).cos() + b * (w * t).sin(), w * (b * (w * t).cos() - a * (w * t).sin()));
    // Transient e^{−ζ(t−t0)} (C cos ω_d (t−t0) + D sin ω_d (t−t0)).
    let zeta = c / (2.0 * m);
    let wd = (k / m - zeta * zeta).sqrt();
    let (xs, vs) = steady(t0);
    let (cc, dd) = (x0 - xs, (v0 - vs + zeta * (x0 - xs)) / wd);
    let tau = t - t0;
    steady(t).0 + (-zeta * tau).exp() * (cc * (wd * tau).cos() + dd * (wd * tau).sin())
}

#[test]
fn a_driven_oscillator_follows_its_closed_form_from_a_later_start() {
    let system = Driven::new();
    let (t0, h, steps) = (0.7, 1e-3, 5000);
    let initial = [Vector2::new(0.3, -0.2), Vector2::new(-1.0, 0.5), Vector2::new(0.0, 0.0)];
    let ensemble = Rollout::rk4(h, steps)
        .starting_at(t0)
        .with_progress(Progress::Hidden)
        .run_actuated(&system, &initial, None)
        .unwrap();
    assert!(ensemble.all_succeeded());
    for (m, x0) in initial.iter().enumerate() {
        for k in [0, 1, 1000, 2500, steps] {
            let t = t0 + h * k as f64;
            let exact = driven_closed_form(&system, (t0, x0[0], x0[1]), t);
            let x = ensemble.state(m, k).unwrap()[0];
            assert!((x - exact).abs() < 1e-11, "member {m}, t = {t}: {x} against {exact}");
        }
    }
    // `run` takes τ and leaves the declared force out: after 5 s its path is another one.
    let unforced = Rollout::rk4(h, steps).starting_at(t0).with_progress(Progress::Hidden).run(&system, &initial, None);
    let x = unforced.unwrap().final_state(2).unwrap()[0];
    assert!((x - driven_closed_form(&system, (t0, 0.0, 0.0), t0 + 5.0)).abs() > 1e-3);
}

#[test]
fn a_rough_cart_under_pushes_is_the_bare_loop_bit_for_bit() {
    let cart = CoulombCart::new();
    let (h, steps) = (2e-3, 400);
    let initial = [Vector2::new(0.0, 1.0), Vector2::new(0.5, -0.3), Vector2::new(-0.2, 0.0)];
    // Member-major pushes, one value per step: a push that reverses, one that stalls the cart, none.
    let push = |m: usize, k: usize| match m {
        0 => 8.0 * (k as f64 * 0.02).sin(),
        1 => 5.0,
        _ => 0.0,
    };
    let inputs: Vec<f64> = (0..3).flat_map(|m| (0..steps).map(move |k| push(m, k))).collect();
    for (euler, rollout) in [(true, Rollout::semi_implicit_euler(h, steps)), (false, Rollout::rk4(h, steps))] {
        let ensemble = rollout.with_progress(Progress::Hidden).run_actuated(&cart, &initial, Some(&inputs)).unwrap();
        for (m, x0) in initial.iter().enumerate() {
            let (mut q, mut v) = (Vector1::new(x0[0]), Vector1::new(x0[1]));
            let a = |t: f64, q: &Vector1<f64>, v: &Vector1<f64>, u: f64| {
                let tau = cart.generalized_force(t, q, v, &Vector1::new(u));
                cart.forward_dynamics(q, v, &tau).unwrap()
            };
            for k in 0..steps {
                let (t, u) = (h * k as f64, push(m, k));
                (q, v) = if euler {
                    let v_next = v + a(t, &q, &v, u) * h;
                    (q + v_next * h, v_next)
                } else {
                    let (half, sixth) = (h * 0.5, h / 6.0);
                    let a1 = a(t, &q, &v, u);
                    let (q2, v2) = (q + v * half, v + a1 * half);
                    let a2 = a(t + half, &q2, &v2, u);
                    let (q3, v3) = (q + v2 * half, v + a2 * half);
                    let a3 = a(t + half, &q3, &v3, u);
                    let (q4, v4) = (q + v3 * h, v + a3 * h);
                    let a4 = a(t + h, &q4, &v4, u);
                    (q + (v + (v2 + v3) * 2.0 + v4) * sixth, v + (a1 + (a2 + a3) * 2.0 + a4) * sixth)
                };
            }
            let last: SVector<f64, 2> = ensemble.final_state(m).unwrap();
            assert_eq!(
                [last[0].to_bits(), last[1].to_bits()],
                [q[0].to_bits(), v[0].to_bits()],
                "member {m}, semi-implicit Euler: {euler}"
            );
        }
        // The friction acts: without it the first cart, pushed alike, ends faster by over 1 m/s (friction
        // decelerates it by μ g = 3.9 m/s² while it slides).
        let smooth = CoulombCart { mu: 0.0, ..CoulombCart::new() };
        let free = rollout.with_progress(Progress::Hidden).run_actuated(&smooth, &initial, Some(&inputs)).unwrap();
        let slowed = free.final_state(0).unwrap()[1] - ensemble.final_state(0).unwrap()[1];
        assert!(slowed > 1.0, "{slowed}");
    }
}

#[test]
fn inputs_are_counted_per_input_not_per_coordinate() {
    let cart = CoulombCart::new();
    let rollout = Rollout::rk4(1e-3, 10).with_progress(Progress::Hidden);
    let initial = [Vector2::new(0.0, 0.0); 2];
    let short = vec![1.0; 19];
    match rollout.run_actuated(&cart, &initial, Some(&short)) {
        Err(BatchError::LengthMismatch { argument: "controls", expected: 20, found: 19 }) => {}
        other => panic!("expected a length mismatch of 20 inputs, got {other:?}"),
    }
    assert!(rollout.run_actuated(&cart, &initial, Some(&[1.0; 20])).unwrap().all_succeeded());
}
