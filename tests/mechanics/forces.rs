//! Inputs and generalized forces: the input matrix B(q) of a thruster declared through its power against the
//! hand-derived Jacobian-transpose forces, B = ∂Q/∂u against finite differences; the Acrobot with a torque at the
//! elbow only against its textbook equations; forces declared per coordinate (a drag and a drive) against the closed
//! forms of the motions they produce.

use crate::common;
use lagrange::actuated::Actuated;

use common::{Rng, assert_close};
use lagrange::controller::ConstantInput;
use lagrange::prelude::*;
use nalgebra::{Matrix2, SVector, Vector1, Vector2, Vector3};

lagrangian! {
    /// A planar rigid body with a thruster at the body point (d, 0) pushing at the angle `beta` to the body axis.
    pub struct Thruster {
        coordinates: [x, y, theta],
        inputs: [thrust],
        parameters: [m = 2.0, inertia = 0.5, d = 0.4, beta = 0.3],
        let px = x + d * cos(theta);
        let py = y + d * sin(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)) + inertia / 2.0 * dot(theta).powi(2),
        potential: 0.0,
        power: thrust * (dot(px) * cos(theta + beta) + dot(py) * sin(theta + beta)),
    }
}

lagrangian! {
    /// The Acrobot: point masses at the ends of two links, `th2` relative to link 1, a torque at the elbow only.
    pub struct Acrobot {
        coordinates: [th1, th2],
        inputs: [tau],
        parameters: [m1 = 1.0, m2 = 1.2, l1 = 1.0, l2 = 0.8, g = 9.81, b = 0.05],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
        dissipation: b / 2.0 * (dot(th1).powi(2) + dot(th2).powi(2)),
        forces: [0.0, tau],
    }
}

lagrangian! {
    /// A mass pushed by `push` against a linear drag, declared as forces in q̇ and u.
    pub struct Dragged {
        coordinates: [x],
        inputs: [push],
        parameters: [m = 2.0, c = 0.5],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        forces: [push - c * dot(x)],
    }
}

lagrangian! {
    /// A damped oscillator driven by a prescribed force f₀ cos(ω t); without an `inputs` section the input is the
    /// generalized force τ on top of it.
    pub struct Driven {
        coordinates: [x],
        parameters: [m = 1.0, k = 4.0, c = 0.3, f0 = 0.5, w = 1.7],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: c / 2.0 * dot(x).powi(2),
        forces: [f0 * cos(w * t)],
    }
}

#[test]
fn thruster_forces_from_the_virtual_power() {
    // The thrust F = u (cos(θ + β), sin(θ + β)) at p = (x + d cos θ, y + d sin θ) gives Q = (∂p/∂q)ᵀ F:
    // Q_x = u cos(θ + β), Q_y = u sin(θ + β), Q_θ = u d sin β (the torque of F about the centre of mass).
    let p = Thruster::new();
    let mut rng = Rng::new(5);
    for _ in 0..25 {
        let (q, qd, u) = (rng.vector::<3>(-3.0, 3.0), rng.vector::<3>(-2.0, 2.0), rng.vector::<1>(-2.0, 2.0));
        let angle = q[2] + p.beta;
        let b = Vector3::new(angle.cos(), angle.sin(), p.d * p.beta.sin());
        assert_close("B", &p.input_matrix(0.0, &q, &qd), &b, 1e-14);
        assert_close("Q", &p.generalized_force(0.0, &q, &qd, &u), &(b * u[0]), 1e-14);
        assert_eq!(p.unactuated_force(0.0, &q, &qd), Vector3::zeros());
        // B = ∂Q/∂u by central differences of the generalized force.
        let h = 1e-6;
        let fd = (p.generalized_force(0.0, &q, &qd, &(u + Vector1::new(h)))
            - p.generalized_force(0.0, &q, &qd, &(u - Vector1::new(h))))
            / (2.0 * h);
        assert_close("∂Q/∂u", &fd, &b, 1e-9);
        // ẋ = f(t, x, u) pushes the body by Q / m and turns it by Q_θ / I.
        let xdot = p.rhs(0.0, &Thruster::state(q, qd), &u).unwrap();
        let want = Vector3::new(b[0] * u[0] / p.m, b[1] * u[0] / p.m, b[2] * u[0] / p.inertia);
        assert_close("q̈", &xdot.fixed_rows::<3>(3).into_owned(), &want, 1e-14);
    }
}

