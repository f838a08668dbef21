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
use crate::mechanics::linearize::ForwardDerivatives;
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
/// step of each component 1e-6 times its scale (at least 1): accurate to about 1e-9 relative, about 1e-6 where the
/// accelerations are large. A robot generated with `derivatives: true` implements [`MultibodyDerivatives`], and
/// [`analytic_tangent_jacobians`] gives the same matrices exactly from them, in one call where this makes 6·NV
/// calls of the forward dynamics.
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

/// The inverse dynamics τ(q, v, v̇) of a multibody system and its partial derivatives in the tangent space, from
/// [`MultibodyDerivatives::inverse_dynamics_derivatives`]: what Pinocchio's `computeRNEADerivatives` returns.
///
/// Column k of [`position`](Self::position) is d/dε τ(q ⊕ ε eₖ, v, v̇) at ε = 0, with ⊕ the
/// [`integrate`](ConfigurationSpace::integrate) of the configuration space: a perturbation of a free flyer's
/// configuration is a twist in its own frame (M exp(δ) on SE(3), the right or local perturbation of
/// `pinocchio::integrate`), of a scalar joint its coordinate. The matrices are NV × NV, never NV × NQ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InverseDerivatives<T: Real, const NV: usize> {
    /// τ(q, v, v̇), the joints' damping included.
    pub tau: SVector<T, NV>,
    /// ∂τ/∂q in the tangent space (see above).
    pub position: SMatrix<T, NV, NV>,
    /// ∂τ/∂v, the damping on its diagonal.
    pub velocity: SMatrix<T, NV, NV>,
    /// ∂τ/∂v̇ = M(q).
    pub mass: SMatrix<T, NV, NV>,
}

/// The partial derivatives of a multibody system's dynamics in the tangent space, and its Coriolis matrix.
///
/// Conventions, Pinocchio's: a derivative by the configuration is taken along q ⊕ δ
/// ([`integrate`](ConfigurationSpace::integrate)), δ ∈ ℝ^NV, the right (local) perturbation of
/// `pinocchio::integrate` (for a free flyer δ = (δv, δω) is a twist in the base's frame), so that every matrix is
/// NV × NV; a derivative by the velocity is by v's components. `robot!` with `base: floating` and
/// `derivatives: true` implements it by the analytic recursion of Carpentier and Mansard evaluated at compile time.
pub trait MultibodyDerivatives<const NQ: usize, const NV: usize>: Multibody<NQ, NV> {
    /// The Coriolis matrix C(q, v) with C v = [`coriolis_vector`](Multibody::coriolis_vector) and Ṁ − 2C skew,
    /// Pinocchio's `computeCoriolisMatrix` (for a floating base C is not unique, and this is not the Christoffel
    /// form).
    fn coriolis_matrix(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
    ) -> SMatrix<Self::Scalar, NV, NV>;

    /// τ(q, v, v̇) and its partial derivatives ∂τ/∂q (in the tangent space), ∂τ/∂v and ∂τ/∂v̇ = M, Pinocchio's
    /// `computeRNEADerivatives`.
    fn inverse_dynamics_derivatives(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
        a: &SVector<Self::Scalar, NV>,
    ) -> InverseDerivatives<Self::Scalar, NV>;

    /// The forward dynamics v̇ = M⁻¹ (τ − b) and its partial derivatives ∂v̇/∂q (in the tangent space), ∂v̇/∂v
    /// and ∂v̇/∂τ = M⁻¹, Pinocchio's `computeABADerivatives`: ∂v̇/∂q = −M⁻¹ ∂τ/∂q and ∂v̇/∂v = −M⁻¹ ∂τ/∂v at v̇,
    /// through one factorization of M.
    ///
    /// # Errors
    /// The error of [`forward_dynamics`](Multibody::forward_dynamics) at (q, v, τ): a non-finite argument, or a
    /// mass matrix that is not positive definite.
    fn forward_dynamics_derivatives(
        &self,
        q: &SVector<Self::Scalar, NQ>,
        v: &SVector<Self::Scalar, NV>,
        tau: &SVector<Self::Scalar, NV>,
    ) -> Result<ForwardDerivatives<Self::Scalar, NV, NV>, DynamicsError>;
}

