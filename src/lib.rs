//! lagrange: compile-time Lagrangian mechanics for Rust.

pub use lagrange_macro::lagrangian;
pub use lagrange_runtime::*;

/// The macro, the traits and the integrators, for `use lagrange::prelude::*`.
pub mod prelude {
    pub use lagrange_macro::lagrangian;
    pub use lagrange_runtime::{
        Controller, DormandPrince, DynamicsError, Euler, FirstOrderSystem, IntegrationError, IntegrationFailure,
        Integrator, Lagrangian, Real, Rk4, Trajectory, ZeroInput,
    };
}

/// Items generated code refers to by absolute path. Not public API: it may change in any release.
#[doc(hidden)]
pub mod __private {
    pub use lagrange_runtime::__private::*;
}
