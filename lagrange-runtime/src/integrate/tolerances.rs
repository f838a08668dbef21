//! The tolerances and step bounds shared by the adaptive methods: [`Tolerances`].

use nalgebra::SVector;

use crate::error::IntegrationError;
use crate::integrate::check_precision;
use crate::scalar::{Real, constant};

/// The tolerances and step bounds of an adaptive method: [`DormandPrince`](super::DormandPrince),
/// [`Radau5`](super::Radau5) and [`AutoSwitch`](super::AutoSwitch), which hands the same values to both of its
/// methods.
///
/// A step is accepted when its error estimate, measured in the RMS norm of errᵢ / (atol + rtol·|xᵢ|), is at most
/// one, so `rtol` bounds the relative error of large components and `atol` the absolute error of those near zero.
/// Each method converts a `Tolerances` with `From` (`DormandPrince::from(tolerances)`), keeping its other options
/// at their defaults; `with_tolerances(rtol, atol)` is the short form with the other fields' defaults.
///
/// The default is rtol = atol = 10⁻⁶, the automatic first step, no bound on the step size but the span, and at
/// most 100 000 attempted steps; [`DormandPrince`](super::DormandPrince)'s own default loosens rtol to 10⁻³, as
/// SciPy's `solve_ivp` `RK45`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerances<T> {
    /// The relative tolerance, finite and non-negative ([`Radau5`](super::Radau5): positive); default 10⁻⁶.
    pub rtol: T,
    /// The absolute tolerance, finite and positive; default 10⁻⁶.
    pub atol: T,
    /// The size of the first attempted step, positive and finite; `None` (the default) lets the method choose:
    /// Dormand-Prince by Hairer's algorithm (Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*,
    /// 2nd ed., Sec. II.4, "Starting step size"), at the cost of one evaluation, and Radau IIA with 10⁻⁶ as
    /// `RADAU5` does (its controller grows the step by up to a factor 8 per step).
    pub initial_step: Option<T>,
    /// The largest step size, positive; `None` (the default) bounds it by the length of the span only.
    pub max_step: Option<T>,
    /// The largest number of attempted (accepted or rejected) steps before the integration fails with
    /// [`TooManySteps`](IntegrationError::TooManySteps); default 100 000.
    pub max_steps: usize,
}

impl<T: Real> Default for Tolerances<T> {
    fn default() -> Self {
        Self { rtol: constant(1e-6), atol: constant(1e-6), initial_step: None, max_step: None, max_steps: 100_000 }
    }
}

impl<T: Real> Tolerances<T> {
    /// The tolerances `rtol` and `atol` with the default step bounds.
    #[must_use]
    pub fn new(rtol: T, atol: T) -> Self {
        Self { rtol, atol, ..Self::default() }
    }

    /// The same tolerances with the first attempted step `step`.
    #[must_use]
    pub fn with_initial_step(self, step: T) -> Self {
        Self { initial_step: Some(step), ..self }
    }

    /// The same tolerances with steps no longer than `step`.
    #[must_use]
    pub fn with_max_step(self, step: T) -> Self {
        Self { max_step: Some(step), ..self }
    }

    /// The same tolerances with a limit of `max_steps` attempted steps.
    #[must_use]
    pub fn with_max_steps(self, max_steps: usize) -> Self {
        Self { max_steps, ..self }
    }

    /// Checks the fields, `rtol` only for being finite and non-negative.
    pub(crate) fn validate(&self) -> Result<(), IntegrationError> {
        let invalid = |reason| Err(IntegrationError::InvalidArgument { reason });
        if !(self.rtol >= T::zero() && self.rtol.is_finite()) {
            return invalid("the relative tolerance must be finite and non-negative");
        }
        if !(self.atol > T::zero() && self.atol.is_finite()) {
            return invalid("the absolute tolerance must be finite and positive");
        }
        if let Some(h) = self.initial_step
            && !(h > T::zero() && h.is_finite())
        {
            return invalid("the initial step must be positive and finite");
        }
        // An infinite maximum step is no bound at all, which is allowed; NaN is not positive.
        if let Some(h) = self.max_step
            && h.partial_cmp(&T::zero()) != Some(core::cmp::Ordering::Greater)
        {
            return invalid("the maximum step must be positive");
        }
        Ok(())
    }

    /// Rejects tolerances finer than the scalar type resolves at the initial state `x0`.
    pub(crate) fn check_precision<const NX: usize>(&self, x0: &SVector<T, NX>) -> Result<(), IntegrationError> {
        check_precision(self.rtol, self.atol, x0)
    }
}
