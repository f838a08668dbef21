//! Runtime of lagrange: the traits generated systems implement, integrators, trajectories, analysis and pictures.
//!
//! The macros of the `lagrange` crate emit plain Rust that implements the traits of this crate ([`Lagrangian`] and
//! [`FirstOrderSystem`] among them); the runtime integrates any [`FirstOrderSystem`] with explicit Euler,
//! classical RK4, adaptive Dormand-Prince 5(4), the stiff Radau IIA of order 5 or an automatic switch between the
//! last two, and a mechanical system in its canonical state with the symplectic
//! [`Variational`](integrate::Variational), [`GeneralizedLeapfrog`](integrate::GeneralizedLeapfrog) and
//! [`StormerVerlet`](integrate::StormerVerlet) (with holonomic constraints, [`Rattle`](integrate::Rattle)), and a
//! hybrid system through its guards, resets and impacts
//! ([`hybrid`]); it analyses a system ([`phase`], [`linearize`]) and, with the
//! `plot` feature, draws it as SVG or PNG files (the module `plot`). It never depends on the compiler.
//!
//! # Layout
//!
//! The source is in rooms by concern. Each room uses only the rooms above it in this table, so the modules form no
//! import cycle (the workspace's `tests/module_graph.rs` checks it):
//!
//! | room | what it holds | public modules |
//! | --- | --- | --- |
//! | `scalar.rs`, `error.rs`, `linalg.rs` | the scalar type, every error, fixed-size checks and Cholesky solves | [`scalar`], [`error`], [`linalg`] |
//! | `controller.rs` | the inputs the integrators evaluate at every stage: [`Controller`](controller::Controller), [`feedback`](controller::feedback) | [`controller`] |
//! | `mechanics/` | [`FirstOrderSystem`], the Lagrangian traits, inputs, constraints, Hamiltonian, linearisation and stability, the derived equations, multibody systems with a floating base and point contacts | the root ([`Lagrangian`], [`FirstOrderSystem`]), [`time_varying`], [`actuated`], [`constrained`], [`hamilton`], [`linearize`], [`equations`], [`multibody`] |
//! | `lanes/` | four states per call: the lane type [`F64x4`](lanes::F64x4), the forward dynamics of four states with its tests and errors per lane | [`lanes`] |
//! | `integrate/` | the explicit, stiff and symplectic integrators, their [`Tolerances`](integrate::Tolerances), events, trajectories and [`IntegrationFailure`](integrate::IntegrationFailure) | [`integrate`] |
//! | `hybrid/` | hybrid automata: modes, guards, reset maps, impacts from the mass matrix, Zeno detection | [`hybrid`] |
//! | `analysis/` | phase portraits, time series and divergence (`phase/`, one file a topic), discretisation and LQR (`lqr.rs`) | [`phase`], [`linearize`] |
//! | `plot/` | pictures of the analysis (feature `plot`) | `plot` |
//! | `view/` | animations of trajectories as an HTML viewer and PNG frames (feature `view`) | `view` |
//! | `batch/` | many initial states or parameter sets integrated over every core into one buffer, and the bare rollout (feature `batch`) | `batch` |
//! | `control/` | kinematic control systems and differential games, which `control_system!` implements | [`kinematic`], [`game`] |
//! | `optimal/` | trajectory optimisation: step derivatives, DDP and FDDP with box constraints, costs, MPC, Pontryagin shooting | [`optimal`] |
//! | `plan/` | kinodynamic planning, RRT, EST and SST over any system with inputs (feature `plan`) | `plan` |
//!
//! Every file starts with a line saying what it holds, and each room's `mod.rs` states the invariants of its
//! traits.
//!
//! **One path per item.** Every public item has exactly one public path, `lagrange_runtime::<topic>::<Item>`, where
//! the topic is one of the public modules in the last column (`integrate::Radau5`, `hamilton::Hamiltonian`,
//! `linearize::Equilibrium`, `error::DynamicsError`). A topic's own files are private and the topic re-exports
//! their items flat: there is no `integrate::radau::Radau5` beside `integrate::Radau5`. The root re-exports no
//! topic's item except the core of every program, the items of `mechanics/system.rs` ([`Lagrangian`],
//! [`FirstOrderSystem`] and [`OperationCount`], which live at the root alone), and the crate [`nalgebra`]. The
//! facade's `lagrange::prelude` is the one second path, to what a first program needs: the macros, the core
//! traits and the common integrators with the traits that call them. The rooms `mechanics`, `control` and
//! `analysis` are private: the public modules `actuated`, `kinematic`, `phase` and so on are re-exported from
//! them, and [`linearize`] gathers the linearisation of `mechanics` with the control design of `analysis`. The
//! hidden module `__private` re-exports every item generated code names, so that generated code need not know
//! which topic an item lives in, and moving a file breaks no user's build.
//!
//! # No std
//!
//! The default feature `std` can be turned off (`default-features = false`); the crate is then `#![no_std]` and
//! needs no allocator either, for the controller of an embedded board. It keeps everything generated code names
//! for `lagrangian!` (without `contacts`), `robot!` and `planar_chain!`: [`scalar`] (the sines and cosines from
//! libm), [`error`] (every error but `IntegrationError`, each a `core::error::Error`), [`linalg`], [`controller`],
//! the traits of `mechanics` ([`Lagrangian`], [`FirstOrderSystem`], [`actuated`], [`constrained`], [`hamilton`],
//! [`multibody`], [`time_varying`], [`equations`] without `to_latex`, and [`linearize`]'s Jacobians without
//! `find_equilibrium`), and of [`integrate`] only the derivative traits of the implicit methods
//! ([`VariationalDerivatives`](integrate::VariationalDerivatives)) and the finite differences. nalgebra is then
//! built with `libm`. The integrators and trajectories, [`hybrid`], [`phase`], [`kinematic`], [`game`],
//! [`optimal`] and the stability of equilibria need `std`, and each optional feature (`plot`, `view`, `plan`,
//! `batch`) turns it on. The workspace's `tests/no_std` builds a crate that uses them for `thumbv7em-none-eabihf`.

