//! The double pendulum with absolute angles written by hand, the way a careful person writes it: each sine and
//! cosine computed once, cos(q1 − q2) and sin(q1 − q2) by the angle-difference formulas, and the 2x2 system solved
//! in closed form by Cramer's rule after a determinant test. The benchmark's reference; `tests/mechanics/handwritten_reference.rs` checks it against generated code.

#![allow(dead_code, unreachable_pub, missing_docs)]

use lagrange::nalgebra::{Matrix2, Vector2};

/// The parameters: masses and lengths of the two links and gravity.
#[derive(Clone, Copy, Debug)]
pub struct Params {
    pub m1: f64,
    pub m2: f64,
    pub l1: f64,
    pub l2: f64,
    pub g: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { m1: 1.0, m2: 1.0, l1: 1.0, l2: 1.0, g: 9.81 }
    }
}

/// M(q), C(q, q̇) and g(q) of the absolute-angle double pendulum.
#[inline]
pub fn mass_matrix(p: &Params, q: &Vector2<f64>) -> Matrix2<f64> {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let c12 = c1 * c2 + s1 * s2;
    let m12 = p.m2 * p.l1 * p.l2 * c12;
    Matrix2::new((p.m1 + p.m2) * p.l1 * p.l1, m12, m12, p.m2 * p.l2 * p.l2)
}

/// The Coriolis matrix C = [[0, a S q̇2], [−a S q̇1, 0]] with a = m2 l1 l2 and S = sin(q1 − q2).
#[inline]
pub fn coriolis_matrix(p: &Params, q: &Vector2<f64>, qd: &Vector2<f64>) -> Matrix2<f64> {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let a = p.m2 * p.l1 * p.l2 * (s1 * c2 - c1 * s2);
    Matrix2::new(0.0, a * qd[1], -a * qd[0], 0.0)
}

/// The gravity vector [(m1 + m2) g l1 sin q1, m2 g l2 sin q2].
#[inline]
pub fn gravity(p: &Params, q: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new((p.m1 + p.m2) * p.g * p.l1 * q[0].sin(), p.m2 * p.g * p.l2 * q[1].sin())
}

/// Forward dynamics as a careful engineer writes it: each sine and cosine once, the 2x2 system by Cramer's rule
/// with one division, and a determinant test, so that a mass matrix singular to working precision (or a NaN, which
/// fails the comparison) is `None` rather than a quotient of garbage. The benchmark's bar for generated code.
#[inline]
pub fn forward_dynamics_checked(
    p: &Params,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    tau: &Vector2<f64>,
) -> Option<Vector2<f64>> {
    forward_dynamics_checked_with(p, q, qd, tau, f64::sin_cos)
}

/// [`forward_dynamics_checked`] with libm's `sincos`, the routine generated code calls for `f64`, instead of std's
/// (glibc's): the same arithmetic with the same trigonometry, so that a comparison with generated code measures the
/// emitted code alone.
#[inline]
pub fn forward_dynamics_checked_libm(
    p: &Params,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    tau: &Vector2<f64>,
) -> Option<Vector2<f64>> {
    forward_dynamics_checked_with(p, q, qd, tau, libm::sincos)
}

#[inline(always)]
fn forward_dynamics_checked_with(
    p: &Params,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    tau: &Vector2<f64>,
    sin_cos: impl Fn(f64) -> (f64, f64),
) -> Option<Vector2<f64>> {
    let (s1, c1) = sin_cos(q[0]);
    let (s2, c2) = sin_cos(q[1]);
    let c12 = c1 * c2 + s1 * s2;
    let s12 = s1 * c2 - c1 * s2;
    let a = p.m2 * p.l1 * p.l2;
    let m11 = (p.m1 + p.m2) * p.l1 * p.l1;
    let m12 = a * c12;
    let m22 = p.m2 * p.l2 * p.l2;
    let r1 = tau[0] - (a * s12 * qd[1] * qd[1] + (p.m1 + p.m2) * p.g * p.l1 * s1);
    let r2 = tau[1] - (-a * s12 * qd[0] * qd[0] + p.m2 * p.g * p.l2 * s2);
    let det = m11 * m22 - m12 * m12;
    // The same relative resolution as the generated pivot tests, 4·N·ε of m11 m22; a NaN determinant fails too.
    if det.partial_cmp(&(8.0 * f64::EPSILON * m11 * m22)) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let inverse = 1.0 / det;
    Some(Vector2::new((r1 * m22 - m12 * r2) * inverse, (m11 * r2 - m12 * r1) * inverse))
}

/// [`forward_dynamics_checked`] with a singular mass matrix as NaN, for comparisons that want a plain vector.
#[inline]
pub fn forward_dynamics(p: &Params, q: &Vector2<f64>, qd: &Vector2<f64>, tau: &Vector2<f64>) -> Vector2<f64> {
    forward_dynamics_checked(p, q, qd, tau).unwrap_or_else(|| Vector2::repeat(f64::NAN))
}

/// Forward dynamics with M and the bias written by hand and the solve left to nalgebra's Cholesky.
#[inline]
pub fn forward_dynamics_nalgebra(p: &Params, q: &Vector2<f64>, qd: &Vector2<f64>, tau: &Vector2<f64>) -> Vector2<f64> {
    let (s1, c1) = q[0].sin_cos();
    let (s2, c2) = q[1].sin_cos();
    let c12 = c1 * c2 + s1 * s2;
    let s12 = s1 * c2 - c1 * s2;
    let a = p.m2 * p.l1 * p.l2;
    let m = Matrix2::new((p.m1 + p.m2) * p.l1 * p.l1, a * c12, a * c12, p.m2 * p.l2 * p.l2);
    let b = Vector2::new(
        a * s12 * qd[1] * qd[1] + (p.m1 + p.m2) * p.g * p.l1 * s1,
        -a * s12 * qd[0] * qd[0] + p.m2 * p.g * p.l2 * s2,
    );
    m.cholesky().map_or_else(Vector2::zeros, |c| c.solve(&(tau - b)))
}
