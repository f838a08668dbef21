//! Discrete-time models x' = F(x, u) and their step derivatives: explicit Euler, semi-implicit Euler and RK4 of a
//! continuous model, each with the exact Jacobian of the whole step.

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::optimal::model::{ContinuousModel, MechanicalModel};
use crate::scalar::{Real, constant};

/// The next state of one step and its Jacobians: δx' ≈ Fx δx + Fu δu.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepJacobians<T: Real, const NX: usize, const NU: usize> {
    /// x' = F(x, u).
    pub next: SVector<T, NX>,
    /// Fx = ∂F/∂x.
    pub fx: SMatrix<T, NX, NX>,
    /// Fu = ∂F/∂u.
    pub fu: SMatrix<T, NX, NU>,
}

/// A discrete-time model xₖ₊₁ = F(k, xₖ, uₖ) with its Jacobians: what the trajectory optimisers consume.
///
/// The knot index k lets a model vary along the horizon (the discretisations below evaluate the continuous model
/// at tₖ = t₀ + k·h). A user may implement it directly for a model that is discrete by nature.
pub trait DiscreteModel<const NX: usize, const NU: usize> {
    /// The scalar type of states and inputs.
    type Scalar: Real;

    /// x' = F(k, x, u).
    ///
    /// # Errors
    /// The error of the dynamics inside the step.
    fn step(
        &self,
        k: usize,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<SVector<Self::Scalar, NX>, DynamicsError>;

    /// x' and the Jacobians Fx = ∂F/∂x, Fu = ∂F/∂u.
    ///
    /// # Errors
    /// The error of the dynamics inside the step.
    fn step_jacobians(
        &self,
        k: usize,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<StepJacobians<Self::Scalar, NX, NU>, DynamicsError>;

    /// The step h when this model is a semi-implicit Euler step of a mechanical model, x = (q, v) with `NX` = 2n,
    /// whose Jacobians have the form Fx = [I 0; 0 0] + [h I; I] D and Fu = [h I; I] G with D, G their lower n rows
    /// (∂v'/∂x and ∂v'/∂u): the backward pass of the solvers then multiplies by D and G alone, about half the work.
    /// `None`, the default, for any other model.
    fn semi_implicit_step(&self) -> Option<Self::Scalar> {
        None
    }
}

/// The time of knot `k`, t₀ + k·h.
fn knot_time<T: Real>(start: T, dt: T, k: usize) -> T {
    start + dt * constant::<T>(k as f64)
}

/// Explicit Euler: x' = x + h f(t, x, u), Fx = I + h A, Fu = h B.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExplicitEuler<M, T> {
    /// The continuous model.
    pub model: M,
    /// The step h.
    pub dt: T,
    /// The time t₀ of knot 0.
    pub start: T,
}

impl<M, T: Real> ExplicitEuler<M, T> {
    /// The discretisation of `model` with step `dt`, knot 0 at t = 0.
    #[must_use]
    pub fn new(model: M, dt: T) -> Self {
        Self { model, dt, start: T::zero() }
    }
}

impl<M, T, const NX: usize, const NU: usize> DiscreteModel<NX, NU> for ExplicitEuler<M, T>
where
    T: Real,
    M: ContinuousModel<NX, NU, Scalar = T>,
{
    type Scalar = T;

    fn step(&self, k: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<SVector<T, NX>, DynamicsError> {
        let f = self.model.derivative(knot_time(self.start, self.dt, k), x, u)?;
        Ok(x + f * self.dt)
    }

    fn step_jacobians(
        &self,
        k: usize,
        x: &SVector<T, NX>,
        u: &SVector<T, NU>,
    ) -> Result<StepJacobians<T, NX, NU>, DynamicsError> {
        let d = self.model.derivatives(knot_time(self.start, self.dt, k), x, u)?;
        Ok(StepJacobians { next: x + d.value * self.dt, fx: SMatrix::identity() + d.a * self.dt, fu: d.b * self.dt })
    }
}

/// Semi-implicit (symplectic) Euler of a mechanical model, x = (q, v): v' = v + h a(t, q, v, u), q' = q + h v'.
///
/// This is Crocoddyl's `IntegratedActionModelEuler`. With the acceleration's Jacobians a_x = ∂a/∂x (the lower rows
/// of A) and a_u, the step's are ∂v'/∂x = [0, I] + h a_x, ∂v'/∂u = h a_u, ∂q'/∂x = [I, 0] + h ∂v'/∂x and
/// ∂q'/∂u = h ∂v'/∂u.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SemiImplicitEuler<M, T> {
    /// The mechanical model.
    pub model: M,
    /// The step h.
    pub dt: T,
    /// The time t₀ of knot 0.
    pub start: T,
}

impl<M, T: Real> SemiImplicitEuler<M, T> {
    /// The discretisation of `model` with step `dt`, knot 0 at t = 0.
    #[must_use]
    pub fn new(model: M, dt: T) -> Self {
        Self { model, dt, start: T::zero() }
    }
}

impl<M, T, const NX: usize, const NU: usize> DiscreteModel<NX, NU> for SemiImplicitEuler<M, T>
where
    T: Real,
    M: MechanicalModel<NX, NU, Scalar = T>,
{
    type Scalar = T;

    fn step(&self, k: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<SVector<T, NX>, DynamicsError> {
        const { assert!(NX.is_multiple_of(2), "a mechanical state is (q, v)") };
        let n = NX / 2;
        let f = self.model.derivative(knot_time(self.start, self.dt, k), x, u)?;
        let mut next = *x;
        for i in 0..n {
            next[n + i] = x[n + i] + self.dt * f[n + i];
            next[i] = x[i] + self.dt * next[n + i];
        }
        Ok(next)
    }

    fn step_jacobians(
        &self,
        k: usize,
        x: &SVector<T, NX>,
        u: &SVector<T, NU>,
    ) -> Result<StepJacobians<T, NX, NU>, DynamicsError> {
        const { assert!(NX.is_multiple_of(2), "a mechanical state is (q, v)") };
        let n = NX / 2;
        let h = self.dt;
        let d = self.model.derivatives(knot_time(self.start, h, k), x, u)?;
        let mut next = *x;
        let mut fx = SMatrix::<T, NX, NX>::identity();
        let mut fu = SMatrix::<T, NX, NU>::zeros();
        for i in 0..n {
            next[n + i] = x[n + i] + h * d.value[n + i];
            next[i] = x[i] + h * next[n + i];
            for j in 0..NX {
                fx[(n + i, j)] += h * d.a[(n + i, j)];
                let velocity = fx[(n + i, j)];
                fx[(i, j)] += h * velocity;
            }
            for j in 0..NU {
                let velocity = h * d.b[(n + i, j)];
                fu[(n + i, j)] = velocity;
                fu[(i, j)] = h * velocity;
            }
        }
        Ok(StepJacobians { next, fx, fu })
    }

    /// h: the upper rows of Fx and Fu above are [I 0] + h times their lower rows, and h times them.
    fn semi_implicit_step(&self) -> Option<T> {
        Some(self.dt)
    }
}

/// The classical fourth-order Runge-Kutta step with the input held over the step, and its exact Jacobian by the
/// chain rule through the four stages.
///
/// With k₁ = f(t, x), k₂ = f(t + h/2, x + h/2 k₁), k₃ = f(t + h/2, x + h/2 k₂), k₄ = f(t + h, x + h k₃) and
/// x' = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄), the stage derivatives are ∂k₁/∂x = A₁,
/// ∂k₂/∂x = A₂ (I + h/2 ∂k₁/∂x), ∂k₃/∂x = A₃ (I + h/2 ∂k₂/∂x), ∂k₄/∂x = A₄ (I + h ∂k₃/∂x), and for the input
/// ∂k₁/∂u = B₁, ∂k₂/∂u = A₂ h/2 ∂k₁/∂u + B₂ and so on, where Aᵢ, Bᵢ are the model's Jacobians at stage i.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rk4<M, T> {
    /// The continuous model.
    pub model: M,
    /// The step h.
    pub dt: T,
    /// The time t₀ of knot 0.
    pub start: T,
}

impl<M, T: Real> Rk4<M, T> {
    /// The discretisation of `model` with step `dt`, knot 0 at t = 0.
    #[must_use]
    pub fn new(model: M, dt: T) -> Self {
        Self { model, dt, start: T::zero() }
    }
}

impl<M, T, const NX: usize, const NU: usize> DiscreteModel<NX, NU> for Rk4<M, T>
where
    T: Real,
    M: ContinuousModel<NX, NU, Scalar = T>,
{
    type Scalar = T;

    fn step(&self, k: usize, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<SVector<T, NX>, DynamicsError> {
        let h = self.dt;
        let half = h * constant::<T>(0.5);
        let t = knot_time(self.start, h, k);
        let k1 = self.model.derivative(t, x, u)?;
        let k2 = self.model.derivative(t + half, &(x + k1 * half), u)?;
        let k3 = self.model.derivative(t + half, &(x + k2 * half), u)?;
        let k4 = self.model.derivative(t + h, &(x + k3 * h), u)?;
        Ok(x + (k1 + (k2 + k3) * constant::<T>(2.0) + k4) * (h / constant::<T>(6.0)))
    }

    fn step_jacobians(
        &self,
        k: usize,
        x: &SVector<T, NX>,
        u: &SVector<T, NU>,
    ) -> Result<StepJacobians<T, NX, NU>, DynamicsError> {
        let h = self.dt;
        let half = h * constant::<T>(0.5);
        let two = constant::<T>(2.0);
        let t = knot_time(self.start, h, k);
        let identity = SMatrix::<T, NX, NX>::identity();
        let d1 = self.model.derivatives(t, x, u)?;
        let (k1x, k1u) = (d1.a, d1.b);
        let d2 = self.model.derivatives(t + half, &(x + d1.value * half), u)?;
        let k2x = d2.a * (identity + k1x * half);
        let k2u = d2.a * k1u * half + d2.b;
        let d3 = self.model.derivatives(t + half, &(x + d2.value * half), u)?;
        let k3x = d3.a * (identity + k2x * half);
        let k3u = d3.a * k2u * half + d3.b;
        let d4 = self.model.derivatives(t + h, &(x + d3.value * h), u)?;
        let k4x = d4.a * (identity + k3x * h);
        let k4u = d4.a * k3u * h + d4.b;
        let sixth = h / constant::<T>(6.0);
        Ok(StepJacobians {
            next: x + (d1.value + (d2.value + d3.value) * two + d4.value) * sixth,
            fx: identity + (k1x + (k2x + k3x) * two + k4x) * sixth,
            fu: (k1u + (k2u + k3u) * two + k4u) * sixth,
        })
    }
}
