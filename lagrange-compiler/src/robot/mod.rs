//! `robot!`: a robot from its URDF description file, read at compile time.
//!
//! ```text
//! robot! {
//!     /// The Franka Emika Panda arm.
//!     pub struct Panda {
//!         urdf: "robots/panda/panda.urdf",   // relative to the declaring crate's manifest directory
//!         gravity: [0.0, 0.0, -9.81],        // optional; this is the default
//!     }
//! }
//! ```
//!
//! The pipeline, pass after pass:
//!
//! 1. the shared front end ([`crate::front`]) parses the declaration against this macro's [`sections`];
//! 2. [`check`]: the sections' meaning; [`urdf::read`] reads the file into a checked [`tree::Tree`] (or
//!    [`rust_tree`] the tree written out), every unsupported element an error at its line ([`diagnostics`]);
//! 3. [`derive`]: [`dynamics`] evaluates forward kinematics, the composite-rigid-body mass matrix, the recursive
//!    Newton-Euler bias and gravity symbolically into one straight-line program, the fixed geometry folded, and
//!    [`derivatives`] adds the Coriolis matrix and, with `derivatives: true`, the inverse dynamics' partial
//!    derivatives, [`forward_derivatives`] the forward dynamics';
//! 4. [`emit::emit`] writes the struct, `Lagrangian<N>`, `FirstOrderSystem<2N, N>`, limits and frames through the
//!    shared mechanical assembly ([`crate::emit::mechanical`]);
//! 5. on any error, [`emit::stub`]: the struct and its items as stubs, so that one mistake gives one error.
//!
//! The method is the recursive algorithms evaluated at compile time rather than the Euler-Lagrange recipe: a
//! spatial arm's Lagrangian expanded symbolically grows beyond what a build can afford (a six-joint arm's expansion
//! through `lagrangian!` is 90 MB of tokens), while the recursive algorithms stay linear in the links and every
//! constant of the file folds into the code.

mod check;
mod derivatives;
mod derive;
mod diagnostics;
mod dynamics;
mod emit;
mod forward_derivatives;
mod frames;
mod rust_tree;
mod sections;
mod size;
mod spatial;
mod tree;
mod urdf;

use proc_macro2::TokenStream;

use crate::ctxt::Ctxt;
use crate::front::Options;
use crate::front::parse::parse_declaration;
use sections::Section;

/// Expands `robot! { pub struct Name { urdf: "path" } }`.
#[must_use]
pub fn robot(input: TokenStream) -> TokenStream {
    robot_with(input, &Options::default())
}

/// Expands `robot!` with options.
#[must_use]
pub fn robot_with(input: TokenStream, options: &Options) -> TokenStream {
    crate::front::expand(input, |input, cx| pipeline(input, options, cx))
}

fn pipeline(input: TokenStream, options: &Options, cx: &Ctxt) -> TokenStream {
    let Some(decl) = parse_declaration::<Section>(input, cx) else { return TokenStream::new() };
    let checked = check::check(&decl, options, cx);
    match &checked {
        Some(c) if !cx.has_errors() => {
            let derived = derive::derive(&c.tree, c.gravity, c.derivatives);
            emit::emit(&decl, c, derived, &options.krate)
        }
        _ => emit::stub(&decl, checked.as_ref(), &options.krate),
    }
}