#[test]
fn acrobot_with_a_torque_at_the_elbow_by_hand() {
    // Spong's equations: M₁₁ = m₁l₁² + m₂(l₁² + l₂² + 2 l₁l₂ cos θ₂), M₁₂ = m₂(l₂² + l₁l₂ cos θ₂), M₂₂ = m₂l₂²,
    // with h = m₂l₁l₂ sin θ₂ the velocity terms (−h(2θ̇₁θ̇₂ + θ̇₂²), h θ̇₁²), gravity
    // ((m₁ + m₂) g l₁ sin θ₁ + m₂ g l₂ sin(θ₁ + θ₂), m₂ g l₂ sin(θ₁ + θ₂)), friction b q̇, input (0, τ).
    let p = Acrobot::new();
    let (m1, m2, l1, l2, g, b) = (p.m1, p.m2, p.l1, p.l2, p.g, p.b);
    let mut rng = Rng::new(6);
    for _ in 0..25 {
        let (q, qd, u) = (rng.vector::<2>(-3.0, 3.0), rng.vector::<2>(-2.0, 2.0), rng.vector::<1>(-3.0, 3.0));
        let c2 = q[1].cos();
        let m = Matrix2::new(
            m1 * l1 * l1 + m2 * (l1 * l1 + l2 * l2 + 2.0 * l1 * l2 * c2),
            m2 * (l2 * l2 + l1 * l2 * c2),
            m2 * (l2 * l2 + l1 * l2 * c2),
            m2 * l2 * l2,
        );
        let h = m2 * l1 * l2 * q[1].sin();
        let velocity = Vector2::new(-h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]), h * qd[0] * qd[0]);
        let s12 = (q[0] + q[1]).sin();
        let gravity = Vector2::new((m1 + m2) * g * l1 * q[0].sin() + m2 * g * l2 * s12, m2 * g * l2 * s12);
        let want = m.try_inverse().unwrap() * (Vector2::new(0.0, u[0]) - velocity - gravity - qd * b);
        let xdot = p.rhs(0.0, &Acrobot::state(q, qd), &u).unwrap();
        assert_close("q̈", &xdot.fixed_rows::<2>(2).into_owned(), &want, 1e-11);
    }
    assert_eq!(p.input_matrix(0.0, &Vector2::new(0.3, 0.2), &Vector2::zeros()), nalgebra::Matrix2x1::new(0.0, 1.0));
    assert_eq!(<Acrobot as FirstOrderSystem<4, 1>>::INPUTS, ["tau"]);
}

#[test]
fn forces_per_coordinate_drive_the_closed_form_motions() {
    // m ẍ = u − c ẋ from rest under a constant push: x(t) = (u/c)(t − (m/c)(1 − e^(−c t/m))).
    let p = Dragged::new();
    let push = 1.5;
    let dp = DormandPrince::with_tolerances(1e-11, 1e-12);
    let traj = dp.integrate(&p, (0.0, 10.0), SVector::zeros(), ConstantInput(Vector1::new(push))).unwrap();
    let tau = p.m / p.c;
    let worst = traj.iter().map(|(t, x)| (x[0] - push / p.c * (t - tau * (1.0 - (-t / tau).exp()))).abs());
    assert!(worst.fold(0.0, f64::max) < 1e-8);

    // m ẍ + c ẋ + k x = f₀ cos ω t: the steady state X cos(ω t − δ) with X = f₀ / √((k − mω²)² + (cω)²) and
    // tan δ = cω / (k − mω²), started on it exactly, stays on it; the extra input τ is zero here.
    let p = Driven::new();
    let (re, im) = (p.k - p.m * p.w * p.w, p.c * p.w);
    let (amplitude, delta) = (p.f0 / (re * re + im * im).sqrt(), im.atan2(re));
    let x0 = Driven::state(Vector1::new(amplitude * delta.cos()), Vector1::new(amplitude * p.w * delta.sin()));
    let traj = dp.integrate_free(&p, (0.0, 30.0), x0).unwrap();
    let worst = traj.iter().map(|(t, x)| (x[0] - amplitude * (p.w * t - delta).cos()).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-8, "{worst:e}");
    assert_eq!(<Driven as FirstOrderSystem<2, 1>>::INPUTS, ["tau_x"]);
    // Q = τ + f₀ cos ω t: B = I and Q₀ the prescribed force.
    let (q, qd) = (Vector1::new(0.2), Vector1::new(0.1));
    assert_eq!(p.input_matrix(1.0, &q, &qd)[0], 1.0);
    assert!((p.unactuated_force(1.0, &q, &qd)[0] - p.f0 * p.w.cos()).abs() < 1e-15);
    assert!((p.generalized_force(1.0, &q, &qd, &Vector1::new(0.7))[0] - 0.7 - p.f0 * p.w.cos()).abs() < 1e-15);
}