/// The [`TangentJacobians`] of `system` at (q, v, τ) from its generated derivatives: the same matrices as
/// [`tangent_jacobians`], exact where that function differentiates numerically, at the cost of one
/// [`forward_dynamics_derivatives`](MultibodyDerivatives::forward_dynamics_derivatives).
///
/// The chart q ⊞ δ of [`TangentJacobians`] moves a free flyer's position in world axes, where ⊕ moves it in the
/// base's frame R: to first order δ_p = R δv, so the position columns are ∂v̇/∂δv Rᵀ. For a free flyer with linear
/// velocity u and angular velocity ω the rate's blocks are ∂ρ/∂v = diag(R, I) and ∂ρ/∂δθ = (−R u×, −½ ω×), x× being
/// the cross-product matrix (from R exp(δθ) u and J_r(δθ)⁻¹ ω); for a ball joint −½ ω× and I, for a scalar joint 0
/// and 1.
///
/// # Errors
/// The forward dynamics' error at (q, v, τ).
pub fn analytic_tangent_jacobians<S, const NQ: usize, const NV: usize>(
    system: &S,
    q: &SVector<f64, NQ>,
    v: &SVector<f64, NV>,
    tau: &SVector<f64, NV>,
) -> Result<TangentJacobians<NV>, DynamicsError>
where
    S: MultibodyDerivatives<NQ, NV, Scalar = f64>,
{
    use super::configuration::JointSpace;
    let d = system.forward_dynamics_derivatives(q, v, tau)?;
    let mut out: TangentJacobians<NV> = TangentJacobians {
        rate_position: SMatrix::zeros(),
        rate_velocity: SMatrix::identity(),
        acceleration_position: d.position,
        acceleration_velocity: d.velocity,
        acceleration_force: d.input,
    };
    let skew = |w: nalgebra::Vector3<f64>| nalgebra::Matrix3::new(0.0, -w.z, w.y, w.z, 0.0, -w.x, -w.y, w.x, 0.0);
    let (mut iq, mut iv) = (0, 0);
    for &space in S::JOINT_SPACES {
        match space {
            JointSpace::FreeFlyer if iq + 7 <= NQ && iv + 6 <= NV => {
                let quaternion = nalgebra::Quaternion::new(q[iq + 6], q[iq + 3], q[iq + 4], q[iq + 5]);
                let r = nalgebra::UnitQuaternion::try_new(quaternion, 0.0)
                    .map_or_else(nalgebra::Matrix3::identity, |u| *u.to_rotation_matrix().matrix());
                let u = nalgebra::Vector3::new(v[iv], v[iv + 1], v[iv + 2]);
                let w = nalgebra::Vector3::new(v[iv + 3], v[iv + 4], v[iv + 5]);
                out.rate_velocity.fixed_view_mut::<3, 3>(iv, iv).copy_from(&r);
                out.rate_position.fixed_view_mut::<3, 3>(iv, iv + 3).copy_from(&(-r * skew(u)));
                out.rate_position.fixed_view_mut::<3, 3>(iv + 3, iv + 3).copy_from(&(-0.5 * skew(w)));
                let linear = d.position.fixed_view::<NV, 3>(0, iv) * r.transpose();
                out.acceleration_position.fixed_view_mut::<NV, 3>(0, iv).copy_from(&linear);
            }
            JointSpace::Spherical if iv + 3 <= NV => {
                let w = nalgebra::Vector3::new(v[iv], v[iv + 1], v[iv + 2]);
                out.rate_position.fixed_view_mut::<3, 3>(iv, iv).copy_from(&(-0.5 * skew(w)));
            }
            _ => {}
        }
        iq += space.nq();
        iv += space.nv();
    }
    Ok(out)
}

/// The error of a generated [`MultibodyDerivatives::forward_dynamics_derivatives`] whose factorization failed a
/// pivot test: the forward dynamics' own error at (q, v, τ), or, should that succeed where the generated
/// factorization did not (rounding on the edge of the test), the first failing pivot, eliminated in the order
/// `order` of the velocities. Not public API: generated code calls it.
#[doc(hidden)]
pub fn forward_derivatives_error<S, const NQ: usize, const NV: usize>(
    system: &S,
    q: &SVector<S::Scalar, NQ>,
    v: &SVector<S::Scalar, NV>,
    tau: &SVector<S::Scalar, NV>,
    pivots: [S::Scalar; NV],
    diagonals: [S::Scalar; NV],
    order: [usize; NV],
) -> DynamicsError
where
    S: Multibody<NQ, NV>,
{
    if let Err(e) = system.forward_dynamics(q, v, tau) {
        return e;
    }
    let resolution = linalg::pivot_resolution::<S::Scalar>(NV);
    // NaN fails the test, comparing as unordered.
    let passes = |k: usize| pivots[k].partial_cmp(&(resolution * diagonals[k])) == Some(core::cmp::Ordering::Greater);
    let failing = (0..NV).find(|&k| !passes(k));
    match failing {
        Some(k) => DynamicsError::MassMatrixNotPositiveDefinite {
            pivot: k,
            coordinate: S::VELOCITIES[order[k]],
            value: crate::scalar::to_f64(pivots[k]),
        },
        None => DynamicsError::NonFiniteOutput { index: 0, value: f64::NAN },
    }
}
