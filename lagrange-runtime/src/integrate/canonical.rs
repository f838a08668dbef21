//! Integrators in the canonical state z = (q, p) of a mechanical system: the [`CanonicalIntegrator`] trait, Newton's
//! method for the implicit momentum equations, and the fixed-step driver the methods share; the derivative contract
//! of the implicit methods, [`VariationalDerivatives`], is in `derivatives.rs`.
//!
//! Every implicit step of [`Variational`](super::Variational) and [`GeneralizedLeapfrog`](super::GeneralizedLeapfrog)
//! is one or two equations of the same shape, for an unknown velocity w:
//!
//! ```text
//! G(w) = p(t, q(w), w) − c_F · F(t, q(w), w, u) − p* = 0,     q(w) = q_b + c_q · w,
//! ```
//!
//! where p = ∂L/∂q̇ are the momenta, F = ∂L/∂q − ∂R/∂q̇ + Q the canonical force, p* a known momentum and q_b, c_q,
//! c_F known. Its Jacobian is
//!
//! ```text
//! ∂G/∂w = M(q) + c_q ∂p/∂q − c_F (c_q ∂F/∂q + ∂F/∂q̇),
//! ```
//!
//! which tends to the mass matrix M as the step shrinks, so Newton's method is well posed for small steps. The
//! factored Newton matrix is reused across iterations and steps (simplified Newton) while the corrections contract
//! fast: it is formed again at the current iterate when a correction is more than a tenth of the one before, and
//! is not carried into the next step when the last contraction of a step was worse than 1/50.

use core::marker::PhantomData;

use nalgebra::{SMatrix, SVector};

use crate::controller::{Controller, ZeroInput};
use crate::error::IntegrationError;
use crate::integrate::failure::finish;
use crate::integrate::fixed_step::start;
use crate::integrate::lu::Lu;
use crate::integrate::{IntegrationFailure, Stats, Trajectory, VariationalDerivatives, check_initial_state};
use crate::mechanics::hamilton::HamiltonianFlow;
use crate::scalar::{Real, constant, epsilon, to_f64};

/// The options of Newton's method in the implicit symplectic methods.
///
/// An equation G(w) = 0 (see the module documentation of `integrate/canonical.rs`) counts as solved when either
///
/// - the residual is small next to the terms it sums: ‖G‖∞ ≤ `tolerance`·(‖p‖∞ + ‖c_F·F‖∞ + ‖p*‖∞), or
/// - the error of the iterate, estimated from the contraction θ of the last two corrections as θ/(1 − θ)·‖Δw‖∞,
///   is at most `tolerance`·‖w‖∞ (the test of Hairer & Wanner, *Solving Ordinary Differential Equations II*,
///   Sec. IV.8, eq. (8.10)).
///
/// Failing both after `max_iterations` corrections is
/// [`NewtonNotConverged`](IntegrationError::NewtonNotConverged), with the time at the start of the step and the
/// norm of the last residual; a singular Newton matrix is
/// [`SingularNewtonMatrix`](IntegrationError::SingularNewtonMatrix). Neither is ever a silent step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NewtonOptions<T> {
    /// The relative tolerance, positive; default 512ε (1.1·10⁻¹³ for `f64`, 6·10⁻⁵ for `f32`), a little above the
    /// rounding level of the residual of typical generated dynamics, so that a step is solved as accurately as
    /// floating point allows without iterating on rounding noise.
    pub tolerance: T,
    /// The largest number of corrections per equation; default 20.
    pub max_iterations: usize,
}

impl<T: Real> Default for NewtonOptions<T> {
    fn default() -> Self {
        Self { tolerance: constant::<T>(512.0) * epsilon::<T>(), max_iterations: 20 }
    }
}

impl<T: Real> NewtonOptions<T> {
    /// Checks the options.
    pub(crate) fn validate(&self) -> Result<(), IntegrationError> {
        if !(self.tolerance > T::zero() && self.tolerance.is_finite()) {
            return Err(IntegrationError::InvalidArgument {
                reason: "the Newton tolerance must be positive and finite",
            });
        }
        if self.max_iterations == 0 {
            return Err(IntegrationError::InvalidArgument { reason: "Newton's method needs at least one iteration" });
        }
        Ok(())
    }
}

