//! Linearisation and equilibria: A = ∂f/∂x and B = ∂f/∂u against the cart-pole's textbook closed form and against
//! central finite differences of the dynamics at random states; rest points found by Newton's method and classified
//! by the eigenvalues of A (the pendulum's centre, focus and saddle); the discrete LQR gain stabilising the
//! upright cart-pole.

use crate::common;
use lagrange::actuated::Actuated;
use lagrange::linearize::Linearize;

use common::{Rng, assert_close};
use lagrange::controller::ConstantInput;
use lagrange::linearize::Stability;
use lagrange::linearize::{discrete_lqr, discretize};
use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector, Vector1, Vector2, Vector4};

lagrangian! {
    /// A cart of mass `mc` pushed by the force `f`, with a point mass `mp` on a rod of length `l`; `theta` is
    /// measured from upright.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
        forces: [f, 0.0],
    }
}

lagrangian! {
    /// A pendulum from the downward vertical with optional viscous damping `b`.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.0],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

lagrangian! {
    /// The Acrobot: a double pendulum with a torque `tau` at the elbow only; angles from the downward vertical,
    /// `th2` relative to link 1, friction in both joints.
    pub struct Acrobot {
        coordinates: [th1, th2],
        inputs: [tau],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81, b = 0.1],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
        dissipation: b / 2.0 * (dot(th1).powi(2) + dot(th2).powi(2)),
        forces: [0.0, tau],
    }
}

lagrangian! {
    /// A pendulum whose pivot is driven vertically, y = a cos(ω t): explicit time in the kinetic and potential
    /// energy, and a torque `u` at the pivot.
    pub struct Kapitza {
        coordinates: [theta],
        inputs: [u],
        parameters: [m = 1.0, l = 1.0, g = 9.81, a = 0.05, w = 40.0],
        let x = l * sin(theta);
        let y = a * cos(w * t) - l * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        forces: [u],
    }
}

/// Central finite differences of ẋ = f(t, x, u) in x and u, steps scaled to each component.
fn finite_differences<S, const NX: usize, const NU: usize>(
    system: &S,
    t: f64,
    x: &SVector<f64, NX>,
    u: &SVector<f64, NU>,
) -> (SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>)
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    let f = |x: &SVector<f64, NX>, u: &SVector<f64, NU>| system.rhs(t, x, u).expect("the dynamics are defined");
    let mut a = SMatrix::<f64, NX, NX>::zeros();
    for j in 0..NX {
        let h = 1e-6 * x[j].abs().max(1.0);
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        a.set_column(j, &((f(&plus, u) - f(&minus, u)) / (2.0 * h)));
    }
    let mut b = SMatrix::<f64, NX, NU>::zeros();
    for k in 0..NU {
        let h = 1e-6 * u[k].abs().max(1.0);
        let (mut plus, mut minus) = (*u, *u);
        plus[k] += h;
        minus[k] -= h;
        b.set_column(k, &((f(x, &plus) - f(x, &minus)) / (2.0 * h)));
    }
    (a, b)
}

#[test]
fn cart_pole_upright_matches_its_closed_form() {
    // Linearised about θ = 0 with M₀ = [[mc + mp, mp l], [mp l, mp l²]] and ∂g/∂θ = −mp g l, by hand:
    // ẍ = −(mp g / mc) θ + f / mc,  θ̈ = (mc + mp) g / (mc l) θ − f / (mc l).
    let p = CartPole { mc: 1.3, mp: 0.2, l: 0.7, g: 9.81 };
    let lin = p.linearize(0.0, &Vector4::zeros(), &Vector1::zeros()).unwrap();
    let (mc, mp, l, g) = (p.mc, p.mp, p.l, p.g);
    #[rustfmt::skip]
    let a = SMatrix::<f64, 4, 4>::from_row_slice(&[
        0.0, 0.0, 1.0, 0.0,
        0.0, 0.0, 0.0, 1.0,
        0.0, -mp * g / mc, 0.0, 0.0,
        0.0, (mc + mp) * g / (mc * l), 0.0, 0.0,
    ]);
    let b = Vector4::new(0.0, 0.0, 1.0 / mc, -1.0 / (mc * l));
    assert_close("A", &lin.a, &a, 1e-14);
    assert_close("B", &lin.b, &b, 1e-14);
    // B(q) is the constant (1, 0)ᵀ: the force acts on the cart only.
    let bq = p.input_matrix(0.0, &Vector2::new(0.3, 1.1), &Vector2::new(-0.2, 0.4));
    assert_eq!(bq, nalgebra::Matrix2x1::new(1.0, 0.0));
    // Upright is a saddle: eigenvalues ±√((mc + mp) g / (mc l)) and a double zero for the free cart.
    let eq = p.find_equilibrium(0.0, &Vector2::new(0.0, 0.05), &Vector1::zeros()).unwrap();
    assert!(eq.q[1].abs() < 1e-12, "{}", eq.q);
    assert_eq!(eq.stability, Stability::Saddle);
    let rate = ((mc + mp) * g / (mc * l)).sqrt();
    assert!((eq.eigenvalues[0].re - rate).abs() < 1e-9 && (eq.eigenvalues[3].re + rate).abs() < 1e-9);
}

