//! Störmer-Verlet (velocity Verlet) for mechanical systems with a constant mass matrix: explicit, symplectic,
//! second order, one evaluation of the canonical force per step.
//!
//! With a constant M and momentum at rest a, H = ½(p − a)ᵀM⁻¹(p − a) + V(q) is separable and the step
//!
//! ```text
//! p½   = pₖ + h/2 · F(qₖ),       qₖ₊₁ = qₖ + h · M⁻¹(p½ − a),       pₖ₊₁ = p½ + h/2 · F(qₖ₊₁)
//! ```
//!
//! is explicit (L. Verlet, "Computer experiments on classical fluids", *Phys. Rev.* 159 (1967) 98–103; Hairer,
//! Lubich & Wanner, "Geometric numerical integration illustrated by the Störmer-Verlet method", *Acta Numerica* 12
//! (2003) 399–450). The force at the end of a step is the force at the start of the next, so each step costs one
//! evaluation. A canonical force that depends on q̇ (dissipation, velocity-dependent forcing) is evaluated at the
//! half-step velocity M⁻¹(p½ − a) of the step that ends there: the method stays explicit, but it is then only first
//! order in those forces and not symplectic; use [`Variational`](super::Variational) for them.
//!
//! **Precondition**: M and a do not depend on q or t (a cart, a particle in Cartesian coordinates, a chain of
//! springs; not a pendulum in angles). It is checked at the start of every step, at the cost of one evaluation of
//! [`momentum_map`](crate::hamilton::Hamiltonian::momentum_map): an entry of M or a that differs from its initial value by
//! more than 64ε relative fails the integration with
//! [`MassMatrixNotConstant`](IntegrationError::MassMatrixNotConstant). For M(q) use
//! [`GeneralizedLeapfrog`](super::GeneralizedLeapfrog), the same method made implicit.

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::VariationalDerivatives;
use crate::integrate::canonical::{Canonical, CanonicalStep, Context, NewtonOptions};
use crate::integrate::fixed_step::DEFAULT_MAX_STEPS;
use crate::linalg::cholesky_solve;
use crate::scalar::{Real, constant, epsilon, to_f64};

/// Störmer-Verlet with a fixed step, for a constant mass matrix (see the module documentation of `integrate/verlet.rs`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StormerVerlet<T> {
    /// The step size, positive and finite; a reversed span steps backwards with the same size.
    pub step: T,
    /// The largest number of steps before [`TooManySteps`](IntegrationError::TooManySteps); default 1 000 000.
    pub max_steps: usize,
}

impl<T: Real> StormerVerlet<T> {
    /// The method with step `step` and the default step limit.
    #[must_use]
    pub fn new(step: T) -> Self {
        Self { step, max_steps: DEFAULT_MAX_STEPS }
    }
}

impl<T: Real> CanonicalStep<T> for StormerVerlet<T> {
    fn settings(&self) -> (T, usize, NewtonOptions<T>) {
        (self.step, self.max_steps, NewtonOptions::default())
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
        let (mass, offset) = context.system.momentum_map(t, q);
        let (m0, a0) = *context.initial_map.get_or_insert((mass, offset));
        let relative = |change: T, scale: T| if scale > T::zero() { change / scale } else { change };
        let change = relative((mass - m0).amax(), m0.amax()).max(relative((offset - a0).amax(), a0.amax()));
        // NaN is not constant either.
        let bound = constant::<T>(64.0) * epsilon::<T>();
        if matches!(change.partial_cmp(&bound), None | Some(core::cmp::Ordering::Greater)) {
            return Err(IntegrationError::MassMatrixNotConstant { t: to_f64(t), change: to_f64(change) });
        }
        let velocity = |momenta: SVector<T, N>| {
            cholesky_solve(&m0, &(momenta - a0))
                .map_err(|e| IntegrationError::Dynamics { t: to_f64(t), source: e.into_error(&[]) })
        };
        let half = h * constant::<T>(0.5);
        let start = match context.carried_force.take() {
            Some(force) => force,
            None => {
                let v = velocity(*p)?;
                context.force(t, q, &v)
            }
        };
        let p_half = p + start * half;
        let w = velocity(p_half)?;
        let q1 = q + w * h;
        let end = context.force(t + h, &q1, &w);
        context.carried_force = Some(end);
        Ok((q1, p_half + end * half))
    }
}