/// A method that integrates a mechanical system in the canonical state z = (q, p), p = ∂L/∂q̇.
///
/// Implemented by the symplectic methods [`Variational`](super::Variational),
/// [`GeneralizedLeapfrog`](super::GeneralizedLeapfrog) and [`StormerVerlet`](super::StormerVerlet). Their
/// trajectories are the canonical states on the time grid t₀ + k·h (the last step shortened to end on t₁, as for
/// the fixed-step [`Rk4`](super::Rk4)); [`integrate`](Self::integrate) converts from and to the phase-space state
/// x = (q, q̇) of the other integrators with the Legendre transform q̇ = M⁻¹(p − a).
///
/// The controller is evaluated wherever the method evaluates the canonical force, at the phase-space state (q, q̇)
/// of that evaluation; Newton's matrix does not include its derivative ∂u/∂x, so stiff feedback slows the
/// iteration down.
pub trait CanonicalIntegrator<T: Real> {
    /// Integrates from the canonical state `z0` = (q₀, p₀) at `span.0` to `span.1`, returning canonical states.
    ///
    /// # Errors
    /// An [`IntegrationFailure`] with the trajectory up to the failure when Newton's method fails
    /// ([`NewtonNotConverged`](IntegrationError::NewtonNotConverged),
    /// [`SingularNewtonMatrix`](IntegrationError::SingularNewtonMatrix)), the mass matrix is not positive
    /// definite or not constant where the method needs it so, a state is not finite or the step limit is reached;
    /// with an empty trajectory when an argument is invalid.
    fn integrate_canonical<S, C, const N: usize, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        z0: SVector<T, NX>,
        controller: C,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: VariationalDerivatives<N, NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>;

    /// Integrates from the phase-space state `x0` = (q₀, q̇₀), returning phase-space states: p₀ = ∂L/∂q̇ at the
    /// start, q̇ₖ = M⁻¹(pₖ − a) at every point of the canonical trajectory.
    ///
    /// # Errors
    /// As [`integrate_canonical`](Self::integrate_canonical), and
    /// [`Dynamics`](IntegrationError::Dynamics) when M is not positive definite at a point of the trajectory.
    fn integrate<S, C, const N: usize, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: VariationalDerivatives<N, NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        const { assert!(NX == 2 * N, "the state is (q, q̇)") };
        if let Err(error) = check_initial_state(span.0, &x0) {
            return Err(IntegrationFailure { error, partial: Trajectory::default() });
        }
        let flow = HamiltonianFlow::<S, N>::new(system);
        let z0 = flow.canonical_state::<NX, NU>(span.0, &x0);
        let to_phase = |canonical: Trajectory<T, NX>| {
            let mut phase = Trajectory::with_capacity(canonical.len());
            phase.stats = canonical.stats;
            for (t, z) in canonical.iter() {
                match flow.phase_state::<NX, NU>(t, z) {
                    Ok(x) => phase.push(t, x),
                    Err(source) => return Err((IntegrationError::Dynamics { t: to_f64(t), source }, phase)),
                }
            }
            Ok(phase)
        };
        match self.integrate_canonical(system, span, z0, controller) {
            Ok(canonical) => to_phase(canonical).map_err(|(error, partial)| IntegrationFailure { error, partial }),
            Err(IntegrationFailure { error, partial }) => match to_phase(partial) {
                Ok(partial) => Err(IntegrationFailure { error, partial }),
                Err((_, partial)) => Err(IntegrationFailure { error, partial }),
            },
        }
    }

    /// [`integrate`](Self::integrate) of the unforced system, u = 0.
    ///
    /// # Errors
    /// As [`integrate`](Self::integrate).
    fn integrate_free<S, const N: usize, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: VariationalDerivatives<N, NX, NU, Scalar = T>,
    {
        self.integrate(system, span, x0, ZeroInput)
    }
}

/// The contraction of the Newton corrections above which the Newton matrix is formed again at the current iterate:
/// at 0.1 a stale matrix still gains a digit per iteration, about the cost of forming a new one.
pub(crate) const REFRESH_CONTRACTION: f64 = 0.1;

/// The contraction of the last correction of a step above which its Newton matrix is not kept for the next step.
pub(crate) const KEEP_CONTRACTION: f64 = 0.02;

