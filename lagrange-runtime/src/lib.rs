//! Runtime of lagrange: the traits generated systems implement, integrators, trajectories and errors.
//!
//! The `lagrangian!` macro of the `lagrange` crate emits plain Rust that implements [`Lagrangian`] and
//! [`FirstOrderSystem`]; this crate integrates any [`FirstOrderSystem`] with explicit Euler, classical RK4 or
//! adaptive Dormand-Prince 5(4). It never depends on the compiler. [`phase`] computes phase portraits, time series
//! and the divergence of nearby trajectories; with the `plot` feature, the module `plot` draws them
//! as SVG or PNG files.

pub mod actuated;
pub mod constrained;
pub mod controller;
pub mod equations;
pub mod error;
pub mod game;
pub mod hamilton;
pub mod integrate;
pub mod kinematic;
pub mod linalg;
pub mod linearize;
pub mod phase;
#[cfg(feature = "plot")]
pub mod plot;
pub mod scalar;
pub mod system;
pub mod time_varying;

pub use actuated::Actuated;
pub use constrained::{Constrained, ConstrainedAcceleration, saddle_point_solve};
pub use controller::{ConstantInput, Controller, ZeroInput, feedback};
pub use equations::{Equation, Equations};
pub use error::{DynamicsError, IntegrationError, IntegrationFailure, SolveError};
pub use game::{Game, Player, Strategy, strategy};
pub use hamilton::{Hamiltonian, HamiltonianFlow};
pub use integrate::{
    Crossing, Direction, DormandPrince, Euler, Event, EventIntegrator, EventSolution, Integrator, Rk4, Stats,
    Trajectory,
};
pub use kinematic::{ControlAffine, ControlSystem, Controllability, LieBrackets, RankReport, integrate_piecewise};
pub use linearize::{Equilibrium, Linearization, Linearize, Lqr, ResidualJacobians, Stability};
/// The linear algebra crate of every signature here, re-exported so that users need not match its version.
pub use nalgebra;
pub use scalar::Real;
pub use system::{FirstOrderSystem, Lagrangian, OperationCount};
pub use time_varying::TimeVaryingLagrangian;

/// Items generated code refers to by absolute path. Not public API: it may change in any release.
#[doc(hidden)]
pub mod __private {
    pub use crate::linalg::{check_finite, check_output, check_pivot, cholesky_solve, pivot_error, pivot_resolution};
    pub use crate::scalar::{Real, constant, to_f64};
    pub use crate::{
        Actuated, Constrained, ConstrainedAcceleration, Hamiltonian, Linearize, ResidualJacobians,
        TimeVaryingLagrangian, saddle_point_solve,
    };
    pub use crate::{DynamicsError, Equation, Equations, FirstOrderSystem, Lagrangian, OperationCount};
    pub use core::clone::Clone;
    pub use core::cmp::{Ordering, PartialOrd};
    pub use core::default::Default;
    pub use core::option::Option::Some;
    pub use core::result::Result::{self, Err, Ok};
    pub use nalgebra::{ArrayStorage, ComplexField, RealField, SMatrix, SVector};
}
