//! The dynamics of a multibody system whose configuration and velocity differ in size (a floating base, ball
//! joints): the mass matrix, the bias, gravity, energies, forward and inverse dynamics over (q, v).
//!
//! The equations of motion are M(q) v̇ + C(q, v) v + g(q) = τ, with v̇ the time derivative of the velocity's
//! components (for a free flyer, of its twist in its own frame) and τ the generalized forces dual to v (for a free
//! flyer, a wrench on the base in its own frame, zero for an unactuated base). `robot!` with `base: floating`
//! implements it from the recursive algorithms.

use nalgebra::{SMatrix, SVector};

pub use super::configuration::{ConfigurationError, ConfigurationSpace, JointSpace};
pub use super::contacts::{ContactAcceleration, ContactImpulse, ContactSet, ContactViolation, PointContacts};
use crate::error::DynamicsError;
use crate::linalg;
use crate::scalar::Real;

/// A multibody system of `NQ` configuration coordinates and `NV` velocities.
///
/// Quaternions in q are read as the rotation of q/|q| by every function (see [`ConfigurationSpace`]); the
/// velocities' names are [`VELOCITIES`](Self::VELOCITIES) and the coordinates' [`CONFIGURATION`](Self::CONFIGURATION).
pub trait Multibody<const NQ: usize, const NV: usize>: ConfigurationSpace<NQ, NV> {
    /// The scalar type.
    type Scalar: Real;

    /// The names of q's components, such as `root_x` … `root_qw` then the joints.
    const CONFIGURATION: [&'static str; NQ];

    /// The names of v's components, such as `root_vx` … `root_wz` then the joints.
    const VELOCITIES: [&'static str; NV];

    /// M(q), symmetric positive definite.
    fn mass_matrix(&self, q: &SVector<Self::Scalar, NQ>) -> SMatrix<Self::Scalar, NV, NV>;

    /// C(q, v) v, the Coriolis and centrifugal forces.
    fn coriolis_vector(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
    ) -> SVector<Self::Scalar, NV>;

    /// g(q), the generalized gravity force.
    fn gravity(&self, q: &SVector<Self::Scalar, NQ>) -> SVector<Self::Scalar, NV>;

    /// The kinetic energy ½ vᵀ M(q) v.
    fn kinetic_energy(&self, q: &SVector<Self::Scalar, NQ>, v: &SVector<Self::Scalar, NV>) -> Self::Scalar;

    /// The potential energy V(q), zero at the world origin as Pinocchio's.
    fn potential_energy(&self, q: &SVector<Self::Scalar, NQ>) -> Self::Scalar;

    /// T + V.
    fn total_energy(&self, q: &SVector<Self::Scalar, NQ>, v: &SVector<Self::Scalar, NV>) -> Self::Scalar {
        self.kinetic_energy(q, v) + self.potential_energy(q)
    }

    /// M(q) and the bias b = C(q, v) v + g(q) (+ the joints' damping), from one fused evaluation; b is Pinocchio's
    /// `nonLinearEffects`.
    fn mass_matrix_and_bias(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
    ) -> (SMatrix<Self::Scalar, NV, NV>, SVector<Self::Scalar, NV>);

    /// Forward dynamics: v̇ solving M(q) v̇ = τ − b(q, v), by a Cholesky factorization.
    ///
    /// # Errors
    /// [`DynamicsError::NonFiniteInput`] when an argument is not finite,
    /// [`DynamicsError::MassMatrixNotPositiveDefinite`] naming the velocity of the failing pivot, and
    /// [`DynamicsError::NonFiniteOutput`] when the result overflows (a zero quaternion).
    fn forward_dynamics(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
        tau: &SVector<Self::Scalar, NV>,
    ) -> Result<SVector<Self::Scalar, NV>, DynamicsError> {
        linalg::check_finite("q", q)?;
        linalg::check_finite("v", v)?;
        linalg::check_finite("tau", tau)?;
        let (m, bias) = self.mass_matrix_and_bias(q, v);
        let a = linalg::cholesky_solve(&m, &(tau - bias)).map_err(|e| e.into_error(&Self::VELOCITIES))?;
        linalg::check_output(&a)?;
        Ok(a)
    }

    /// Inverse dynamics: τ = M(q) v̇ + b(q, v), by the recursive Newton-Euler algorithm where generated.
    fn inverse_dynamics(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
        a: &SVector<Self::Scalar, NV>,
    ) -> SVector<Self::Scalar, NV> {
        let (m, bias) = self.mass_matrix_and_bias(q, v);
        m * a + bias
    }
}
