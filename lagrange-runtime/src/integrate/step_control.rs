//! Step-size control for adaptive methods: Hairer's PI controller, separate from any particular method.
//!
//! The controller sees only the scaled error norm of each attempted step (≤ 1 means the tolerances are met) and
//! the step size; the method computes the error. The rule is that of Hairer's code `DOPRI5`: Hairer, Nørsett &
//! Wanner, *Solving Ordinary Differential Equations I*, 2nd ed., Sec. II.4, eq. (4.13) for the basic rule, and
//! Hairer & Wanner, *Solving Ordinary Differential Equations II*, Sec. IV.2, for the stabilized (PI) version after
//! K. Gustafsson, "Control theoretic techniques for stepsize selection in explicit Runge-Kutta methods", *ACM
//! TOMS* 17 (1991) 533–554.

use crate::error::IntegrationError;
use crate::scalar::{Real, constant};

/// The parameters of the PI step-size controller, with Hairer's defaults.
///
/// An accepted step of error norm `err` is followed by a step `h·clamp(safety·err_prev^beta / err^alpha,
/// min_factor, max_factor)` with alpha = 1/k − 0.75·beta, where k is the order of the error estimate plus one and
/// `err_prev` the error norm of the previous accepted step. A rejected step is retried with
/// `h·max(safety / err^alpha, min_factor)`, and the step after a rejection does not grow. `beta = 0` is the plain
/// integral controller of Hairer, Nørsett & Wanner, eq. (4.13).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PiControl {
    /// The safety factor that aims a little below the tolerance, in (0, 1]; default 0.9.
    pub safety: f64,
    /// The smallest factor a step may shrink by, in (0, 1]; default 0.2.
    pub min_factor: f64,
    /// The largest factor a step may grow by, at least 1; default 10.
    pub max_factor: f64,
    /// The weight of the previous error, in [0, 0.2]; default 0.04 as in `DOPRI5` (0 turns the PI controller into
    /// an I controller).
    pub beta: f64,
}

impl Default for PiControl {
    fn default() -> Self {
        Self { safety: 0.9, min_factor: 0.2, max_factor: 10.0, beta: 0.04 }
    }
}

impl PiControl {
    /// Checks that every parameter is in its documented range.
    ///
    /// # Errors
    /// [`IntegrationError::InvalidArgument`] naming the first parameter out of range (NaN is out of every range).
    pub fn validate(&self) -> Result<(), IntegrationError> {
        let invalid = |reason| Err(IntegrationError::InvalidArgument { reason });
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return invalid("the step-control safety factor must be in (0, 1]");
        }
        if !(self.min_factor > 0.0 && self.min_factor <= 1.0) {
            return invalid("the step-control minimum factor must be in (0, 1]");
        }
        if !(self.max_factor >= 1.0 && self.max_factor.is_finite()) {
            return invalid("the step-control maximum factor must be finite and at least 1");
        }
        if !(0.0..=0.2).contains(&self.beta) {
            return invalid("the step-control beta must be in [0, 0.2]");
        }
        Ok(())
    }
}

/// What to do with an attempted step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum StepDecision<T> {
    /// The error is within the tolerances: keep the step and continue with `next_step`.
    Accept {
        /// The size of the next step.
        next_step: T,
    },
    /// The error is too large (or not finite): retry from the same point with `next_step`.
    Reject {
        /// The size of the retried step, smaller than the rejected one.
        next_step: T,
    },
}

/// The running state of the PI controller over one integration.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepSizeController<T> {
    safety: T,
    min_factor: T,
    max_factor: T,
    alpha: T,
    beta: T,
    previous_error: T,
    after_rejection: bool,
}

impl<T: Real> StepSizeController<T> {
    /// The smallest previous error the PI term uses, as in `DOPRI5`, so that an exact step does not explode the
    /// next factor.
    const MIN_PREVIOUS_ERROR: f64 = 1e-4;

    /// A controller for an error estimate of order `estimate_order` (4 for DOPRI5), that is, a local error that
    /// scales as h^(estimate_order + 1).
    ///
    /// # Errors
    /// [`IntegrationError::InvalidArgument`] when `control` is out of range or `estimate_order` is zero.
    pub fn new(control: &PiControl, estimate_order: usize) -> Result<Self, IntegrationError> {
        control.validate()?;
        if estimate_order == 0 {
            return Err(IntegrationError::InvalidArgument { reason: "the error estimate must have positive order" });
        }
        let alpha = 1.0 / (estimate_order as f64 + 1.0) - 0.75 * control.beta;
        if alpha <= 0.0 {
            return Err(IntegrationError::InvalidArgument {
                reason: "the step-control beta is too large for the order",
            });
        }
        Ok(Self {
            safety: constant(control.safety),
            min_factor: constant(control.min_factor),
            max_factor: constant(control.max_factor),
            alpha: constant(alpha),
            beta: constant(control.beta),
            previous_error: constant(Self::MIN_PREVIOUS_ERROR),
            after_rejection: false,
        })
    }

