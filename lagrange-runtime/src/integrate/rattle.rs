//! The constrained variational integrator (RATTLE): the midpoint discrete Lagrangian with holonomic constraints
//! enforced by Lagrange multipliers, and the momenta projected onto the hidden constraint after every step.
//!
//! For a system with holonomic constraints φ(q, t) = 0 and their Jacobian J = ∂φ/∂q, the discrete
//! Lagrange-d'Alembert principle with the constraints adjoined by multipliers (J. E. Marsden and M. West,
//! "Discrete mechanics and variational integrators", *Acta Numerica* 10 (2001), Sec. 3.4–3.5; Hairer, Lubich &
//! Wanner, *Geometric Numerical Integration*, 2nd ed., Sec. VII.1.4) gives, with the midpoint quadrature of
//! [`Variational`](super::Variational) (q̄ = qₖ + h/2·v, mean velocity v, canonical force F at (q̄, v)):
//!
//! ```text
//! pₖ + J(qₖ)ᵀλ = p(q̄, v) − h/2 · F(q̄, v),      φ(qₖ + h·v, tₖ₊₁) = 0,        Newton in (v, λ),
//! p*   = pₖ + h·F(q̄, v) + J(qₖ)ᵀλ,               qₖ₊₁ = qₖ + h·v,
//! pₖ₊₁ = p* + J(qₖ₊₁)ᵀμ   with   J(qₖ₊₁) M(qₖ₊₁)⁻¹ pₖ₊₁ = −∂φ/∂t,                 one saddle-point solve.
//! ```
//!
//! The first line is the position step: the momentum equation of the unconstrained integrator with the
//! constraint force Jᵀλ of the start of the step, and the constraints at its end. The last line is RATTLE's
//! projection of the momenta onto the hidden constraint dφ/dt = J q̇ + ∂φ/∂t = 0 by a second multiplier μ, so both
//! φ(qₖ₊₁) and J q̇ₖ₊₁ + ∂φ/∂t vanish to the Newton tolerance (to round-off in practice) at every step, and the
//! velocities q̇ₖ₊₁ = M⁻¹pₖ₊₁ are those of the solve. The map (qₖ, pₖ) ↦ (qₖ₊₁, pₖ₊₁) is symplectic on the
//! constraint manifold and second order; without forcing its energy error stays bounded over long times, and the
//! momentum of a symmetry that the constraints respect (a zero column of J and of F) is conserved exactly. The
//! multipliers are impulses of the constraint forces over the step; they are not returned.
//!
//! The Newton equations are solved on the augmented system in (v, λ) by block elimination with the N × N matrix
//! A = ∂/∂v [p(q̄, v) − h/2·F(q̄, v)] and the K × K Schur complement J(qₖ₊₁) A⁻¹ J(qₖ)ᵀ, so no (N + K)-sized
//! matrix is needed. A is kept across iterations and steps while the corrections contract fast, as in
//! [`canonical`](super::canonical).
//!
//! **What is generated and what is not.** `lagrangian!` gives a constrained system φ, J, ∂φ/∂t (through
//! [`Constrained`]), M, C, g, −∂R/∂q̇ and Q, but not its momenta and canonical force (it implements
//! [`Hamiltonian`](crate::hamilton::Hamiltonian) only without constraints) nor their derivatives. The momenta are p = M q̇
//! (a kinetic energy with a part linear in q̇ is rejected, see [`Rattle::integrate`]), and the canonical force is
//! assembled exactly from the generated terms ([`canonical_force`]): with the Coriolis matrix of the Christoffel
//! symbols, ∂T/∂q = Cᵀq̇. Only the Newton matrix A is a documented fallback, by central finite differences of the
//! exact residual ([`central_jacobian`](super::differences::central_jacobian), relative error about ε^(2/3)), which
//! leaves the solution exact and costs a linear instead of quadratic convergence with contraction ~10⁻¹¹.

use nalgebra::{SMatrix, SVector};

