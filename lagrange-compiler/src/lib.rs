//! The lagrange compiler: turns the declarations of `lagrangian!`, `control_system!` and `planar_chain!` into Rust.
//!
//! The rooms, in pipeline order:
//!
//! - `front`: the one front end every declaration macro shares: the syntax tree generic
//!   over a macro's section vocabulary, the parser with error recovery, the one item loop that binds names and
//!   checks sections, defaults and derives, and the lowering of expressions in a scope of declared name classes;
//! - `lagrangian`, `control`, `chain`, `robot`: one folder per macro, each holding only its own sections, their meaning, its
//!   derivation and its emission, with a short driver that reads like its pipeline;
//! - `symbolic`: the symbolic engine, a hash-consed normal form with differentiation;
//! - `program`: the straight-line program, with common subexpressions once, factoring, and the solves it emits;
//! - `emit`: the shared emission of programs and of the struct shell every macro generates;
//! - `stack`: the stack every expansion runs on, grown to fit the nesting of its input.
//!
//! The macro crate `lagrange-macro` is a shim over [`lagrangian`], [`control_system`] and [`planar_chain`];
//! everything works on `proc_macro2::TokenStream` so it can be tested and benchmarked as an ordinary library.
//! Every module is private: what tools, benchmarks, fuzz targets and tests use is the list below.

mod chain;
mod control;
mod ctxt;
mod emit;
mod front;
mod hash;
mod lagrangian;
mod program;
mod robot;
mod stack;
mod symbolic;

// The expansions of the declaration macros, and what they report.
pub use chain::{MAX_LINKS, chain_declaration, chain_input, planar_chain, planar_chain_with};
pub use control::{control_system, control_system_with};
pub use front::Options;
pub use lagrangian::emit::JOINT_MASS_CORIOLIS_GRAVITY;
pub use lagrangian::equations::{Equation, Equations, MAX_SHOWN_TERMS};
pub use lagrangian::{Report, lagrangian, lagrangian_with, report, report_with};
pub use program::OpCount;
pub use robot::{robot, robot_with};

/// The symbolic engine and the lowering of expressions, for property tests, fuzzing and benchmarks of the
/// derivation itself.
pub mod engine {
    pub use crate::ctxt::{Ctxt, Warning};
    pub use crate::front::lower::lower;
    pub use crate::front::lowered::{Lowered, Witness};
    pub use crate::front::scope::Scope;
    pub use crate::program::Builder;
    pub use crate::symbolic::{Atom, AtomId, Coeff, Func, MonoId, Pool, Series, SymError, TrigKind, Var};
}

#[cfg(test)]
mod tests;
