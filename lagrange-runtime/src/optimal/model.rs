//! Continuous-time models ẋ = f(t, x, u) with their Jacobians, and the adapters that make one of a declared system.

use nalgebra::{SMatrix, SVector};

use crate::control::kinematic::ControlSystem;
use crate::error::DynamicsError;
use crate::mechanics::linearize::Linearize;
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, epsilon};

/// The value and the Jacobians of ẋ = f(t, x, u) at one point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Derivatives<T: Real, const NX: usize, const NU: usize> {
    /// f(t, x, u).
    pub value: SVector<T, NX>,
    /// A = ∂f/∂x.
    pub a: SMatrix<T, NX, NX>,
    /// B = ∂f/∂u.
    pub b: SMatrix<T, NX, NU>,
}

/// A continuous-time model ẋ = f(t, x, u) with its Jacobians: what the discretisations consume
/// ([`ExplicitEuler`](super::ExplicitEuler), [`SemiImplicitEuler`](super::SemiImplicitEuler), [`Rk4`](super::Rk4)).
///
/// The adapters [`Mechanical`] (a `lagrangian!` system, or any [`Linearize`]), [`Kinematic`] (a
/// `control_system!`, any [`ControlSystem`]) and [`FiniteDifferences`] (any [`FirstOrderSystem`]) implement it.
pub trait ContinuousModel<const NX: usize, const NU: usize> {
    /// The scalar type of states and inputs.
    type Scalar: Real;

    /// f(t, x, u).
    ///
    /// # Errors
    /// The error of the dynamics at (t, x, u).
    fn derivative(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<SVector<Self::Scalar, NX>, DynamicsError>;

    /// f and its Jacobians A = ∂f/∂x, B = ∂f/∂u at (t, x, u).
    ///
    /// # Errors
    /// The error of the dynamics at (t, x, u).
    fn derivatives(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<Derivatives<Self::Scalar, NX, NU>, DynamicsError>;
}

/// A [`ContinuousModel`] in mechanical phase-space form: x = (q, v) with `NX` = 2N, and f = (v, a(t, q, v, u)).
///
/// The semi-implicit Euler step ([`SemiImplicitEuler`](super::SemiImplicitEuler)) needs this structure:
/// it uses the lower half of f as the acceleration and the upper half of x as the velocity. Implementing this
/// marker states that the upper half of f is the velocity, which [`Mechanical`] guarantees and [`PhaseSpace`]
/// asserts for any other model.
pub trait MechanicalModel<const NX: usize, const NU: usize>: ContinuousModel<NX, NU> {}

/// A mechanical system with `N` coordinates as a [`ContinuousModel`]: f is its phase-space dynamics
/// ([`FirstOrderSystem::rhs`]) and A, B come from [`Linearize::forward_dynamics_derivatives`] (the symbolic residual
/// Jacobians and one Cholesky factorisation of M), which also gives f, so a knot's derivatives cost one forward
/// dynamics.
///
/// Every `lagrangian!` declaration without constraints is one, with u its inputs; so is any other system that
/// implements [`Linearize`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mechanical<S, const N: usize> {
    /// The system.
    pub system: S,
}

impl<S, const N: usize> Mechanical<S, N> {
    /// Wraps `system`.
    #[must_use]
    pub const fn new(system: S) -> Self {
        Self { system }
    }
}

impl<S, const N: usize, const NX: usize, const NU: usize> ContinuousModel<NX, NU> for Mechanical<S, N>
where
    S: Linearize<N, NX, NU>,
{
    type Scalar = S::Scalar;

    fn derivative(
        &self,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        u: &SVector<S::Scalar, NU>,
    ) -> Result<SVector<S::Scalar, NX>, DynamicsError> {
        self.system.rhs(t, x, u)
    }

    fn derivatives(
        &self,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        u: &SVector<S::Scalar, NU>,
    ) -> Result<Derivatives<S::Scalar, NX, NU>, DynamicsError> {
        // One forward dynamics per knot: `forward_dynamics_derivatives` computes q̈ on its way to its Jacobians, so
        // ẋ = (q̇, q̈) is assembled from it rather than from a second `rhs`.
        const { assert!(NX == 2 * N, "the phase-space state is (q, q̇)") };
        let q = x.fixed_rows::<N>(0).into_owned();
        let qd = x.fixed_rows::<N>(N).into_owned();
        let d = self.system.forward_dynamics_derivatives(t, &q, &qd, u)?;
        let mut value = SVector::<S::Scalar, NX>::zeros();
        value.fixed_rows_mut::<N>(0).copy_from(&qd);
        value.fixed_rows_mut::<N>(N).copy_from(&d.qdd);
        let mut a = SMatrix::<S::Scalar, NX, NX>::zeros();
        let mut b = SMatrix::<S::Scalar, NX, NU>::zeros();
        for i in 0..N {
            a[(i, N + i)] = constant(1.0);
        }
        a.fixed_view_mut::<N, N>(N, 0).copy_from(&d.position);
        a.fixed_view_mut::<N, N>(N, N).copy_from(&d.velocity);
        b.fixed_view_mut::<N, NU>(N, 0).copy_from(&d.input);
        Ok(Derivatives { value, a, b })
    }
}

impl<S, const N: usize, const NX: usize, const NU: usize> MechanicalModel<NX, NU> for Mechanical<S, N> where
    S: Linearize<N, NX, NU>
{
}

/// A kinematic control system ẋ = f(x, u) as a [`ContinuousModel`], with the Jacobians `control_system!` derives
/// ([`ControlSystem::state_jacobian`], [`ControlSystem::input_jacobian`]). Time-invariant: t is ignored.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematic<S> {
    /// The system.
    pub system: S,
}