/// The convergence test of one simplified Newton iteration with a correction of size `size`: converged when the
/// contraction θ = size / previous size predicts the remaining error below `bound` (or, at the first iteration,
/// when `size` is below it). Returns whether to keep the factored Newton matrix: a slow contraction means it is
/// stale, to be formed again at the next iterate, or (once converged) at the first iterate of the next step.
pub(crate) fn contraction<T: Real>(previous: &mut Option<T>, converged: &mut bool, size: T, bound: T) -> bool {
    let mut keep = true;
    match *previous {
        Some(last) if last > T::zero() => {
            let theta = size / last;
            if theta < T::one() && theta / (T::one() - theta) * size <= bound {
                *converged = true;
            }
            keep = theta <= constant(if *converged { KEEP_CONTRACTION } else { REFRESH_CONTRACTION });
        }
        _ => *converged = size <= bound,
    }
    *previous = Some(size);
    keep
}

/// A pair (q, p) of coordinates and momenta.
pub(crate) type Canonical<T, const N: usize> = (SVector<T, N>, SVector<T, N>);

/// One step of a canonical method, as the shared driver [`run`] calls it.
pub(crate) trait CanonicalStep<T: Real> {
    /// The step size, the step limit and the Newton options.
    fn settings(&self) -> (T, usize, NewtonOptions<T>);

    /// The step of size `h` (signed) from (t, q, p).
    fn advance<S, C, const N: usize, const NX: usize, const NU: usize>(
        &self,
        context: &mut Context<'_, S, C, T, N, NX, NU>,
        t: T,
        h: T,
        z: &Canonical<T, N>,
    ) -> Result<Canonical<T, N>, IntegrationError>
    where
        S: VariationalDerivatives<N, NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>;
}

/// The system, the controller, the work counters and what carries over from one step to the next.
pub(crate) struct Context<'a, S, C, T: Real, const N: usize, const NX: usize, const NU: usize> {
    pub(crate) system: &'a S,
    controller: C,
    pub(crate) newton: NewtonOptions<T>,
    pub(crate) stats: Stats,
    /// The last two velocities solved for, whose linear extrapolation is the first Newton iterate of the next step.
    velocities: [Option<SVector<T, N>>; 2],
    /// The factored Newton matrix of each equation of a step, with its coefficients (c_q, c_F), kept across steps.
    matrices: [Option<(Lu<T, N>, T, T)>; 2],
    /// The canonical force of the end of the last step, for a method whose next step starts with it.
    pub(crate) carried_force: Option<SVector<T, N>>,
    /// M and a at the start, for a method that needs them constant.
    pub(crate) initial_map: Option<(SMatrix<T, N, N>, SVector<T, N>)>,
    _inputs: PhantomData<[(); NU]>,
}

/// An equation G(w) = p(t, q_b + c_q w, w) − c_F F(t, q_b + c_q w, w, u) − p* = 0 for the velocity w.
pub(crate) struct MomentumEquation<T: Real, const N: usize> {
    /// Which equation of the step this is (0 or 1), whose Newton matrix is kept for the next step.
    pub(crate) slot: usize,
    /// The time of the evaluations.
    pub(crate) t: T,
    /// The time at the start of the step, reported in errors.
    pub(crate) t_step: T,
    /// q_b.
    pub(crate) base: SVector<T, N>,
    /// c_q.
    pub(crate) c_q: T,
    /// c_F.
    pub(crate) c_f: T,
    /// p*.
    pub(crate) target: SVector<T, N>,
}

/// The solution of a [`MomentumEquation`] with the values at it.
pub(crate) struct MomentumSolution<T: Real, const N: usize> {
    /// The velocity w.
    pub(crate) w: SVector<T, N>,
    /// The canonical force F(t, q(w), w, u).
    pub(crate) force: SVector<T, N>,
}

