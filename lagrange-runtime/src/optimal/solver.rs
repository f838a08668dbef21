//! DDP and FDDP, with box-constrained controls: the shooting problem, the guess, the options, and the solver.

use std::time::{Duration, Instant};

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::optimal::boxqp::{BoxQpOptions, box_qp};
use crate::optimal::cost::{Cost, CostDerivatives};
use crate::optimal::error::OcpError;
use crate::optimal::step::DiscreteModel;

/// Box bounds lower ≤ u ≤ upper on every control of the horizon.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlBounds<const NU: usize> {
    /// The lower ends.
    pub lower: SVector<f64, NU>,
    /// The upper ends.
    pub upper: SVector<f64, NU>,
}

/// An optimal-control problem in shooting form: minimise Σₖ₌₀^{T−1} l(k, xₖ, uₖ) + l_T(x_T) subject to
/// xₖ₊₁ = F(k, xₖ, uₖ), x₀ given, and optionally lower ≤ uₖ ≤ upper.
#[derive(Clone, Debug)]
pub struct Problem<M, C, CT, const NX: usize, const NU: usize> {
    /// The discrete-time dynamics F.
    pub model: M,
    /// The running cost l, evaluated at knots 0 to T − 1.
    pub running: C,
    /// The terminal cost l_T, evaluated at knot T with u = 0 (its u parts are ignored).
    pub terminal: CT,
    /// The initial state x₀.
    pub x0: SVector<f64, NX>,
    /// The number of steps T.
    pub horizon: usize,
    /// The control bounds, if any.
    pub bounds: Option<ControlBounds<NU>>,
}

impl<M, C, CT, const NX: usize, const NU: usize> Problem<M, C, CT, NX, NU>
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
    C: Cost<NX, NU>,
    CT: Cost<NX, NU>,
{
    /// The unconstrained problem.
    #[must_use]
    pub fn new(model: M, running: C, terminal: CT, x0: SVector<f64, NX>, horizon: usize) -> Self {
        Self { model, running, terminal, x0, horizon, bounds: None }
    }

    /// The same problem with the controls bounded to [lower, upper].
    #[must_use]
    pub fn with_bounds(self, lower: SVector<f64, NU>, upper: SVector<f64, NU>) -> Self {
        Self { bounds: Some(ControlBounds { lower, upper }), ..self }
    }

    /// The states x₀ … x_T reached from x₀ under the controls `us`.
    ///
    /// # Errors
    /// [`OcpError::GuessLength`] when `us` does not have T entries, [`OcpError::Dynamics`] with the knot where a
    /// step fails.
    pub fn rollout(&self, us: &[SVector<f64, NU>]) -> Result<Vec<SVector<f64, NX>>, OcpError> {
        if us.len() != self.horizon {
            return Err(OcpError::GuessLength { what: "controls", expected: self.horizon, found: us.len() });
        }
        let mut xs = Vec::with_capacity(self.horizon + 1);
        xs.push(self.x0);
        for (k, u) in us.iter().enumerate() {
            let next = self
                .model
                .step(k, &xs[k], u)
                .and_then(finite_state)
                .map_err(|source| OcpError::Dynamics { knot: k, source })?;
            xs.push(next);
        }
        Ok(xs)
    }

    /// The total cost Σ l(k, xₖ, uₖ) + l_T(x_T) of a trajectory (states x₀ … x_T, controls u₀ … u_{T−1}).
    ///
    /// # Errors
    /// [`OcpError::GuessLength`] for wrong lengths, [`OcpError::NonFiniteCost`] with the knot of a NaN.
    pub fn cost(&self, xs: &[SVector<f64, NX>], us: &[SVector<f64, NU>]) -> Result<f64, OcpError> {
        check_lengths(self.horizon, xs.len(), us.len())?;
        let mut total = 0.0;
        for (k, u) in us.iter().enumerate() {
            let value = self.running.value(k, &xs[k], u);
            if !value.is_finite() {
                return Err(OcpError::NonFiniteCost { knot: k, value });
            }
            total += value;
        }
        let value = self.terminal.value(self.horizon, &xs[self.horizon], &SVector::zeros());
        if !value.is_finite() {
            return Err(OcpError::NonFiniteCost { knot: self.horizon, value });
        }
        Ok(total + value)
    }
}

fn check_lengths(horizon: usize, states: usize, controls: usize) -> Result<(), OcpError> {
    if states != horizon + 1 {
        return Err(OcpError::GuessLength { what: "states", expected: horizon + 1, found: states });
    }
    if controls != horizon {
        return Err(OcpError::GuessLength { what: "controls", expected: horizon, found: controls });
    }
    Ok(())
}

fn finite_state<const NX: usize>(x: SVector<f64, NX>) -> Result<SVector<f64, NX>, DynamicsError> {
    match x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, &value)) => Err(DynamicsError::NonFiniteOutput { index, value }),
        None => Ok(x),
    }
}

/// The starting trajectory of a solve: states x₀ … x_T and controls u₀ … u_{T−1}.
///
/// A guess need not satisfy the dynamics: FDDP starts from the gaps fₖ₊₁ = F(xₖ, uₖ) − xₖ₊₁ and closes them.
#[derive(Clone, Debug, PartialEq)]
pub struct Guess<const NX: usize, const NU: usize> {
    /// The states, T + 1 of them.
    pub xs: Vec<SVector<f64, NX>>,
    /// The controls, T of them.
    pub us: Vec<SVector<f64, NU>>,
    /// Whether the states are the rollout of the controls from x₀ (then the gaps are zero).
    pub feasible: bool,
}

impl<const NX: usize, const NU: usize> Guess<NX, NU> {
    /// Crocoddyl's default: every state and control zero, infeasible (x₀ itself is a gap).
    #[must_use]
    pub fn zero(horizon: usize) -> Self {
        Self { xs: vec![SVector::zeros(); horizon + 1], us: vec![SVector::zeros(); horizon], feasible: false }
    }

    /// States and controls given, not necessarily dynamically consistent.
    #[must_use]
    pub fn trajectory(xs: Vec<SVector<f64, NX>>, us: Vec<SVector<f64, NU>>) -> Self {
        Self { xs, us, feasible: false }
    }

