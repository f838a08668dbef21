//! lagrange: compile-time Lagrangian mechanics for Rust.
//!
//! The rest of this page is the README: how to declare a system with [`lagrangian!`], what is generated, and how
//! to integrate it. Its examples run as doctests.
//!
//! Features: `std` (default) is the standard library; without it (`default-features = false`) the crate is
//! `#![no_std]` and needs no allocator, and keeps the macros, the traits generated code implements and the scalar
//! functions through libm (the README's "No std", and the runtime's crate documentation for the exact list). `plot`,
//! `view`, `plan`, `plan-parallel` and `batch` add the optional rooms, each with `std`.
#![doc = include_str!("../README.md")]
#![cfg_attr(not(feature = "std"), no_std)]

pub use lagrange_macro::{control_system, lagrangian, planar_chain, robot};

pub mod guide;
pub use lagrange_runtime::*;

/// What a first program needs, for `use lagrange::prelude::*`: the macros, the core traits [`Lagrangian`] and
/// [`FirstOrderSystem`], the common integrators with the traits that call them, and `nalgebra`.
///
/// Everything else is one `use` away at its one path, `lagrange::<topic>::<Item>` (for example
/// `lagrange::hamilton::Hamiltonian` or `lagrange::linearize::Linearize`); the crate documentation of
/// `lagrange_runtime` lists the topics under "Layout". The prelude is the only second path to an item.
pub mod prelude {
    pub use lagrange_macro::{control_system, lagrangian, planar_chain, robot};
    #[cfg(feature = "std")]
    pub use lagrange_runtime::integrate::{
        AutoSwitch, CanonicalIntegrator, DormandPrince, Euler, Integrator, Radau5, Rattle, Rk4, StormerVerlet,
        Variational,
    };
    pub use lagrange_runtime::nalgebra;
    pub use lagrange_runtime::{FirstOrderSystem, Lagrangian};
}

/// Items generated code refers to by absolute path. Not public API: it may change in any release.
#[doc(hidden)]
pub mod __private {
    pub use lagrange_runtime::__private::*;
}