impl<S> Kinematic<S> {
    /// Wraps `system`.
    #[must_use]
    pub const fn new(system: S) -> Self {
        Self { system }
    }
}

impl<S, const NX: usize, const NU: usize> ContinuousModel<NX, NU> for Kinematic<S>
where
    S: ControlSystem<NX, NU>,
{
    type Scalar = S::Scalar;

    fn derivative(
        &self,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        u: &SVector<S::Scalar, NU>,
    ) -> Result<SVector<S::Scalar, NX>, DynamicsError> {
        self.system.rhs(t, x, u)
    }

    fn derivatives(
        &self,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
        u: &SVector<S::Scalar, NU>,
    ) -> Result<Derivatives<S::Scalar, NX, NU>, DynamicsError> {
        let value = self.system.rhs(t, x, u)?;
        Ok(Derivatives { value, a: self.system.state_jacobian(x, u), b: self.system.input_jacobian(x, u) })
    }
}

/// Any [`FirstOrderSystem`] as a [`ContinuousModel`], its Jacobians by central differences of
/// [`rhs`](FirstOrderSystem::rhs): 2(NX + NU) extra evaluations, about 8 digits.
///
/// For a system that has no derivatives of its own yet; the perturbation of component j is
/// `relative_step`·max(1, |zⱼ|), by default ε^(1/3) (about 6·10⁻⁶), which balances truncation and rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FiniteDifferences<S, T> {
    /// The system.
    pub system: S,
    /// The relative perturbation of each component.
    pub relative_step: T,
}

impl<S, T: Real> FiniteDifferences<S, T> {
    /// Wraps `system` with the default perturbation ε^(1/3).
    #[must_use]
    pub fn new(system: S) -> Self {
        Self { system, relative_step: epsilon::<T>().powf(constant(1.0 / 3.0)) }
    }
}

impl<S, T, const NX: usize, const NU: usize> ContinuousModel<NX, NU> for FiniteDifferences<S, T>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
{
    type Scalar = T;

    fn derivative(&self, t: T, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<SVector<T, NX>, DynamicsError> {
        self.system.rhs(t, x, u)
    }

    fn derivatives(
        &self,
        t: T,
        x: &SVector<T, NX>,
        u: &SVector<T, NU>,
    ) -> Result<Derivatives<T, NX, NU>, DynamicsError> {
        let value = self.system.rhs(t, x, u)?;
        let two = constant::<T>(2.0);
        let mut a = SMatrix::<T, NX, NX>::zeros();
        for j in 0..NX {
            let h = self.relative_step * x[j].abs().max(T::one());
            let (mut plus, mut minus) = (*x, *x);
            plus[j] += h;
            minus[j] -= h;
            let column = (self.system.rhs(t, &plus, u)? - self.system.rhs(t, &minus, u)?) / (two * h);
            a.set_column(j, &column);
        }
        let mut b = SMatrix::<T, NX, NU>::zeros();
        for k in 0..NU {
            let h = self.relative_step * u[k].abs().max(T::one());
            let (mut plus, mut minus) = (*u, *u);
            plus[k] += h;
            minus[k] -= h;
            let column = (self.system.rhs(t, x, &plus)? - self.system.rhs(t, x, &minus)?) / (two * h);
            b.set_column(k, &column);
        }
        Ok(Derivatives { value, a, b })
    }
}

/// Declares a [`ContinuousModel`] to be in mechanical phase-space form (see [`MechanicalModel`]): the wrapper's
/// user asserts that x = (q, v) and that the upper half of f is v, for example a [`FiniteDifferences`] of a
/// `robot!`, whose state is (q, q̇).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseSpace<M> {
    /// The model.
    pub model: M,
}

impl<M, const NX: usize, const NU: usize> ContinuousModel<NX, NU> for PhaseSpace<M>
where
    M: ContinuousModel<NX, NU>,
{
    type Scalar = M::Scalar;

    fn derivative(
        &self,
        t: M::Scalar,
        x: &SVector<M::Scalar, NX>,
        u: &SVector<M::Scalar, NU>,
    ) -> Result<SVector<M::Scalar, NX>, DynamicsError> {
        self.model.derivative(t, x, u)
    }

    fn derivatives(
        &self,
        t: M::Scalar,
        x: &SVector<M::Scalar, NX>,
        u: &SVector<M::Scalar, NU>,
    ) -> Result<Derivatives<M::Scalar, NX, NU>, DynamicsError> {
        self.model.derivatives(t, x, u)
    }
}

impl<M, const NX: usize, const NU: usize> MechanicalModel<NX, NU> for PhaseSpace<M> where M: ContinuousModel<NX, NU> {}
