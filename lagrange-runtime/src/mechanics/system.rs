//! The traits generated systems implement: first-order dynamics ẋ = f(t, x, u), what every integrator consumes, and
//! time-invariant Lagrangian mechanics.

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::linalg;
use crate::scalar::Real;

/// A first-order system ẋ = f(t, x, u) with `NX` states and `NU` inputs.
///
/// This is what every integrator consumes. Lagrangian systems implement it in phase space, x = (q, q̇) with the
/// coordinates first and the velocities after them, and u = τ; kinematic models implement it directly.
pub trait FirstOrderSystem<const NX: usize, const NU: usize> {
    /// The scalar type of states, inputs and parameters.
    type Scalar: Real;

    /// The names of the state components, in order, for printing and CSV headers.
    const STATES: [&'static str; NX];

    /// The names of the input components, in order.
    const INPUTS: [&'static str; NU];

    /// Evaluates ẋ = f(t, x, u).
    ///
    /// # Errors
    /// Returns an error when an argument is not finite or the dynamics are undefined at `x` (for a mechanical system,
    /// a mass matrix that is not positive definite).
    fn rhs(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<SVector<Self::Scalar, NX>, DynamicsError>;
}

/// A mechanical system derived from a Lagrangian L = T − V with `N` generalized coordinates.
///
/// Its equations of motion are the manipulator equation
///
/// ```text
/// M(q) q̈ + C(q, q̇) q̇ + g(q) + ∂R/∂q̇ = τ
/// ```
///
/// where M is the mass matrix, C the Coriolis matrix (from the Christoffel symbols of the first kind, so that
/// Ṁ − 2C is skew-symmetric), g the gradient of the potential, R the Rayleigh dissipation function and τ the
/// generalized forces. When the kinetic energy has parts of degree 1 and 0 in q̇ (T = T₂ + T₁ + T₀, as in a rotating
/// frame), the gyroscopic matrix of T₁ is part of C and −∂T₀/∂q is part of g: g is the gradient of the effective
/// potential V − T₀.
///
/// Implementations come from the `lagrangian!` macro; every method is generated code except those with a default.
pub trait Lagrangian<const N: usize> {
    /// The scalar type of coordinates, velocities and parameters.
    type Scalar: Real;

    /// The names of the generalized coordinates, in declaration order.
    const COORDINATES: [&'static str; N];

    /// The mass matrix M(q) = ∂²T/∂q̇∂q̇, symmetric.
    fn mass_matrix(&self, q: &SVector<Self::Scalar, N>) -> SMatrix<Self::Scalar, N, N>;

    /// The Coriolis matrix C(q, q̇), including the gyroscopic terms of a kinetic energy linear in q̇.
    fn coriolis_matrix(
        &self,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SMatrix<Self::Scalar, N, N>;

    /// The Coriolis and centrifugal force C(q, q̇) q̇, computed directly rather than as a matrix product.
    fn coriolis_vector(&self, q: &SVector<Self::Scalar, N>, qd: &SVector<Self::Scalar, N>) -> SVector<Self::Scalar, N>;

    /// The generalized gravity (potential) force g(q) = ∂(V − T₀)/∂q.
    fn gravity(&self, q: &SVector<Self::Scalar, N>) -> SVector<Self::Scalar, N>;

    /// The Rayleigh dissipation function R(q, q̇); zero when the declaration has none.
    fn dissipation_function(&self, q: &SVector<Self::Scalar, N>, qd: &SVector<Self::Scalar, N>) -> Self::Scalar;

    /// The generalized dissipative force −∂R/∂q̇.
    fn dissipation_force(
        &self,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N>;

    /// The kinetic energy T(q, q̇).
    fn kinetic_energy(&self, q: &SVector<Self::Scalar, N>, qd: &SVector<Self::Scalar, N>) -> Self::Scalar;

    /// The potential energy V(q).
    fn potential_energy(&self, q: &SVector<Self::Scalar, N>) -> Self::Scalar;

    /// The total mechanical energy T + V.
    fn total_energy(&self, q: &SVector<Self::Scalar, N>, qd: &SVector<Self::Scalar, N>) -> Self::Scalar {
        self.kinetic_energy(q, qd) + self.potential_energy(q)
    }

    /// The energy function (Jacobi integral) h = q̇·∂L/∂q̇ − L = T₂ − T₀ + V.
    ///
    /// It is conserved by the unforced, undamped motion. It equals [`total_energy`](Self::total_energy) when T is
    /// quadratic in q̇, and differs from it in a rotating frame, where T + V is not conserved.
    fn energy_function(&self, q: &SVector<Self::Scalar, N>, qd: &SVector<Self::Scalar, N>) -> Self::Scalar;

    /// The mass matrix and the bias force b = C(q, q̇) q̇ + g(q) + ∂R/∂q̇, from one fused evaluation.
    fn mass_matrix_and_bias(
        &self,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> (SMatrix<Self::Scalar, N, N>, SVector<Self::Scalar, N>);

    /// Forward dynamics: solves M(q) q̈ = τ − C(q, q̇) q̇ − g(q) − ∂R/∂q̇ for q̈ by a Cholesky factorization.
    ///
    /// # Errors
    /// [`DynamicsError::NonFiniteInput`] when an argument is not finite,
    /// [`DynamicsError::MassMatrixNotPositiveDefinite`] when M(q) is singular or indefinite at `q`, and
    /// [`DynamicsError::NonFiniteOutput`] when the result overflows.
    fn forward_dynamics(
        &self,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        tau: &SVector<Self::Scalar, N>,
    ) -> Result<SVector<Self::Scalar, N>, DynamicsError> {
        solve_forward_dynamics(&Self::COORDINATES, q, qd, tau, || self.mass_matrix_and_bias(q, qd))
    }

    /// [`forward_dynamics`](Self::forward_dynamics) as code to compile into its caller: the same function, the
    /// same results bit for bit.
    ///
    /// The mechanical macros generate the forward dynamics' body here, `#[inline(always)]` in release builds, and
    /// `forward_dynamics` as its one call, so that a caller compiled for other target features gets a copy of the
    /// body built with them: the batch rollout's loop compiled for AVX2 and FMA runs a robot's forward dynamics with
    /// the three-operand instructions in a default build, where calling `forward_dynamics` would run the build's
    /// SSE2 copy. Call `forward_dynamics` otherwise: each call of this one compiles the whole body again. The
    /// default calls `forward_dynamics`; an implementation that overrides `forward_dynamics` by calling this
    /// method must override this one too.
    ///
    /// # Errors
    /// As [`forward_dynamics`](Self::forward_dynamics).
    #[inline(always)]
    fn forward_dynamics_inline(
        &self,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        tau: &SVector<Self::Scalar, N>,
    ) -> Result<SVector<Self::Scalar, N>, DynamicsError> {
        self.forward_dynamics(q, qd, tau)
    }

    /// Inverse dynamics: the generalized forces τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + ∂R/∂q̇ that produce `qdd`.
    fn inverse_dynamics(
        &self,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        qdd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N> {
        let (m, bias) = self.mass_matrix_and_bias(q, qd);
        m * qdd + bias
    }
}

/// Forward dynamics from the fused mass matrix and bias force, the default method of both
/// [`Lagrangian::forward_dynamics`] and
/// [`TimeVaryingLagrangian::forward_dynamics`](crate::time_varying::TimeVaryingLagrangian::forward_dynamics): the arguments are
/// checked before `mass_matrix_and_bias` is evaluated, M q̈ = τ − b is solved by a Cholesky factorization that names
/// the failing pivot's coordinate, and the result is checked.
#[inline]
pub(super) fn solve_forward_dynamics<T: Real, const N: usize>(
    coordinates: &[&'static str; N],
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
    mass_matrix_and_bias: impl FnOnce() -> (SMatrix<T, N, N>, SVector<T, N>),
) -> Result<SVector<T, N>, DynamicsError> {
    linalg::check_finite("q", q)?;
    linalg::check_finite("qd", qd)?;
    linalg::check_finite("tau", tau)?;
    let (m, bias) = mass_matrix_and_bias();
    let qdd = linalg::cholesky_solve(&m, &(tau - bias)).map_err(|e| e.into_error(coordinates))?;
    linalg::check_output(&qdd)?;
    Ok(qdd)
}

/// The size of one generated function: how many arithmetic operations and function calls it performs.
///
/// Generated systems list one per function in `OPERATION_COUNTS`; a `sin`/`cos` pair of one argument counts as one
/// `sin_cos` call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct OperationCount {
    /// The function's name, for example `mass_matrix`.
    pub function: &'static str,
    /// Additions and subtractions.
    pub additions: usize,
    /// Multiplications.
    pub multiplications: usize,
    /// Divisions.
    pub divisions: usize,
    /// Negations.
    pub negations: usize,
    /// Calls of `sin_cos`, `sin`, `cos`, `sqrt` and the other functions.
    pub calls: usize,
}

impl OperationCount {
    /// The arithmetic operations: additions, multiplications, divisions and negations.
    #[must_use]
    pub const fn arithmetic(&self) -> usize {
        self.additions + self.multiplications + self.divisions + self.negations
    }

    /// Arithmetic operations plus function calls.
    #[must_use]
    pub const fn total(&self) -> usize {
        self.arithmetic() + self.calls
    }
}

impl core::fmt::Display for OperationCount {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(
            f,
            "{}: {} operations ({} +/−, {} ×, {} ÷, {} negations) and {} calls",
            self.function,
            self.arithmetic(),
            self.additions,
            self.multiplications,
            self.divisions,
            self.negations,
            self.calls
        )
    }
}
