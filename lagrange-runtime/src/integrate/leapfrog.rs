//! The generalized leapfrog (Störmer-Verlet for a mass matrix M(q)): symplectic, second order, two implicit
//! half steps.
//!
//! For a Hamiltonian H(q, p) that is not separable, Störmer-Verlet reads (Hairer, Lubich & Wanner, *Geometric
//! Numerical Integration*, 2nd ed., Sec. VI.3, eq. (3.4))
//!
//! ```text
//! p½   = pₖ + h/2 · F(qₖ, ∂H/∂p(qₖ, p½)),                       implicit in p½,
//! qₖ₊₁ = qₖ + h/2 · (∂H/∂p(qₖ, p½) + ∂H/∂p(qₖ₊₁, p½)),           implicit in qₖ₊₁,
//! pₖ₊₁ = p½ + h/2 · F(qₖ₊₁, ∂H/∂p(qₖ₊₁, p½)),                    explicit,
//! ```
//!
//! with −∂H/∂q = ∂L/∂q (the Legendre identity) extended by the non-conservative forces to the canonical force
//! F = ∂L/∂q − ∂R/∂q̇ + Q. Both implicit equations are momentum equations of [`super::canonical`] for a
//! velocity: the first for w = ∂H/∂p(qₖ, p½), p(qₖ, w) − h/2·F(qₖ, w) = pₖ (c_q = 0, c_F = h/2); the second for
//! w′ = ∂H/∂p(qₖ₊₁, p½), p(qₖ + h/2·(w + w′), w′) = p½ (c_q = h/2, c_F = 0). With a constant mass matrix both
//! are linear and Newton's method solves them in one iteration: the method is then
//! [`StormerVerlet`](super::StormerVerlet), which needs no solve at all. It is the variational integrator of a
//! discrete Lagrangian of the trapezoidal kind.

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::VariationalDerivatives;
use crate::integrate::canonical::{Canonical, CanonicalStep, Context, MomentumEquation, NewtonOptions};
use crate::integrate::fixed_step::DEFAULT_MAX_STEPS;
use crate::scalar::{Real, constant};

/// The generalized leapfrog with a fixed step (see the module documentation of `integrate/leapfrog.rs`): symplectic, second order,
/// for mass matrices that depend on q.
///
/// A step solves two equations of N unknowns; with exact derivatives each takes a few Newton iterations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneralizedLeapfrog<T> {
    /// The step size, positive and finite; a reversed span steps backwards with the same size.
    pub step: T,
    /// The largest number of steps before [`TooManySteps`](IntegrationError::TooManySteps); default 1 000 000.
    pub max_steps: usize,
    /// Newton's method for the implicit equations of each step.
    pub newton: NewtonOptions<T>,
}

impl<T: Real> GeneralizedLeapfrog<T> {
    /// The method with step `step`, the default step limit and the default Newton options.
    #[must_use]
    pub fn new(step: T) -> Self {
        Self { step, max_steps: DEFAULT_MAX_STEPS, newton: NewtonOptions::default() }
    }
}

impl<T: Real> CanonicalStep<T> for GeneralizedLeapfrog<T> {
    fn settings(&self) -> (T, usize, NewtonOptions<T>) {
        (self.step, self.max_steps, self.newton)
    }

    fn advance<S, C, const N: usize, const NX: usize, const NU: usize>(
        &self,
        context: &mut Context<'_, S, C, T, N, NX, NU>,
        t: T,
        h: T,
        (q, p): &Canonical<T, N>,
    ) -> Result<Canonical<T, N>, IntegrationError>
    where
        S: VariationalDerivatives<N, NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        let half = h * constant::<T>(0.5);
        let guess = context.predict(t, q, p)?;
        let kick = MomentumEquation { slot: 0, t, t_step: t, base: *q, c_q: T::zero(), c_f: half, target: *p };
        let first = context.solve(&kick, guess)?;
        let p_half = p + first.force * half;
        let base = q + first.w * half;
        let drift = MomentumEquation { slot: 1, t: t + h, t_step: t, base, c_q: half, c_f: T::zero(), target: p_half };
        let second = context.solve(&drift, first.w)?;
        context.record(second.w);
        Ok((q + (first.w + second.w) * half, p_half + second.force * half))
    }
}