    /// The rollout of `us` from the problem's x₀: a feasible guess.
    ///
    /// # Errors
    /// As [`Problem::rollout`].
    pub fn rollout<M, C, CT>(problem: &Problem<M, C, CT, NX, NU>, us: Vec<SVector<f64, NU>>) -> Result<Self, OcpError>
    where
        M: DiscreteModel<NX, NU, Scalar = f64>,
        C: Cost<NX, NU>,
        CT: Cost<NX, NU>,
    {
        let xs = problem.rollout(&us)?;
        Ok(Self { xs, us, feasible: true })
    }
}

/// Which of the two solvers runs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Classical DDP: every trial step is a full nonlinear rollout from x₀, so an infeasible guess becomes feasible
    /// at the first accepted step.
    Ddp,
    /// Feasibility-driven DDP (Mastalli et al. 2020): the gaps of an infeasible guess are kept in the backward
    /// pass and closed by the fraction α of each step, so that the states of the guess are used.
    Fddp,
}

/// The options of [`Solver`]; the defaults are Crocoddyl 3.2's.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// DDP or FDDP.
    pub method: Method,
    /// The iteration limit.
    pub max_iterations: usize,
    /// The solve stops when the trajectory is feasible and the expected improvement |d₁ + d₂/2| is below this:
    /// 10⁻⁹, or 5·10⁻⁵ for the box-constrained solvers, whose Qu keeps the bound multipliers.
    pub stop_threshold: f64,
    /// The first Levenberg-Marquardt regularisation μ added to Quu and Vxx (default `regularization_min`).
    pub initial_regularization: Option<f64>,
    /// The smallest μ, 10⁻⁹.
    pub regularization_min: f64,
    /// The largest μ, 10⁹: reaching it ends the solve without convergence.
    pub regularization_max: f64,
    /// The factor μ grows and shrinks by, 10.
    pub regularization_factor: f64,
    /// The step lengths the line search tries, in order: 1, ½, …, 2⁻⁹.
    pub step_lengths: Vec<f64>,
    /// A step is accepted when the actual decrease exceeds this fraction of the expected one, 0.1.
    pub step_accept: f64,
    /// While infeasible, FDDP accepts a cost increase up to this multiple of a negative expected change, 2.
    pub negative_step_accept: f64,
    /// Below this |d₁| every step is accepted, 10⁻¹².
    pub gradient_threshold: f64,
    /// μ shrinks after a step longer than this, ½.
    pub step_decrease_threshold: f64,
    /// μ grows after a step no longer than this, 0.01.
    pub step_increase_threshold: f64,
    /// The box QP of the bounded backward pass.
    pub box_qp: BoxQpOptions,
}

impl Options {
    /// Crocoddyl's `SolverFDDP` defaults.
    #[must_use]
    pub fn fddp() -> Self {
        Self {
            method: Method::Fddp,
            max_iterations: 100,
            stop_threshold: 1e-9,
            initial_regularization: None,
            regularization_min: 1e-9,
            regularization_max: 1e9,
            regularization_factor: 10.0,
            step_lengths: (0..10).map(|n| 0.5_f64.powi(n)).collect(),
            step_accept: 0.1,
            negative_step_accept: 2.0,
            gradient_threshold: 1e-12,
            step_decrease_threshold: 0.5,
            step_increase_threshold: 0.01,
            box_qp: BoxQpOptions::default(),
        }
    }

    /// Crocoddyl's `SolverDDP` defaults.
    #[must_use]
    pub fn ddp() -> Self {
        Self { method: Method::Ddp, ..Self::fddp() }
    }

    /// Crocoddyl's `SolverBoxFDDP` defaults: FDDP with the stopping threshold 5·10⁻⁵.
    #[must_use]
    pub fn box_fddp() -> Self {
        Self { stop_threshold: 5e-5, ..Self::fddp() }
    }

    /// Crocoddyl's `SolverBoxDDP` defaults: DDP with the stopping threshold 5·10⁻⁵.
    #[must_use]
    pub fn box_ddp() -> Self {
        Self { stop_threshold: 5e-5, ..Self::ddp() }
    }

    /// The same options with the iteration limit `max_iterations`.
    #[must_use]
    pub fn with_max_iterations(self, max_iterations: usize) -> Self {
        Self { max_iterations, ..self }
    }
}

/// One iteration of a solve, as Crocoddyl's verbose callback prints it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IterationRecord {
    /// The iteration, from 0.
    pub iteration: usize,
    /// The cost after the iteration's step.
    pub cost: f64,
    /// The stopping value |d₁ + d₂/2|.
    pub stop: f64,
    /// The largest gap at the start of the iteration.
    pub gaps: f64,
    /// The step length of the line search (the last one tried when none was accepted).
    pub step: f64,
    /// Whether a step was accepted.
    pub accepted: bool,
    /// The regularisation after the iteration.
    pub regularization: f64,
    /// The wall time of the iteration.
    pub time: Duration,
}

/// The result of a solve.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution<const NX: usize, const NU: usize> {
    /// The states x₀ … x_T.
    pub xs: Vec<SVector<f64, NX>>,
    /// The controls u₀ … u_{T−1}.
    pub us: Vec<SVector<f64, NU>>,
    /// The feedback gains Kₖ of the last backward pass: near the solution, uₖ − Kₖ(x − xₖ) is optimal.
    pub gains: Vec<SMatrix<f64, NU, NX>>,
    /// The total cost.
    pub cost: f64,
    /// The iterations done (backward passes with a line search).
    pub iterations: usize,
    /// Whether the stopping test held.
    pub converged: bool,
    /// The last stopping value |d₁ + d₂/2|.
    pub stop: f64,
    /// The largest gap of the final trajectory.
    pub gaps: f64,
    /// The final regularisation.
    pub regularization: f64,
    /// The log, one record per iteration.
    pub log: Vec<IterationRecord>,
    /// The wall time of the whole solve.
    pub time: Duration,
}