    /// Decides on a step of size `step` (positive) whose scaled error norm is `error`.
    ///
    /// A non-finite error (a stage overflowed or the dynamics returned NaN) rejects the step with the largest
    /// allowed reduction.
    pub fn decide(&mut self, error: T, step: T) -> StepDecision<T> {
        if !error.is_finite() {
            self.after_rejection = true;
            return StepDecision::Reject { next_step: step * self.min_factor };
        }
        let growth = error.powf(self.alpha);
        if error <= T::one() {
            // An exact step (error 0) gives an infinite ratio, which the clamp turns into `max_factor`.
            let ratio = self.safety * self.previous_error.powf(self.beta) / growth;
            let mut factor = self.max_factor.min(self.min_factor.max(ratio));
            if self.after_rejection {
                factor = factor.min(T::one());
            }
            self.previous_error = error.max(constant(Self::MIN_PREVIOUS_ERROR));
            self.after_rejection = false;
            StepDecision::Accept { next_step: step * factor }
        } else {
            self.after_rejection = true;
            StepDecision::Reject { next_step: step * self.min_factor.max(self.safety / growth) }
        }
    }

    /// Rejects a step without an error estimate, shrinking it by the largest allowed reduction.
    ///
    /// Used when a stage state is not finite, so the error cannot be computed.
    pub fn reject(&mut self, step: T) -> T {
        self.after_rejection = true;
        step * self.min_factor
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn controller() -> StepSizeController<f64> {
        StepSizeController::new(&PiControl::default(), 4).unwrap()
    }

    fn next(decision: StepDecision<f64>) -> (bool, f64) {
        match decision {
            StepDecision::Accept { next_step } => (true, next_step),
            StepDecision::Reject { next_step } => (false, next_step),
        }
    }

    #[test]
    fn accepts_within_tolerance_and_rejects_beyond() {
        let mut c = controller();
        let (accepted, h) = next(c.decide(0.5, 1.0));
        // 0.9 · (1e-4)^0.04 / 0.5^0.17 with alpha = 0.2 − 0.75·0.04 = 0.17.
        assert!(accepted);
        assert!((h - 0.9 * 1e-4f64.powf(0.04) / 0.5f64.powf(0.17)).abs() < 1e-15, "{h}");
        let (accepted, h) = next(c.decide(3.0, 1.0));
        assert!(!accepted);
        assert!((h - 0.9 / 3.0f64.powf(0.17)).abs() < 1e-15, "{h}");
    }

    #[test]
    fn factors_are_clamped() {
        let mut c = controller();
        assert_eq!(next(c.decide(0.0, 1.0)), (true, 10.0));
        assert_eq!(next(c.decide(1e30, 1.0)), (false, 0.2));
        assert_eq!(next(c.decide(f64::NAN, 1.0)), (false, 0.2));
        assert_eq!(next(c.decide(f64::INFINITY, 1.0)), (false, 0.2));
        assert_eq!(c.reject(1.0), 0.2);
    }

    #[test]
    fn no_growth_right_after_a_rejection() {
        let mut c = controller();
        assert!(!next(c.decide(2.0, 1.0)).0);
        assert_eq!(next(c.decide(0.0, 0.5)), (true, 0.5));
        // The following step may grow again.
        assert_eq!(next(c.decide(0.0, 0.5)), (true, 5.0));
    }

    #[test]
    fn rejects_bad_parameters() {
        for bad in [
            PiControl { safety: 0.0, ..PiControl::default() },
            PiControl { safety: f64::NAN, ..PiControl::default() },
            PiControl { min_factor: 1.5, ..PiControl::default() },
            PiControl { max_factor: 0.5, ..PiControl::default() },
            PiControl { max_factor: f64::INFINITY, ..PiControl::default() },
            PiControl { beta: -0.1, ..PiControl::default() },
            PiControl { beta: f64::NAN, ..PiControl::default() },
        ] {
            assert!(matches!(StepSizeController::<f64>::new(&bad, 4), Err(IntegrationError::InvalidArgument { .. })));
        }
        assert!(StepSizeController::<f64>::new(&PiControl::default(), 0).is_err());
        // beta = 0.2 is allowed for order 4 (alpha = 0.05) but not for order 9 (alpha = 0.1 − 0.15 < 0).
        let strong = PiControl { beta: 0.2, ..PiControl::default() };
        assert!(StepSizeController::<f64>::new(&strong, 4).is_ok());
        assert!(StepSizeController::<f64>::new(&strong, 9).is_err());
    }
}