impl<'a, S, C, T, const N: usize, const NX: usize, const NU: usize> Context<'a, S, C, T, N, NX, NU>
where
    T: Real,
    S: VariationalDerivatives<N, NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    fn new(system: &'a S, controller: C, newton: NewtonOptions<T>) -> Self {
        Self {
            system,
            controller,
            newton,
            stats: Stats::default(),
            velocities: [None, None],
            matrices: [None, None],
            carried_force: None,
            initial_map: None,
            _inputs: PhantomData,
        }
    }

    /// The first Newton iterate of a step from (t, q, p): the linear extrapolation of the last two solved
    /// velocities, the last one alone after the first step, and q̇ = M⁻¹(p − a) at the first step.
    pub(crate) fn predict(
        &self,
        t: T,
        q: &SVector<T, N>,
        p: &SVector<T, N>,
    ) -> Result<SVector<T, N>, IntegrationError> {
        match self.velocities {
            [Some(last), Some(before)] => Ok(last * constant::<T>(2.0) - before),
            [Some(last), None] => Ok(last),
            _ => self.velocities(t, q, p),
        }
    }

    /// Records the velocity a step solved for, for [`predict`](Self::predict).
    pub(crate) fn record(&mut self, w: SVector<T, N>) {
        self.velocities = [Some(w), self.velocities[0]];
    }

    /// The input u = k(t, x) at the phase-space state x = (q, q̇).
    pub(crate) fn input(&mut self, t: T, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, NU> {
        let mut x = SVector::<T, NX>::zeros();
        x.fixed_rows_mut::<N>(0).copy_from(q);
        x.fixed_rows_mut::<N>(N).copy_from(qd);
        self.controller.input(t, &x)
    }

    /// The canonical force F(t, q, q̇, u) under the controller's input, counted as one evaluation.
    pub(crate) fn force(&mut self, t: T, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        let u = self.input(t, q, qd);
        self.stats.rhs_evaluations += 1;
        self.system.canonical_force(t, q, qd, &u)
    }

    /// The velocities q̇ = M⁻¹(p − a) at (t, q, p).
    pub(crate) fn velocities(
        &self,
        t: T,
        q: &SVector<T, N>,
        p: &SVector<T, N>,
    ) -> Result<SVector<T, N>, IntegrationError> {
        self.system.velocities(t, q, p).map_err(|source| IntegrationError::Dynamics { t: to_f64(t), source })
    }

    /// Solves `equation` by simplified Newton from `guess` (see [`NewtonOptions`]).
    pub(crate) fn solve(
        &mut self,
        equation: &MomentumEquation<T, N>,
        guess: SVector<T, N>,
    ) -> Result<MomentumSolution<T, N>, IntegrationError> {
        let MomentumEquation { slot, t, t_step, base, c_q, c_f, target } = *equation;
        let tolerance = self.newton.tolerance;
        let with_force = c_f != T::zero();
        let mut w = guess;
        // The matrix of the last step is kept while its coefficients are those of this one.
        let mut lu = match self.matrices[slot].take() {
            Some((factors, kept_q, kept_f)) if kept_q == c_q && kept_f == c_f => Some(factors),
            _ => None,
        };
        let mut previous: Option<T> = None;
        let mut converged = false;
        for iteration in 0..=self.newton.max_iterations {
            let q = base + w * c_q;
            let momenta = self.system.momenta(t, &q, &w);
            let (u, force) = if with_force {
                let u = self.input(t, &q, &w);
                self.stats.rhs_evaluations += 1;
                let force = self.system.canonical_force(t, &q, &w, &u);
                (u, force)
            } else {
                self.stats.rhs_evaluations += 1;
                (SVector::zeros(), SVector::zeros())
            };
            let residual = momenta - force * c_f - target;
            let norm = residual.amax();
            let not_converged = |iterations| IntegrationError::NewtonNotConverged {
                t: to_f64(t_step),
                iterations,
                residual: to_f64(norm),
            };
            if !norm.is_finite() {
                return Err(not_converged(iteration));
            }
            let scale = momenta.amax() + (force * c_f).amax() + target.amax();
            if converged || norm <= tolerance * scale {
                self.matrices[slot] = lu.map(|factors| (factors, c_q, c_f));
                let force = if with_force { force } else { self.force(t, &q, &w) };
                return Ok(MomentumSolution { w, force });
            }
            if iteration == self.newton.max_iterations {
                return Err(not_converged(iteration));
            }
            let factors = match lu.take() {
                Some(factors) => factors,
                None => {
                    let (mass, _) = self.system.momentum_map(t, &q);
                    let mut matrix = mass;
                    if c_q != T::zero() {
                        matrix += self.system.momentum_jacobian(t, &q, &w) * c_q;
                    }
                    if with_force {
                        let jacobians = self.system.canonical_force_jacobians(t, &q, &w, &u);
                        matrix -= (jacobians.position * c_q + jacobians.velocity) * c_f;
                    }
                    self.stats.jacobian_evaluations += 1;
                    self.stats.factorizations += 1;
                    Lu::factor(matrix).ok_or(IntegrationError::SingularNewtonMatrix { t: to_f64(t_step), iteration })?
                }
            };
            let delta = factors.solve(&residual);
            let size = delta.amax();
            if !size.is_finite() {
                return Err(IntegrationError::SingularNewtonMatrix { t: to_f64(t_step), iteration });
            }
            w -= delta;
            self.stats.newton_iterations += 1;
            let keep = contraction(&mut previous, &mut converged, size, tolerance * w.amax());
            if keep {
                lu = Some(factors);
            }
        }
        unreachable!("the loop returns at its last iteration")
    }
}

