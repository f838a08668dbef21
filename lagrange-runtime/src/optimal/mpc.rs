//! Model-predictive control: the receding-horizon loop, warm-started by shifting the previous solution, and the
//! closed loop on a simulated system.

use std::time::Duration;

use nalgebra::SVector;

use crate::controller::ConstantInput;
use crate::integrate::Integrator;
use crate::mechanics::system::FirstOrderSystem;
use crate::optimal::cost::Cost;
use crate::optimal::error::OcpError;
use crate::optimal::solver::{Guess, Problem, Solver};
use crate::optimal::step::DiscreteModel;

/// One solve of the receding-horizon loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MpcStep<const NU: usize> {
    /// The first control of the solution, to apply now.
    pub u: SVector<f64, NU>,
    /// The solver's iterations.
    pub iterations: usize,
    /// The cost of the solution over the horizon.
    pub cost: f64,
    /// Whether the solve met its stopping test within its iteration limit.
    pub converged: bool,
    /// The wall time of the solve.
    pub time: Duration,
}

/// A receding-horizon controller: at every sample, the problem is re-solved from the measured state over the same
/// horizon, starting from the previous solution shifted by one knot (its last state and control repeated), and the
/// first control is applied.
///
/// The solver's iteration limit is the budget of one sample; a solve that stops at it is used as it is
/// ([`MpcStep::converged`] is false), as a real-time loop must.
#[derive(Debug)]
pub struct Mpc<M, C, CT, const NX: usize, const NU: usize> {
    /// The problem; its x₀ is set to the measured state at each solve.
    pub problem: Problem<M, C, CT, NX, NU>,
    /// The solver and its per-sample budget.
    pub solver: Solver,
    previous: Option<Trajectory<NX, NU>>,
}

/// States and controls of one horizon.
type Trajectory<const NX: usize, const NU: usize> = (Vec<SVector<f64, NX>>, Vec<SVector<f64, NU>>);

/// The record of a closed loop: the states at the samples, the controls applied, and each solve.
#[derive(Clone, Debug, PartialEq)]
pub struct ClosedLoop<const NX: usize, const NU: usize> {
    /// The sample times.
    pub times: Vec<f64>,
    /// The states at the samples, one more than the controls (the last is the final state).
    pub states: Vec<SVector<f64, NX>>,
    /// The controls applied over each sample.
    pub inputs: Vec<SVector<f64, NU>>,
    /// The solves, one per sample.
    pub solves: Vec<MpcStep<NU>>,
}

impl<M, C, CT, const NX: usize, const NU: usize> Mpc<M, C, CT, NX, NU>
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
    C: Cost<NX, NU>,
    CT: Cost<NX, NU>,
{
    /// The controller of `problem` solved by `solver`, without a previous solution.
    #[must_use]
    pub fn new(problem: Problem<M, C, CT, NX, NU>, solver: Solver) -> Self {
        Self { problem, solver, previous: None }
    }

    /// Forgets the previous solution: the next solve starts cold.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// Seeds the warm start with a trajectory (states x₀ … x_T, controls u₀ … u_{T−1}), for example an offline
    /// solution, used as it is (not shifted) by the next solve.
    pub fn warm_start(&mut self, xs: Vec<SVector<f64, NX>>, us: Vec<SVector<f64, NU>>) {
        self.previous = Some((xs, us));
    }

    /// Solves from the measured state `x` and returns the control to apply.
    ///
    /// The warm start is the previous solution shifted by one knot with its first state replaced by `x` (an
    /// infeasible guess, whose gaps FDDP closes), or, on the first call, `x` held with zero controls.
    ///
    /// # Errors
    /// As [`Solver::iterate`].
    pub fn control(&mut self, x: &SVector<f64, NX>) -> Result<MpcStep<NU>, OcpError> {
        let horizon = self.problem.horizon;
        self.problem.x0 = *x;
        let mut guess = match self.previous.take() {
            Some((xs, us)) => Guess::trajectory(xs, us),
            None => Guess::trajectory(vec![*x; horizon + 1], vec![SVector::zeros(); horizon]),
        };
        if let Some(first) = guess.xs.first_mut() {
            *first = *x;
        }
        let solution = self.solver.iterate(&self.problem, &guess)?;
        let u = solution.us.first().copied().unwrap_or_else(SVector::zeros);
        let step = MpcStep {
            u,
            iterations: solution.iterations,
            cost: solution.cost,
            converged: solution.converged,
            time: solution.time,
        };
        let (mut xs, mut us) = (solution.xs, solution.us);
        if horizon > 0 {
            xs.rotate_left(1);
            xs[horizon] = xs[horizon - 1];
            us.rotate_left(1);
            if horizon > 1 {
                us[horizon - 1] = us[horizon - 2];
            }
        }
        self.previous = Some((xs, us));
        Ok(step)
    }

    /// Closes the loop on `plant`: at each of `samples` samples of length `dt`, `disturbance` may change the
    /// state (a push), the controller solves from it, and `integrator` carries the plant over the sample with the
    /// control held.
    ///
    /// # Errors
    /// [`OcpError::Simulation`] with the sample where the plant fails to integrate; the errors of
    /// [`control`](Self::control).
    pub fn closed_loop<S, I>(
        &mut self,
        plant: &S,
        integrator: &I,
        x0: SVector<f64, NX>,
        dt: f64,
        samples: usize,
        mut disturbance: impl FnMut(usize, &mut SVector<f64, NX>),
    ) -> Result<ClosedLoop<NX, NU>, OcpError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = f64>,
        I: Integrator<f64>,
    {
        let mut record = ClosedLoop {
            times: Vec::with_capacity(samples + 1),
            states: Vec::with_capacity(samples + 1),
            inputs: Vec::with_capacity(samples),
            solves: Vec::with_capacity(samples),
        };
        let mut x = x0;
        for sample in 0..samples {
            let t = dt * sample as f64;
            disturbance(sample, &mut x);
            let solve = self.control(&x)?;
            record.times.push(t);
            record.states.push(x);
            record.inputs.push(solve.u);
            record.solves.push(solve);
            let trajectory = integrator
                .integrate(plant, (t, t + dt), x, ConstantInput(solve.u))
                .map_err(|failure| OcpError::Simulation { step: sample, source: failure.error })?;
            x = trajectory.final_state().copied().unwrap_or(x);
        }
        record.times.push(dt * samples as f64);
        record.states.push(x);
        Ok(record)
    }
}