use crate::controller::{Controller, ZeroInput};
use crate::error::IntegrationError;
use crate::integrate::canonical::{NewtonOptions, contraction};
use crate::integrate::differences::central_jacobian_infallible;
use crate::integrate::failure::finish;
use crate::integrate::fixed_step::{DEFAULT_MAX_STEPS, start};
use crate::integrate::lu::Lu;
use crate::integrate::{IntegrationFailure, Stats, Trajectory};
use crate::mechanics::actuated::Actuated;
use crate::mechanics::constrained::{Constrained, saddle_point_solve};
use crate::mechanics::system::Lagrangian;
use crate::scalar::{Real, constant, epsilon, to_f64};

/// The constrained midpoint variational integrator with RATTLE's momentum projection, with a fixed step (see the
/// module documentation of `integrate/rattle.rs`): symplectic on the constraint manifold, second order, one Newton solve in the
/// N velocities and K multipliers per step and one saddle-point solve.
///
/// ```
/// use lagrange_runtime::integrate::{NewtonOptions, Rattle};
///
/// let method = Rattle::new(1e-3);
/// let strict = Rattle { newton: NewtonOptions { max_iterations: 8, ..NewtonOptions::default() }, ..method };
/// # let _ = strict;
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rattle<T> {
    /// The step size, positive and finite; a reversed span steps backwards with the same size.
    pub step: T,
    /// The largest number of steps before [`TooManySteps`](IntegrationError::TooManySteps); default 1 000 000.
    pub max_steps: usize,
    /// Newton's method for the position step. The momentum equations are solved to its relative tolerance as in
    /// [`Variational`](super::Variational), and the constraints to |φᵢ(qₖ₊₁)| ≤ tolerance · Σⱼ |Jᵢⱼ||qⱼ| (the
    /// terms of φ set its rounding level); a solution with some |φᵢ| still above 8ε · Σⱼ |Jᵢⱼ||qⱼ| gets one more
    /// correction, if an iteration is left, which puts the constraints at round-off.
    pub newton: NewtonOptions<T>,
}

/// The rounding level of the constraints, in units of ε · Σⱼ |Jᵢⱼ||qⱼ|: below it a solved step is not corrected
/// once more.
const ROUND_OFF: f64 = 8.0;

/// How far the initial state may be off the constraints, relative to their scale, before it is rejected: √ε
/// accepts a state computed in floating point (off by rounding errors), which is then projected exactly, and
/// rejects one that is simply wrong.
fn initial_slack<T: Real>() -> T {
    epsilon::<T>().sqrt()
}

impl<T: Real> Rattle<T> {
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

