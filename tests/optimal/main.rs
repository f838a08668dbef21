//! Trajectory optimisation: step derivatives, DDP and FDDP, Crocoddyl's problems, Pontryagin.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

// The Crocoddyl reference problems, defined once for the examples, the timing and these tests.
#[path = "../../examples/ocp_panda.rs"]
mod ocp_panda;
#[path = "../../examples/ocp_problems.rs"]
mod ocp_problems;

mod optimal_crocoddyl;
mod optimal_panda;
mod optimal_pontryagin;
mod optimal_solver;
mod optimal_steps;
