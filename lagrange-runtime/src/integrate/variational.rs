//! The variational integrator of the midpoint discrete Lagrangian, in position-momentum form, with forcing and
//! dissipation through the discrete Lagrange-d'Alembert principle.
//!
//! Hamilton's principle makes the action ∫ L dt stationary; its discrete version makes the discrete action
//! Σₖ L_d(qₖ, qₖ₊₁) stationary over sequences with fixed ends. With the midpoint quadrature
//!
//! ```text
//! L_d(q₀, q₁) = h · L(q̄, v, t + h/2),     q̄ = (q₀ + q₁)/2,   v = (q₁ − q₀)/h,
//! D₁L_d = h/2 ∂L/∂q − ∂L/∂q̇,              D₂L_d = h/2 ∂L/∂q + ∂L/∂q̇     (at (q̄, v, t + h/2)),
//! ```
//!
//! the discrete Euler-Lagrange equations D₂L_d(qₖ₋₁, qₖ) + D₁L_d(qₖ, qₖ₊₁) + f_d⁺ + f_d⁻ = 0, written with the
//! discrete momenta pₖ (the discrete Legendre transforms), become one step (qₖ, pₖ) ↦ (qₖ₊₁, pₖ₊₁):
//!
//! ```text
//! pₖ   = −D₁L_d(qₖ, qₖ₊₁) − f_d⁻,     solved for qₖ₊₁ by Newton's method,
//! pₖ₊₁ =  D₂L_d(qₖ, qₖ₊₁) + f_d⁺,     explicit,
//! ```
//!
//! where the discrete forces of the Lagrange-d'Alembert principle δΣL_d + Σ(f_d⁻·δqₖ + f_d⁺·δqₖ₊₁) = 0 are the
//! midpoint quadrature of the virtual work of the non-conservative forces, f_d± = h/2 · (Q − ∂R/∂q̇)(q̄, v) (the
//! virtual displacement of the midpoint is δq̄ = (δqₖ + δqₖ₊₁)/2). With p(q̄, v) = ∂L/∂q̇ and the canonical force
//! F = ∂L/∂q − ∂R/∂q̇ + Q of [`Hamiltonian`](crate::hamilton::Hamiltonian), both are one expression each:
//!
//! ```text
//! pₖ   = p(q̄, v) − h/2 · F(q̄, v),       pₖ₊₁ = p(q̄, v) + h/2 · F(q̄, v),
//! ```
//!
//! so the unknown is the mean velocity v, with q̄ = qₖ + h/2·v (the momentum equation of [`super::canonical`]
//! with c_q = c_F = h/2). Written with p̄ = (pₖ + pₖ₊₁)/2 = p(q̄, v), the step is q₁ = q₀ + h·∂H/∂p(q̄, p̄),
//! p₁ = p₀ + h·F(q̄, ∂H/∂p(q̄, p̄)): the implicit midpoint rule of Hamilton's equations, which this integrator
//! therefore also is.
//!
//! The method is symplectic and second order (J. E. Marsden and M. West, "Discrete mechanics and variational
//! integrators", *Acta Numerica* 10 (2001) 357–514, Sec. 2.2 and 3.2; Hairer, Lubich & Wanner, *Geometric
//! Numerical Integration*, 2nd ed., Sec. VI.6). Without forcing its energy error stays bounded over exponentially
//! long times, and the momentum of a symmetry, p_φ for a coordinate φ absent from L (∂L/∂φ = 0), is conserved to
//! the Newton tolerance: pₖ₊₁,φ − pₖ,φ = h·F_φ = 0 exactly by the two formulas above.

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::VariationalDerivatives;
use crate::integrate::canonical::{Canonical, CanonicalStep, Context, MomentumEquation, NewtonOptions};
use crate::integrate::fixed_step::DEFAULT_MAX_STEPS;
use crate::scalar::{Real, constant};

/// The midpoint variational integrator with a fixed step (see the module documentation of `integrate/variational.rs`): symplectic,
/// second order, one nonlinear solve per step.
///
/// A step costs one evaluation of the momenta and of the canonical force per Newton iteration (usually 2 to 4
/// with exact derivatives, a few more with the finite-difference defaults of [`VariationalDerivatives`]) and one
/// set of derivatives per Newton matrix, which is kept across steps while it contracts the Newton corrections by a
/// factor 2 or better. The first iterate of a step extrapolates the mean velocities of the last two.
///
/// ```
/// use lagrange_runtime::integrate::{NewtonOptions, Variational};
///
/// let method = Variational::new(1e-3);
/// let strict = Variational { newton: NewtonOptions { max_iterations: 8, ..NewtonOptions::default() }, ..method };
/// # let _ = strict;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Variational<T> {
    /// The step size, positive and finite; a reversed span steps backwards with the same size.
    pub step: T,
    /// The largest number of steps before [`TooManySteps`](IntegrationError::TooManySteps); default 1 000 000.
    pub max_steps: usize,
    /// Newton's method for the implicit equation of each step.
    pub newton: NewtonOptions<T>,
}

impl<T: Real> Variational<T> {
    /// The method with step `step`, the default step limit and the default Newton options.
    #[must_use]
    pub fn new(step: T) -> Self {
        Self { step, max_steps: DEFAULT_MAX_STEPS, newton: NewtonOptions::default() }
    }

    /// The same method with a step limit of `max_steps`.
    #[must_use]
    pub fn with_max_steps(self, max_steps: usize) -> Self {
        Self { max_steps, ..self }
    }
}

impl<T: Real> CanonicalStep<T> for Variational<T> {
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
        let equation = MomentumEquation { slot: 0, t: t + half, t_step: t, base: *q, c_q: half, c_f: half, target: *p };
        let solution = context.solve(&equation, guess)?;
        context.record(solution.w);
        // pₖ₊₁ = p(q̄, v) + h/2·F equals pₖ + h·F up to the Newton residual; the second form keeps a component
        // whose force is exactly zero (the momentum of a symmetry) exactly constant.
        Ok((q + solution.w * h, p + solution.force * h))
    }
}
