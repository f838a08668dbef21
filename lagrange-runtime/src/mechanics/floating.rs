//! The trait of a multibody system whose configuration and velocity differ in size (a floating base, ball
//! joints): the mass matrix, the bias, gravity, energies, forward and inverse dynamics over (q, v).
//!
//! The equations of motion are M(q) v̇ + C(q, v) v + g(q) = τ, with v̇ the time derivative of the velocity's
//! components (for a free flyer, of its twist in its own frame) and τ the generalized forces dual to v (for a free
//! flyer, a wrench on the base in its own frame, zero for an unactuated base). `robot!` with `base: floating`
//! implements it from the recursive algorithms.

use nalgebra::{SMatrix, SVector};

use super::configuration::ConfigurationSpace;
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

/// The linearisation of a multibody system's dynamics in the tangent space at (q, v, τ): with the configuration
/// written q ⊞ δ in the chart of q (δ ∈ ℝ^NV, see `LieGroupRk4`), the state (δ, v) moves by
/// d/dt δ = ρ(δ, v) and d/dt v = v̇(q ⊞ δ, v, τ), and these are the blocks of its Jacobian at δ = 0. About a rest
/// point (v = 0) ∂ρ/∂δ = 0 and ∂ρ/∂v = diag(R, I) (a free flyer's δp is in world axes, its linear velocity in its
/// own frame R), so the linearisation is the familiar [[0, diag(R, I)], [∂v̇/∂δ, ∂v̇/∂v]].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TangentJacobians<const NV: usize> {
    /// ∂ρ/∂δ.
    pub rate_position: SMatrix<f64, NV, NV>,
    /// ∂ρ/∂v.
    pub rate_velocity: SMatrix<f64, NV, NV>,
    /// ∂v̇/∂δ.
    pub acceleration_position: SMatrix<f64, NV, NV>,
    /// ∂v̇/∂v.
    pub acceleration_velocity: SMatrix<f64, NV, NV>,
    /// ∂v̇/∂τ = M⁻¹.
    pub acceleration_force: SMatrix<f64, NV, NV>,
}

/// The [`TangentJacobians`] of `system` at (q, v, τ) by central differences of the generated forward dynamics, the
/// step of each component 1e-6 times its scale (at least 1): accurate to about 1e-9 relative.
///
/// # Errors
/// The forward dynamics' error at a perturbed point.
pub fn tangent_jacobians<S, const NQ: usize, const NV: usize>(
    system: &S,
    q: &SVector<f64, NQ>,
    v: &SVector<f64, NV>,
    tau: &SVector<f64, NV>,
) -> Result<TangentJacobians<NV>, DynamicsError>
where
    S: Multibody<NQ, NV, Scalar = f64>,
{
    use super::configuration::{chart, chart_rate};
    let spaces = S::JOINT_SPACES;
    type Pair<const NV: usize> = (SVector<f64, NV>, SVector<f64, NV>);
    let evaluate =
        |delta: &SVector<f64, NV>, v: &SVector<f64, NV>, tau: &SVector<f64, NV>| -> Result<Pair<NV>, DynamicsError> {
            let at: SVector<f64, NQ> = chart(spaces, q, delta);
            Ok((chart_rate(spaces, &at, delta, v), system.forward_dynamics(&at, v, tau)?))
        };
    let zero = SVector::<f64, NV>::zeros();
    let mut out: TangentJacobians<NV> = TangentJacobians {
        rate_position: SMatrix::zeros(),
        rate_velocity: SMatrix::zeros(),
        acceleration_position: SMatrix::zeros(),
        acceleration_velocity: SMatrix::zeros(),
        acceleration_force: SMatrix::zeros(),
    };
    for k in 0..NV {
        let unit = |scale: f64| SVector::<f64, NV>::from_fn(|i, _| if i == k { 1e-6 * scale.max(1.0) } else { 0.0 });
        let h = unit(1.0);
        let (plus, minus) = (evaluate(&h, v, tau)?, evaluate(&-h, v, tau)?);
        let column: SVector<f64, NV> = (plus.0 - minus.0) / (2.0 * h[k]);
        out.rate_position.set_column(k, &column);
        let column: SVector<f64, NV> = (plus.1 - minus.1) / (2.0 * h[k]);
        out.acceleration_position.set_column(k, &column);
        let h = unit(v[k].abs());
        let (plus, minus) = (evaluate(&zero, &(v + h), tau)?, evaluate(&zero, &(v - h), tau)?);
        let column: SVector<f64, NV> = (plus.0 - minus.0) / (2.0 * h[k]);
        out.rate_velocity.set_column(k, &column);
        let column: SVector<f64, NV> = (plus.1 - minus.1) / (2.0 * h[k]);
        out.acceleration_velocity.set_column(k, &column);
        let h = unit(tau[k].abs());
        let (plus, minus) = (evaluate(&zero, v, &(tau + h))?, evaluate(&zero, v, &(tau - h))?);
        let column: SVector<f64, NV> = (plus.1 - minus.1) / (2.0 * h[k]);
        out.acceleration_force.set_column(k, &column);
    }
    Ok(out)
}
