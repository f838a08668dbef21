//! Mechanical systems whose energies depend on time explicitly: the [`Lagrangian`] contract with `t` in every method.
//!
//! # Why a second trait
//!
//! [`TimeVaryingLagrangian`] has the methods of [`Lagrangian`], each with the time first. They stay two traits
//! rather than one with a time argument:
//!
//! - a time-invariant system's M(q), C(q, q̇) and g(q) take no `t` that they would have to ignore, so their calls
//!   read as the mathematics does and a `t` passed by mistake cannot look meaningful;
//! - `lagrangian!` implements exactly one of them, chosen by whether the declaration uses `t`;
//! - a blanket implementation of one for the other would make every method call ambiguous wherever both traits are
//!   imported, as they are by `lagrange::prelude`.
//!
//! Nothing is written twice for them: the integrators and the analysis take the [`FirstOrderSystem`] that both
//! kinds of system implement, and the one default method with a body, the checked Cholesky solve of
//! [`forward_dynamics`](TimeVaryingLagrangian::forward_dynamics), is shared with `Lagrangian`'s.
//!
//! [`Lagrangian`]: crate::Lagrangian
//! [`FirstOrderSystem`]: crate::FirstOrderSystem

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::mechanics::system::solve_forward_dynamics;
use crate::scalar::Real;

/// A mechanical system whose Lagrangian L(q, q̇, t) = T − V depends on time explicitly, with `N` coordinates.
///
/// `lagrangian!` implements this trait instead of [`Lagrangian`](crate::Lagrangian) when the kinetic energy, the
/// potential energy or the dissipation function uses `t` (a pendulum whose pivot is driven, a spring whose anchor
/// moves). The methods are those of `Lagrangian`, each taking the time first. The equations of motion gain the term
/// ∂²L/∂q̇∂t, the explicit time rate of the momenta p = ∂L/∂q̇:
///
/// ```text
/// M(q, t) q̈ + C(q, q̇, t) q̇ + ∂²L/∂q̇∂t + g(q, t) + ∂R/∂q̇ = τ
/// ```
///
/// With T = ½ q̇ᵀM q̇ + a·q̇ + T₀, that term is ∂M/∂t q̇ + ∂a/∂t; it is part of the bias force and of
/// [`explicit_momentum_rate`](Self::explicit_momentum_rate), not of C, so that Ṁ − 2C (with Ṁ the change of M
/// along q̇ at fixed t) stays skew-symmetric. The energy function h = T₂ − T₀ + V is not conserved:
/// dh/dt = −∂L/∂t along unforced, undamped motions.
pub trait TimeVaryingLagrangian<const N: usize> {
    /// The scalar type of time, coordinates, velocities and parameters.
    type Scalar: Real;

    /// The names of the generalized coordinates, in declaration order.
    const COORDINATES: [&'static str; N];

    /// The mass matrix M(q, t), symmetric.
    fn mass_matrix(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>) -> SMatrix<Self::Scalar, N, N>;

    /// The Coriolis matrix C(q, q̇, t), from the Christoffel symbols of M and the gyroscopic terms.
    fn coriolis_matrix(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SMatrix<Self::Scalar, N, N>;

    /// C(q, q̇, t) q̇, computed directly.
    fn coriolis_vector(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N>;

    /// ∂²L/∂q̇∂t, the explicit time rate of the momenta: ∂M/∂t q̇ + ∂a/∂t.
    fn explicit_momentum_rate(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N>;

    /// The generalized potential force g(q, t) = ∂(V − T₀)/∂q.
    fn gravity(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>) -> SVector<Self::Scalar, N>;

    /// The Rayleigh dissipation function R(q, q̇, t).
    fn dissipation_function(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> Self::Scalar;

    /// The generalized dissipative force −∂R/∂q̇.
    fn dissipation_force(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N>;

    /// The kinetic energy T(q, q̇, t).
    fn kinetic_energy(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> Self::Scalar;

    /// The potential energy V(q, t).
    fn potential_energy(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>) -> Self::Scalar;

    /// The total mechanical energy T + V.
    fn total_energy(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> Self::Scalar {
        self.kinetic_energy(t, q, qd) + self.potential_energy(t, q)
    }

    /// The energy function h = T₂ − T₀ + V, which changes at the rate −∂L/∂t.
    fn energy_function(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> Self::Scalar;

    /// The mass matrix and the bias force b = C q̇ + ∂²L/∂q̇∂t + g + ∂R/∂q̇, from one fused evaluation.
    fn mass_matrix_and_bias(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> (SMatrix<Self::Scalar, N, N>, SVector<Self::Scalar, N>);

    /// Forward dynamics: solves M q̈ = τ − b for q̈.
    ///
    /// # Errors
    /// As [`Lagrangian::forward_dynamics`](crate::Lagrangian::forward_dynamics).
    fn forward_dynamics(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        tau: &SVector<Self::Scalar, N>,
    ) -> Result<SVector<Self::Scalar, N>, DynamicsError> {
        solve_forward_dynamics(&Self::COORDINATES, q, qd, tau, || self.mass_matrix_and_bias(t, q, qd))
    }

    /// Inverse dynamics: the generalized forces τ = M q̈ + b that produce `qdd`.
    fn inverse_dynamics(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        qdd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N> {
        let (m, bias) = self.mass_matrix_and_bias(t, q, qd);
        m * qdd + bias
    }
}
