//! Integrators for first-order systems: explicit Euler, classical RK4 and adaptive Dormand-Prince 5(4), with
//! located events ([`events`]); the stiff [`Radau5`] (with its dense output and events on the collocation
//! polynomial) and the automatic switch [`AutoSwitch`]; for mechanical systems in the canonical state z = (q, p)
//! the symplectic [`Variational`], [`GeneralizedLeapfrog`] and [`StormerVerlet`] ([`CanonicalIntegrator`],
//! [`canonical`]), and for systems with holonomic constraints [`Rattle`], the constrained variational integrator;
//! the trajectories they return and the failures that keep a partial trajectory.
//!
//! Every method implements [`Integrator`]. An integration returns the [`Trajectory`] from the initial point to the
//! end of the span, whose last time is exactly the end of the span, or an [`IntegrationFailure`] holding the
//! trajectory up to the failure. Spans may run backwards (t₁ < t₀), which integrates backwards in time; t₁ = t₀
//! returns the initial point alone without evaluating the dynamics.
//!
//! The controller is evaluated at every stage of every step, at the stage's time and state, so u = k(t, x) is true
//! state feedback and the methods keep their order of accuracy under it.

pub mod auto;
pub mod canonical;
pub mod differences;
mod dopri5;
mod euler;
pub mod events;
mod explicit;
mod failure;
mod fixed_step;
pub mod jacobian;
pub mod leapfrog;
pub mod lie_group;
mod lu;
mod observer;
pub mod radau;
pub mod radau_tableau;
pub mod rattle;
mod rk4;
pub mod step_control;
pub mod tableau;
mod trajectory;
pub mod variational;
pub mod verlet;

pub use auto::AutoSwitch;
pub use canonical::{CanonicalForceJacobians, CanonicalIntegrator, NewtonOptions, VariationalDerivatives};
pub use dopri5::{Dopri5Interpolant, DormandPrince};
pub use euler::Euler;
pub use events::{Crossing, Direction, Event, EventIntegrator, EventSolution};
pub use failure::IntegrationFailure;
pub use jacobian::{FiniteDifferences, JacobianSource, Linearized};
pub use leapfrog::GeneralizedLeapfrog;
pub use lie_group::{LieGroupEuler, LieGroupRk4};
pub use radau::Radau5;
pub use rattle::Rattle;
pub use rk4::Rk4;
pub use trajectory::{Iter, Stats, Trajectory};
pub use variational::Variational;
pub use verlet::StormerVerlet;

use nalgebra::SVector;

use crate::controller::{Controller, ZeroInput};
use crate::error::IntegrationError;
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::Real;

/// A method that integrates a [`FirstOrderSystem`] over a time span.
pub trait Integrator<T: Real> {
    /// Integrates ẋ = f(t, x, u) with u = `controller`(t, x) from `x0` at `span.0` to `span.1`.
    ///
    /// # Errors
    /// An [`IntegrationFailure`] with the trajectory up to the failure when the dynamics fail, a state becomes
    /// non-finite, the step size underflows or the step limit is reached; with an empty trajectory when an argument
    /// is invalid (a non-finite span, a bad step or tolerance) or `x0` is not finite, and for an adaptive method
    /// with [`ToleranceBelowPrecision`](IntegrationError::ToleranceBelowPrecision) when its tolerances are finer
    /// than the scalar type resolves at `x0`.
    fn integrate<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>;

    /// Integrates the unforced system, u = 0 (see [`ZeroInput`]).
    ///
    /// The number of inputs is inferred from the system when it implements a single [`FirstOrderSystem`].
    ///
    /// # Errors
    /// As [`integrate`](Self::integrate).
    fn integrate_free<S, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
    {
        self.integrate(system, span, x0, ZeroInput)
    }
}

/// Rejects a span with NaN or an infinite end.
fn check_span<T: Real>((t0, t1): (T, T)) -> Result<(), IntegrationError> {
    if t0.is_finite() && t1.is_finite() {
        Ok(())
    } else {
        Err(IntegrationError::InvalidArgument { reason: "the time span must be finite" })
    }
}

/// Rejects an initial state with NaN or an infinite component, reporting it at the initial time.
fn check_initial_state<T: Real, const NX: usize>(t0: T, x0: &SVector<T, NX>) -> Result<(), IntegrationError> {
    match explicit::first_non_finite(x0) {
        Some((index, value)) => Err(IntegrationError::NonFiniteState { t: crate::scalar::to_f64(t0), index, value }),
        None => Ok(()),
    }
}

/// Rejects tolerances finer than the scalar type resolves at the initial state: with s = ‖x₀‖∞, the tolerance of
/// the largest component, atol + rtol·s, must be at least ε·s (which always holds for rtol ≥ ε).
///
/// A NaN tolerance or state is left to the other checks, which reject it first.
fn check_precision<T: Real, const NX: usize>(rtol: T, atol: T, x0: &SVector<T, NX>) -> Result<(), IntegrationError> {
    let epsilon = crate::scalar::epsilon::<T>();
    let scale = x0.amax();
    if atol + rtol * scale < epsilon * scale {
        let f = crate::scalar::to_f64;
        Err(IntegrationError::ToleranceBelowPrecision {
            rtol: f(rtol),
            atol: f(atol),
            epsilon: f(epsilon),
            scale: f(scale),
        })
    } else {
        Ok(())
    }
}

/// The direction of integration: 1 forwards, −1 backwards.
fn direction<T: Real>(t0: T, t1: T) -> T {
    if t1 < t0 { -T::one() } else { T::one() }
}