/// DDP or FDDP with Gauss-Newton dynamics (the second derivatives of F are dropped), a Levenberg-Marquardt
/// regularised backward pass, a box-QP backward pass for bounded controls, and a backtracking line search.
///
/// # The algorithm
///
/// Around the trajectory (xₖ, uₖ) with gaps f₀ = x₀ − x̄₀ and fₖ₊₁ = F(xₖ, uₖ) − xₖ₊₁, the backward pass forms
///
/// ```text
/// Qx = lx + Fxᵀ V'x,   Qu = lu + Fuᵀ V'x,   Qxx = lxx + Fxᵀ V'xx Fx,
/// Qxu = lxu + Fxᵀ V'xx Fu,   Quu = luu + Fuᵀ V'xx Fu + μI,
/// ```
///
/// with V' at knot k + 1, solves δu = −k − K δx with k = Quu⁻¹ Qu, K = Quu⁻¹ Qxuᵀ, and sets
/// Vx = Qx − Kᵀ Qu, Vxx = sym(Qxx − Qxu K) + μI and, while the gaps are open, Vx ← Vx + Vxx fₖ (the value's
/// gradient at the end of the gap). With bounds and a feasible trajectory, k comes from the box QP
/// min ½ δuᵀ Quu δu + Quᵀ δu over lower − u ≤ δu ≤ upper − u ([`box_qp`]), K from the inverse of its free block,
/// and the clamped entries of Qu are zeroed.
///
/// The forward pass with step α rolls out x̂₀ = x₀ + (α − 1) f₀ … x̂ₖ₊₁ = F(x̂ₖ, ûₖ) + (α − 1) fₖ₊₁ (FDDP, until the
/// trajectory is feasible; DDP and feasible FDDP roll out from x₀ exactly) with ûₖ = uₖ − α kₖ − Kₖ (x̂ₖ − xₖ),
/// clamped into the bounds. The expected improvement is ΔV(α) = α(d₁ + α d₂/2) with d₁ = Σ Quᵀk − Σ Vxᵀf + …,
/// d₂ = −Σ kᵀQuu k + Σ fᵀVxx f + … (Mastalli et al., "Crocoddyl", ICRA 2020); a step is accepted when the actual
/// decrease exceeds 0.1 ΔV. μ shrinks tenfold after a step longer than ½ and grows tenfold after one of 0.01 or
/// less. The solve stops when the trajectory is feasible and |d₁ + d₂/2| is below the threshold.
///
/// # The work of an iteration
///
/// The trial of the first step length evaluates the step Jacobians and the cost derivatives of the trajectory it
/// rolls out, so that an accepted step needs no separate linearisation; it only evaluates values when the last
/// iteration backtracked, or when the stopping test is already met (a feasible trajectory's d does not depend on
/// the step). For a [`SemiImplicitEuler`](super::SemiImplicitEuler) model
/// ([`DiscreteModel::semi_implicit_step`]) the backward pass multiplies by the lower half of Fx and Fu only, and
/// the costs add their derivatives in place ([`Cost::add_derivatives`]), the residual costs without multiplying
/// out their identity or zero Jacobian blocks. None of this changes the iterates beyond rounding.
#[derive(Clone, Debug, PartialEq)]
pub struct Solver {
    /// The options.
    pub options: Options,
}

impl Default for Solver {
    fn default() -> Self {
        Self::fddp()
    }
}

/// The per-knot data of one solve, allocated once.
///
/// The `_try` buffers are the trial trajectory of the line search; a trial that linearises on its way (see
/// [`forward`]) fills `fx_try` … `fs_try` too, and accepting it swaps them with the linearisation's buffers.
struct Work<const NX: usize, const NU: usize> {
    fx: Vec<SMatrix<f64, NX, NX>>,
    fu: Vec<SMatrix<f64, NX, NU>>,
    costs: Vec<CostDerivatives<NX, NU>>,
    fs: Vec<SVector<f64, NX>>,
    fx_try: Vec<SMatrix<f64, NX, NX>>,
    fu_try: Vec<SMatrix<f64, NX, NU>>,
    costs_try: Vec<CostDerivatives<NX, NU>>,
    fs_try: Vec<SVector<f64, NX>>,
    vx: Vec<SVector<f64, NX>>,
    vxx: Vec<SMatrix<f64, NX, NX>>,
    qu: Vec<SVector<f64, NU>>,
    quuk: Vec<SVector<f64, NU>>,
    k: Vec<SVector<f64, NU>>,
    gains: Vec<SMatrix<f64, NU, NX>>,
    scratch: Scratch<NX, NU>,
    xs_try: Vec<SVector<f64, NX>>,
    us_try: Vec<SVector<f64, NU>>,
}

impl<const NX: usize, const NU: usize> Work<NX, NU> {
    fn new(horizon: usize) -> Self {
        Self {
            fx: vec![SMatrix::zeros(); horizon],
            fu: vec![SMatrix::zeros(); horizon],
            costs: vec![CostDerivatives::zeros(); horizon + 1],
            fs: vec![SVector::zeros(); horizon + 1],
            fx_try: vec![SMatrix::zeros(); horizon],
            fu_try: vec![SMatrix::zeros(); horizon],
            costs_try: vec![CostDerivatives::zeros(); horizon + 1],
            fs_try: vec![SVector::zeros(); horizon + 1],
            vx: vec![SVector::zeros(); horizon + 1],
            vxx: vec![SMatrix::zeros(); horizon + 1],
            qu: vec![SVector::zeros(); horizon],
            quuk: vec![SVector::zeros(); horizon],
            k: vec![SVector::zeros(); horizon],
            gains: vec![SMatrix::zeros(); horizon],
            scratch: Scratch::new(),
            xs_try: vec![SVector::zeros(); horizon + 1],
            us_try: vec![SVector::zeros(); horizon],
        }
    }
}

impl Solver {
    /// FDDP with Crocoddyl's defaults ([`Options::fddp`]).
    #[must_use]
    pub fn fddp() -> Self {
        Self { options: Options::fddp() }
    }

    /// DDP with Crocoddyl's defaults ([`Options::ddp`]).
    #[must_use]
    pub fn ddp() -> Self {
        Self { options: Options::ddp() }
    }

    /// Box-FDDP with Crocoddyl's defaults ([`Options::box_fddp`]).
    #[must_use]
    pub fn box_fddp() -> Self {
        Self { options: Options::box_fddp() }
    }

