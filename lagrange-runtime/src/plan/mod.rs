//! Kinodynamic planning (feature `plan`): random trees over ẋ = f(x, u) whose edges are the system's own
//! integration, RRT, EST and SST.
//!
//! Instead of sampling configurations and joining them by straight lines, a kinodynamic planner samples controls
//! u and integrates ẋ = f(x, u) forward: the differential model is the edge generator. Any
//! [`FirstOrderSystem`](crate::FirstOrderSystem) with inputs can be planned for: a `control_system!`, an actuated
//! `lagrangian!` (x = (q, q̇), u = τ), a `robot!`.
//!
//! # A query
//!
//! A [`Problem`] gathers the system, the [`StateSpace`] (bounds, angles that wrap, the weights of the distance),
//! the [`ControlSpace`] (bounds on u), the [`Validity`] of states ([`Obstacle`]s in the plane of two state
//! components and/or a closure), the start, the [`Goal`] (a ball about a state, or a predicate) and the
//! [`Propagation`]: each edge holds a control drawn uniformly from the bounds for a number of steps drawn from
//! `min_steps..=max_steps`, integrated by the runtime's [`Rk4`](crate::integrate::Rk4) (or [`Euler`](crate::integrate::Euler)) at the
//! propagation step. Every step's state is wrapped, checked against the bounds and the validity, and tested for the
//! goal: an edge ends before its first invalid state (edges shorter than `min_steps` are dropped) or at its first
//! state in the goal. OMPL checks the goal at the ends of edges only, so the same edges reach the goal a little
//! earlier here.
//!
//! [`Problem::solve`] runs a [`Planner`] within a [`Budget`] from a seed and returns a [`Plan`] (segments of
//! constant control, its duration, statistics and the tree) or a [`PlanError`]. A budget of iterations gives the
//! same plan for the same seed on every machine; the wall time is reported in [`PlanStats`]. Running out of budget
//! is [`PlanError::Exhausted`], with the closest state reached, its distance and the tree's size.
//!
//! - [`Rrt`]: the nearest node to a random state (the goal's centre with probability `goal_bias`) is extended by a
//!   random control; the first edge into the goal ends the search.
//! - [`Est`]: a node is drawn from a density grid, sparse cells first, and extended; to the first solution.
//! - [`Sst`] (Li, Littlefield and Bekris, *Asymptotically optimal sampling-based kinodynamic planning*, IJRR 2016):
//!   best-near selection, a witness set and pruning of dominated nodes keep the tree sparse; it runs for the whole
//!   budget and returns the shortest plan found (asymptotically near-optimal in duration).
//!
//! With the feature `plan-parallel`, `Problem::solve_many` spreads independent [`Query`]s (seeds, starts) over
//! the cores with rayon; with `plot`, `picture` draws the tree, the obstacles and the path.
//!
//! # Nearest neighbours
//!
//! States are kept in an R*-tree (the `rstar` crate) as points scaled by the weights, so the weighted distance is
//! Euclidean there. Angles are not embedded as (cos θ, sin θ), which would measure chords and add dimensions; the
//! index instead queries the wrapped images θ ± 2π where they can be closer than the best found, so neighbours
//! across the seam at ±π are found exactly, with the same distance [`StateSpace::distance`] computes.
//!
//! # Example
//!
//! ```
//! use lagrange_runtime::nalgebra::{SVector, Vector2};
//! use lagrange_runtime::plan::{Budget, ControlSpace, Goal, Planner, Problem, Rrt, StateSpace};
//! use lagrange_runtime::error::DynamicsError;
//! use lagrange_runtime::FirstOrderSystem;
//!
//! /// A double integrator, ẍ = u.
//! struct Cart;
//! impl FirstOrderSystem<2, 1> for Cart {
//!     type Scalar = f64;
//!     const STATES: [&'static str; 2] = ["x", "v"];
//!     const INPUTS: [&'static str; 1] = ["a"];
//!     fn rhs(&self, _t: f64, x: &SVector<f64, 2>, u: &SVector<f64, 1>) -> Result<SVector<f64, 2>, DynamicsError> {
//!         Ok(Vector2::new(x[1], u[0]))
//!     }
//! }
//!
//! let space = StateSpace::new([-1.0, -2.0], [1.0, 2.0]);
//! let problem = Problem::new(&Cart, space, ControlSpace::new([-1.0], [1.0]), Vector2::new(-0.5, 0.0),
//!                            Goal::region(Vector2::new(0.5, 0.0), 0.1));
//! let plan = problem.solve(&Planner::Rrt(Rrt::default()), Budget::iterations(20_000), 1)?;
//! assert!(plan.duration() > 0.0 && problem.goal.contains(&problem.space, &plan.end()));
//! # Ok::<(), lagrange_runtime::plan::PlanError>(())
//! ```

mod error;
mod est;
mod goal;
mod nearest;
mod obstacle;
#[cfg(feature = "plot")]
pub mod picture;
mod problem;
mod propagate;
mod rng;
mod rrt;
mod search;
mod solve;
mod space;
mod sst;
mod tree;

pub use error::{PlanError, Which};
pub use goal::Goal;
pub use obstacle::{Obstacle, StateCheck, Validity, Workspace};
pub use problem::{Budget, Est, Method, Planner, Problem, Propagation, Rrt, Sst};
pub use solve::Query;
pub use space::{ControlSpace, StateSpace, wrap_angle};
pub use tree::{FirstSolution, Node, NodeId, Plan, PlanStats, Segment, Tree};
