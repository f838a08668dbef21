//! The sizes that used to break the build, built in the default dev profile (CI builds them again with full debug
//! information, a user's default, beside the workspace's line tables) and checked against models that share no code
//! with the generated one: a planar chain of 30 links against the recursive Newton-Euler oracle, and an arm of 12
//! uniform rods (relative angles, the rods' centres in `let`s, the m l²/24 rotational terms) against its mass matrix
//! and gravity written from the rods' Jacobians.

use crate::common;

use common::{Rng, rel_diff};
use lagrange::nalgebra::{SMatrix, SVector};
use lagrange::prelude::*;
use lagrange_test_support::PlanarChain;

lagrange::planar_chain! { pub struct Chain30 { links: 30 } }

lagrangian! {
    /// Twelve uniform rods of mass `m` and length `l`; `q2…q12` are relative angles.
    pub struct RodArm12 {
        coordinates: [q1, q2, q3, q4, q5, q6, q7, q8, q9, q10, q11, q12],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let a1 = q1;
        let a2 = q1 + q2;
        let a3 = q1 + q2 + q3;
        let a4 = q1 + q2 + q3 + q4;
        let a5 = q1 + q2 + q3 + q4 + q5;
        let a6 = q1 + q2 + q3 + q4 + q5 + q6;
        let a7 = q1 + q2 + q3 + q4 + q5 + q6 + q7;
        let a8 = q1 + q2 + q3 + q4 + q5 + q6 + q7 + q8;
        let a9 = q1 + q2 + q3 + q4 + q5 + q6 + q7 + q8 + q9;
        let a10 = q1 + q2 + q3 + q4 + q5 + q6 + q7 + q8 + q9 + q10;
        let a11 = q1 + q2 + q3 + q4 + q5 + q6 + q7 + q8 + q9 + q10 + q11;
        let a12 = q1 + q2 + q3 + q4 + q5 + q6 + q7 + q8 + q9 + q10 + q11 + q12;
        let x1 = l / 2.0 * sin(a1);
        let y1 = -(l / 2.0 * cos(a1));
        let x2 = l * sin(a1) + l / 2.0 * sin(a2);
        let y2 = -(l * cos(a1) + l / 2.0 * cos(a2));
        let x3 = l * sin(a1) + l * sin(a2) + l / 2.0 * sin(a3);
        let y3 = -(l * cos(a1) + l * cos(a2) + l / 2.0 * cos(a3));
        let x4 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l / 2.0 * sin(a4);
        let y4 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l / 2.0 * cos(a4));
        let x5 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l / 2.0 * sin(a5);
        let y5 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l / 2.0 * cos(a5));
        let x6 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l / 2.0 * sin(a6);
        let y6 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l / 2.0 * cos(a6));
        let x7 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l * sin(a6) + l / 2.0 * sin(a7);
        let y7 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l * cos(a6) + l / 2.0 * cos(a7));
        let x8 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l * sin(a6) + l * sin(a7) + l / 2.0 * sin(a8);
        let y8 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l * cos(a6) + l * cos(a7) + l / 2.0 * cos(a8));
        let x9 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l * sin(a6) + l * sin(a7) + l * sin(a8) + l / 2.0 * sin(a9);
        let y9 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l * cos(a6) + l * cos(a7) + l * cos(a8) + l / 2.0 * cos(a9));
        let x10 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l * sin(a6) + l * sin(a7) + l * sin(a8) + l * sin(a9) + l / 2.0 * sin(a10);
        let y10 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l * cos(a6) + l * cos(a7) + l * cos(a8) + l * cos(a9) + l / 2.0 * cos(a10));
        let x11 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l * sin(a6) + l * sin(a7) + l * sin(a8) + l * sin(a9) + l * sin(a10) + l / 2.0 * sin(a11);
        let y11 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l * cos(a6) + l * cos(a7) + l * cos(a8) + l * cos(a9) + l * cos(a10) + l / 2.0 * cos(a11));
        let x12 = l * sin(a1) + l * sin(a2) + l * sin(a3) + l * sin(a4) + l * sin(a5) + l * sin(a6) + l * sin(a7) + l * sin(a8) + l * sin(a9) + l * sin(a10) + l * sin(a11) + l / 2.0 * sin(a12);
        let y12 = -(l * cos(a1) + l * cos(a2) + l * cos(a3) + l * cos(a4) + l * cos(a5) + l * cos(a6) + l * cos(a7) + l * cos(a8) + l * cos(a9) + l * cos(a10) + l * cos(a11) + l / 2.0 * cos(a12));
        kinetic: m / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2) + dot(x2).powi(2) + dot(y2).powi(2) + dot(x3).powi(2) + dot(y3).powi(2) + dot(x4).powi(2) + dot(y4).powi(2) + dot(x5).powi(2) + dot(y5).powi(2) + dot(x6).powi(2) + dot(y6).powi(2) + dot(x7).powi(2) + dot(y7).powi(2) + dot(x8).powi(2) + dot(y8).powi(2) + dot(x9).powi(2) + dot(y9).powi(2) + dot(x10).powi(2) + dot(y10).powi(2) + dot(x11).powi(2) + dot(y11).powi(2) + dot(x12).powi(2) + dot(y12).powi(2))
            + m * l.powi(2) / 24.0 * (dot(a1).powi(2) + dot(a2).powi(2) + dot(a3).powi(2) + dot(a4).powi(2) + dot(a5).powi(2) + dot(a6).powi(2) + dot(a7).powi(2) + dot(a8).powi(2) + dot(a9).powi(2) + dot(a10).powi(2) + dot(a11).powi(2) + dot(a12).powi(2)),
        potential: m * g * (y1 + y2 + y3 + y4 + y5 + y6 + y7 + y8 + y9 + y10 + y11 + y12),
    }
}