    /// Box-DDP with Crocoddyl's defaults ([`Options::box_ddp`]).
    #[must_use]
    pub fn box_ddp() -> Self {
        Self { options: Options::box_ddp() }
    }

    /// Solves `problem` from `guess`.
    ///
    /// # Errors
    /// [`OcpError::NotConverged`] when the iteration limit or the largest regularisation is reached first;
    /// otherwise as [`iterate`](Self::iterate).
    pub fn solve<M, C, CT, const NX: usize, const NU: usize>(
        &self,
        problem: &Problem<M, C, CT, NX, NU>,
        guess: &Guess<NX, NU>,
    ) -> Result<Solution<NX, NU>, OcpError>
    where
        M: DiscreteModel<NX, NU, Scalar = f64>,
        C: Cost<NX, NU>,
        CT: Cost<NX, NU>,
    {
        let solution = self.iterate(problem, guess)?;
        if solution.converged {
            Ok(solution)
        } else {
            Err(OcpError::NotConverged {
                iterations: solution.iterations,
                cost: solution.cost,
                step: solution.log.last().map_or(f64::NAN, |r| r.step),
                stop: solution.stop,
                gaps: solution.gaps,
                regularization: solution.regularization,
            })
        }
    }

    /// Runs the solver from `guess` and returns its last trajectory whether or not the stopping test held
    /// ([`Solution::converged`] says which): what a receding-horizon loop with a few iterations per solve needs.
    ///
    /// # Errors
    /// [`OcpError::GuessLength`] for a guess of the wrong length, [`OcpError::InvalidArgument`] for a non-finite
    /// guess or x₀, [`OcpError::InvalidBounds`] for lower > upper, and [`OcpError::Dynamics`] or
    /// [`OcpError::NonFiniteCost`] with the knot where the trajectory being linearised fails. A trial step that
    /// fails is rejected by the line search instead.
    pub fn iterate<M, C, CT, const NX: usize, const NU: usize>(
        &self,
        problem: &Problem<M, C, CT, NX, NU>,
        guess: &Guess<NX, NU>,
    ) -> Result<Solution<NX, NU>, OcpError>
    where
        M: DiscreteModel<NX, NU, Scalar = f64>,
        C: Cost<NX, NU>,
        CT: Cost<NX, NU>,
    {
        let start = Instant::now();
        let o = &self.options;
        let horizon = problem.horizon;
        check_lengths(horizon, guess.xs.len(), guess.us.len())?;
        check_finite("x0", problem.x0.iter())?;
        check_finite("guess.xs", guess.xs.iter().flat_map(|x| x.iter()))?;
        check_finite("guess.us", guess.us.iter().flat_map(|u| u.iter()))?;
        if let Some(bounds) = &problem.bounds {
            for index in 0..NU {
                let (lower, upper) = (bounds.lower[index], bounds.upper[index]);
                if lower.is_nan() || upper.is_nan() || lower > upper {
                    return Err(OcpError::InvalidBounds { index, lower, upper });
                }
            }
        }
        if o.step_lengths.is_empty() {
            return Err(OcpError::InvalidArgument { name: "step_lengths", value: 0.0 });
        }

        let mut w = Work::<NX, NU>::new(horizon);
        let mut xs = guess.xs.clone();
        let mut us = guess.us.clone();
        let mut feasible = guess.feasible;
        let mut was_feasible = false;
        let mut mu = o.initial_regularization.unwrap_or(o.regularization_min);
        let mut cost = 0.0;
        let mut gaps = 0.0;
        let mut d = [0.0_f64; 2];
        let mut stop = f64::NAN;
        let mut log = Vec::new();
        let mut recompute = true;
        // The largest gap of a trajectory accepted from a trial that linearised it, for the next iteration.
        let mut next_gaps = None;
        // Whether the last iteration accepted its first step length.
        let mut first_accepted = true;
        let mut converged = false;

        for iteration in 0..o.max_iterations {
            let iteration_start = Instant::now();
            if let Some(g) = next_gaps.take() {
                gaps = g;
            }
            loop {
                if recompute {
                    cost = linearize(problem, &xs, &us, &mut w)?;
                    gaps = largest_gap(&w.fs);
                }
                if backward(problem, &us, feasible, mu, &o.box_qp, &mut w) {
                    break;
                }
                recompute = false;
                mu = (mu * o.regularization_factor).min(o.regularization_max);
                if mu == o.regularization_max {
                    return Ok(finish(xs, us, w, cost, log.len(), false, stop, gaps, mu, log, start));
                }
            }
            let (dg, dq) = expected_terms(feasible, &w);
            if o.method == Method::Ddp {
                let (d1, d2) = expected_terms(true, &w);
                d = [d1, d2];
            }
            recompute = false;
            // From a feasible trajectory the expected improvement does not depend on the step (d is (dg, dq) for
            // both methods), so the stopping test is known now: below the threshold, the step accepted next ends
            // the solve, and its trajectory will not be linearised.
            let last = feasible && (dg + 0.5 * dq).abs() < o.stop_threshold;
            let mut step = o.step_lengths[o.step_lengths.len() - 1];
            let mut accepted = false;
            for (trial, &alpha) in o.step_lengths.iter().enumerate() {
                step = alpha;
                // The first step length is the one usually accepted: its trial linearises the trajectory it
                // rolls out, so that the next iteration needs no linearisation of its own, as long as the last
                // iteration took it too (a swing-up that backtracks often would pay for derivatives it throws
                // away); a later, shorter trial only evaluates.
                let linearizing = trial == 0 && !last && first_accepted;
                let Some(trial_cost) = forward(problem, o.method, alpha, feasible, linearizing, &xs, &us, &mut w)
                else {
                    continue;
                };
                let decrease = cost - trial_cost;
                if o.method == Method::Fddp {
                    let dv = if feasible {
                        0.0
                    } else {
                        -(0..=horizon).map(|t| w.fs[t].dot(&(w.vxx[t] * (xs[t] - w.xs_try[t])))).sum::<f64>()
                    };
                    d = [dg + dv, dq - 2.0 * dv];
                }
                let expected = alpha * (d[0] + 0.5 * alpha * d[1]);
                let accept = if expected >= 0.0 {
                    d[0].abs() < o.gradient_threshold
                        || (o.method == Method::Ddp && !feasible)
                        || decrease > o.step_accept * expected
                } else {
                    o.method == Method::Fddp && !feasible && decrease > o.negative_step_accept * expected
                };
                if accept {
                    was_feasible = feasible;
                    feasible = o.method == Method::Ddp || was_feasible || alpha == 1.0;
                    std::mem::swap(&mut xs, &mut w.xs_try);
                    std::mem::swap(&mut us, &mut w.us_try);
                    if linearizing {
                        std::mem::swap(&mut w.fx, &mut w.fx_try);
                        std::mem::swap(&mut w.fu, &mut w.fu_try);
                        std::mem::swap(&mut w.costs, &mut w.costs_try);
                        std::mem::swap(&mut w.fs, &mut w.fs_try);
                        next_gaps = Some(largest_gap(&w.fs));
                    }
                    cost = trial_cost;
                    recompute = !linearizing;
                    accepted = true;
                    first_accepted = trial == 0;
                    break;
                }
            }
            if !accepted {
                first_accepted = false;
            }
            if step > o.step_decrease_threshold {
                mu = (mu / o.regularization_factor).max(o.regularization_min);
            }
            if step <= o.step_increase_threshold {
                mu = (mu * o.regularization_factor).min(o.regularization_max);
            }
            stop = (d[0] + 0.5 * d[1]).abs();
            log.push(IterationRecord {
                iteration,
                cost,
                stop,
                gaps,
                step,
                accepted,
                regularization: mu,
                time: iteration_start.elapsed(),
            });
            if step <= o.step_increase_threshold && mu == o.regularization_max {
                break;
            }
            if was_feasible && stop < o.stop_threshold {
                converged = true;
                break;
            }
        }
        if recompute {
            // The last accepted step's gaps, for the report.
            gaps = final_gaps(problem, &xs, &us);
        } else if let Some(g) = next_gaps {
            gaps = g;
        }
        let iterations = log.len();
        Ok(finish(xs, us, w, cost, iterations, converged, stop, gaps, mu, log, start))
    }
}

