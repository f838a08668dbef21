//! Where the stiff solver takes the Jacobian A = ∂f/∂x of the dynamics from: finite differences of any system, or
//! the symbolic linearisation of a system that implements [`Linearize`].
//!
//! [`Radau5`](super::Radau5) forms its Newton matrices from A at the start of a step and reuses it over several
//! steps while Newton's method converges fast, so the Jacobian is evaluated rarely; its source matters for
//! accuracy (a finite-difference Jacobian is accurate to about ε^(2/3)) and for cost (2·NX evaluations of the
//! dynamics for finite differences, one [`Linearize::linearize`] for the symbolic one). Choose it with
//! [`Radau5::integrate_with`](super::Radau5::integrate_with); [`Integrator::integrate`](super::Integrator::integrate)
//! uses [`FiniteDifferences`], which every system supports.

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::integrate::differences::central_jacobian;
use crate::mechanics::linearize::Linearize;
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::Real;

/// The closed-loop right-hand side y ↦ f(t, y, k(t, y)) at the time of a Jacobian, each call counted as one
/// evaluation of the dynamics.
pub type ClosedLoop<'r, T, const NX: usize> = dyn FnMut(&SVector<T, NX>) -> Result<SVector<T, NX>, DynamicsError> + 'r;

/// A source of the Jacobian A = ∂f/∂x of a first-order system.
pub trait JacobianSource<S, const NX: usize, const NU: usize>
where
    S: FirstOrderSystem<NX, NU>,
{
    /// A at (t, x) under the input `u` = k(t, x); `closed_loop` evaluates f(t, y, k(t, y)) at other states y.
    ///
    /// # Errors
    /// The error of the dynamics at a point the source evaluates.
    fn jacobian(
        &mut self,
        system: &S,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        u: &SVector<S::Scalar, NU>,
        closed_loop: &mut ClosedLoop<'_, S::Scalar, NX>,
    ) -> Result<SMatrix<S::Scalar, NX, NX>, DynamicsError>;
}

/// A by central differences of the closed-loop dynamics (see [`central_jacobian`]): 2·NX evaluations, relative
/// error about ε^(2/3), and the derivative of a feedback law included.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FiniteDifferences;

impl<S, const NX: usize, const NU: usize> JacobianSource<S, NX, NU> for FiniteDifferences
where
    S: FirstOrderSystem<NX, NU>,
{
    fn jacobian(
        &mut self,
        _system: &S,
        _t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        _u: &SVector<S::Scalar, NU>,
        closed_loop: &mut ClosedLoop<'_, S::Scalar, NX>,
    ) -> Result<SMatrix<S::Scalar, NX, NX>, DynamicsError> {
        central_jacobian(x, closed_loop)
    }
}

/// A from the symbolic linearisation of a mechanical system with `N` coordinates, [`Linearize::linearize`]: the
/// exact ∂f/∂x at fixed u, from the derivatives `lagrangian!` generates and one Cholesky factorization of M. The
/// derivative of a feedback law u = k(t, x) is not included (Newton's method then converges more slowly under
/// strong feedback; [`FiniteDifferences`] includes it).
///
/// `N` is inferred from the system: `radau.integrate_with(&system, span, x0, ZeroInput, Linearized::new())`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Linearized<const N: usize>;

impl<const N: usize> Linearized<N> {
    /// The symbolic Jacobian source.
    #[must_use]
    pub fn new() -> Self {
        Self
    }
}

impl<S, const N: usize, const NX: usize, const NU: usize> JacobianSource<S, NX, NU> for Linearized<N>
where
    S: Linearize<N, NX, NU>,
{
    fn jacobian(
        &mut self,
        system: &S,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        u: &SVector<S::Scalar, NU>,
        _closed_loop: &mut ClosedLoop<'_, S::Scalar, NX>,
    ) -> Result<SMatrix<S::Scalar, NX, NX>, DynamicsError> {
        system.linearize(t, x, u).map(|linearization| linearization.a)
    }
}

/// The ∞-norm max_i Σ_j |a_ij| of a square matrix, an upper bound of its spectral radius.
pub(crate) fn infinity_norm<T: Real, const D: usize>(a: &SMatrix<T, D, D>) -> T {
    (0..D).map(|i| a.row(i).iter().fold(T::zero(), |sum, v| sum + v.abs())).fold(T::zero(), |m, v| m.max(v))
}