    /// Integrates the constrained system from the phase-space state `x0` = (q₀, q̇₀) at `span.0` to `span.1`
    /// under u = `controller`(t, x), returning phase-space states on the grid t₀ + k·h (the last step shortened
    /// to end on t₁).
    ///
    /// `x0` must satisfy the constraints up to rounding: φ(q₀) and J q̇₀ + ∂φ/∂t within √ε of their scale (see
    /// [`Constrained::project_position`] and [`Constrained::project_velocity`], which make a state so). It is
    /// projected onto them exactly before the first step, and the first point of the trajectory is the projected
    /// state. Every later point satisfies φ(qₖ) = 0 and J q̇ₖ + ∂φ/∂t = 0 to the Newton tolerance.
    ///
    /// The controller is evaluated at the midpoint (q̄, v) of every Newton iterate, where the force is.
    ///
    /// # Errors
    /// An [`IntegrationFailure`] with the trajectory up to the failure when Newton's method does not converge
    /// ([`NewtonNotConverged`](IntegrationError::NewtonNotConverged), with the time at the start of the step and
    /// the larger of the norms of the momentum residual and of φ/h) or meets a singular matrix
    /// ([`SingularNewtonMatrix`](IntegrationError::SingularNewtonMatrix), also for constraints that are dependent
    /// along the step), when the saddle-point solve of the projection fails
    /// ([`Dynamics`](IntegrationError::Dynamics): a mass matrix that is not positive definite, dependent
    /// constraints), a state is not finite or the step limit is reached. With an empty trajectory and
    /// [`InvalidArgument`](IntegrationError::InvalidArgument) when an argument is invalid, the system has
    /// Pfaffian (velocity) constraints, which this method does not handle, its kinetic energy has a part linear in
    /// the velocities at q₀ (whose momentum terms are not generated for constrained systems), or `x0` is off the
    /// constraints.
    pub fn integrate<S, C, const N: usize, const NX: usize, const NU: usize, const K: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: Constrained<N, NX, NU, K, Scalar = T> + Lagrangian<N, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        const { assert!(NX == 2 * N, "the state is (q, q̇)") };
        let (t0, t1) = span;
        let prepared = self.newton.validate().and_then(|()| start(span, self.step, &x0)).and_then(|grid| {
            let (q, qd) = initial_state(system, t0, &x0)?;
            Ok((grid, q, qd))
        });
        let (grid, q0, qd0) = match prepared {
            Ok(prepared) => prepared,
            Err(error) => return Err(IntegrationFailure { error, partial: Trajectory::default() }),
        };
        let mut trajectory = Trajectory::with_capacity(grid.reserved_points(self.max_steps));
        trajectory.push(t0, phase(&q0, &qd0));
        if t0 == t1 {
            return Ok(trajectory);
        }
        let mut stepper = Stepper {
            system,
            controller,
            newton: self.newton,
            stats: Stats::default(),
            matrix: None,
            history: [None, None],
        };
        let (mut t, mut q, mut p) = (t0, q0, system.mass_matrix(&q0) * qd0);
        let mut qd = qd0;
        let mut accepted = 0;
        let result = loop {
            if accepted == grid.steps {
                break Ok(());
            }
            if accepted >= self.max_steps {
                break Err(IntegrationError::TooManySteps { t: to_f64(t), steps: self.max_steps });
            }
            let t_next = grid.time(accepted + 1);
            let h = t_next - t;
            if h == T::zero() {
                break Err(IntegrationError::StepSizeUnderflow { t: to_f64(t), step: to_f64(self.step) });
            }
            let next = match stepper.step(t, h, &q, &qd, &p) {
                Ok(next) => next,
                Err(error) => break Err(error),
            };
            let state: SVector<T, NX> = phase(&next.q, &next.qd);
            if let Some(index) = state.iter().position(|v| !v.is_finite()) {
                break Err(IntegrationError::NonFiniteState { t: to_f64(t_next), index, value: to_f64(state[index]) });
            }
            (t, q, qd, p) = (t_next, next.q, next.qd, next.p);
            trajectory.push(t, state);
            accepted += 1;
        };
        finish(trajectory, Stats { accepted_steps: accepted, ..stepper.stats }, result)
    }

    /// Integrates the unforced system, u = 0 (see [`ZeroInput`]).
    ///
    /// # Errors
    /// As [`integrate`](Self::integrate).
    pub fn integrate_free<S, const N: usize, const NX: usize, const NU: usize, const K: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
    ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
    where
        S: Constrained<N, NX, NU, K, Scalar = T> + Lagrangian<N, Scalar = T>,
    {
        self.integrate(system, span, x0, ZeroInput)
    }
}

