//! Linear control design on a linearisation: its zero-order-hold discretisation and the infinite-horizon discrete
//! linear-quadratic regulator.
//!
//! Everything here is `f64` and allocates freely (a matrix exponential, a Riccati iteration): this is design work,
//! done once, not a hot path. The linearisation comes from [`Linearize::linearize`](crate::linearize::Linearize::linearize)
//! or [`Equilibrium::linearization`](crate::linearize::Equilibrium::linearization).

use nalgebra::{DMatrix, SMatrix};

use crate::error::SolveError;
use crate::mechanics::linearize::Linearization;

/// The zero-order-hold discretisation of a linearisation with sampling time `dt`: x₊ = A_d x + B_d u with
/// A_d = e^(A dt) and B_d = ∫₀^dt e^(A s) ds B, both read off the exponential of [[A, B], [0, 0]] dt.
///
/// The exponential is computed by scaling and squaring of a 20-term Taylor series, in `f64`.
#[must_use]
pub fn discretize<const NX: usize, const NU: usize>(
    linearization: &Linearization<f64, NX, NU>,
    dt: f64,
) -> (SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>) {
    let size = NX + NU;
    let mut m = DMatrix::<f64>::zeros(size, size);
    m.view_mut((0, 0), (NX, NX)).copy_from(&(linearization.a * dt));
    m.view_mut((0, NX), (NX, NU)).copy_from(&(linearization.b * dt));
    // Scale so that the series converges fast, ‖M / 2^s‖ ≤ 1/2, then square s times.
    let norm = m.abs().row_sum().max();
    let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scaled = m / 2f64.powi(squarings);
    let mut exponential = DMatrix::<f64>::identity(size, size);
    let mut term = DMatrix::<f64>::identity(size, size);
    for k in 1..=20 {
        term = &term * &scaled / f64::from(k);
        exponential += &term;
    }
    for _ in 0..squarings {
        exponential = &exponential * &exponential;
    }
    let ad = SMatrix::<f64, NX, NX>::from_fn(|i, j| exponential[(i, j)]);
    let bd = SMatrix::<f64, NX, NU>::from_fn(|i, j| exponential[(i, NX + j)]);
    (ad, bd)
}

/// The infinite-horizon discrete linear-quadratic regulator: the gain K of u = −K x minimising
/// Σ xᵀQx + uᵀRu subject to x₊ = A x + B u, and the cost matrix P of the discrete algebraic Riccati equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<const NX: usize, const NU: usize> {
    /// The feedback gain K = (R + BᵀPB)⁻¹ BᵀPA.
    pub gain: SMatrix<f64, NU, NX>,
    /// The solution P of P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA.
    pub cost: SMatrix<f64, NX, NX>,
    /// The Riccati iterations it took.
    pub iterations: usize,
}

/// Solves the discrete algebraic Riccati equation by its fixed-point iteration P ← Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹
/// BᵀPA from P = Q, the value iteration of dynamic programming, until a step changes P by at most 10⁻¹² of its
/// norm; it converges when (A, B) is stabilisable and (A, Q^½) detectable.
///
/// # Errors
/// [`SolveError::Singular`] when R + BᵀPB is not invertible, [`SolveError::NotConverged`] after `max_iterations`.
pub fn discrete_lqr<const NX: usize, const NU: usize>(
    a: &SMatrix<f64, NX, NX>,
    b: &SMatrix<f64, NX, NU>,
    q: &SMatrix<f64, NX, NX>,
    r: &SMatrix<f64, NU, NU>,
    max_iterations: usize,
) -> Result<Lqr<NX, NU>, SolveError> {
    let mut p = *q;
    for iteration in 1..=max_iterations {
        let inner = (r + b.transpose() * p * b).try_inverse().ok_or(SolveError::Singular { iteration })?;
        let gain = inner * b.transpose() * p * a;
        let next = q + a.transpose() * p * a - a.transpose() * p * b * gain;
        // Symmetrise against the drift of rounding, which the iteration would otherwise accumulate.
        let next = (next + next.transpose()) * 0.5;
        let change = (next - p).norm();
        p = next;
        if !change.is_finite() {
            return Err(SolveError::Singular { iteration });
        }
        if change <= 1e-12 * p.norm() {
            let inner = (r + b.transpose() * p * b).try_inverse().ok_or(SolveError::Singular { iteration })?;
            return Ok(Lqr { gain: inner * b.transpose() * p * a, cost: p, iterations: iteration });
        }
    }
    Err(SolveError::NotConverged { iterations: max_iterations, residual: f64::NAN })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Matrix2x1};

    /// ẋ = a x + b u held for dt: A_d = e^(a dt) and B_d = (e^(a dt) − 1) b / a.
    #[test]
    fn zero_order_hold_of_a_scalar_system() {
        let (a, b, dt) = (-0.7, 2.0, 0.3);
        let lin = Linearization { a: Matrix1::new(a), b: Matrix1::new(b) };
        let (ad, bd) = discretize(&lin, dt);
        assert!((ad[0] - (a * dt).exp()).abs() < 1e-15);
        assert!((bd[0] - ((a * dt).exp() - 1.0) * b / a).abs() < 1e-15);
        // A double integrator: A_d = [[1, dt], [0, 1]], B_d = (dt²/2, dt), exactly.
        let lin = Linearization { a: Matrix2::new(0.0, 1.0, 0.0, 0.0), b: Matrix2x1::new(0.0, 1.0) };
        let (ad, bd) = discretize(&lin, 0.5);
        assert!((ad - Matrix2::new(1.0, 0.5, 0.0, 1.0)).norm() < 1e-15);
        assert!((bd - Matrix2x1::new(0.125, 0.5)).norm() < 1e-15);
    }

    /// The scalar Riccati equation p = q + a²p − a²b²p²/(r + b²p) is the quadratic
    /// b²p² + (r − a²r − qb²) p − qr = 0, whose positive root is the cost; the gain is abp/(r + b²p).

    #[test]
    fn scalar_riccati_by_hand() {
        let (a, b, q, r) = (1.2, 0.5, 2.0, 0.3);
        let lqr = discrete_lqr(&Matrix1::new(a), &Matrix1::new(b), &Matrix1::new(q), &Matrix1::new(r), 10_000).unwrap();
        let (qa, qb, qc) = (b * b, r - a * a * r - q * b * b, -q * r);
        let p = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        assert!((lqr.cost[0] - p).abs() < 1e-10 * p, "{} vs {p}", lqr.cost[0]);
        assert!((lqr.gain[0] - a * b * p / (r + b * b * p)).abs() < 1e-10);
        // The unstable open loop a = 1.2 is stabilised: |a − b k| < 1.
        assert!((a - b * lqr.gain[0]).abs() < 1.0);
    }
}
