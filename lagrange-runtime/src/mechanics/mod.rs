//! Mechanics: the traits generated systems implement, from the first-order form every integrator consumes to the
//! Lagrangian, its inputs, constraints, Hamiltonian and linearisation, and the derived equations as text.
//!
//! - [`system`]: [`FirstOrderSystem`](system::FirstOrderSystem), ẋ = f(t, x, u), and the time-invariant
//!   [`Lagrangian`](system::Lagrangian); [`time_varying`]: the same contract with the time in every method.
//! - [`actuated`]: how the inputs enter, Q = Q₀ + B u; [`constrained`]: Lagrange multipliers and the saddle-point
//!   solve; [`hamilton`]: momenta, H and Hamilton's equations.
//! - [`linearize`]: the Jacobians of the dynamics from the symbolic Jacobians of the residual, and the equilibria;
//!   [`stability`]: the eigenvalues that classify them.
//! - [`equations`]: the derived equations of a generated system, as text and LaTeX.
//! - [`multibody`]: systems whose configuration and velocity differ in size (a floating base, ball joints), with
//!   their configuration space's exponential map (`configuration.rs`).
//! - `validity`: the run-time checks of rigid bodies whose mass, inertia or rotation depend on parameters, behind
//!   the generated `validate()`.
//!
//! Invariants of every trait here:
//!
//! - A mechanical system with `N` coordinates has the phase-space state x = (q, q̇), coordinates first, so
//!   `NX = 2N`; methods that split or join a state assert it at compile time.
//! - The required methods are implemented by generated code (`lagrangian!`, `planar_chain!`); the runtime itself
//!   implements only [`FirstOrderSystem`](system::FirstOrderSystem), for its adaptor
//!   [`HamiltonianFlow`](hamilton::HamiltonianFlow). The default methods evaluate on the stack for fixed sizes and
//!   allocate nothing, except the eigenvalues of [`stability`] that `find_equilibrium` classifies by, which are
//!   analysis in `f64`.
//! - Nothing here integrates or draws: mechanics depends only on the numbers below it (`scalar`, `linalg`,
//!   `error`), so the integrators, the analysis and the control systems can all build on it.
//!
//! [`Lagrangian`](system::Lagrangian) and [`TimeVaryingLagrangian`](time_varying::TimeVaryingLagrangian) are two
//! traits with the same methods, the second with the time in each; [`time_varying`] says why, and the default
//! method they share is written once, in [`system`].

pub mod actuated;
pub(crate) mod configuration;
pub mod constrained;
pub(crate) mod contacts;
pub mod equations;
pub(crate) mod features;
pub(crate) mod floating;
pub mod hamilton;
pub(crate) mod linearize;
pub mod multibody;
#[cfg(feature = "std")]
pub(crate) mod stability;
pub(crate) mod system;
pub mod time_varying;
mod validity;