#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(feature = "std")]
mod analysis;
#[cfg(feature = "std")]
mod control;
mod mechanics;

#[cfg(feature = "batch")]
pub mod batch;
pub mod controller;
pub mod error;
#[cfg(feature = "std")]
pub mod hybrid;
pub mod integrate;
pub mod lanes;
pub mod linalg;
#[cfg(feature = "std")]
pub mod optimal;
#[cfg(feature = "plan")]
pub mod plan;
#[cfg(feature = "plot")]
pub mod plot;
pub mod scalar;
#[cfg(feature = "view")]
pub mod view;

#[cfg(feature = "std")]
pub use analysis::phase;
#[cfg(feature = "std")]
pub use control::{game, kinematic};
pub use mechanics::{actuated, constrained, equations, hamilton, multibody, time_varying};

pub mod linearize {
    //! Linearisation of the phase-space dynamics, equilibria and their stability, and the discrete LQR gain.
    //!
    //! [`Linearize`] turns the symbolic Jacobians of a system's equations of motion into A = ∂f/∂x and B = ∂f/∂u
    //! and finds the rest points (its documentation has the derivation); [`eigenvalues`] and [`classify`] decide
    //! their [`Stability`]; [`discretize`] and [`discrete_lqr`] design a sampled state feedback on a linearisation.
    //! The first part is mechanics, the last analysis: this module gathers both under the one path.

    #[cfg(feature = "std")]
    pub use crate::analysis::lqr::{Lqr, discrete_lqr, discretize};
    #[cfg(feature = "std")]
    pub use crate::mechanics::linearize::Equilibrium;
    pub use crate::mechanics::linearize::{ForwardDerivatives, Linearization, Linearize, ResidualJacobians};
    #[cfg(feature = "std")]
    pub use crate::mechanics::stability::{Stability, ZERO_REAL_PART, classify, eigenvalues};
}

