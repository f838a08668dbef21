//! The numbers behind phase portraits and time-series pictures: vector fields, trajectories, level sets, equilibria.
//!
//! For a system with one degree of freedom, a [`FirstOrderSystem<2, NU>`](crate::FirstOrderSystem) with state
//! x = (q, q̇), this module computes everything a phase portrait shows: the [`vector_field`] (q, q̇) → (q̇, q̈) on a
//! [`PhaseGrid`], the [`equilibria`] on the axis q̇ = 0 with their linear stability, [`orbits`] from a set of
//! initial conditions, and the [`level_sets`] of an energy function by marching squares, including the level
//! through a chosen point ([`level_through`]) such as the separatrix through the pendulum's saddle (π, 0). For
//! systems of any size it samples [`TimeSeries`] of the coordinates and the energy, and measures how fast two nearby
//! starts separate ([`divergence`]) or how fast oscillations decay ([`peak_decay_rate`]).
//!
//! One file a topic: `grid.rs` (the sampled rectangle and its errors), `field.rs` (the vector field and the rest
//! points), `trajectories.rs` (orbits sampled from the dense output), `contours.rs` (level sets), `time_series.rs`
//! (series, exponential fits, peaks), `sensitivity.rs` (divergence and the Lyapunov exponent) and `portrait.rs`
//! (all of a phase portrait in one value).
//!
//! Everything here is plain data with public fields, in `f64`, so that tests can check it and the `plot` module can
//! draw it. Pictures need the `plot` feature; this module does not.
//!
//! ```
//! use lagrange_runtime::phase::{PhaseGrid, level_through};
//!
//! // The undamped pendulum with m g l = 1: E = θ̇²/2 + 1 − cos θ, whose separatrix E = 2 passes through (π, 0).
//! let energy = |theta: f64, theta_dot: f64| theta_dot * theta_dot / 2.0 + 1.0 - theta.cos();
//! let grid = PhaseGrid::new((-4.0, 4.0), (-3.0, 3.0), 81, 61);
//! let separatrix = level_through(energy, &grid, [std::f64::consts::PI, 0.0])?;
//! assert_eq!(separatrix.level, 2.0);
//! assert!(!separatrix.curves.is_empty());
//! # Ok::<(), lagrange_runtime::phase::PhaseError>(())
//! ```

mod contours;
mod field;
mod grid;
mod portrait;
mod sensitivity;
mod time_series;
mod trajectories;

pub use contours::{LevelSet, Polyline, level_sets, level_through, phase_energy};
pub use field::{Arrow, EquilibriumKind, RestPoint, VectorField, equilibria, vector_field};
pub use grid::{PhaseError, PhaseGrid};
pub use portrait::{OrbitFamily, PhasePortrait};
pub use sensitivity::{Divergence, divergence};
pub use time_series::{ExponentialFit, TimeSeries, exponential_fit, peak_decay_rate, peaks};
pub use trajectories::{Orbit, TrajectoryOptions, orbit, orbits};