#[allow(clippy::too_many_arguments)]
fn finish<const NX: usize, const NU: usize>(
    xs: Vec<SVector<f64, NX>>,
    us: Vec<SVector<f64, NU>>,
    w: Work<NX, NU>,
    cost: f64,
    iterations: usize,
    converged: bool,
    stop: f64,
    gaps: f64,
    regularization: f64,
    log: Vec<IterationRecord>,
    start: Instant,
) -> Solution<NX, NU> {
    Solution {
        xs,
        us,
        gains: w.gains,
        cost,
        iterations,
        converged,
        stop,
        gaps,
        regularization,
        log,
        time: start.elapsed(),
    }
}

fn check_finite<'a>(name: &'static str, mut values: impl Iterator<Item = &'a f64>) -> Result<(), OcpError> {
    match values.find(|v| !v.is_finite()) {
        Some(&value) => Err(OcpError::InvalidArgument { name, value }),
        None => Ok(()),
    }
}

/// The largest entry of the gaps `fs`.
fn largest_gap<const NX: usize>(fs: &[SVector<f64, NX>]) -> f64 {
    fs.iter().map(|f| f.amax()).fold(0.0, f64::max)
}

/// The largest gap of a trajectory, NaN when a step fails.
fn final_gaps<M, C, CT, const NX: usize, const NU: usize>(
    problem: &Problem<M, C, CT, NX, NU>,
    xs: &[SVector<f64, NX>],
    us: &[SVector<f64, NU>],
) -> f64
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
{
    let mut largest = (problem.x0 - xs[0]).amax();
    for (k, u) in us.iter().enumerate() {
        match problem.model.step(k, &xs[k], u) {
            Ok(next) => largest = largest.max((next - xs[k + 1]).amax()),
            Err(_) => return f64::NAN,
        }
    }
    largest
}

/// The step Jacobians, the cost derivatives and the gaps along (xs, us); returns the total cost.
fn linearize<M, C, CT, const NX: usize, const NU: usize>(
    problem: &Problem<M, C, CT, NX, NU>,
    xs: &[SVector<f64, NX>],
    us: &[SVector<f64, NU>],
    w: &mut Work<NX, NU>,
) -> Result<f64, OcpError>
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
    C: Cost<NX, NU>,
    CT: Cost<NX, NU>,
{
    let horizon = problem.horizon;
    let mut total = 0.0;
    w.fs[0] = problem.x0 - xs[0];
    for k in 0..horizon {
        let step = problem
            .model
            .step_jacobians(k, &xs[k], &us[k])
            .and_then(|s| finite_state(s.next).map(|_| s))
            .map_err(|source| OcpError::Dynamics { knot: k, source })?;
        w.fx[k] = step.fx;
        w.fu[k] = step.fu;
        w.fs[k + 1] = step.next - xs[k + 1];
        let c = &mut w.costs[k];
        *c = CostDerivatives::zeros();
        problem.running.add_derivatives(k, &xs[k], &us[k], 1.0, c);
        if !c.value.is_finite() {
            return Err(OcpError::NonFiniteCost { knot: k, value: c.value });
        }
        total += c.value;
    }
    let c = &mut w.costs[horizon];
    *c = CostDerivatives::zeros();
    problem.terminal.add_derivatives(horizon, &xs[horizon], &SVector::zeros(), 1.0, c);
    if !c.value.is_finite() {
        return Err(OcpError::NonFiniteCost { knot: horizon, value: c.value });
    }
    Ok(total + c.value)
}

