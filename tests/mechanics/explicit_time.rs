//! Explicit time: energies that depend on `t` give the ∂²L/∂q̇∂t term, checked against hand-derived equations
//! (the Kapitza pendulum, a pendulum whose length is driven), a closed-form forced response (a spring whose anchor
//! moves) and the law dh/dt = −∂L/∂t; in simulation, the inverted Kapitza pendulum is stable exactly on the side of
//! the criterion a²ω² > 2gl that the averaged theory predicts.

use crate::common;
use lagrange::time_varying::TimeVaryingLagrangian;

use common::Rng;
use lagrange::controller::ZeroInput;
use lagrange::prelude::*;
use nalgebra::Vector1;

lagrangian! {
    /// A pendulum of length `l` from the downward vertical whose pivot moves as y = a cos(ω t).
    pub struct Kapitza {
        coordinates: [theta],
        parameters: [m = 1.0, l = 0.5, g = 9.81, a = 0.02, w = 200.0],
        let x = l * sin(theta);
        let y = a * cos(w * t) - l * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

lagrangian! {
    /// A mass on a spring whose anchor moves as A sin(ω t).
    pub struct MovingAnchor {
        coordinates: [x],
        parameters: [m = 2.0, k = 8.0, amplitude = 0.3, w = 1.5],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * (x - amplitude * sin(w * t)).powi(2),
    }
}

lagrangian! {
    /// A pendulum whose length is driven, l(t) = l0 + d sin(ν t): the mass matrix depends on time.
    pub struct VariableLength {
        coordinates: [theta],
        parameters: [m = 1.5, l0 = 1.0, d = 0.2, nu = 3.0, g = 9.81],
        let len = l0 + d * sin(nu * t);
        let x = len * sin(theta);
        let y = -len * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

#[test]
fn kapitza_equation_of_motion_by_hand() {
    // θ̈ = (a ω² cos ω t − g) sin θ / l + τ / (m l²): gravity plus the pivot's acceleration −a ω² cos ω t.
    let p = Kapitza { m: 0.7, l: 0.4, g: 9.81, a: 0.03, w: 50.0 };
    let mut rng = Rng::new(7);
    for _ in 0..25 {
        let (t, theta, theta_dot, tau) =
            (rng.uniform(0.0, 2.0), rng.uniform(-3.0, 3.0), rng.uniform(-5.0, 5.0), rng.uniform(-1.0, 1.0));
        let (q, qd) = (Vector1::new(theta), Vector1::new(theta_dot));
        let got = p.forward_dynamics(t, &q, &qd, &Vector1::new(tau)).unwrap()[0];
        let want = (p.a * p.w * p.w * (p.w * t).cos() - p.g) * theta.sin() / p.l + tau / (p.m * p.l * p.l);
        assert!((got - want).abs() < 1e-10 * want.abs().max(1.0), "{got} vs {want}");
        // The explicit-time term is ∂a/∂t of T₁ = −m a ω l sin(ω t) sin θ θ̇: −m a ω² l cos(ω t) sin θ.
        let rate = p.explicit_momentum_rate(t, &q, &qd)[0];
        let want = -p.m * p.a * p.w * p.w * p.l * (p.w * t).cos() * theta.sin();
        assert!((rate - want).abs() < 1e-10 * want.abs().max(1.0), "{rate} vs {want}");
    }
}

#[test]
fn variable_length_pendulum_by_hand() {
    // d/dt(m l² θ̇) = −m g l sin θ: θ̈ = −(2 l̇ θ̇ + g sin θ) / l, with ∂²L/∂θ̇∂t = 2 m l l̇ θ̇.
    let p = VariableLength::new();
    let mut rng = Rng::new(8);
    for _ in 0..25 {
        let (t, theta, theta_dot) = (rng.uniform(0.0, 5.0), rng.uniform(-3.0, 3.0), rng.uniform(-4.0, 4.0));
        let len = p.l0 + p.d * (p.nu * t).sin();
        let len_dot = p.d * p.nu * (p.nu * t).cos();
        let (q, qd) = (Vector1::new(theta), Vector1::new(theta_dot));
        let got = p.forward_dynamics(t, &q, &qd, &Vector1::zeros()).unwrap()[0];
        let want = -(2.0 * len_dot * theta_dot + p.g * theta.sin()) / len;
        assert!((got - want).abs() < 1e-10 * want.abs().max(1.0), "{got} vs {want}");
        assert!((p.mass_matrix(t, &q)[0] - p.m * len * len).abs() < 1e-12);
        let rate = p.explicit_momentum_rate(t, &q, &qd)[0];
        assert!((rate - 2.0 * p.m * len * len_dot * theta_dot).abs() < 1e-10 * rate.abs().max(1.0));
        // Ṁ − 2C at frozen t is skew, here zero: C = m l² ... has no θ dependence, so C = 0.
        assert_eq!(p.coriolis_matrix(t, &q, &qd)[0], 0.0);
    }
}

#[test]
fn moving_anchor_follows_the_forced_response() {
    // m ẍ = −k (x − A sin ω t): from x(0) = 0, ẋ(0) = A ω ω₀²/(ω₀² − ω²) the motion is the particular solution
    // x(t) = A ω₀²/(ω₀² − ω²) sin ω t alone.
    let p = MovingAnchor::new();
    let w0_squared = p.k / p.m;
    let gain = p.amplitude * w0_squared / (w0_squared - p.w * p.w);
    let x0 = MovingAnchor::state(Vector1::new(0.0), Vector1::new(gain * p.w));
    let traj = DormandPrince::with_tolerances(1e-11, 1e-12).integrate_free(&p, (0.0, 20.0), x0).unwrap();
    let worst = traj.iter().map(|(t, x)| (x[0] - gain * (p.w * t).sin()).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-8, "{worst:e}");
}

#[test]
fn energy_function_changes_at_the_rate_minus_dl_dt() {
    // h = T₂ − T₀ + V is not conserved when L depends on t: dh/dt = −∂L/∂t. For the variable-length pendulum,
    // L = m/2 (l̇² + l² θ̇²) + m g l cos θ, so ∂L/∂t = m l̇ l̈ + m l l̇ θ̇² + m g l̇ cos θ.
    let p = VariableLength::new();
    let x0 = VariableLength::state(Vector1::new(0.8), Vector1::new(0.0));
    let times: Vec<f64> = (0..=400).map(|i| f64::from(i) * 0.01).collect();
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let traj = dp.integrate_dense(&p, (0.0, 4.0), x0, ZeroInput, &times).unwrap();
    let h = |t: f64, x: &nalgebra::Vector2<f64>| {
        let (q, qd) = VariableLength::split_state(x);
        p.energy_function(t, &q, &qd)
    };
    let dl_dt = |t: f64, x: &nalgebra::Vector2<f64>| {
        let (len, len_dot, len_ddot) =
            (p.l0 + p.d * (p.nu * t).sin(), p.d * p.nu * (p.nu * t).cos(), -p.d * p.nu * p.nu * (p.nu * t).sin());
        p.m * len_dot * len_ddot + p.m * len * len_dot * x[1] * x[1] + p.m * p.g * len_dot * x[0].cos()
    };
    // Trapezoidal quadrature of −∂L/∂t against the change of h over the whole run.
    let points: Vec<(f64, nalgebra::Vector2<f64>)> = traj.iter().map(|(t, x)| (t, *x)).collect();
    let integral: f64 =
        points.windows(2).map(|w| -(dl_dt(w[0].0, &w[0].1) + dl_dt(w[1].0, &w[1].1)) / 2.0 * (w[1].0 - w[0].0)).sum();
    let change = h(points[points.len() - 1].0, &points[points.len() - 1].1) - h(0.0, &x0);
    assert!(change.abs() > 0.1, "the drive changes the energy: {change}");
    assert!((change - integral).abs() < 1e-3 * change.abs(), "{change} vs {integral}");
}

/// The largest distance from upright of the Kapitza pendulum over 10 s, released at rest 0.1 rad from it, with the
/// drive ratio a²ω²/(2gl) = `ratio`.
fn kapitza_excursion(ratio: f64) -> f64 {
    let mut p = Kapitza::new();
    p.w = (ratio * 2.0 * p.g * p.l).sqrt() / p.a;
    let pi = std::f64::consts::PI;
    let x0 = Kapitza::state(Vector1::new(pi + 0.1), Vector1::new(0.0));
    let dp = DormandPrince::with_tolerances(1e-9, 1e-9);
    let traj = dp.integrate_free(&p, (0.0, 10.0), x0).unwrap();
    traj.states.iter().map(|x| (x[0] - pi).abs()).fold(0.0, f64::max)
}

#[test]
fn kapitza_inverted_position_is_stable_above_the_criterion_only() {
    // Averaging over the fast drive gives the effective potential m g l cos θ + m a²ω² sin²θ / 4, whose maximum
    // upright turns into a minimum for a²ω² > 2 g l (a = 2 cm ≪ l = 50 cm, ω ≫ √(g/l), as the theory assumes).
    let stable = kapitza_excursion(2.0);
    assert!(stable < 0.2, "above the criterion the pendulum stays up: {stable}");
    let unstable = kapitza_excursion(0.5);
    assert!(unstable > 1.0, "below the criterion it falls: {unstable}");
    // Closer to the boundary on both sides, still on the predicted side.
    assert!(kapitza_excursion(1.3) < 0.5);
    assert!(kapitza_excursion(0.7) > 1.0);
}
