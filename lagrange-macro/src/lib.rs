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
