//! lagrange: compile-time Lagrangian mechanics for Rust.
//!
//! The rest of this page is the README: how to declare a system with [`lagrangian!`], what is generated, and how
//! to integrate it. Its examples run as doctests.
#![doc = include_str!("../README.md")]

pub use lagrange_macro::{control_system, lagrangian, planar_chain, robot};

pub mod guide;
pub use lagrange_runtime::*;

/// The macro, the traits and the integrators, for `use lagrange::prelude::*`.
///
/// The `Strategy` trait of games is not in it, so that it does not clash with
/// proptest's `Strategy` in a test that imports both preludes; `strategy` and closures need no import.
pub mod prelude {
    pub use lagrange_macro::{control_system, lagrangian, robot};
    pub use lagrange_runtime::nalgebra;
    // Inputs, time, constraints, linearisation and the Hamiltonian.
    pub use lagrange_runtime::{
        Actuated, Constrained, Hamiltonian, HamiltonianFlow, Linearize, SolveError, Stability, TimeVaryingLagrangian,
    };
    // Hybrid systems: modes, guards, resets and impacts.
    pub use lagrange_runtime::{Contact, HybridSystem, Impact, ResetMap, Transition, ZenoDetection, contact};
    // Long runs and stiff systems: the symplectic methods and their derivatives.
    pub use lagrange_runtime::{
        AutoSwitch, CanonicalIntegrator, GeneralizedLeapfrog, Linearized, Radau5, StormerVerlet, Variational,
        VariationalDerivatives,
    };
    pub use lagrange_runtime::{
        ConstantInput, ControlAffine, ControlSystem, Controller, DormandPrince, DynamicsError, Euler, Event,
        EventIntegrator, FirstOrderSystem, Game, IntegrationError, IntegrationFailure, Integrator, Lagrangian,
        LieBrackets, Real, Rk4, Trajectory, ZeroInput, feedback, strategy,
    };
}

/// Items generated code refers to by absolute path. Not public API: it may change in any release.
#[doc(hidden)]
pub mod __private {
    pub use lagrange_runtime::__private::*;
}
