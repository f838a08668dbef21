//! The Furuta (rotary inverted) pendulum declared with two `bodies:` against the closed form of Cazzolato and Prime,
//! "On the dynamics of the Furuta pendulum" (Journal of Control Science and Engineering, 2011), eqs. (33)-(34),
//! with principal inertia tensors and viscous friction; the upright equilibrium, its linearisation against the
//! same closed form, and an LQR that balances it from 0.2 rad off upright.
//!
//! Their frames: the arm (mass m₁, centre of mass at l₁, length L₁) turns by θ₁ about the vertical; the pendulum
//! (m₂, centre of mass at l₂) turns by θ₂ about the arm's axis, θ₂ = 0 hanging down; the pendulum's y axis runs
//! along it and its z axis along the arm. With Ĵ₀ = J₁zz + m₁l₁² + m₂L₁², Ĵ₂xx = J₂xx + m₂l₂², Ĵ₂zz = J₂zz + m₂l₂²:
//!
//! ```text
//! M = [[Ĵ₀ + Ĵ₂xx sin²θ₂ + J₂yy cos²θ₂, m₂L₁l₂ cos θ₂], [m₂L₁l₂ cos θ₂, Ĵ₂zz]]
//! C q̇ = [(Ĵ₂xx − J₂yy) sin 2θ₂ θ̇₁θ̇₂ − m₂L₁l₂ sin θ₂ θ̇₂², −½ (Ĵ₂xx − J₂yy) sin 2θ₂ θ̇₁²]
//! g = [0, m₂ g l₂ sin θ₂]
//! ```

use crate::common;
use lagrange::linearize::Linearize;

use common::{Rng, assert_close};
use lagrange::controller::ConstantInput;
use lagrange::linearize::{discrete_lqr, discretize, eigenvalues};
use lagrange::prelude::*;
use nalgebra::{Matrix2, Matrix4, SMatrix, Vector1, Vector2, Vector4};

lagrangian! {
    /// The Furuta pendulum: the arm turns by `th1` about the vertical z axis, driven by the torque `tau`; the
    /// pendulum turns by `th2` about the arm's axis, hanging down at `th2 = 0`.
    pub struct Furuta {
        coordinates: [th1, th2],
        inputs: [tau],
        parameters: [
            m1 = 0.3, l1 = 0.1, big_l1 = 0.2, j1xx = 0.0002, j1yy = 0.0011, j1zz = 0.0012,
            m2 = 0.075, l2 = 0.148, j2xx = 0.00055, j2yy = 0.00002, j2zz = 0.00056,
            g = 9.81, b1 = 0.0001, b2 = 0.00003,
        ],
        let arm = rot_z(th1);
        // The pendulum's frame at th2 = 0: its z axis along the arm (x), its y axis down.
        let pendulum = arm * [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]] * rot_z(th2);
        bodies: [
            Body { mass: m1, position: arm * [l1, 0.0, 0.0], rotation: arm, inertia: diag(j1xx, j1yy, j1zz) },
            Body {
                mass: m2,
                position: arm * [big_l1, 0.0, 0.0] + pendulum * [0.0, l2, 0.0],
                rotation: pendulum,
                inertia: diag(j2xx, j2yy, j2zz),
            },
        ],
        gravity: [0.0, 0.0, -g],
        dissipation: b1 / 2.0 * dot(th1).powi(2) + b2 / 2.0 * dot(th2).powi(2),
        power: tau * dot(th1),
    }
}

/// The hatted inertias Ĵ₀, Ĵ₂xx, Ĵ₂zz of Cazzolato and Prime.
fn hats(p: &Furuta) -> (f64, f64, f64) {
    (p.j1zz + p.m1 * p.l1 * p.l1 + p.m2 * p.big_l1 * p.big_l1, p.j2xx + p.m2 * p.l2 * p.l2, p.j2zz + p.m2 * p.l2 * p.l2)
}

fn paper_mass(p: &Furuta, th2: f64) -> Matrix2<f64> {
    let (j0, j2xx, j2zz) = hats(p);
    let (s, c) = th2.sin_cos();
    let coupling = p.m2 * p.big_l1 * p.l2 * c;
    Matrix2::new(j0 + j2xx * s * s + p.j2yy * c * c, coupling, coupling, j2zz)
}

fn paper_velocity_terms(p: &Furuta, th2: f64, qd: &Vector2<f64>) -> Vector2<f64> {
    let (_, j2xx, _) = hats(p);
    let (s2, s) = ((2.0 * th2).sin(), th2.sin());
    Vector2::new(
        (j2xx - p.j2yy) * s2 * qd[0] * qd[1] - p.m2 * p.big_l1 * p.l2 * s * qd[1] * qd[1],
        -0.5 * (j2xx - p.j2yy) * s2 * qd[0] * qd[0],
    )
}

