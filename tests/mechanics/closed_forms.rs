//! Derived M, C, g and q̈ against closed forms derived by hand, at random states and parameters.
//!
//! Each system is declared with `lagrangian!` and compared with the textbook equations written out in this file,
//! which share no code with the compiler: M, C and g to 1e-12 relative, q̈ to 1e-10, at 25 random states.

use crate::common;

use common::{Rng, assert_close};
use lagrange::prelude::*;
use nalgebra::{Matrix2, SMatrix, SVector, Vector1, Vector2};

const STATES: usize = 25;

lagrangian! {
    /// A simple pendulum of mass `m` on a massless rod of length `l`, with viscous damping `b` at the pivot.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.1],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * (1.0 - cos(theta)),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

lagrangian! {
    /// A mass on a linear spring with a linear damper.
    pub struct SpringMassDamper {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0, b = 0.2],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: b / 2.0 * dot(x).powi(2),
    }
}

lagrangian! {
    /// A cart of mass `mc` with a pendulum of mass `mp` and length `l`; `theta` is measured from upright.
    pub struct CartPole {
        coordinates: [x, theta],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
    }
}

lagrangian! {
    /// The double pendulum with absolute angles: both measured from the downward vertical.
    pub struct DoublePendulumAbsolute {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th2);
        let y2 = y1 - l2 * cos(th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

lagrangian! {
    /// The double pendulum with `th2` measured relative to link 1, as in the textbook's derivation.
    pub struct DoublePendulumRelative {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

/// Solves a 2x2 system by Cramer's rule, independently of the runtime's Cholesky.
fn solve2(m: &Matrix2<f64>, b: &Vector2<f64>) -> Vector2<f64> {
    let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    Vector2::new((b[0] * m[(1, 1)] - m[(0, 1)] * b[1]) / det, (m[(0, 0)] * b[1] - m[(1, 0)] * b[0]) / det)
}

/// Checks a system against its closed form at random states.
fn check<S, const N: usize>(
    name: &str,
    rng: &mut Rng,
    system: &S,
    closed: impl Fn(
        &SVector<f64, N>,
        &SVector<f64, N>,
    ) -> (SMatrix<f64, N, N>, SMatrix<f64, N, N>, SVector<f64, N>, SVector<f64, N>),
    solve: impl Fn(&SMatrix<f64, N, N>, &SVector<f64, N>) -> SVector<f64, N>,
) where
    S: Lagrangian<N, Scalar = f64>,
{
    for _ in 0..STATES {
        let q = rng.vector::<N>(-3.0, 3.0);
        let qd = rng.vector::<N>(-2.0, 2.0);
        let tau = rng.vector::<N>(-1.0, 1.0);
        let (m, c, g, damping) = closed(&q, &qd);
        assert_close(&format!("{name} M"), &system.mass_matrix(&q), &m, 1e-12);
        assert_close(&format!("{name} C"), &system.coriolis_matrix(&q, &qd), &c, 1e-12);
        assert_close(&format!("{name} C q̇"), &system.coriolis_vector(&q, &qd), &(c * qd), 1e-12);
        assert_close(&format!("{name} g"), &system.gravity(&q), &g, 1e-12);
        assert_close(&format!("{name} −∂R/∂q̇"), &system.dissipation_force(&q, &qd), &(-damping), 1e-12);
        let want = solve(&m, &(tau - c * qd - g - damping));
        let got = system.forward_dynamics(&q, &qd, &tau).expect("M is positive definite");
        assert_close(&format!("{name} q̈"), &got, &want, 1e-10);
    }
}

#[test]
fn simple_pendulum() {
    // m l² θ̈ = −m g l sin θ − b θ̇ + τ.
    let mut rng = Rng::new(1);
    for _ in 0..5 {
        let (m, l, g, b) =
            (rng.uniform(0.5, 2.0), rng.uniform(0.5, 2.0), rng.uniform(1.0, 10.0), rng.uniform(0.0, 1.0));
        let system = Pendulum { m, l, g, b };
        check(
            "pendulum",
            &mut rng,
            &system,
            |q, qd| {
                (
                    SMatrix::<f64, 1, 1>::new(m * l * l),
                    SMatrix::<f64, 1, 1>::zeros(),
                    Vector1::new(m * g * l * q[0].sin()),
                    Vector1::new(b * qd[0]),
                )
            },
            |m, r| Vector1::new(r[0] / m[(0, 0)]),
        );
    }
}

#[test]
fn spring_mass_damper() {
    // m ẍ = −k x − b ẋ + τ.
    let mut rng = Rng::new(2);
    for _ in 0..5 {
        let (m, k, b) = (rng.uniform(0.5, 2.0), rng.uniform(0.1, 10.0), rng.uniform(0.0, 1.0));
        let system = SpringMassDamper { m, k, b };
        check(
            "spring",
            &mut rng,
            &system,
            |q, qd| {
                (
                    SMatrix::<f64, 1, 1>::new(m),
                    SMatrix::<f64, 1, 1>::zeros(),
                    Vector1::new(k * q[0]),
                    Vector1::new(b * qd[0]),
                )
            },
            |m, r| Vector1::new(r[0] / m[(0, 0)]),
        );
    }
}

#[test]
fn cart_pole() {
    // M = [[mc + mp, mp l cos θ], [mp l cos θ, mp l²]], C = [[0, −mp l sin θ θ̇], [0, 0]], g = [0, −mp g l sin θ].
    let mut rng = Rng::new(3);
    for _ in 0..5 {
        let (mc, mp, l, g) =
            (rng.uniform(0.5, 2.0), rng.uniform(0.05, 1.0), rng.uniform(0.2, 1.5), rng.uniform(1.0, 10.0));
        let system = CartPole { mc, mp, l, g };
        check(
            "cart-pole",
            &mut rng,
            &system,
            |q, qd| {
                let (s, c) = q[1].sin_cos();
                (
                    Matrix2::new(mc + mp, mp * l * c, mp * l * c, mp * l * l),
                    Matrix2::new(0.0, -mp * l * s * qd[1], 0.0, 0.0),
                    Vector2::new(0.0, -mp * g * l * s),
                    Vector2::zeros(),
                )
            },
            solve2,
        );
    }
}

#[test]
fn double_pendulum_absolute_angles() {
    // With a = m2 l1 l2 and S = sin(θ1 − θ2): M = [[(m1 + m2) l1², a cos(θ1 − θ2)], [a cos(θ1 − θ2), m2 l2²]],
    // C = [[0, a S θ̇2], [−a S θ̇1, 0]], g = [(m1 + m2) g l1 sin θ1, m2 g l2 sin θ2].
    let mut rng = Rng::new(4);
    for _ in 0..5 {
        let [m1, m2, l1, l2] = [0; 4].map(|_| rng.uniform(0.3, 2.0));
        let g = rng.uniform(1.0, 10.0);
        let system = DoublePendulumAbsolute { m1, m2, l1, l2, g };
        check(
            "double pendulum (absolute)",
            &mut rng,
            &system,
            |q, qd| {
                let a = m2 * l1 * l2;
                let (s, c) = (q[0] - q[1]).sin_cos();
                (
                    Matrix2::new((m1 + m2) * l1 * l1, a * c, a * c, m2 * l2 * l2),
                    Matrix2::new(0.0, a * s * qd[1], -a * s * qd[0], 0.0),
                    Vector2::new((m1 + m2) * g * l1 * q[0].sin(), m2 * g * l2 * q[1].sin()),
                    Vector2::zeros(),
                )
            },
            solve2,
        );
    }
}

#[test]
fn double_pendulum_relative_angles() {
    // With h = m2 l1 l2 sin θ2: M11 = (m1 + m2) l1² + m2 l2² + 2 m2 l1 l2 cos θ2, M12 = m2 l2² + m2 l1 l2 cos θ2,
    // M22 = m2 l2², C = [[−h θ̇2, −h (θ̇1 + θ̇2)], [h θ̇1, 0]],
    // g = [(m1 + m2) g l1 sin θ1 + m2 g l2 sin(θ1 + θ2), m2 g l2 sin(θ1 + θ2)].
    let mut rng = Rng::new(5);
    for _ in 0..5 {
        let [m1, m2, l1, l2] = [0; 4].map(|_| rng.uniform(0.3, 2.0));
        let g = rng.uniform(1.0, 10.0);
        let system = DoublePendulumRelative { m1, m2, l1, l2, g };
        check(
            "double pendulum (relative)",
            &mut rng,
            &system,
            |q, qd| {
                let (s2, c2) = q[1].sin_cos();
                let h = m2 * l1 * l2 * s2;
                let m11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c2;
                let m12 = m2 * l2 * l2 + m2 * l1 * l2 * c2;
                let s12 = (q[0] + q[1]).sin();
                (
                    Matrix2::new(m11, m12, m12, m2 * l2 * l2),
                    Matrix2::new(-h * qd[1], -h * (qd[0] + qd[1]), h * qd[0], 0.0),
                    Vector2::new((m1 + m2) * g * l1 * q[0].sin() + m2 * g * l2 * s12, m2 * g * l2 * s12),
                    Vector2::zeros(),
                )
            },
            solve2,
        );
    }
}