/// Implements [`CanonicalIntegrator`] for fixed-step canonical methods by the shared driver [`run`].
macro_rules! canonical_integrator {
    ($($method:ident),*) => {$(
        impl<T: Real> CanonicalIntegrator<T> for super::$method<T> {
            fn integrate_canonical<S, C, const N: usize, const NX: usize, const NU: usize>(
                &self,
                system: &S,
                span: (T, T),
                z0: SVector<T, NX>,
                controller: C,
            ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
            where
                S: VariationalDerivatives<N, NX, NU, Scalar = T>,
                C: Controller<T, NX, NU>,
            {
                run(self, self.settings(), system, span, z0, controller)
            }
        }
    )*};
}

canonical_integrator!(Variational, GeneralizedLeapfrog, StormerVerlet);

/// The fixed-step driver of every canonical method: validation, the time grid, the step loop and its checks.
pub(crate) fn run<M, S, C, T, const N: usize, const NX: usize, const NU: usize>(
    method: &M,
    (step, max_steps, newton): (T, usize, NewtonOptions<T>),
    system: &S,
    span: (T, T),
    z0: SVector<T, NX>,
    controller: C,
) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
where
    M: CanonicalStep<T>,
    T: Real,
    S: VariationalDerivatives<N, NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    const { assert!(NX == 2 * N, "the canonical state is (q, p)") };
    let (t0, t1) = span;
    let grid = match newton.validate().and_then(|()| start(span, step, &z0)) {
        Ok(grid) => grid,
        Err(error) => return Err(IntegrationFailure { error, partial: Trajectory::default() }),
    };
    let mut trajectory = Trajectory::with_capacity(grid.reserved_points(max_steps));
    trajectory.push(t0, z0);
    if t0 == t1 {
        return Ok(trajectory);
    }
    let mut context = Context::new(system, controller, newton);
    let split = |z: &SVector<T, NX>| (z.fixed_rows::<N>(0).into_owned(), z.fixed_rows::<N>(N).into_owned());
    let (mut t, mut z) = (t0, split(&z0));
    let mut accepted = 0;
    let result = loop {
        if accepted == grid.steps {
            break Ok(());
        }
        if accepted >= max_steps {
            break Err(IntegrationError::TooManySteps { t: to_f64(t), steps: max_steps });
        }
        let t_next = grid.time(accepted + 1);
        let h = t_next - t;
        if h == T::zero() {
            break Err(IntegrationError::StepSizeUnderflow { t: to_f64(t), step: to_f64(step) });
        }
        let next = match method.advance(&mut context, t, h, &z) {
            Ok(next) => next,
            Err(error) => break Err(error),
        };
        let mut state = SVector::<T, NX>::zeros();
        state.fixed_rows_mut::<N>(0).copy_from(&next.0);
        state.fixed_rows_mut::<N>(N).copy_from(&next.1);
        if let Some(index) = state.iter().position(|v| !v.is_finite()) {
            break Err(IntegrationError::NonFiniteState { t: to_f64(t_next), index, value: to_f64(state[index]) });
        }
        (t, z) = (t_next, next);
        trajectory.push(t, state);
        accepted += 1;
    };
    finish(trajectory, Stats { accepted_steps: accepted, ..context.stats }, result)
}
