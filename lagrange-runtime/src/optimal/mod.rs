//! Trajectory optimisation and optimal control: step derivatives of discretised models, DDP and FDDP with box
//! constraints, costs, model-predictive control and a Pontryagin shooting solver.
//!
//! # Pieces
//!
//! - [`ContinuousModel`]: ẋ = f(t, x, u) with A = ∂f/∂x, B = ∂f/∂u, adapted from a `lagrangian!` system
//!   ([`Mechanical`], any [`Linearize`](crate::linearize::Linearize)), a `control_system!` ([`Kinematic`], any
//!   [`ControlSystem`](crate::kinematic::ControlSystem)) or any [`FirstOrderSystem`](crate::FirstOrderSystem) by central
//!   differences ([`FiniteDifferences`]).
//! - [`DiscreteModel`]: xₖ₊₁ = F(k, xₖ, uₖ) with the step derivatives Fx, Fu: [`ExplicitEuler`],
//!   [`SemiImplicitEuler`] (x = (q, v): v' = v + h q̈, q' = q + h v') and [`Rk4`], each with the exact Jacobian of
//!   the whole step.
//! - [`Cost`]: l(k, x, u) and its quadratic model, written by the user or built from a [`Residual`] r with
//!   [`ResidualCost`], ½ rᵀWr with the Gauss-Newton Hessian RᵀWR; provided: [`StateResidual`],
//!   [`ControlResidual`], [`FrameTranslation`], [`FramePlacement`], bounds as penalties
//!   ([`Activation::QuadraticBarrier`]) and weighted sums ([`CostSum`]).
//! - [`Solver`]: DDP and FDDP as Crocoddyl's (Gauss-Newton, feasibility-driven with gaps, box-QP backward pass for
//!   bounded controls, backtracking line search, Levenberg-Marquardt regularisation, stop on the expected
//!   improvement) on a [`Problem`] from a [`Guess`]; the [`Solution`] carries the iteration log.
//! - [`Mpc`]: the receding-horizon loop, warm-started by shifting the previous solution, with its time per solve,
//!   and [`Mpc::closed_loop`] on a simulated system.
//! - [`Pontryagin`]: multiple shooting for the two-point boundary-value problem of the maximum principle,
//!   ẋ = ∂H/∂λ, λ̇ = −∂H/∂x, u = argmin H over the input bounds, given the Hamiltonian's derivatives
//!   ([`HamiltonianDerivatives`]), which `control_system!` derives at compile time from a declaration with
//!   `running_cost:`, `terminal_cost:` and `bounds:`.
//!
//! # The optimal-control problem
//!
//! ```text
//! minimise   Σₖ₌₀^{T−1} l(k, xₖ, uₖ) + l_T(x_T)
//! subject to xₖ₊₁ = F(k, xₖ, uₖ),  x₀ given,  lower ≤ uₖ ≤ upper.
//! ```
//!
//! Running costs are per step: a continuous cost ∫ L dt discretised with step h is l = h·L, as Crocoddyl's
//! integrated action models do.
//!
//! Invariants: this room sits above `mechanics`, `control` and `integrate` and uses their traits only through the
//! adapters of `model.rs`; its files form the chain error → model → step → cost → boxqp → solver → mpc, with
//! `pontryagin` beside them on error and boxqp (the minimiser of H in u) alone. Everything is `f64` except the
//! discretisations and [`HamiltonianDerivatives`], which are generic over the scalar.

mod boxqp;
mod cost;
mod error;
mod model;
mod mpc;
mod pontryagin;
mod solver;
mod step;

pub use boxqp::{BoxQpOptions, BoxQpSolution, box_qp};
pub use cost::{
    Activation, ControlResidual, Cost, CostDerivatives, CostSum, FramePlacement, FramePose, FramePosition,
    FrameTranslation, Residual, ResidualCost, StateResidual, log3,
};
pub use error::OcpError;
pub use model::{ContinuousModel, Derivatives, FiniteDifferences, Kinematic, Mechanical, MechanicalModel, PhaseSpace};
pub use mpc::{ClosedLoop, Mpc, MpcStep};
pub use pontryagin::{HamiltonianDerivatives, Pontryagin, PontryaginSolution};
pub use solver::{ControlBounds, Guess, IterationRecord, Method, Options, Problem, Solution, Solver};
pub use step::{DiscreteModel, ExplicitEuler, Rk4, SemiImplicitEuler, StepJacobians};