#[test]
fn jacobians_agree_with_finite_differences() {
    let mut rng = Rng::new(41);
    let cart = CartPole::new();
    let acrobot = Acrobot::new();
    let kapitza = Kapitza::new();
    let mut worst = 0.0_f64;
    for _ in 0..20 {
        let t = rng.uniform(0.0, 3.0);
        let x = rng.vector::<4>(-2.0, 2.0);
        let u = rng.vector::<1>(-1.0, 1.0);
        for (lin, fd) in [
            (cart.linearize(t, &x, &u).unwrap(), finite_differences(&cart, t, &x, &u)),
            (acrobot.linearize(t, &x, &u).unwrap(), finite_differences(&acrobot, t, &x, &u)),
        ] {
            assert_close("A", &lin.a, &fd.0, 1e-7);
            assert_close("B", &lin.b, &fd.1, 1e-7);
            worst = worst.max(common::rel_diff(&lin.a, &fd.0));
        }
        let (x1, u1) = (rng.vector::<2>(-3.0, 3.0), rng.vector::<1>(-1.0, 1.0));
        let lin = kapitza.linearize(t, &x1, &u1).unwrap();
        let fd = finite_differences(&kapitza, t, &x1, &u1);
        assert_close("Kapitza A", &lin.a, &fd.0, 1e-7);
        assert_close("Kapitza B", &lin.b, &fd.1, 1e-7);
    }
    assert!(worst < 1e-7, "{worst:e}");
}

#[test]
fn pendulum_rest_points_are_a_center_a_focus_and_a_saddle() {
    let undamped = Pendulum { b: 0.0, ..Pendulum::new() };
    let damped = Pendulum { b: 0.5, ..Pendulum::new() };
    let zero = Vector1::zeros();
    let down = undamped.find_equilibrium(0.0, &Vector1::new(0.4), &zero).unwrap();
    assert!(down.q[0].abs() < 1e-14, "{}", down.q);
    assert_eq!(down.stability, Stability::Center);
    // Eigenvalues ±i√(g/l).
    let omega = (undamped.g / undamped.l).sqrt();
    assert!((down.eigenvalues[0].im.abs() - omega).abs() < 1e-12, "{}", down.eigenvalues);
    assert_eq!(damped.find_equilibrium(0.0, &Vector1::new(-0.4), &zero).unwrap().stability, Stability::Stable);
    for system in [undamped, damped] {
        let up = system.find_equilibrium(0.0, &Vector1::new(2.8), &zero).unwrap();
        assert!((up.q[0] - std::f64::consts::PI).abs() < 1e-14, "{}", up.q);
        assert_eq!(up.stability, Stability::Saddle);
    }
    // Under a constant torque u the rest point moves to m g l sin θ = u.
    let u = 2.0;
    let tilted = undamped
        .find_equilibrium(0.0, &Vector1::new(0.1), &Vector1::new(u))
        .expect("a rest point exists for |u| < m g l");
    assert!((tilted.q[0] - (u / (undamped.m * undamped.g * undamped.l)).asin()).abs() < 1e-14);
}

#[test]
fn acrobot_hanging_down_is_stable_and_up_up_is_a_saddle() {
    let acrobot = Acrobot::new();
    let down = acrobot.find_equilibrium(0.0, &Vector2::new(0.3, -0.2), &Vector1::zeros()).unwrap();
    assert!(down.q.norm() < 1e-12 && down.stability == Stability::Stable, "{down:?}");
    let pi = std::f64::consts::PI;
    let up = acrobot.find_equilibrium(0.0, &Vector2::new(3.0, 0.1), &Vector1::zeros()).unwrap();
    assert!((up.q - Vector2::new(pi, 0.0)).norm() < 1e-12 && up.stability == Stability::Saddle, "{up:?}");
}

#[test]
fn lqr_balances_the_cart_pole() {
    let p = CartPole::new();
    let lin = p.linearize(0.0, &Vector4::zeros(), &Vector1::zeros()).unwrap();
    let dt = 0.01;
    let (ad, bd) = discretize(&lin, dt);
    let q = SMatrix::<f64, 4, 4>::from_diagonal(&Vector4::new(1.0, 10.0, 1.0, 1.0));
    let lqr = discrete_lqr(&ad, &bd, &q, &nalgebra::Matrix1::new(0.1), 100_000).unwrap();
    // The closed loop of the discretised model is stable: every eigenvalue strictly inside the unit circle.
    let closed = ad - bd * lqr.gain;
    let radius = lagrange::linearize::eigenvalues(&closed).iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!(radius < 1.0, "{radius}");
    // The nonlinear cart-pole under the sampled feedback returns to upright from 0.3 rad.
    let mut x = CartPole::state(Vector2::new(0.0, 0.3), Vector2::zeros());
    let rk4 = Rk4::new(dt / 10.0);
    for step in 0..1000 {
        let u = -lqr.gain * x;
        let t = f64::from(step) * dt;
        let traj = rk4.integrate(&p, (t, t + dt), x, ConstantInput(u)).unwrap();
        x = *traj.final_state().unwrap();
    }
    assert!(x.norm() < 1e-3, "{x}");
}