pub use mechanics::system::{FirstOrderSystem, Lagrangian, OperationCount};
/// The linear algebra crate of every signature here, re-exported so that users need not match its version.
pub use nalgebra;

/// Items generated code refers to by absolute path. Not public API: it may change in any release.
#[doc(hidden)]
pub mod __private {
    pub use crate::actuated::Actuated;
    pub use crate::constrained::{Constrained, ConstrainedAcceleration, saddle_point_solve};
    pub use crate::hamilton::Hamiltonian;
    pub use crate::integrate::{CanonicalForceJacobians, VariationalDerivatives};
    pub use crate::lanes::{
        ActuatedLanes, ForwardLanes, LaneForward, LaneMath, Lanes, lanes_all_finite, lanes_constant,
    };
    pub use crate::linalg::{
        ForwardFailure, all_finite, check_finite, check_output, check_pivot, cholesky_solve, forward_error,
        non_finite_error, pivot_error, pivot_resolution,
    };
    pub use crate::linearize::{ForwardDerivatives, Linearize, ResidualJacobians};
    pub use crate::scalar::{Real, constant, cos, sin, sin_cos, to_f64};
    pub use crate::time_varying::TimeVaryingLagrangian;
    // What `control_system!` implements and calls: the kinematic traits, the game's players and strategies, and the
    // controller its `play` returns.
    pub use crate::controller::Controller;
    #[cfg(feature = "std")]
    pub use crate::game::{Game, Player, Strategy};
    #[cfg(feature = "std")]
    pub use crate::kinematic::{ControlAffine, ControlSystem, LieBrackets};
    // What `control_system!` implements for a declaration with a running or terminal cost.
    #[cfg(feature = "std")]
    pub use crate::optimal::HamiltonianDerivatives;
    // What `lagrangian!` implements for a declaration with `contacts`.
    pub use crate::equations::{Equation, Equations};
    pub use crate::error::DynamicsError;
    #[cfg(feature = "std")]
    pub use crate::hybrid::Contact;
    // What `robot!` with a floating base implements.
    pub use crate::mechanics::features::forward_dynamics_for_cpu;
    pub use crate::mechanics::floating::forward_derivatives_error;
    pub use crate::multibody::{
        ConfigurationSpace, ContactAcceleration, ContactSet, InverseDerivatives, JointSpace, Multibody,
        MultibodyDerivatives, PointContacts,
    };
    pub use crate::{FirstOrderSystem, Lagrangian, OperationCount};
    pub use core::clone::Clone;
    pub use core::cmp::{Ordering, PartialOrd};
    pub use core::default::Default;
    pub use core::option::Option::{self, None, Some};
    pub use core::result::Result::{self, Err, Ok};
    pub use nalgebra::{ArrayStorage, ComplexField, RealField, SMatrix, SVector};

    /// The position of `name` in `list`, in constant contexts: a generated robot's `frame_index`.
    #[must_use]
    pub const fn position_of(list: &[&str], name: &str) -> Option<usize> {
        let mut i = 0;
        while i < list.len() {
            let (a, b) = (list[i].as_bytes(), name.as_bytes());
            if a.len() == b.len() {
                let mut k = 0;
                while k < a.len() && a[k] == b[k] {
                    k += 1;
                }
                if k == a.len() {
                    return Some(i);
                }
            }
            i += 1;
        }
        None
    }

    /// Implemented by no type: the bound of the `new()` that a system with a parameter without default has, so
    /// that calling it is an error in lagrange's words rather than rustc's "no function `new` found".
    #[diagnostic::on_unimplemented(
        message = "`{Self}` has no `new()`: some of its parameters have no default",
        label = "`new()` needs a default for every parameter",
        note = "give every parameter a default, such as `parameters: [m = 1.0]`, or build the system with a struct \
                literal naming every parameter"
    )]
    pub trait EveryParameterHasADefault {}
}