/// The canonical force F = ∂L/∂q − ∂R/∂q̇ + Q of a system whose kinetic energy is T = ½ q̇ᵀM(q)q̇ (+ T₀(q)),
/// assembled from the generated terms of [`Lagrangian`] and [`Actuated`]:
///
/// ```text
/// F = C(q, q̇)ᵀ q̇ − g(q) + (−∂R/∂q̇) + Q(q, q̇, t, u),
/// ```
///
/// because the Christoffel form of the Coriolis matrix, Cᵢⱼ = Σₖ ½(∂Mᵢⱼ/∂qₖ + ∂Mᵢₖ/∂qⱼ − ∂Mⱼₖ/∂qᵢ) q̇ₖ, has
/// (Cᵀq̇)ᵢ = ½ Σⱼₖ ∂Mⱼₖ/∂qᵢ q̇ⱼq̇ₖ = ∂T/∂qᵢ (the first and third terms cancel in the symmetric sum), and
/// g = ∂(V − T₀)/∂q. It is what [`Hamiltonian::canonical_force`](crate::hamilton::Hamiltonian::canonical_force) is for a
/// system without constraints; for one with a part of T linear in q̇ it misses the term (∂a/∂q)ᵀq̇.
pub fn canonical_force<S, T, const N: usize, const NX: usize, const NU: usize>(
    system: &S,
    t: T,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    u: &SVector<T, NU>,
) -> SVector<T, N>
where
    T: Real,
    S: Actuated<N, NX, NU, Scalar = T> + Lagrangian<N, Scalar = T>,
{
    system.coriolis_matrix(q, qd).transpose() * qd - system.gravity(q)
        + system.dissipation_force(q, qd)
        + system.generalized_force(t, q, qd, u)
}

/// The phase-space state (q, q̇).
fn phase<T: Real, const N: usize, const NX: usize>(q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, NX> {
    let mut x = SVector::<T, NX>::zeros();
    x.fixed_rows_mut::<N>(0).copy_from(q);
    x.fixed_rows_mut::<N>(N).copy_from(qd);
    x
}

/// Σⱼ |Jᵢⱼ||qⱼ| for every row i: the size of the terms of φᵢ near q, the scale of its rounding error.
fn constraint_scale<T: Real, const N: usize, const K: usize>(j: &SMatrix<T, K, N>, q: &SVector<T, N>) -> SVector<T, K> {
    j.abs() * q.abs()
}

/// Whether every |rᵢ| is at most `factor`·sᵢ.
fn within<T: Real, const K: usize>(r: &SVector<T, K>, s: &SVector<T, K>, factor: T) -> bool {
    r.iter().zip(s.iter()).all(|(r, s)| r.abs() <= factor * *s)
}

/// Checks the system and the initial state and projects the state exactly onto the constraints.
fn initial_state<S, T, const N: usize, const NX: usize, const NU: usize, const K: usize>(
    system: &S,
    t0: T,
    x0: &SVector<T, NX>,
) -> Result<(SVector<T, N>, SVector<T, N>), IntegrationError>
where
    T: Real,
    S: Constrained<N, NX, NU, K, Scalar = T> + Lagrangian<N, Scalar = T>,
{
    let invalid = |reason| Err(IntegrationError::InvalidArgument { reason });
    if S::HOLONOMIC != K {
        return invalid("the constrained variational integrator handles holonomic constraints only");
    }
    let q = x0.fixed_rows::<N>(0).into_owned();
    let qd = x0.fixed_rows::<N>(N).into_owned();
    // T is a polynomial of degree 2 in q̇, so its central difference with unit steps is exact: aᵢ = ∂T₁/∂q̇ᵢ.
    let tiny = constant::<T>(64.0) * epsilon::<T>();
    for i in 0..N {
        let mut e = SVector::<T, N>::zeros();
        e[i] = T::one();
        let (plus, minus) = (system.kinetic_energy(&q, &e), system.kinetic_energy(&q, &(-e)));
        if (plus - minus).abs() > tiny * (plus.abs() + minus.abs()) {
            return invalid("the constrained variational integrator needs a kinetic energy without a part linear in q̇");
        }
    }
    let slack = initial_slack::<T>();
    let phi = system.constraint_residual(t0, &q);
    let scale = constraint_scale(&system.constraint_jacobian(t0, &q), &q);
    if !within(&phi, &scale, slack) {
        return invalid("the initial coordinates must satisfy the constraints (see Constrained::project_position)");
    }
    let q = system.project_position(t0, &q).map_err(|_| IntegrationError::InvalidArgument {
        reason: "the initial coordinates could not be projected onto the constraints",
    })?;
    let psi = system.constraint_velocity(t0, &q, &qd);
    let j = system.constraint_jacobian(t0, &q);
    let rate = system.constraint_velocity(t0, &q, &SVector::zeros());
    let velocity_scale = j.abs() * qd.abs() + rate.abs();
    if !within(&psi, &velocity_scale, slack) {
        return invalid("the initial velocities must satisfy the constraints (see Constrained::project_velocity)");
    }
    let qd =
        system.project_velocity(t0, &q, &qd).map_err(|source| IntegrationError::Dynamics { t: to_f64(t0), source })?;
    Ok((q, qd))
}

/// The state after one step.
struct Next<T: Real, const N: usize> {
    q: SVector<T, N>,
    qd: SVector<T, N>,
    p: SVector<T, N>,
}

/// The state of an integration between steps: the system, the controller, the work done, the kept Newton matrix
/// and the last two solved (v, λ) for the predictor.
struct Stepper<'a, S, C, T: Real, const N: usize, const K: usize> {
    system: &'a S,
    controller: C,
    newton: NewtonOptions<T>,
    stats: Stats,
    /// The factored A and the step size it was formed for.
    matrix: Option<(Lu<T, N>, T)>,
    history: [Option<(SVector<T, N>, SVector<T, K>)>; 2],
}

