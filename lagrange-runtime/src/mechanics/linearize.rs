//! Linearisation of a mechanical system's phase-space dynamics and the equilibria it rests at, from the symbolic
//! Jacobians of its equations of motion.
//!
//! The derivation is in the documentation of [`Linearize`], which rustdoc shows under the public `linearize`.

#[cfg(feature = "std")]
use nalgebra::Complex;
use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
#[cfg(feature = "std")]
use crate::error::SolveError;
use crate::linalg::{backward_substitute, cholesky_factor, forward_substitute};
use crate::mechanics::actuated::Actuated;
#[cfg(feature = "std")]
use crate::mechanics::stability::{Stability, classify, eigenvalues};
use crate::scalar::Real;
#[cfg(feature = "std")]
use crate::scalar::{constant, epsilon, to_f64};

/// The partial derivatives of the residual r = M q̈ + b − Q at one point (q, q̇, q̈, t, u).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResidualJacobians<T: Real, const N: usize, const NU: usize> {
    /// ∂r/∂q̈ = M(q, t).
    pub mass: SMatrix<T, N, N>,
    /// ∂r/∂q, including ∂M/∂q q̈ and −∂Q/∂q.
    pub position: SMatrix<T, N, N>,
    /// ∂r/∂q̇, including −∂Q/∂q̇.
    pub velocity: SMatrix<T, N, N>,
    /// ∂r/∂u = −B.
    pub input: SMatrix<T, N, NU>,
}

/// The Jacobians of ẋ = f(t, x, u) at one point: δẋ ≈ A δx + B δu.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization<T: Real, const NX: usize, const NU: usize> {
    /// A = ∂f/∂x.
    pub a: SMatrix<T, NX, NX>,
    /// B = ∂f/∂u.
    pub b: SMatrix<T, NX, NU>,
}

/// The partial derivatives of the forward dynamics q̈ = FD(t, q, q̇, u) at one point, from
/// [`Linearize::forward_dynamics_derivatives`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ForwardDerivatives<T: Real, const N: usize, const NU: usize> {
    /// The accelerations q̈ themselves.
    pub qdd: SVector<T, N>,
    /// ∂q̈/∂q = −M⁻¹ ∂r/∂q.
    pub position: SMatrix<T, N, N>,
    /// ∂q̈/∂q̇ = −M⁻¹ ∂r/∂q̇.
    pub velocity: SMatrix<T, N, N>,
    /// ∂q̈/∂u = M⁻¹ B; for a robot or a declaration without `inputs` (u = τ, B = I) this is M⁻¹.
    pub input: SMatrix<T, N, NU>,
}

/// An equilibrium (q*, q̇ = 0) found by [`Linearize::find_equilibrium`], with its linearisation.
#[cfg(feature = "std")]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium<T: Real, const N: usize, const NX: usize, const NU: usize> {
    /// The coordinates of the rest point.
    pub q: SVector<T, N>,
    /// The Jacobians of the dynamics at the rest point.
    pub linearization: Linearization<T, NX, NU>,
    /// The eigenvalues of A, in `f64`, sorted by decreasing real part.
    pub eigenvalues: SVector<Complex<f64>, NX>,
    /// The stability the eigenvalues imply.
    pub stability: Stability,
    /// The Newton iterations it took.
    pub iterations: usize,
}

