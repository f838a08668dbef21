//! lagrange against symplex 0.57, side by side: the systems of both, and symplex's forward dynamics written as a
//! symplex user writes it on top of its generated M and C q̇ + g.
//!
//! `build.rs` derives the double pendulum and the planar chains n = 2..10 with symplex (parameters as function
//! arguments in the modules `*_symbols`, folded into literals in `*_numbers`) and declares the same systems for
//! lagrange (`planar_chain!` with the parameters as fields, and `lagrangian!` with the numbers written into T and
//! V). `tests/agreement.rs` checks one against the other; `benches/side_by_side.rs` times them.

use nalgebra::{SMatrix, SVector, Vector2};

pub mod numbers;

/// symplex's generated code, one module per system and variant, each with its `System`.
pub mod symplex_generated {
    include!(concat!(env!("OUT_DIR"), "/symplex_generated.rs"));
}

/// lagrange's declarations of the chains (parameters as fields, constructors `chainNN(&p)`) and of the systems with
/// their numbers written into T and V.
pub mod lagrange_systems {
    #![allow(missing_docs)]
    include!(concat!(env!("OUT_DIR"), "/lagrange_declarations.rs"));
}

/// The double pendulum of lagrange's own tests and benches, the parameters as fields.
#[path = "../../../tests/common/systems.rs"]
pub mod lagrange_common;

/// The careful hand-written double pendulum of lagrange's benches.
#[path = "../../support/handwritten.rs"]
pub mod handwritten;

/// symplex's generated functions of one system behind one interface: as emitted (row-major arrays) and adapted to
/// nalgebra.
pub trait SymplexSystem<const N: usize> {
    /// The array of an N × N matrix, row by row, as symplex returns it.
    type Square;
    /// The array of an N-vector.
    type Column;
    /// M(q) as emitted.
    fn mass_raw(&self, q: &SVector<f64, N>) -> Self::Square;
    /// C(q, q̇) as emitted.
    fn coriolis_raw(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Self::Square;
    /// g(q) as emitted.
    fn gravity_raw(&self, q: &SVector<f64, N>) -> Self::Column;
    /// C(q, q̇) q̇ + g(q) as emitted.
    fn bias_raw(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> Self::Column;
    /// M(q) as a matrix.
    fn mass(&self, q: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    /// C(q, q̇) as a matrix.
    fn coriolis(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SMatrix<f64, N, N>;
    /// g(q) as a vector.
    fn gravity(&self, q: &SVector<f64, N>) -> SVector<f64, N>;
    /// C(q, q̇) q̇ + g(q) as a vector.
    fn bias(&self, q: &SVector<f64, N>, qd: &SVector<f64, N>) -> SVector<f64, N>;
}

/// Forward dynamics of a two-coordinate symplex system: its M and C q̇ + g, then the 2 × 2 system by Cramer's rule
/// with the determinant test of the hand-written version (`None` for a mass matrix singular to working precision).
#[inline]
pub fn forward_dynamics_cramer<S: SymplexSystem<2>>(
    system: &S,
    q: &Vector2<f64>,
    qd: &Vector2<f64>,
    tau: &Vector2<f64>,
) -> Option<Vector2<f64>> {
    let m = system.mass(q);
    let r = tau - system.bias(q, qd);
    let (m11, m12, m22) = (m[(0, 0)], m[(0, 1)], m[(1, 1)]);
    let det = m11 * m22 - m12 * m12;
    if det.partial_cmp(&(8.0 * f64::EPSILON * m11 * m22)) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    let inverse = 1.0 / det;
    Some(Vector2::new((r[0] * m22 - m12 * r[1]) * inverse, (m11 * r[1] - m12 * r[0]) * inverse))
}

/// Forward dynamics of a symplex system: its M and C q̇ + g, then nalgebra's Cholesky (`None` when M is not
/// positive definite).
#[inline]
pub fn forward_dynamics_cholesky<S: SymplexSystem<N>, const N: usize>(
    system: &S,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Option<SVector<f64, N>> {
    let m = system.mass(q);
    let r = tau - system.bias(q, qd);
    m.cholesky().map(|c| c.solve(&r))
}

/// The parameters `[m1…mn, l1…ln, g]` of the folded variant, as numbers.
#[must_use]
pub fn folded_parameters<const P: usize>() -> [f64; P] {
    let n = (P - 1) / 2;
    std::array::from_fn(|k| {
        if k < n {
            numbers::mass_hundredths(k + 1) as f64 / 100.0
        } else if k < 2 * n {
            numbers::length_hundredths(k - n + 1) as f64 / 100.0
        } else {
            numbers::GRAVITY_HUNDREDTHS as f64 / 100.0
        }
    })
}
