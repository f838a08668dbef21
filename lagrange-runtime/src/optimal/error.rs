//! Why a trajectory optimisation or a shooting solve gave no answer, with the knot, iteration and values.

use thiserror::Error;

use crate::error::{DynamicsError, IntegrationError};

/// Why an optimal-control solve failed.
///
/// Every variant carries its values as `f64` and the knot or iteration where it happened, so that no error type
/// depends on the sizes or the scalar type.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum OcpError {
    /// The iteration limit was reached, or the regularisation grew to its maximum, before the stopping test held.
    #[error(
        "no convergence after {iterations} iterations: cost {cost:e}, last step {step}, stopping value {stop:e}, \
         largest gap {gaps:e}, regularisation {regularization:e}"
    )]
    NotConverged {
        /// The iterations done.
        iterations: usize,
        /// The cost of the last accepted trajectory.
        cost: f64,
        /// The step length of the last line search (the smallest tried when none was accepted).
        step: f64,
        /// The last value of the stopping test |d₁ + d₂/2|.
        stop: f64,
        /// The largest gap |f(xₖ, uₖ) − xₖ₊₁|∞ of the last trajectory.
        gaps: f64,
        /// The regularisation at the end.
        regularization: f64,
    },
    /// A control bound has its lower end above its upper end, or is NaN.
    #[error("control bound {index}: lower {lower} is not at most upper {upper}")]
    InvalidBounds {
        /// The input's index.
        index: usize,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A cost evaluated to NaN or an infinity on the trajectory being linearised.
    #[error("the cost at knot {knot} is {value}")]
    NonFiniteCost {
        /// The knot (the horizon length for the terminal cost).
        knot: usize,
        /// The offending value.
        value: f64,
    },
    /// The dynamics failed on the trajectory being linearised.
    #[error("the dynamics failed at knot {knot}")]
    Dynamics {
        /// The knot of the failed step.
        knot: usize,
        /// Why the step failed.
        #[source]
        source: DynamicsError,
    },
    /// The initial guess or the initial state does not fit the problem.
    #[error("the guess has {found} {what}, the problem needs {expected}")]
    GuessLength {
        /// `states` or `controls`.
        what: &'static str,
        /// The length the horizon needs.
        expected: usize,
        /// The length given.
        found: usize,
    },
    /// A guess, an initial state or an option is not finite or out of its range.
    #[error("invalid argument `{name}`: {value}")]
    InvalidArgument {
        /// The argument's name.
        name: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The simulated plant of a closed loop failed to integrate.
    #[error("the simulated system failed at step {step}")]
    Simulation {
        /// The control step at which the integration failed.
        step: usize,
        /// Why the integration failed.
        #[source]
        source: IntegrationError,
    },
    /// Newton's method on the shooting equations did not converge.
    #[error("shooting: no convergence after {iterations} Newton iterations, residual {residual:e}")]
    ShootingNotConverged {
        /// The Newton iterations done.
        iterations: usize,
        /// The norm of the last residual.
        residual: f64,
    },
    /// The Newton system of the shooting equations is singular or a step is not finite.
    #[error("shooting: singular Newton system at iteration {iteration}")]
    ShootingSingular {
        /// The Newton iteration.
        iteration: usize,
    },
    /// The state or costate left the finite numbers on a shooting interval.
    #[error("shooting: non-finite state or costate on interval {interval} at t = {t}")]
    ShootingNonFinite {
        /// The shooting interval.
        interval: usize,
        /// The time reached.
        t: f64,
    },
    /// ∂²H/∂u² (plus the regularisation) is not positive definite on the free inputs, so H has no unique
    /// minimiser in u there.
    #[error("the Hamiltonian is not convex in the inputs at t = {t}: ∂²H/∂u² has smallest entry {value:e}")]
    HamiltonianNotConvex {
        /// The time.
        t: f64,
        /// The smallest entry of ∂²H/∂u² + 2εI.
        value: f64,
    },
    /// The Newton steps of the minimiser of H in u did not settle.
    #[error("the minimiser of the Hamiltonian in the inputs did not converge at t = {t}: last step {step:e}")]
    MinimizerNotConverged {
        /// The time.
        t: f64,
        /// The last step's infinity norm.
        step: f64,
    },
}