#[test]
fn a_thirty_link_chain_matches_newton_euler() {
    let chain = Chain30::new();
    let oracle = PlanarChain::<f64, 30>::new([1.0; 30], [1.0; 30], 9.81);
    let mut rng = Rng::new(30);
    for _ in 0..3 {
        let q: SVector<f64, 30> = rng.vector(-1.0, 1.0);
        let qd: SVector<f64, 30> = rng.vector(-1.0, 1.0);
        let qdd: SVector<f64, 30> = rng.vector(-1.0, 1.0);
        assert!(rel_diff(&chain.mass_matrix(&q), &oracle.mass_matrix(&q)) < 1e-11);
        assert!(rel_diff(&chain.gravity(&q), &oracle.gravity(&q)) < 1e-11);
        let tau = chain.inverse_dynamics(&q, &qd, &qdd);
        assert!(rel_diff(&tau, &oracle.inverse_dynamics(&q, &qd, &qdd)) < 1e-10);
        // Forward dynamics undoes inverse dynamics, to the conditioning of M.
        let back = chain.forward_dynamics(&q, &qd, &tau).expect("a chain with unit masses is regular");
        assert!(rel_diff(&back, &qdd) < 1e-6, "{}", rel_diff(&back, &qdd));
    }
}

/// M and g of the rod arm from its rods' Jacobians: rod i's centre has ∂x/∂q_k = Σ_(j=k..i) c_j cos a_j and
/// ∂y/∂q_k = Σ_(j=k..i) c_j sin a_j with c_j = l for j < i and l/2 for j = i, and its angle a_i = q_1 + … + q_i has
/// ∂a_i/∂q_k = 1 for k ≤ i; M = Σ m (JxᵀJx + JyᵀJy) + m l²/12 JaᵀJa and g_k = m g Σ_i ∂y_i/∂q_k.
fn rod_arm_oracle(m: f64, l: f64, g: f64, q: &SVector<f64, 12>) -> (SMatrix<f64, 12, 12>, SVector<f64, 12>) {
    let mut a = [0.0; 12];
    let mut sum = 0.0;
    for i in 0..12 {
        sum += q[i];
        a[i] = sum;
    }
    let mut mass = SMatrix::<f64, 12, 12>::zeros();
    let mut gravity = SVector::<f64, 12>::zeros();
    for i in 0..12 {
        let mut jx = SVector::<f64, 12>::zeros();
        let mut jy = SVector::<f64, 12>::zeros();
        let mut ja = SVector::<f64, 12>::zeros();
        for k in 0..=i {
            for j in k..=i {
                let c = if j < i { l } else { l / 2.0 };
                jx[k] += c * a[j].cos();
                jy[k] += c * a[j].sin();
            }
            ja[k] = 1.0;
        }
        mass += m * (jx * jx.transpose() + jy * jy.transpose()) + m * l * l / 12.0 * ja * ja.transpose();
        gravity += m * g * jy;
    }
    (mass, gravity)
}

#[test]
fn a_twelve_rod_arm_matches_its_jacobians() {
    let arm = RodArm12 { m: 1.3, l: 0.7, g: 9.81 };
    let mut rng = Rng::new(12);
    for _ in 0..5 {
        let q: SVector<f64, 12> = rng.vector(-std::f64::consts::PI, std::f64::consts::PI);
        let (mass, gravity) = rod_arm_oracle(arm.m, arm.l, arm.g, &q);
        assert!(rel_diff(&arm.mass_matrix(&q), &mass) < 1e-12, "{}", rel_diff(&arm.mass_matrix(&q), &mass));
        assert!(rel_diff(&arm.gravity(&q), &gravity) < 1e-12, "{}", rel_diff(&arm.gravity(&q), &gravity));
    }
    // Straight down the arm is one rod of mass 12 m and length 12 l about the shoulder.
    let straight = arm.mass_matrix(&SVector::zeros())[(0, 0)];
    assert!((straight - 12.0 * arm.m * (12.0 * arm.l).powi(2) / 3.0).abs() < 1e-10);
}
