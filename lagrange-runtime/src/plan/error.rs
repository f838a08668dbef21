//! Why a planning query gave no plan: bad input named by its component, a failing model, or a spent budget.

use thiserror::Error;

use crate::error::IntegrationError;

/// Which state a check is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Which {
    /// The start state.
    Start,
    /// The goal's centre.
    Goal,
}

impl core::fmt::Display for Which {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Start => "start",
            Self::Goal => "goal",
        })
    }
}

/// Why a planning query returned no plan.
///
/// Every variant carries the values it is about. Running out of budget is [`PlanError::Exhausted`], which reports
/// how close the tree came: it is an outcome of a well-posed query, not a failure of the input.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum PlanError {
    /// A state bound is not finite or is inverted (lower > upper) on a component that does not wrap.
    #[error("state bounds of `{component}` are invalid: [{lower}, {upper}] must be finite and not inverted")]
    InvalidStateBounds {
        /// The name of the state component.
        component: &'static str,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A control bound is not finite, or the interval is empty (lower > upper).
    #[error("control bounds of `{component}` are empty or inverted: [{lower}, {upper}]")]
    EmptyControlBounds {
        /// The name of the input.
        component: &'static str,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// A weight of the distance is negative or not finite, or every weight is zero.
    #[error("distance weight of `{component}` is {weight}: weights must be finite, non-negative and not all zero")]
    InvalidWeight {
        /// The name of the state component.
        component: &'static str,
        /// The weight.
        weight: f64,
    },
    /// The start or the goal's centre lies outside the state bounds or is not finite.
    #[error("the {which} is outside the state bounds: `{component}` = {value} is not in [{lower}, {upper}]")]
    OutOfBounds {
        /// The start or the goal.
        which: Which,
        /// The name of the state component.
        component: &'static str,
        /// Its value.
        value: f64,
        /// The lower bound.
        lower: f64,
        /// The upper bound.
        upper: f64,
    },
    /// The start or the goal's centre is not valid: it lies in an obstacle or the user's check rejects it.
    #[error("the {which} is in collision at {state:?}")]
    InCollision {
        /// The start or the goal.
        which: Which,
        /// The state.
        state: Vec<f64>,
    },
    /// An option has a value the planners cannot work with.
    #[error("invalid option `{name}` = {value}: {reason}")]
    InvalidOption {
        /// The option's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// What it must be.
        reason: &'static str,
    },
    /// An obstacle is malformed: a negative size, fewer than three vertices, or a polygon that is not convex.
    #[error("obstacle {index} is malformed: {reason}")]
    InvalidObstacle {
        /// The index of the obstacle in its workspace.
        index: usize,
        /// What is wrong with it.
        reason: &'static str,
    },
    /// An obstacle's state component is not a component of the state.
    #[error("obstacles are placed on state component {index}, but the state has {dimension}")]
    InvalidComponent {
        /// The component's index.
        index: usize,
        /// The number of state components.
        dimension: usize,
    },
    /// Integrating the dynamics from `state` under `control` produced NaN or an infinity.
    #[error("the dynamics gave a non-finite `{component}` = {value} from {state:?} under the control {control:?}")]
    NonFiniteDynamics {
        /// The state the edge started from.
        state: Vec<f64>,
        /// The control held along the edge.
        control: Vec<f64>,
        /// The name of the first non-finite state component.
        component: &'static str,
        /// Its value.
        value: f64,
    },
    /// Integrating an edge failed otherwise: for a mechanical system, a mass matrix that is not positive definite.
    #[error("integrating the edge from {state:?} under the control {control:?} failed")]
    Integration {
        /// The state the edge started from.
        state: Vec<f64>,
        /// The control held along the edge.
        control: Vec<f64>,
        /// Why the integration failed.
        #[source]
        source: IntegrationError,
    },
    /// The budget ran out before the tree reached the goal.
    #[error(
        "no plan within the budget: after {iterations} iterations the closest of {tree_size} states is at \
         distance {distance} from the goal"
    )]
    Exhausted {
        /// The tree's state closest to the goal (by the distance of the state space to the goal's centre).
        closest: Vec<f64>,
        /// Its distance to the goal's centre.
        distance: f64,
        /// The number of states in the tree.
        tree_size: usize,
        /// The iterations done.
        iterations: usize,
    },
}