impl<S, C, T, const N: usize, const K: usize> Stepper<'_, S, C, T, N, K>
where
    T: Real,
{
    /// The input u = k(t, x) at (q, q̇).
    fn input<const NX: usize, const NU: usize>(&mut self, t: T, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, NU>
    where
        C: Controller<T, NX, NU>,
    {
        self.controller.input(t, &phase(q, qd))
    }

    /// One step from (t, qₖ, q̇ₖ, pₖ) of size h (see the module documentation of `integrate/rattle.rs`).
    fn step<const NX: usize, const NU: usize>(
        &mut self,
        t: T,
        h: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        p: &SVector<T, N>,
    ) -> Result<Next<T, N>, IntegrationError>
    where
        S: Constrained<N, NX, NU, K, Scalar = T> + Lagrangian<N, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        let system = self.system;
        let tolerance = self.newton.tolerance;
        let half = h * constant::<T>(0.5);
        let (t_mid, t_end) = (t + half, t + h);
        let jkt = system.constraint_jacobian(t, q).transpose();
        // The first iterate extrapolates the last two solutions; at the first step v = q̇ₖ and λ = 0.
        let (mut v, mut lambda) = match self.history {
            [Some((v1, l1)), Some((v0, l0))] => (v1 * constant::<T>(2.0) - v0, l1 * constant::<T>(2.0) - l0),
            [Some(last), None] => last,
            _ => (*qd, SVector::zeros()),
        };
        let mut lu = match self.matrix.take() {
            Some((factors, kept)) if kept == h => Some(factors),
            _ => None,
        };
        // A⁻¹J(qₖ)ᵀ for the matrix in `lu`.
        let mut y: Option<SMatrix<T, N, K>> = None;
        let mut previous: Option<T> = None;
        let mut converged = false;
        let mut polishing = false;
        for iteration in 0..=self.newton.max_iterations {
            let (qm, q1) = (q + v * half, q + v * h);
            let u = self.input(t_mid, &qm, &v);
            self.stats.rhs_evaluations += 1;
            let force = canonical_force(system, t_mid, &qm, &v, &u);
            let momentum = system.mass_matrix(&qm) * v;
            let reaction = jkt * lambda;
            let r1 = momentum - force * half - p - reaction;
            let phi = system.constraint_residual(t_end, &q1);
            let j1 = system.constraint_jacobian(t_end, &q1);
            let r2 = phi / h;
            let residual = r1.amax().max(r2.amax());
            if !residual.is_finite() {
                return Err(IntegrationError::NewtonNotConverged {
                    t: to_f64(t),
                    iterations: iteration,
                    residual: to_f64(residual),
                });
            }
            let scale = momentum.amax() + (force * half).amax() + p.amax() + reaction.amax();
            let phi_scale = constraint_scale(&j1, &q1);
            let solved = within(&phi, &phi_scale, tolerance) && (converged || r1.amax() <= tolerance * scale);
            // A solution within the tolerance gets one more correction unless φ is at its rounding level already:
            // it costs one evaluation and puts the constraints at round-off, not merely at the tolerance.
            let round_off = within(&phi, &phi_scale, constant::<T>(ROUND_OFF) * epsilon::<T>());
            if solved && !round_off && !polishing && iteration < self.newton.max_iterations {
                polishing = true;
            } else if solved {
                self.matrix = lu.map(|factors| (factors, h));
                self.history = [Some((v, lambda)), self.history[0]];
                return self.project(t_end, h, q, p, &v, &(force * h + reaction), &j1);
            } else if iteration == self.newton.max_iterations {
                return Err(IntegrationError::NewtonNotConverged {
                    t: to_f64(t),
                    iterations: iteration,
                    residual: to_f64(residual),
                });
            }
            let singular = IntegrationError::SingularNewtonMatrix { t: to_f64(t), iteration };
            let factors = match lu.take() {
                Some(factors) => factors,
                None => {
                    // The documented fallback: A by central differences of the exact residual, at fixed u.
                    let a = central_jacobian_infallible(&v, |w| {
                        let qm = q + w * half;
                        system.mass_matrix(&qm) * w - canonical_force(system, t_mid, &qm, w, &u) * half
                    });
                    self.stats.rhs_evaluations += 2 * N;
                    self.stats.jacobian_evaluations += 1;
                    self.stats.factorizations += 1;
                    y = None;
                    Lu::factor(a).ok_or(singular.clone())?
                }
            };
            let yk = *y.get_or_insert_with(|| {
                let mut yk = SMatrix::<T, N, K>::zeros();
                for k in 0..K {
                    yk.set_column(k, &factors.solve(&jkt.column(k).into_owned()));
                }
                yk
            });
            let d = factors.solve(&r1);
            let schur = Lu::factor(j1 * yk).ok_or(singular.clone())?;
            let delta_lambda = -schur.solve(&(r2 - j1 * d));
            let delta_v = yk * delta_lambda - d;
            let size = delta_v.amax();
            if !(size.is_finite() && delta_lambda.amax().is_finite()) {
                return Err(singular);
            }
            v += delta_v;
            lambda += delta_lambda;
            self.stats.newton_iterations += 1;
            let keep = contraction(&mut previous, &mut converged, size, tolerance * v.amax());
            if keep {
                lu = Some(factors);
            } else {
                y = None;
            }
        }
        unreachable!("the loop returns at its last iteration")
    }

    /// The end of a step: qₖ₊₁ = qₖ + h·v, p* = pₖ + `impulse` (h·F + J(qₖ)ᵀλ), and the projection of p* onto the
    /// hidden constraint at qₖ₊₁ by one saddle-point solve, which also gives q̇ₖ₊₁.
    #[allow(clippy::too_many_arguments)]
    fn project<const NX: usize, const NU: usize>(
        &self,
        t_end: T,
        h: T,
        q: &SVector<T, N>,
        p: &SVector<T, N>,
        v: &SVector<T, N>,
        impulse: &SVector<T, N>,
        j1: &SMatrix<T, K, N>,
    ) -> Result<Next<T, N>, IntegrationError>
    where
        S: Constrained<N, NX, NU, K, Scalar = T> + Lagrangian<N, Scalar = T>,
    {
        let system = self.system;
        let q1 = q + v * h;
        // pₖ + h·F keeps a component whose force and constraint columns are zero (a symmetry's momentum) exact.
        let p_star = p + impulse;
        let rate = system.constraint_velocity(t_end, &q1, &SVector::zeros());
        let (qd1, mu) = saddle_point_solve(&system.mass_matrix(&q1), j1, &p_star, &(-rate), &S::COORDINATES)
            .map_err(|source| IntegrationError::Dynamics { t: to_f64(t_end), source })?;
        Ok(Next { q: q1, qd: qd1, p: p_star + j1.transpose() * mu })
    }
}