/// The backward pass; false when a Quu (or the free block of the box QP) is not positive definite or the value
/// function is not finite.
fn backward<M, C, CT, const NX: usize, const NU: usize>(
    problem: &Problem<M, C, CT, NX, NU>,
    us: &[SVector<f64, NU>],
    feasible: bool,
    mu: f64,
    qp: &BoxQpOptions,
    w: &mut Work<NX, NU>,
) -> bool
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
{
    let horizon = problem.horizon;
    let semi_implicit = problem.model.semi_implicit_step();
    let identity_x = SMatrix::<f64, NX, NX>::identity();
    let terminal = &w.costs[horizon];
    w.vxx[horizon] = terminal.lxx + identity_x * mu;
    w.vx[horizon] = terminal.lx;
    if !feasible {
        w.vx[horizon] += w.vxx[horizon] * w.fs[horizon];
    }
    for t in (0..horizon).rev() {
        // Qxx is formed in the slot of Vxx at t, which it becomes in place.
        let (vxx_head, vxx_tail) = w.vxx.split_at_mut(t + 1);
        let (vxx, vxx_next) = (&mut vxx_head[t], &vxx_tail[0]);
        let vx_next = &w.vx[t + 1];
        let (fx, fu, c) = (&w.fx[t], &w.fu[t], &w.costs[t]);
        let (mut qx, mut qu, mut quu, mut qxu) = (c.lx, c.lu, c.luu, c.lxu);
        vxx.copy_from(&c.lxx);
        match semi_implicit {
            Some(h) => semi_implicit_products(
                h,
                fx,
                fu,
                vx_next,
                vxx_next,
                &mut w.scratch,
                &mut QTerms { qx: &mut qx, qxx: vxx, qu: &mut qu, quu: &mut quu, qxu: &mut qxu },
            ),
            None => {
                // V'xx Fx and V'xx Fu once, then Fxᵀ(·) and Fuᵀ(·), each accumulated onto the cost's term.
                let vxx_fx = vxx_next * fx;
                let vxx_fu = vxx_next * fu;
                qx.gemv_tr(1.0, fx, vx_next, 1.0);
                vxx.gemm_tr(1.0, fx, &vxx_fx, 1.0);
                qu.gemv_tr(1.0, fu, vx_next, 1.0);
                quu.gemm_tr(1.0, fu, &vxx_fu, 1.0);
                qxu.gemm_tr(1.0, fx, &vxx_fu, 1.0);
            }
        }
        for i in 0..NU {
            quu[(i, i)] += mu;
        }
        let (k, gain) = match (&problem.bounds, feasible) {
            (Some(bounds), true) => {
                let lower = bounds.lower - us[t];
                let upper = bounds.upper - us[t];
                // Crocoddyl starts the box QP from the previous feedforward term kₖ.
                let Some(solution) = box_qp(&quu, &qu, &lower, &upper, &w.k[t], qp) else {
                    return false;
                };
                for j in 0..NU {
                    if solution.clamped[j] {
                        qu[j] = 0.0;
                    }
                }
                (-solution.x, solution.free_inverse * qxu.transpose())
            }
            _ => {
                let Some(cholesky) = quu.cholesky() else {
                    return false;
                };
                (cholesky.solve(&qu), solve_right(cholesky.l_dirty(), qxu).transpose())
            }
        };
        let mut vx = qx;
        vx.gemv_tr(-1.0, &gain, &qu, 1.0);
        // Vxx = Qxx − Qxu K, symmetrised as (Vxx + Vxxᵀ)/2, in place.
        vxx.gemm(-1.0, &qxu, &gain, 1.0);
        for j in 0..NX {
            for i in 0..j {
                let mean = 0.5 * (vxx[(i, j)] + vxx[(j, i)]);
                vxx[(i, j)] = mean;
                vxx[(j, i)] = mean;
            }
            vxx[(j, j)] += mu;
        }
        if !feasible {
            vx.gemv(1.0, vxx, &w.fs[t], 1.0);
        }
        if !vx.iter().all(|v| v.is_finite()) || !vxx.iter().all(|v| v.is_finite()) {
            return false;
        }
        w.vx[t] = vx;
        w.quuk[t] = quu * k;
        w.qu[t] = qu;
        w.k[t] = k;
        w.gains[t] = gain;
    }
    true
}

/// B Quu⁻¹ for Quu = L Lᵀ, from its Cholesky factor `l` (only the lower triangle is read): Z Lᵀ = B forwards,
/// then X L = Z backwards, each step an axpy of whole NX-columns, which vectorise, rather than a triangular solve
/// per row of B. For the feedback gain, Kᵀ = Qxu Quu⁻¹.
fn solve_right<const NX: usize, const NU: usize>(
    l: &SMatrix<f64, NU, NU>,
    b: SMatrix<f64, NX, NU>,
) -> SMatrix<f64, NX, NU> {
    let mut x = b;
    let columns = x.as_mut_slice();
    for i in 0..NU {
        let (done, rest) = columns.split_at_mut(i * NX);
        let column = &mut rest[..NX];
        for j in 0..i {
            let a = l[(i, j)];
            for (c, z) in column.iter_mut().zip(&done[j * NX..(j + 1) * NX]) {
                *c -= a * z;
            }
        }
        let d = l[(i, i)];
        column.iter_mut().for_each(|c| *c /= d);
    }
    for i in (0..NU).rev() {
        let (head, tail) = columns.split_at_mut((i + 1) * NX);
        let column = &mut head[i * NX..];
        for j in i + 1..NU {
            let a = l[(j, i)];
            for (c, z) in column.iter_mut().zip(&tail[(j - i - 1) * NX..(j - i) * NX]) {
                *c -= a * z;
            }
        }
        let d = l[(i, i)];
        column.iter_mut().for_each(|c| *c /= d);
    }
    x
}

/// The Q-function terms a knot of the backward pass accumulates onto the cost's derivatives.
struct QTerms<'a, const NX: usize, const NU: usize> {
    qx: &'a mut SVector<f64, NX>,
    qxx: &'a mut SMatrix<f64, NX, NX>,
    qu: &'a mut SVector<f64, NU>,
    quu: &'a mut SMatrix<f64, NU, NU>,
    qxu: &'a mut SMatrix<f64, NX, NU>,
}

/// The intermediate products of [`semi_implicit_products`], of which only the first n columns are used.
struct Scratch<const NX: usize, const NU: usize> {
    /// V'xx L, NX × n.
    vl: SMatrix<f64, NX, NX>,
    /// Dᵀ, NX × n.
    dt: SMatrix<f64, NX, NX>,
    /// V'xx Fx.
    w: SMatrix<f64, NX, NX>,
    /// Lᵀ V'xx Fx, in the first n rows.
    y: SMatrix<f64, NX, NX>,
    /// V'xx Fu.
    vfu: SMatrix<f64, NX, NU>,
}

