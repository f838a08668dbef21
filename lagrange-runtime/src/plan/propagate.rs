//! The edge generator: a control held for a number of steps, integrated by the runtime's fixed-step methods, and
//! every step's state checked.

use nalgebra::SVector;

use crate::controller::ConstantInput;
use crate::error::{DynamicsError, IntegrationError};
use crate::integrate::{Euler, Integrator, Rk4, Trajectory};
use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::PlanError;
use crate::plan::problem::{Method, Problem};

/// The valid part of a propagated edge.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Edge<const NX: usize> {
    /// The state at its end, angles wrapped.
    pub(crate) end: SVector<f64, NX>,
    /// The number of steps it was held for.
    pub(crate) steps: usize,
    /// Whether its end lies in the goal.
    pub(crate) reached_goal: bool,
}

impl<S, const NX: usize, const NU: usize> Problem<'_, S, NX, NU>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    /// The states of `steps` propagation steps from `x0` at time `t0` under the constant control `u`: the start
    /// first, angles wrapped, or why the integration failed.
    ///
    /// The whole edge is one call of the runtime's [`Rk4`] (or [`Euler`]) over `steps` steps, so the planners use
    /// the integrators' own step and checks; the states are checked afterwards.
    pub(crate) fn integrate_edge(
        &self,
        x0: &SVector<f64, NX>,
        t0: f64,
        u: &SVector<f64, NU>,
        steps: usize,
    ) -> Result<Vec<SVector<f64, NX>>, PlanError> {
        let h = self.propagation.step;
        let span = (t0, t0 + h * steps as f64);
        let result: Result<Trajectory<f64, NX>, _> = match self.propagation.method {
            Method::Rk4 => Rk4::new(h).integrate(self.system, span, *x0, ConstantInput(*u)),
            Method::Euler => Euler::new(h).integrate(self.system, span, *x0, ConstantInput(*u)),
        };
        let (state, control) = (x0.as_slice().to_vec(), u.as_slice().to_vec());
        match result {
            Ok(trajectory) => Ok(trajectory.states.into_iter().map(|x| self.space.wrap(x)).collect()),
            Err(failure) => Err(match failure.error {
                IntegrationError::NonFiniteState { index, value, .. }
                | IntegrationError::Dynamics { source: DynamicsError::NonFiniteOutput { index, value }, .. } => {
                    PlanError::NonFiniteDynamics {
                        state,
                        control,
                        component: S::STATES.get(index).copied().unwrap_or("?"),
                        value,
                    }
                }
                source => PlanError::Integration { state, control, source },
            }),
        }
    }

    /// Propagates `u` from `x0` (at time `t0`) for `steps` steps and keeps the valid prefix: the edge up to the
    /// last state before the first one that leaves the bounds or is invalid, or up to the first state in the goal.
    ///
    /// `None` when no step is valid, or the valid prefix is shorter than the propagation's `min_steps` without
    /// reaching the goal.
    pub(crate) fn propagate(
        &self,
        x0: &SVector<f64, NX>,
        t0: f64,
        u: &SVector<f64, NU>,
        steps: usize,
    ) -> Result<Option<Edge<NX>>, PlanError> {
        let states = self.integrate_edge(x0, t0, u, steps)?;
        let mut last = None;
        for (k, x) in states.iter().enumerate().skip(1) {
            if !self.is_valid(x) {
                break;
            }
            if self.goal.contains(&self.space, x) {
                return Ok(Some(Edge { end: *x, steps: k, reached_goal: true }));
            }
            last = Some((k, *x));
        }
        Ok(last.filter(|&(k, _)| k >= self.propagation.min_steps).map(|(steps, end)| Edge {
            end,
            steps,
            reached_goal: false,
        }))
    }
}
