//! The lagrange compiler: turns a `lagrangian!` declaration into Rust for M(q), C(q, q̇), g(q) and the dynamics.
//!
//! The passes, each a pure function in its own module, chained in [`expand`]:
//!
//! 1. [`parse`]: syn syntax to the [`ast`], recovering after errors;
//! 2. [`check`]: sections, names and defaults validated into a [`check::Model`];
//! 3. [`lower`]: expressions to the [`symbolic`] normal form, names resolved;
//! 4. [`mechanics`]: the Euler-Lagrange derivation of M, C, g and the rest, with the physical checks;
//! 5. [`program`]: the derived quantities as a straight-line program, factored, with common subexpressions once;
//! 6. [`emit`]: the program as Rust tokens, with the derived [`equations`] in the struct's docs and at run time.
//!
//! The macro crate `lagrange-macro` is a shim over [`expand::lagrangian`]; everything here works on
//! `proc_macro2::TokenStream` so it can be tested and benchmarked as an ordinary library.

pub mod ast;
pub mod chain;
pub mod check;
pub mod constraints;
pub mod control;
pub mod ctxt;
pub mod emit;
pub mod emit_system;
pub mod equations;
pub mod expand;
pub mod forces;
pub mod hash;
pub mod linearize;
pub mod locate;
pub mod lower;
pub mod mechanics;
pub mod parse;
pub mod program;
pub mod symbol;
pub mod symbolic;

pub use chain::{planar_chain, planar_chain_with};
pub use control::{control_system, control_system_with};
pub use expand::{Options, lagrangian, lagrangian_with};

#[cfg(test)]
mod tests;
