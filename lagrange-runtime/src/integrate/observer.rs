//! What the step loops report to: one [`Observer`] trait for every method's loop, and the [`Step`] it is shown.
//!
//! A step loop validates its arguments, reports the initial point to [`Observer::start`], then every accepted step
//! to [`Observer::step`], which records what it needs and may end the integration inside that step (a terminal
//! event) or fail it. Recording the steps ([`Recorder`]), sampling the solution at requested times, locating events
//! and watching for stiffness are observers of the same loops. An observer that needs only the ends of a step and
//! its continuous extension is written once for every method, over the [`Step`] trait; one that needs a method's
//! own quantities (the stages of Dormand-Prince, the stiffness estimate of Radau IIA) observes that method's step
//! type alone.
//!
//! The methods whose loops are observers' ([`StepLoop`]: Euler, RK4, Dormand-Prince, Radau IIA) share one body of
//! [`Integrator`](super::Integrator) (a [`Recorder`]) and one of [`EventIntegrator`](super::EventIntegrator) (the
//! event locator), written once in `integrate/mod.rs`.

use core::ops::ControlFlow;

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::{Stats, Trajectory};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::Real;

/// The ends of an accepted step, all that most observers need.
pub(crate) struct Ends<'a, T: Real, const NX: usize> {
    /// The time at the start of the step.
    pub(crate) t0: T,
    /// The time at the end of the step.
    pub(crate) t1: T,
    /// The state at the end of the step.
    pub(crate) x1: &'a SVector<T, NX>,
}

/// One accepted step as a step loop shows it to its observer: its ends and, on demand, its continuous extension.
pub(crate) trait Step<T: Real, const NX: usize> {
    /// The times at both ends of the step and the state at its end.
    fn ends(&self) -> Ends<'_, T, NX>;

    /// The step's continuous extension x̃(t), for t between its ends: Dormand-Prince's dense output or Radau IIA's
    /// collocation polynomial, which cost no evaluation, or for a fixed-step method the cubic Hermite interpolant of
    /// the ends and their derivatives, which costs one evaluation of the dynamics.
    ///
    /// # Errors
    /// The failure of that evaluation.
    fn extension(&mut self) -> Result<impl Fn(T) -> SVector<T, NX> + use<Self, T, NX>, IntegrationError>;
}

/// What a step loop reports its progress to: the validated initial point, then every accepted step of type `S`.
pub(crate) trait Observer<T: Real, const NX: usize, S> {
    /// The validated initial point.
    fn start(&mut self, t: T, x: &SVector<T, NX>);

    /// An accepted step. [`ControlFlow::Break`] ends the integration inside it, at the point the observer recorded
    /// last (a terminal event).
    ///
    /// # Errors
    /// A failed evaluation of the dynamics the observer asked for, which fails the integration there.
    fn step(&mut self, step: &mut S) -> Result<ControlFlow<()>, IntegrationError>;
}

/// Records the initial point and the end of every accepted step: the trajectory of a plain integration.
pub(crate) struct Recorder<T: Real, const NX: usize> {
    /// The points recorded so far.
    pub(crate) trajectory: Trajectory<T, NX>,
}

impl<T: Real, const NX: usize> Recorder<T, NX> {
    /// A recorder with room for `points` points.
    pub(crate) fn with_capacity(points: usize) -> Self {
        Self { trajectory: Trajectory::with_capacity(points) }
    }
}

impl<T: Real, const NX: usize, S: Step<T, NX>> Observer<T, NX, S> for Recorder<T, NX> {
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        self.trajectory.push(t, *x);
    }

    fn step(&mut self, step: &mut S) -> Result<ControlFlow<()>, IntegrationError> {
        let Ends { t1, x1, .. } = step.ends();
        self.trajectory.push(t1, *x1);
        Ok(ControlFlow::Continue(()))
    }
}

/// A method whose step loop reports to an [`Observer`], over which [`Integrator`](super::Integrator) and
/// [`EventIntegrator`](super::EventIntegrator) are implemented once.
pub(crate) trait StepLoop<T: Real> {
    /// What the loop shows its observer of an accepted step.
    type Accepted<'s, const NX: usize>: Step<T, NX>
    where
        T: 's;

    /// The number of points to reserve for the trajectory of an integration over `span` from `x0`: the grid of a
    /// fixed-step method; none for an adaptive one.
    fn reserved_points<const NX: usize>(&self, _span: (T, T), _x0: &SVector<T, NX>) -> usize {
        0
    }

    /// Runs the integration, reporting the validated initial point and every accepted step to `observer`, until
    /// the end of the span or until the observer stops it; returns the work done and how the loop ended.
    fn observe_steps<S, C, O, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        observer: &mut O,
    ) -> (Stats, Result<(), IntegrationError>)
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        O: for<'s> Observer<T, NX, Self::Accepted<'s, NX>>;
}
