//! The derivative contract of the implicit symplectic methods, [`VariationalDerivatives`], and the Jacobians of the
//! canonical force it returns: what `lagrangian!` implements with exact symbolic derivatives, without std.
//!
//! The equations these derivatives enter, and the Newton matrix they make, are in the module documentation of
//! `integrate/canonical.rs`.

use nalgebra::{SMatrix, SVector};

use crate::integrate::differences::central_jacobian_infallible;
use crate::mechanics::hamilton::Hamiltonian;
use crate::scalar::Real;

/// The partial derivatives of the canonical force F = ∂L/∂q − ∂R/∂q̇ + Q at one point (q, q̇, t, u).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CanonicalForceJacobians<T: Real, const N: usize> {
    /// ∂F/∂q at fixed q̇, t and u.
    pub position: SMatrix<T, N, N>,
    /// ∂F/∂q̇ at fixed q, t and u.
    pub velocity: SMatrix<T, N, N>,
}

/// The derivatives the implicit symplectic methods need beyond [`Hamiltonian`]: ∂p/∂q of the momenta and the two
/// Jacobians of the canonical force. With ∂p/∂q̇ = M from [`Hamiltonian::momentum_map`] they make the Newton matrix
/// of every implicit step (see the module documentation of `integrate/canonical.rs`).
///
/// `lagrangian!` implements it for every system without constraints with the exact symbolic derivatives. Both
/// methods also have defaults by central finite differences of [`Hamiltonian::momenta`] and
/// [`Hamiltonian::canonical_force`] (steps ε^(1/3)·max(|xⱼ|, 1), relative error about ε^(2/3); see
/// [`central_jacobian`](super::differences::central_jacobian)), so a hand-written [`Hamiltonian`] system can use
/// the implicit methods with an empty implementation.
///
/// The default [`momentum_jacobian`](Self::momentum_jacobian) costs 2N evaluations of the momenta and the default
/// [`canonical_force_jacobians`](Self::canonical_force_jacobians) 4N evaluations of the canonical force. Exact
/// (symbolic) overrides make the Newton iterations converge quadratically instead of linearly with a contraction
/// of about ε^(2/3), and cost less.
pub trait VariationalDerivatives<const N: usize, const NX: usize, const NU: usize>: Hamiltonian<N, NX, NU> {
    /// ∂p/∂q at fixed q̇ (p = ∂L/∂q̇ = M(q, t) q̇ + a(q, t), so ∂p/∂q = ∂(M q̇)/∂q + ∂a/∂q).
    fn momentum_jacobian(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SMatrix<Self::Scalar, N, N> {
        central_jacobian_infallible(q, |q| self.momenta(t, q, qd))
    }

    /// ∂F/∂q and ∂F/∂q̇ of the canonical force F = [`canonical_force`](Hamiltonian::canonical_force), at fixed u.
    fn canonical_force_jacobians(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> CanonicalForceJacobians<Self::Scalar, N> {
        CanonicalForceJacobians {
            position: central_jacobian_infallible(q, |q| self.canonical_force(t, q, qd, u)),
            velocity: central_jacobian_infallible(qd, |qd| self.canonical_force(t, q, qd, u)),
        }
    }
}
