//! Explicit Euler, the first-order fixed-step method x ← x + h·f(t, x, u).

use crate::integrate::fixed_step;
use crate::scalar::Real;

/// Explicit Euler with a fixed step (see [`EXPLICIT_EULER`](super::EXPLICIT_EULER)): one evaluation per step, global error O(h).
///
/// Steps have size `step`; the last one is shortened to end exactly at the end of the span, or stretched by less
/// than 1% of a step when the span is a whole number of steps up to rounding. Mostly useful as a reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Euler<T> {
    /// The step size, positive and finite; a reversed span steps backwards with the same size.
    pub step: T,
    /// The largest number of steps before the integration fails with
    /// [`TooManySteps`](crate::error::IntegrationError::TooManySteps); default 1 000 000.
    pub max_steps: usize,
}

impl<T: Real> Euler<T> {
    /// Explicit Euler with step `step` and the default step limit.
    #[must_use]
    pub fn new(step: T) -> Self {
        Self { step, max_steps: fixed_step::DEFAULT_MAX_STEPS }
    }

    /// The same method with a step limit of `max_steps`.
    #[must_use]
    pub fn with_max_steps(self, max_steps: usize) -> Self {
        Self { max_steps, ..self }
    }
}