fn paper_gravity(p: &Furuta, th2: f64) -> Vector2<f64> {
    Vector2::new(0.0, p.m2 * p.g * p.l2 * th2.sin())
}

#[test]
fn mass_coriolis_gravity_and_friction_match_cazzolato_and_prime() {
    let p = Furuta::new();
    let mut rng = Rng::new(41);
    for _ in 0..50 {
        let (q, qd, u) = (rng.vector::<2>(-3.5, 3.5), rng.vector::<2>(-6.0, 6.0), rng.vector::<1>(-0.1, 0.1));
        assert_close("M", &p.mass_matrix(&q), &paper_mass(&p, q[1]), 1e-12);
        assert_close("C q̇", &p.coriolis_vector(&q, &qd), &paper_velocity_terms(&p, q[1], &qd), 1e-12);
        assert_close("g", &p.gravity(&q), &paper_gravity(&p, q[1]), 1e-12);
        // The friction force is −∂R/∂q̇ = −(b₁ θ̇₁, b₂ θ̇₂).
        assert_close("friction", &p.dissipation_force(&q, &qd), &Vector2::new(-p.b1 * qd[0], -p.b2 * qd[1]), 1e-12);
        // The accelerations of their equations, solved here with nalgebra's inverse.
        let rhs = Vector2::new(u[0], 0.0)
            - paper_velocity_terms(&p, q[1], &qd)
            - paper_gravity(&p, q[1])
            - Vector2::new(p.b1 * qd[0], p.b2 * qd[1]);
        let want = paper_mass(&p, q[1]).try_inverse().unwrap() * rhs;
        let xdot = p.rhs(0.0, &Furuta::state(q, qd), &u).unwrap();
        assert_close("q̈", &xdot.fixed_rows::<2>(2).into_owned(), &want, 1e-11);
    }
}

#[test]
fn upright_linearisation_and_lqr_balance() {
    let p = Furuta::new();
    let upright = p.find_equilibrium(0.0, &Vector2::new(0.0, 3.0), &Vector1::zeros()).unwrap();
    assert!((upright.q[1] - std::f64::consts::PI).abs() < 1e-12, "upright at {}", upright.q);
    // The closed form at θ₂ = π: M₀ δq̈ + D δq̇ + K δq = e₁ τ with K = diag(0, −m₂ g l₂) and D = diag(b₁, b₂).
    let m0 = paper_mass(&p, std::f64::consts::PI);
    let inverse = m0.try_inverse().unwrap();
    let stiffness = Matrix2::new(0.0, 0.0, 0.0, -p.m2 * p.g * p.l2);
    let damping = Matrix2::new(p.b1, 0.0, 0.0, p.b2);
    let mut a = Matrix4::zeros();
    a.fixed_view_mut::<2, 2>(0, 2).copy_from(&Matrix2::identity());
    a.fixed_view_mut::<2, 2>(2, 0).copy_from(&(-inverse * stiffness));
    a.fixed_view_mut::<2, 2>(2, 2).copy_from(&(-inverse * damping));
    let mut b = SMatrix::<f64, 4, 1>::zeros();
    b.fixed_view_mut::<2, 1>(2, 0).copy_from(&inverse.column(0));
    assert_close("A", &upright.linearization.a, &a, 1e-12);
    assert_close("B", &upright.linearization.b, &b, 1e-12);
    assert!(upright.eigenvalues.iter().any(|z| z.re > 1.0), "upright is not unstable: {:?}", upright.eigenvalues);

    // LQR on the zero-order hold at 5 ms, then the nonlinear pendulum from 0.2 rad off upright.
    let dt = 0.005;
    let (ad, bd) = discretize(&upright.linearization, dt);
    let q = Matrix4::from_diagonal(&Vector4::new(1.0, 10.0, 0.1, 0.1));
    let lqr = discrete_lqr(&ad, &bd, &q, &nalgebra::Matrix1::new(10.0), 1_000_000).unwrap();
    let radius = eigenvalues(&(ad - bd * lqr.gain)).iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!(radius < 1.0, "closed-loop spectral radius {radius}");
    let x_eq = Furuta::state(upright.q, Vector2::zeros());
    let mut x = Furuta::state(Vector2::new(0.0, std::f64::consts::PI + 0.2), Vector2::zeros());
    let rk4 = Rk4::new(dt / 5.0);
    let mut largest = 0.0_f64;
    for step in 0..2000 {
        let t = f64::from(step) * dt;
        let u = -lqr.gain * (x - x_eq);
        largest = largest.max(u[0].abs());
        x = *rk4.integrate(&p, (t, t + dt), x, ConstantInput(u)).unwrap().final_state().unwrap();
    }
    let error = (x - x_eq).norm();
    println!("spectral radius {radius:.5}; after 10 s |x − x_eq| = {error:.2e}; largest torque {largest:.4} N m");
    assert!(error < 1e-4, "not balanced after 10 s: |x − x_eq| = {error:e}");
}