impl<const NX: usize, const NU: usize> Scratch<NX, NU> {
    fn new() -> Self {
        Self {
            vl: SMatrix::zeros(),
            dt: SMatrix::zeros(),
            w: SMatrix::zeros(),
            y: SMatrix::zeros(),
            vfu: SMatrix::zeros(),
        }
    }
}

/// Adds Fxᵀ V'x, Fxᵀ V'xx Fx, Fuᵀ V'x, Fuᵀ V'xx Fu and Fxᵀ V'xx Fu to `q` for a semi-implicit Euler step
/// ([`DiscreteModel::semi_implicit_step`]), whose Jacobians are Fx = P + L D and Fu = L G with P = [I 0; 0 0],
/// L = [h I; I] and D, G the lower n rows of Fx, Fu. With W = V'xx Fx = [V'xx,q 0] + (V'xx L) D:
///
/// ```text
/// Fxᵀ V'xx Fx = P W + Dᵀ (Lᵀ W),   Fxᵀ V'xx Fu = P (V'xx L G) + Dᵀ (Lᵀ V'xx L G),   Fuᵀ V'xx Fu = Gᵀ (Lᵀ V'xx L G),
/// Fxᵀ V'x = P V'x + Dᵀ (Lᵀ V'x),   Fuᵀ V'x = Gᵀ (Lᵀ V'x),
/// ```
///
/// where multiplying by P or Lᵀ only adds rows: two NX × n × NX products instead of four NX³ ones.
fn semi_implicit_products<const NX: usize, const NU: usize>(
    h: f64,
    fx: &SMatrix<f64, NX, NX>,
    fu: &SMatrix<f64, NX, NU>,
    vx: &SVector<f64, NX>,
    vxx: &SMatrix<f64, NX, NX>,
    s: &mut Scratch<NX, NU>,
    q: &mut QTerms<'_, NX, NU>,
) {
    let n = NX / 2;
    for l in 0..n {
        for i in 0..NX {
            s.vl[(i, l)] = h * vxx[(i, l)] + vxx[(i, n + l)];
            s.dt[(i, l)] = fx[(n + l, i)];
        }
    }
    // W = [V'xx,q 0] + (V'xx L) D, column by column.
    for j in 0..NX {
        let mut column = if j < n { vxx.column(j).into_owned() } else { SVector::<f64, NX>::zeros() };
        for l in 0..n {
            column.axpy(fx[(n + l, j)], &s.vl.column(l), 1.0);
        }
        s.w.set_column(j, &column);
    }
    for j in 0..NX {
        for l in 0..n {
            s.y[(l, j)] = h * s.w[(l, j)] + s.w[(n + l, j)];
        }
    }
    for j in 0..NX {
        let mut column = q.qxx.column(j).into_owned();
        for i in 0..n {
            column[i] += s.w[(i, j)];
        }
        for l in 0..n {
            column.axpy(s.y[(l, j)], &s.dt.column(l), 1.0);
        }
        q.qxx.set_column(j, &column);
    }
    // V'xx Fu = (V'xx L) G, then Z = Lᵀ V'xx Fu.
    for j in 0..NU {
        let mut column = SVector::<f64, NX>::zeros();
        for l in 0..n {
            column.axpy(fu[(n + l, j)], &s.vl.column(l), 1.0);
        }
        s.vfu.set_column(j, &column);
    }
    for j in 0..NU {
        let mut column = q.qxu.column(j).into_owned();
        for i in 0..n {
            column[i] += s.vfu[(i, j)];
        }
        for l in 0..n {
            let z = h * s.vfu[(l, j)] + s.vfu[(n + l, j)];
            column.axpy(z, &s.dt.column(l), 1.0);
            for i in 0..NU {
                q.quu[(i, j)] += fu[(n + l, i)] * z;
            }
        }
        q.qxu.set_column(j, &column);
    }
    for l in 0..n {
        let lv = h * vx[l] + vx[n + l];
        q.qx.axpy(lv, &s.dt.column(l), 1.0);
        for i in 0..NU {
            q.qu[i] += fu[(n + l, i)] * lv;
        }
    }
    for i in 0..n {
        q.qx[i] += vx[i];
    }
}

/// The terms (d₁, d₂) of the expected improvement that do not depend on the step: Σ Quᵀk, −Σ kᵀQuu k, and while
/// infeasible −Σ Vxᵀf and Σ fᵀVxx f.
fn expected_terms<const NX: usize, const NU: usize>(feasible: bool, w: &Work<NX, NU>) -> (f64, f64) {
    let (mut dg, mut dq) = (0.0, 0.0);
    let horizon = w.k.len();
    if !feasible {
        dg -= w.vx[horizon].dot(&w.fs[horizon]);
        dq += w.fs[horizon].dot(&(w.vxx[horizon] * w.fs[horizon]));
    }
    for t in 0..horizon {
        if NU != 0 {
            dg += w.qu[t].dot(&w.k[t]);
            dq -= w.k[t].dot(&w.quuk[t]);
        }
        if !feasible {
            dg -= w.vx[t].dot(&w.fs[t]);
            dq += w.fs[t].dot(&(w.vxx[t] * w.fs[t]));
        }
    }
    (dg, dq)
}

