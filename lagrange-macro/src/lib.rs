//! Procedural macros of lagrange: a shim over `lagrange-compiler`, where all the logic lives.
//!
//! Use these macros through the `lagrange` crate, which documents the declaration language and re-exports the
//! runtime the generated code needs.

use proc_macro::TokenStream;

/// Declares a mechanical system by its kinetic and potential energy and derives its dynamics at compile time.
///
/// See the documentation of `lagrange::lagrangian!` for the declaration language and what is generated.
#[proc_macro]
pub fn lagrangian(input: TokenStream) -> TokenStream {
    lagrange_compiler::lagrangian(input.into()).into()
}

/// Declares a planar chain of `n` pendulum links: `planar_chain! { pub struct Chain8 { links: 8 } }`.
///
/// It expands to the `lagrangian!` declaration of point masses `m1…mn` at the ends of links `l1…ln` with absolute
/// angles `q1…qn` from the downward vertical and gravity `g`, every parameter defaulting to 1 (and `g` to 9.81):
/// the reference workload of the benchmarks, declared for any `n` without writing it out.
#[proc_macro]
pub fn planar_chain(input: TokenStream) -> TokenStream {
    lagrange_compiler::planar_chain(input.into()).into()
}

/// Declares a kinematic control system ẋ = f(x, u) and derives its Jacobians and Lie brackets at compile time.
///
/// See `lagrange::kinematic` for the declaration language, what is generated and the controllability test.
#[proc_macro]
pub fn control_system(input: TokenStream) -> TokenStream {
    lagrange_compiler::control_system(input.into()).into()
}

/// Declares a robot from its URDF description file, read at compile time: `robot! { pub struct Panda { urdf:
/// "robots/panda/panda.urdf" } }`.
///
/// See the documentation of `lagrange::robot!` for what is read and what is generated.
#[proc_macro]
pub fn robot(input: TokenStream) -> TokenStream {
    lagrange_compiler::robot(input.into()).into()
}
