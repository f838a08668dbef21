//! The classical fourth-order Runge-Kutta method with a fixed step.

use crate::integrate::fixed_step;
use crate::scalar::Real;

/// Classical RK4 with a fixed step (see [`CLASSICAL_RK4`](super::CLASSICAL_RK4)): four evaluations per step, global error O(h⁴).
///
/// Steps have size `step`; the last one is shortened to end exactly at the end of the span, or stretched by less
/// than 1% of a step when the span is a whole number of steps up to rounding.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rk4<T> {
    /// The step size, positive and finite; a reversed span steps backwards with the same size.
    pub step: T,
    /// The largest number of steps before the integration fails with
    /// [`TooManySteps`](crate::error::IntegrationError::TooManySteps); default 1 000 000.
    pub max_steps: usize,
}

impl<T: Real> Rk4<T> {
    /// Classical RK4 with step `step` and the default step limit.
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