/// The forward pass with step `alpha` into `w.xs_try`, `w.us_try`; its cost, or `None` when a step or a cost is
/// not finite.
///
/// With `linearizing`, each knot's step Jacobians and cost derivatives are evaluated instead of the step and the
/// cost alone, into `w.fx_try`, `w.fu_try`, `w.costs_try`, with the trial's gaps into `w.fs_try`: the
/// linearisation of the trial trajectory, which [`linearize`] would compute again once it is accepted.
#[allow(clippy::too_many_arguments)]
fn forward<M, C, CT, const NX: usize, const NU: usize>(
    problem: &Problem<M, C, CT, NX, NU>,
    method: Method,
    alpha: f64,
    feasible: bool,
    linearizing: bool,
    xs: &[SVector<f64, NX>],
    us: &[SVector<f64, NU>],
    w: &mut Work<NX, NU>,
) -> Option<f64>
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
    C: Cost<NX, NU>,
    CT: Cost<NX, NU>,
{
    let horizon = problem.horizon;
    let exact = method == Method::Ddp || feasible || alpha == 1.0;
    let mut next = problem.x0;
    let mut total = 0.0;
    for t in 0..horizon {
        let x = if exact { next } else { next + w.fs[t] * (alpha - 1.0) };
        let mut u = us[t] - w.k[t] * alpha - w.gains[t] * (x - xs[t]);
        if let Some(bounds) = &problem.bounds {
            u = u.sup(&bounds.lower).inf(&bounds.upper);
        }
        if linearizing {
            w.fs_try[t] = next - x;
            let c = &mut w.costs_try[t];
            *c = CostDerivatives::zeros();
            problem.running.add_derivatives(t, &x, &u, 1.0, c);
            total += c.value;
            let step = problem.model.step_jacobians(t, &x, &u).ok()?;
            w.fx_try[t] = step.fx;
            w.fu_try[t] = step.fu;
            next = step.next;
        } else {
            total += problem.running.value(t, &x, &u);
            next = problem.model.step(t, &x, &u).ok()?;
        }
        if !total.is_finite() || !next.iter().all(|v| v.is_finite()) {
            return None;
        }
        w.xs_try[t] = x;
        w.us_try[t] = u;
    }
    let x = if exact { next } else { next + w.fs[horizon] * (alpha - 1.0) };
    if linearizing {
        w.fs_try[horizon] = next - x;
        let c = &mut w.costs_try[horizon];
        *c = CostDerivatives::zeros();
        problem.terminal.add_derivatives(horizon, &x, &SVector::zeros(), 1.0, c);
        total += c.value;
    } else {
        total += problem.terminal.value(horizon, &x, &SVector::zeros());
    }
    w.xs_try[horizon] = x;
    total.is_finite().then_some(total)
}

#[cfg(test)]
mod tests {
    use nalgebra::{SMatrix, SVector};

    use super::{QTerms, Scratch, semi_implicit_products, solve_right};

    /// The products of a semi-implicit Euler step's structured Jacobians against the dense ones, for a random
    /// acceleration Jacobian of a three-coordinate system with two inputs, added onto non-zero cost terms.
    #[test]
    fn semi_implicit_products_match_the_dense_ones() {
        const N: usize = 3;
        let h = 0.01;
        let ax = SMatrix::<f64, N, 6>::from_fn(|i, j| ((i * 5 + j * 7) % 13) as f64 / 13.0 - 0.45);
        let au = SMatrix::<f64, N, 2>::from_fn(|i, j| ((i * 3 + j * 11) % 7) as f64 / 7.0 - 0.3);
        // The step's Jacobians as `SemiImplicitEuler::step_jacobians` forms them: lower rows ∂v'/∂x = [0 I] + h a_x,
        // upper rows [I 0] + h ∂v'/∂x.
        let mut fx = SMatrix::<f64, 6, 6>::identity();
        let mut fu = SMatrix::<f64, 6, 2>::zeros();
        for i in 0..N {
            for j in 0..6 {
                fx[(N + i, j)] += h * ax[(i, j)];
                fx[(i, j)] += h * fx[(N + i, j)];
            }
            for j in 0..2 {
                fu[(N + i, j)] = h * au[(i, j)];
                fu[(i, j)] = h * fu[(N + i, j)];
            }
        }
        let a = SMatrix::<f64, 6, 6>::from_fn(|i, j| ((i * 7 + j * 5) % 11) as f64 / 11.0 - 0.5);
        let vxx = a * a.transpose();
        let vx = SVector::<f64, 6>::from_fn(|i, _| 0.3 - 0.1 * i as f64);
        let (lx, lxx) = (SVector::<f64, 6>::repeat(0.2), SMatrix::<f64, 6, 6>::identity() * 0.5);
        let (lu, luu, lxu) = (SVector::<f64, 2>::repeat(-0.1), SMatrix::<f64, 2, 2>::identity(), SMatrix::repeat(0.05));
        let (mut qx, mut qxx, mut qu, mut quu, mut qxu) = (lx, lxx, lu, luu, lxu);
        semi_implicit_products(
            h,
            &fx,
            &fu,
            &vx,
            &vxx,
            &mut Scratch::new(),
            &mut QTerms { qx: &mut qx, qxx: &mut qxx, qu: &mut qu, quu: &mut quu, qxu: &mut qxu },
        );
        let close = |name: &str, error: f64| assert!(error < 1e-14, "{name} off by {error:e}");
        close("qx", (qx - (lx + fx.transpose() * vx)).amax());
        close("qxx", (qxx - (lxx + fx.transpose() * vxx * fx)).amax());
        close("qu", (qu - (lu + fu.transpose() * vx)).amax());
        close("quu", (quu - (luu + fu.transpose() * vxx * fu)).amax());
        close("qxu", (qxu - (lxu + fx.transpose() * vxx * fu)).amax());
    }

    /// B Quu⁻¹ by the column axpys against nalgebra's Cholesky solve of Quu X = Bᵀ, transposed.
    #[test]
    fn solve_right_matches_the_cholesky_solve() {
        let a = SMatrix::<f64, 5, 5>::from_fn(|i, j| ((i * 7 + j * 3) % 11) as f64 / 11.0 - 0.4);
        let quu = a * a.transpose() + SMatrix::<f64, 5, 5>::identity() * 0.3;
        let b = SMatrix::<f64, 9, 5>::from_fn(|i, j| ((i * 5 + j * 13) % 17) as f64 / 17.0 - 0.5);
        let cholesky = quu.cholesky().expect("positive definite");
        let ours = solve_right(cholesky.l_dirty(), b);
        let theirs = cholesky.solve(&b.transpose()).transpose();
        assert!((ours - theirs).amax() < 1e-12, "{:e}", (ours - theirs).amax());
        assert!((ours * quu - b).amax() < 1e-12);
    }
}
