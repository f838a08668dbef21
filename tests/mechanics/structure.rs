//! Structural properties of the derived dynamics at random states: M symmetric positive definite, Ṁ − 2C
//! skew-symmetric (Ṁ by finite differences), C q̇ consistent with C, and inverse dynamics inverting forward dynamics.

use crate::common;

use common::{Rng, assert_close};
use lagrange::error::DynamicsError;
use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector};

lagrangian! {
    /// A three-link planar chain with absolute angles and point masses at the link ends.
    pub struct Chain3 {
        coordinates: [a, b, c],
        parameters: [m1 = 1.0, m2 = 0.8, m3 = 0.6, l1 = 1.0, l2 = 0.7, l3 = 0.5, g = 9.81],
        let x1 = l1 * sin(a);
        let y1 = -l1 * cos(a);
        let x2 = x1 + l2 * sin(b);
        let y2 = y1 - l2 * cos(b);
        let x3 = x2 + l3 * sin(c);
        let y3 = y2 - l3 * cos(c);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2))
            + m3 / 2.0 * (dot(x3).powi(2) + dot(y3).powi(2)),
        potential: g * (m1 * y1 + m2 * y2 + m3 * y3),
        dissipation: 0.1 / 2.0 * (dot(a).powi(2) + dot(b).powi(2) + dot(c).powi(2)),
    }
}

lagrangian! {
    /// A cart carrying a double pendulum with relative angles: mixed prismatic and revolute coordinates.
    pub struct CartDoublePendulum {
        coordinates: [x, p, r],
        parameters: [mc = 2.0, m1 = 0.5, m2 = 0.4, l1 = 0.6, l2 = 0.5, g = 9.81],
        let x1 = x + l1 * sin(p);
        let y1 = l1 * cos(p);
        let x2 = x1 + l2 * sin(p + r);
        let y2 = y1 + l2 * cos(p + r);
        kinetic: mc / 2.0 * dot(x).powi(2) + m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2))
            + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

lagrangian! {
    /// A particle in a rotating plane: T has gyroscopic (degree 1) and centrifugal (degree 0) parts.
    pub struct RotatingFrame {
        coordinates: [x, y],
        parameters: [m = 1.2, w = 0.8, k = 2.0],
        kinetic: m / 2.0 * ((dot(x) - w * y).powi(2) + (dot(y) + w * x).powi(2)),
        potential: k / 2.0 * (x.powi(2) + y.powi(2)),
    }
}

fn check<S: Lagrangian<N, Scalar = f64>, const N: usize>(name: &str, system: &S, seed: u64) {
    let mut rng = Rng::new(seed);
    for _ in 0..30 {
        let q = rng.vector::<N>(-3.0, 3.0);
        let qd = rng.vector::<N>(-2.0, 2.0);
        let m = system.mass_matrix(&q);
        assert_eq!(m, m.transpose(), "{name}: M is symmetric exactly");
        // nalgebra's own Cholesky, not the runtime's, decides positive definiteness.
        assert!(nalgebra::linalg::Cholesky::new(m).is_some(), "{name}: M is not positive definite: {m}");

        // Ṁ along q̇ by central differences: truncation h²|M‴| ≈ 1e-12, rounding ε|M|/h ≈ 1e-10.
        let h = 1e-6;
        let m_dot: SMatrix<f64, N, N> =
            (system.mass_matrix(&(q + qd * h)) - system.mass_matrix(&(q - qd * h))) / (2.0 * h);
        let n = m_dot - system.coriolis_matrix(&q, &qd) * 2.0;
        let scale = m_dot.amax().max(1.0);
        assert!((n + n.transpose()).amax() / scale < 1e-8, "{name}: Ṁ − 2C is not skew-symmetric: {n}");

        let c = system.coriolis_matrix(&q, &qd);
        assert_close(&format!("{name} C q̇"), &system.coriolis_vector(&q, &qd), &(c * qd), 1e-12);

        let tau = rng.vector::<N>(-5.0, 5.0);
        let qdd = system.forward_dynamics(&q, &qd, &tau).expect("M is positive definite");
        assert_close(&format!("{name} inverse ∘ forward"), &system.inverse_dynamics(&q, &qd, &qdd), &tau, 1e-11);

        let (fused_m, bias) = system.mass_matrix_and_bias(&q, &qd);
        assert_close(&format!("{name} fused M"), &fused_m, &m, 1e-14);
        let separate: SVector<f64, N> = c * qd + system.gravity(&q) - system.dissipation_force(&q, &qd);
        assert_close(&format!("{name} fused bias"), &bias, &separate, 1e-12);
    }
}

#[test]
fn three_link_chain() {
    check("chain", &Chain3::new(), 21);
}

#[test]
fn cart_with_double_pendulum() {
    check("cart double pendulum", &CartDoublePendulum::new(), 22);
}

#[test]
fn rotating_frame_with_gyroscopic_terms() {
    check("rotating frame", &RotatingFrame::new(), 23);
}

#[test]
fn singular_mass_matrix_is_an_error_not_a_nan() {
    // With l1 = 0 the first link has no length: M loses rank and forward dynamics must say so.
    let system = Chain3 { l1: 0.0, ..Chain3::new() };
    let q = SVector::<f64, 3>::new(0.1, 0.2, 0.3);
    match system.forward_dynamics(&q, &SVector::zeros(), &SVector::zeros()) {
        Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot, coordinate, .. }) => {
            assert_eq!((pivot, coordinate), (0, "a"));
        }
        other => panic!("expected a singular mass matrix, got {other:?}"),
    }
    let nan = SVector::<f64, 3>::new(0.1, f64::NAN, 0.3);
    assert!(matches!(
        Chain3::new().forward_dynamics(&nan, &SVector::zeros(), &SVector::zeros()),
        Err(DynamicsError::NonFiniteInput { argument: "q", index: 1, .. })
    ));
}
