//! A planning query and its knobs: the system, spaces, validity, start and goal, propagation, planner and budget.

use std::time::Duration;

use nalgebra::SVector;

use crate::mechanics::system::FirstOrderSystem;
use crate::plan::error::{PlanError, Which};
use crate::plan::goal::Goal;
use crate::plan::obstacle::Validity;
use crate::plan::space::{ControlSpace, StateSpace};

/// The fixed-step integrator that generates the edges.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Method {
    /// Classical RK4, [`Rk4`](crate::integrate::Rk4): four evaluations a step.
    #[default]
    Rk4,
    /// Explicit Euler, [`Euler`](crate::integrate::Euler): one evaluation a step, first order.
    Euler,
}

/// How edges are generated: a control held for a whole number of propagation steps, drawn uniformly from
/// `min_steps..=max_steps`, integrated by `method` at the step `step`, every step's state checked.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Propagation {
    /// The propagation step, in the system's time unit: the integrator's step and the resolution of the checks.
    pub step: f64,
    /// The fewest steps an edge is held for; a shorter valid prefix is discarded unless it reaches the goal.
    pub min_steps: usize,
    /// The most steps an edge is held for.
    pub max_steps: usize,
    /// The integrator.
    pub method: Method,
}

impl Default for Propagation {
    /// Steps of 0.1 with RK4, edges of 1 to 10 steps.
    fn default() -> Self {
        Self { step: 0.1, min_steps: 1, max_steps: 10, method: Method::Rk4 }
    }
}

/// A planning query: drive `system` from `start` into `goal` through valid states within the bounds.
///
/// Build it with [`Problem::new`] and the `with_` methods, then solve it with
/// [`solve`](Problem::solve) (or many at once with `solve_many`, feature `plan-parallel`). Nothing is checked
/// until then; a bad input is a [`PlanError`] naming it.
///
/// The dynamics are evaluated at the time since the start, so time-varying systems are planned correctly; the
/// planners' cost is the duration of the path.
#[derive(Debug)]
pub struct Problem<'s, S, const NX: usize, const NU: usize> {
    /// The system, whose [`FirstOrderSystem::rhs`] generates the edges.
    pub system: &'s S,
    /// The state space.
    pub space: StateSpace<NX>,
    /// The control space.
    pub controls: ControlSpace<NU>,
    /// Which states are valid, besides lying within the bounds.
    pub validity: Validity<NX>,
    /// The start state.
    pub start: SVector<f64, NX>,
    /// The goal.
    pub goal: Goal<NX>,
    /// How edges are generated.
    pub propagation: Propagation,
}

// By hand: a derived `Clone` would require `S: Clone`, and only the reference is cloned.
impl<S, const NX: usize, const NU: usize> Clone for Problem<'_, S, NX, NU> {
    fn clone(&self) -> Self {
        Self {
            system: self.system,
            space: self.space.clone(),
            controls: self.controls.clone(),
            validity: self.validity.clone(),
            start: self.start,
            goal: self.goal.clone(),
            propagation: self.propagation,
        }
    }
}

impl<'s, S, const NX: usize, const NU: usize> Problem<'s, S, NX, NU>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
{
    /// The query from `start` to `goal` with every state valid and the default [`Propagation`].
    #[must_use]
    pub fn new(
        system: &'s S,
        space: StateSpace<NX>,
        controls: ControlSpace<NU>,
        start: SVector<f64, NX>,
        goal: Goal<NX>,
    ) -> Self {
        Self { system, space, controls, validity: Validity::always(), start, goal, propagation: Propagation::default() }
    }

    /// The query with `validity`.
    #[must_use]
    pub fn with_validity(mut self, validity: Validity<NX>) -> Self {
        self.validity = validity;
        self
    }

    /// The query with `propagation`.
    #[must_use]
    pub fn with_propagation(mut self, propagation: Propagation) -> Self {
        self.propagation = propagation;
        self
    }

    /// The query from another start state.
    #[must_use]
    pub fn with_start(mut self, start: SVector<f64, NX>) -> Self {
        self.start = start;
        self
    }

    /// Whether `x` is within the bounds and valid.
    #[must_use]
    pub fn is_valid(&self, x: &SVector<f64, NX>) -> bool {
        self.space.contains(x) && self.validity.is_valid(x)
    }

    /// Checks every input of the query, in the order of the fields.
    pub(crate) fn check(&self) -> Result<(), PlanError> {
        self.space.check(&S::STATES)?;
        self.controls.check(&S::INPUTS)?;
        self.validity.check_shapes()?;
        let p = self.propagation;
        if !(p.step.is_finite() && p.step > 0.0) {
            return Err(PlanError::InvalidOption {
                name: "propagation.step",
                value: p.step,
                reason: "must be positive and finite",
            });
        }
        if p.min_steps == 0 || p.min_steps > p.max_steps {
            return Err(PlanError::InvalidOption {
                name: "propagation.min_steps",
                value: p.min_steps as f64,
                reason: "must be at least 1 and at most `max_steps`",
            });
        }
        if let Goal::Region { radius, .. } = self.goal
            && !(radius.is_finite() && radius > 0.0)
        {
            return Err(PlanError::InvalidOption {
                name: "goal.radius",
                value: radius,
                reason: "must be positive and finite",
            });
        }
        for (which, x) in [(Which::Start, &self.start), (Which::Goal, self.goal.centre())] {
            self.space.check_inside(which, x, &S::STATES)?;
            if !self.validity.is_valid(x) {
                return Err(PlanError::InCollision { which, state: x.as_slice().to_vec() });
            }
        }
        Ok(())
    }
}