/// The linearisation of a mechanical system with `N` coordinates, state size `NX` = 2N and `NU` inputs.
///
/// `lagrangian!` implements it for every declaration without constraints.
///
/// The equations of motion of a mechanical system are written as a residual that vanishes along every motion,
///
/// ```text
/// r(q, q̇, q̈, t, u) = M(q, t) q̈ + b(q, q̇, t) − Q(q, q̇, t, u) = 0,
/// ```
///
/// whose partial derivatives `lagrangian!` derives symbolically ([`ResidualJacobians`]). Differentiating
/// r(q, q̇, q̈(q, q̇, u), t, u) = 0 gives the Jacobians of the forward dynamics without a symbolic inverse of M:
/// ∂q̈/∂q = −M⁻¹ ∂r/∂q, ∂q̈/∂q̇ = −M⁻¹ ∂r/∂q̇ and ∂q̈/∂u = −M⁻¹ ∂r/∂u, one Cholesky factorization of M for all
/// of them. With x = (q, q̇) the phase-space Jacobians are
///
/// ```text
/// A = ∂f/∂x = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]],     B = ∂f/∂u = [[0], [∂q̈/∂u]].
/// ```
///
/// An equilibrium of the system held at a constant input u is a rest point: q̇ = 0 and q̈ = 0, that is
/// r(q, 0, 0, t, u) = 0, which reads g(q) = Q(q, 0, t, u) (∂V/∂q = 0 for the unforced conservative system). Its
/// Jacobian ∂r/∂q at rest is the symbolic Hessian of the effective potential, so Newton's method converges
/// quadratically ([`find_equilibrium`](Self::find_equilibrium)); the eigenvalues of A then classify it ([`Stability`]).
pub trait Linearize<const N: usize, const NX: usize, const NU: usize>: Actuated<N, NX, NU> {
    /// The residual r(q, q̇, q̈, t, u) = M q̈ + b − Q of the equations of motion, zero along motions.
    fn residual(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        qdd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, N>;

    /// The symbolic partial derivatives of the [`residual`](Self::residual) at a point.
    fn residual_jacobians(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        qdd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> ResidualJacobians<Self::Scalar, N, NU>;

    /// The forward dynamics q̈ and its partial derivatives ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂u at (t, q, q̇, u), from the
    /// residual's Jacobians and one Cholesky factorization of M, with no symbolic inverse (see the
    /// [trait documentation](Linearize)).
    ///
    /// # Errors
    /// The error of the forward dynamics at (t, q, q̇, u): a non-finite argument, or a mass matrix that is not
    /// positive definite, with the state.
    fn forward_dynamics_derivatives(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<ForwardDerivatives<Self::Scalar, N, NU>, DynamicsError> {
        const { assert!(NX == 2 * N, "the phase-space state is (q, q̇)") };
        let mut x = SVector::<Self::Scalar, NX>::zeros();
        x.fixed_rows_mut::<N>(0).copy_from(q);
        x.fixed_rows_mut::<N>(N).copy_from(qd);
        let xdot = self.rhs(t, &x, u)?;
        let qdd = xdot.fixed_rows::<N>(N).into_owned();
        let jacobians = self.residual_jacobians(t, q, qd, &qdd, u);
        let l = cholesky_factor(&jacobians.mass).map_err(|e| e.into_error(&[]))?;
        // −M⁻¹ times a column of a residual Jacobian.
        let solve = |column: SVector<Self::Scalar, N>| {
            let mut v = -column;
            forward_substitute(&l, &mut v);
            backward_substitute(&l, &mut v);
            v
        };
        let mut position = SMatrix::<Self::Scalar, N, N>::zeros();
        let mut velocity = SMatrix::<Self::Scalar, N, N>::zeros();
        let mut input = SMatrix::<Self::Scalar, N, NU>::zeros();
        for j in 0..N {
            position.set_column(j, &solve(jacobians.position.column(j).into_owned()));
            velocity.set_column(j, &solve(jacobians.velocity.column(j).into_owned()));
        }
        for k in 0..NU {
            input.set_column(k, &solve(jacobians.input.column(k).into_owned()));
        }
        Ok(ForwardDerivatives { qdd, position, velocity, input })
    }

    /// A = ∂f/∂x and B = ∂f/∂u of the phase-space dynamics at (t, x, u), assembled from
    /// [`forward_dynamics_derivatives`](Self::forward_dynamics_derivatives) (see the [trait documentation](Linearize)).
    ///
    /// # Errors
    /// The error of the forward dynamics at (t, x, u).
    fn linearize(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<Linearization<Self::Scalar, NX, NU>, DynamicsError> {
        const { assert!(NX == 2 * N, "the phase-space state is (q, q̇)") };
        let q = x.fixed_rows::<N>(0).into_owned();
        let qd = x.fixed_rows::<N>(N).into_owned();
        let d = self.forward_dynamics_derivatives(t, &q, &qd, u)?;
        let mut a = SMatrix::<Self::Scalar, NX, NX>::zeros();
        let mut b = SMatrix::<Self::Scalar, NX, NU>::zeros();
        for i in 0..N {
            a[(i, N + i)] = nalgebra::one::<Self::Scalar>();
        }
        a.fixed_view_mut::<N, N>(N, 0).copy_from(&d.position);
        a.fixed_view_mut::<N, N>(N, N).copy_from(&d.velocity);
        b.fixed_view_mut::<N, NU>(N, 0).copy_from(&d.input);
        Ok(Linearization { a, b })
    }

    /// The rest point nearest `guess` of the system held at the constant input `u` at time `t`, by Newton's
    /// method on r(q, 0, 0, t, u) = 0 with the symbolic Jacobian ∂r/∂q, then linearised and classified.
    ///
    /// Each step solves (JᵀJ + μI) Δ = Jᵀr with μ = ε·tr(JᵀJ), a Levenberg-Marquardt step that equals the Newton
    /// step where J is invertible and stays finite where rest points form a continuum (the free cart of a
    /// cart-pole can rest anywhere, so J has a zero column). The iteration stops when a step is at rounding level.
    ///
    /// # Errors
    /// [`SolveError::NotConverged`] after 100 iterations, [`SolveError::Singular`] for a non-finite step and
    /// [`SolveError::Dynamics`] when the dynamics fail at the rest point.
    #[cfg(feature = "std")]
    fn find_equilibrium(
        &self,
        t: Self::Scalar,
        guess: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<Equilibrium<Self::Scalar, N, NX, NU>, SolveError> {
        const ITERATIONS: usize = 100;
        let zero = SVector::<Self::Scalar, N>::zeros();
        let eps = epsilon::<Self::Scalar>();
        let mut q = *guess;
        for iteration in 1..=ITERATIONS {
            let r = self.residual(t, &q, &zero, &zero, u);
            let j = self.residual_jacobians(t, &q, &zero, &zero, u).position;
            let normal = j.transpose() * j;
            let mu = eps * normal.trace();
            let damped = normal + SMatrix::<Self::Scalar, N, N>::identity() * mu;
            let step = if r == zero {
                zero
            } else {
                crate::linalg::cholesky_solve(&damped, &(j.transpose() * r))
                    .map_err(|_| SolveError::Singular { iteration })?
            };
            if !to_f64(step.norm()).is_finite() {
                return Err(SolveError::Singular { iteration });
            }
            q -= step;
            // Near a regular root Newton doubles the correct digits each step, so a step at rounding level means
            // the iterate is as accurate as floating point allows.
            if step.norm() <= constant::<Self::Scalar>(16.0) * eps * (q.norm() + nalgebra::one::<Self::Scalar>()) {
                let mut x = SVector::<Self::Scalar, NX>::zeros();
                x.fixed_rows_mut::<N>(0).copy_from(&q);
                let linearization = self.linearize(t, &x, u)?;
                let eigenvalues = eigenvalues(&linearization.a);
                let stability = classify(&eigenvalues);
                return Ok(Equilibrium { q, linearization, eigenvalues, stability, iterations: iteration });
            }
        }
        let r = self.residual(t, &q, &zero, &zero, u);
        Err(SolveError::NotConverged { iterations: ITERATIONS, residual: to_f64(r.norm()) })
    }
}
