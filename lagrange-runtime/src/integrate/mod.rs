//! Integrators for first-order systems: explicit Euler, classical RK4 and adaptive Dormand-Prince 5(4), with
//! located events ([`Event`], [`EventIntegrator`]); the stiff [`Radau5`] (with its dense output and events on the collocation
//! polynomial) and the automatic switch [`AutoSwitch`]; for mechanical systems in the canonical state z = (q, p)
//! the symplectic [`Variational`], [`GeneralizedLeapfrog`] and [`StormerVerlet`] ([`CanonicalIntegrator`]), and for systems with holonomic constraints [`Rattle`], the constrained variational integrator;
//! the trajectories they return and the failures that keep a partial trajectory.
//!
//! Every method implements [`Integrator`]. An integration returns the [`Trajectory`] from the initial point to the
//! end of the span, whose last time is exactly the end of the span, or an [`IntegrationFailure`] holding the
//! trajectory up to the failure. Spans may run backwards (t₁ < t₀), which integrates backwards in time; t₁ = t₀
//! returns the initial point alone without evaluating the dynamics.
//!
//! The controller is evaluated at every stage of every step, at the stage's time and state, so u = k(t, x) is true
//! state feedback and the methods keep their order of accuracy under it.

#[cfg(feature = "std")]
mod auto;
#[cfg(feature = "std")]
mod canonical;
mod derivatives;
mod differences;
#[cfg(feature = "std")]
mod dopri5;
#[cfg(feature = "std")]
mod euler;
#[cfg(feature = "std")]
mod events;
#[cfg(feature = "std")]
mod explicit;
#[cfg(feature = "std")]
mod failure;
#[cfg(feature = "std")]
mod fixed_step;
#[cfg(feature = "std")]
mod jacobian;
#[cfg(feature = "std")]
mod leapfrog;
#[cfg(feature = "std")]
mod lie_group;
#[cfg(feature = "std")]
mod lu;
#[cfg(feature = "std")]
mod observer;
#[cfg(feature = "std")]
mod radau;
#[cfg(feature = "std")]
mod radau_tableau;
#[cfg(feature = "std")]
mod rattle;
#[cfg(feature = "std")]
mod rk4;
#[cfg(feature = "std")]
mod step_control;
#[cfg(feature = "std")]
mod tableau;
#[cfg(feature = "std")]
mod tolerances;
#[cfg(feature = "std")]
mod trajectory;
#[cfg(feature = "std")]
mod variational;
#[cfg(feature = "std")]
mod verlet;

#[cfg(feature = "std")]
pub use auto::AutoSwitch;
#[cfg(feature = "std")]
pub use canonical::{CanonicalIntegrator, NewtonOptions};
pub use derivatives::{CanonicalForceJacobians, VariationalDerivatives};
pub use differences::{central_jacobian, central_jacobian_infallible, central_step};
#[cfg(feature = "std")]
pub use dopri5::{Dopri5Interpolant, DormandPrince};
#[cfg(feature = "std")]
pub use euler::Euler;
#[cfg(feature = "std")]
pub use events::{Crossing, Direction, Event, EventIntegrator, EventSolution, MAX_CERTIFY_EVALUATIONS};
#[cfg(feature = "std")]
pub use failure::IntegrationFailure;
#[cfg(feature = "std")]
pub use jacobian::{ClosedLoop, FiniteDifferences, JacobianSource, Linearized};
#[cfg(feature = "std")]
pub use leapfrog::GeneralizedLeapfrog;
#[cfg(feature = "std")]
pub use lie_group::{LieGroupEuler, LieGroupRk4, QUATERNION_TOLERANCE};
#[cfg(feature = "std")]
pub use radau::Radau5;
#[cfg(feature = "std")]
pub use radau_tableau::{RADAU_IIA_5, RadauTableau};
#[cfg(feature = "std")]
pub use rattle::{Rattle, canonical_force};
#[cfg(feature = "std")]
pub use rk4::Rk4;
#[cfg(feature = "std")]
pub use step_control::{PiControl, StepDecision, StepSizeController};
#[cfg(feature = "std")]
pub use tableau::{
    ButcherTableau, CLASSICAL_RK4, DORMAND_PRINCE_54, DORMAND_PRINCE_54_DENSE, EXPLICIT_EULER, EmbeddedTableau,
};
#[cfg(feature = "std")]
pub use tolerances::Tolerances;
#[cfg(feature = "std")]
pub use trajectory::{Iter, Stats, Trajectory};
#[cfg(feature = "std")]
pub use variational::Variational;
#[cfg(feature = "std")]
pub use verlet::StormerVerlet;

#[cfg(feature = "std")]
use nalgebra::SVector;

#[cfg(feature = "std")]
use crate::controller::{Controller, ZeroInput};
#[cfg(feature = "std")]
use crate::error::IntegrationError;
#[cfg(feature = "std")]
use crate::integrate::failure::finish;
#[cfg(feature = "std")]
use crate::integrate::observer::{Recorder, StepLoop};
#[cfg(feature = "std")]
use crate::mechanics::system::FirstOrderSystem;
#[cfg(feature = "std")]
use crate::scalar::Real;

/// A method that integrates a [`FirstOrderSystem`] over a time span.
#[cfg(feature = "std")]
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

/// Implements [`Integrator`] and [`EventIntegrator`] for methods with a [`StepLoop`]: the integration records
/// every accepted step, the one with events locates them on each step's continuous extension.
#[cfg(feature = "std")]
macro_rules! observed_integrators {
    ($($method:ident),*) => {$(
        impl<T: Real> Integrator<T> for $method<T> {
            fn integrate<S, C, const NX: usize, const NU: usize>(
                &self,
                system: &S,
                span: (T, T),
                x0: SVector<T, NX>,
                controller: C,
            ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
            where
                S: FirstOrderSystem<NX, NU, Scalar = T>,
                C: Controller<T, NX, NU>,
            {
                let mut recorder = Recorder::with_capacity(self.reserved_points(span, &x0));
                let (stats, result) = self.observe_steps(system, span, x0, controller, &mut recorder);
                finish(recorder.trajectory, stats, result)
            }
        }

        impl<T: Real> EventIntegrator<T> for $method<T> {
            fn integrate_with_events<S, C, const NX: usize, const NU: usize>(
                &self,
                system: &S,
                span: (T, T),
                x0: SVector<T, NX>,
                controller: C,
                events: &[Event<'_, T, NX>],
            ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
            where
                S: FirstOrderSystem<NX, NU, Scalar = T>,
                C: Controller<T, NX, NU>,
            {
                events::integrate_with_events(self, system, span, x0, controller, events)
            }
        }
    )*};
}

#[cfg(feature = "std")]
observed_integrators!(Euler, Rk4, DormandPrince, Radau5);

/// Rejects a span with NaN or an infinite end.
#[cfg(feature = "std")]
fn check_span<T: Real>((t0, t1): (T, T)) -> Result<(), IntegrationError> {
    if t0.is_finite() && t1.is_finite() {
        Ok(())
    } else {
        Err(IntegrationError::InvalidArgument { reason: "the time span must be finite" })
    }
}

/// Rejects an initial state with NaN or an infinite component, reporting it at the initial time.
#[cfg(feature = "std")]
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
#[cfg(feature = "std")]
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
#[cfg(feature = "std")]
fn direction<T: Real>(t0: T, t1: T) -> T {
    if t1 < t0 { -T::one() } else { T::one() }
}