/// RRT with control sampling (LaValle and Kuffner 2001): grow the tree from the node nearest a random state (the
/// goal's centre with probability `goal_bias`) by a random control held for a random duration; stop at the first
/// edge that reaches the goal.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rrt {
    /// The probability of steering towards the goal's centre instead of a uniform sample.
    pub goal_bias: f64,
    /// How many random controls are tried from the nearest node; the one ending closest to the sample is kept (1,
    /// the default, is the classic algorithm and OMPL's default).
    pub control_samples: usize,
}

impl Default for Rrt {
    /// OMPL's defaults: a goal bias of 0.05 and one control sample.
    fn default() -> Self {
        Self { goal_bias: 0.05, control_samples: 1 }
    }
}

/// EST, expansive space trees (Hsu, Latombe and Motwani 1999) in OMPL's form: pick a cell of a grid over the state
/// space with probability inversely proportional to the nodes in it, a node of that cell, and extend it by a random
/// control (with probability `goal_bias`, the best of `control_samples` towards the goal's centre).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Est {
    /// The probability of steering towards the goal's centre.
    pub goal_bias: f64,
    /// How many controls a goal-biased extension tries.
    pub control_samples: usize,
    /// The cells of the density grid along each component's bounds.
    pub cells: usize,
}

impl Default for Est {
    /// A goal bias of 0.05, 5 controls towards the goal, 16 cells a component.
    fn default() -> Self {
        Self { goal_bias: 0.05, control_samples: 5, cells: 16 }
    }
}

/// SST, the stable sparse RRT (Li, Littlefield and Bekris 2016), asymptotically near-optimal in the path's
/// duration.
///
/// Each iteration selects, among the active nodes within `selection_radius` of a random state, the one of least
/// cost (the nearest when none is that close), and extends it by a random control for a random duration. The new
/// node is kept only if it is the cheapest so far near its witness, the nearest of a set of witness states at
/// least `pruning_radius` apart; the node it displaces turns inactive, and inactive leaves are removed, up the
/// tree. SST runs until the budget is spent and returns the cheapest plan found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sst {
    /// The probability of steering towards the goal's centre.
    pub goal_bias: f64,
    /// δ_BN: the radius within which the cheapest active node is selected.
    pub selection_radius: f64,
    /// δ_s: the radius of a witness's neighbourhood.
    pub pruning_radius: f64,
}

impl Default for Sst {
    /// OMPL's defaults: goal bias 0.05, selection radius 0.2, pruning radius 0.1.
    fn default() -> Self {
        Self { goal_bias: 0.05, selection_radius: 0.2, pruning_radius: 0.1 }
    }
}

/// The planner of a query and its options.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Planner {
    /// RRT, to the first solution.
    Rrt(Rrt),
    /// EST, to the first solution.
    Est(Est),
    /// SST, for the whole budget, improving the solution.
    Sst(Sst),
}

impl Planner {
    /// The planner's name: `RRT`, `EST` or `SST`.
    #[must_use]
    pub fn name(&self) -> &'static str {
        match self {
            Self::Rrt(_) => "RRT",
            Self::Est(_) => "EST",
            Self::Sst(_) => "SST",
        }
    }

    /// Checks the options.
    pub(crate) fn check(&self) -> Result<(), PlanError> {
        let bias = match self {
            Self::Rrt(o) => o.goal_bias,
            Self::Est(o) => o.goal_bias,
            Self::Sst(o) => o.goal_bias,
        };
        if !(0.0..=1.0).contains(&bias) {
            return Err(PlanError::InvalidOption { name: "goal_bias", value: bias, reason: "must be in [0, 1]" });
        }
        let positive = |name, value: usize| {
            if value == 0 {
                Err(PlanError::InvalidOption { name, value: 0.0, reason: "must be at least 1" })
            } else {
                Ok(())
            }
        };
        match self {
            Self::Rrt(o) => positive("control_samples", o.control_samples),
            Self::Est(o) => positive("control_samples", o.control_samples).and(positive("cells", o.cells)),
            Self::Sst(o) => {
                for (name, value) in [("selection_radius", o.selection_radius), ("pruning_radius", o.pruning_radius)] {
                    if !(value.is_finite() && value >= 0.0) {
                        return Err(PlanError::InvalidOption {
                            name,
                            value,
                            reason: "must be finite and non-negative",
                        });
                    }
                }
                Ok(())
            }
        }
    }
}

/// When a planner stops: after `iterations` iterations or `time` of wall time, whichever comes first.
///
/// A budget of iterations alone gives the same result for the same seed on every machine; a time budget depends
/// on the machine's speed. At least one must be set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Budget {
    /// The most iterations (each one tries one extension of the tree).
    pub iterations: Option<usize>,
    /// The most wall time.
    pub time: Option<Duration>,
}

impl Budget {
    /// A budget of `n` iterations: deterministic.
    #[must_use]
    pub fn iterations(n: usize) -> Self {
        Self { iterations: Some(n), time: None }
    }

    /// A budget of wall time.
    #[must_use]
    pub fn time(time: Duration) -> Self {
        Self { iterations: None, time: Some(time) }
    }

    /// This budget with a limit of wall time too.
    #[must_use]
    pub fn and_time(self, time: Duration) -> Self {
        Self { time: Some(time), ..self }
    }

    /// Checks that a limit is set.
    pub(crate) fn check(&self) -> Result<(), PlanError> {
        if self.iterations.is_none() && self.time.is_none() {
            return Err(PlanError::InvalidOption {
                name: "budget",
                value: f64::INFINITY,
                reason: "set a number of iterations, a time, or both",
            });
        }
        Ok(())
    }
}
