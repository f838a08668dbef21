//! The `lagrangian!` compiler: energies to Rust for M(q), C(q, q̇), g(q), the forces, constraints and the rest.
//!
//! The passes, each a pure function in its own module, in pipeline order:
//!
//! 1. the shared front end ([`crate::front`]) parses the declaration with this macro's [`sections`];
//! 2. [`check`]: the meaning of the sections, on top of the shared item loop, into a [`check::Model`];
//! 3. [`lower`]: every `let` and section to the symbolic normal form, each rigid body ([`bodies`]) with its
//!    constants judged physically valid ([`validity`]);
//! 4. [`derive`]: the checks that need no derivation (the [`dependences`] rules among them), the gathering of
//!    every section's series, then [`mechanics`] (M, C, g), [`forces`], [`constraints`] and [`linearize`] into one
//!    [`system::System`], each a stage function with its invariants, every failure rendered by [`diagnostics`];
//! 5. [`emit`] and [`emit_system`]: the system as one straight-line program ([`crate::program`]) written as the
//!    runtime traits' functions, with the derived [`equations`] in the docs, and [`emit_validate`] the run-time
//!    half of the bodies' validity;
//!    Bodies whose expansion would be too large take [`kane`] instead of steps 3 to 5: Kane's method on the
//!    program, each `let` kept as one product, emitted by the same shared emission;
//! 6. on any error, [`fallback`]: a stub of the struct and its traits next to the errors, so no cascade follows.
//!
//! Invariants of the expansion: it never panics on any input; on errors it emits every error at once.

mod bodies;
mod check;
mod constraints;
mod dependences;
mod derive;
mod diagnostics;
pub(crate) mod emit;
mod emit_outputs;
mod emit_system;
mod emit_validate;
pub(crate) mod equations;
mod fallback;
mod forces;
mod kane;
mod linearize;
mod locate;
mod lower;
pub(crate) mod mechanics;
mod outputs;
mod sections;
mod system;
mod validity;

use proc_macro2::TokenStream;

use crate::front::Options;
use crate::front::parse::parse_declaration;
use crate::front::variables::Variables;
use crate::program::OpCount;
use crate::symbolic::Pool;
use check::{Model, check};
use derive::{Derivation, derive_model};
use equations::Equations;
use fallback::stub;
use system::System;

/// Expands `lagrangian! { ... }` with the default options.
#[must_use]
pub fn lagrangian(input: TokenStream) -> TokenStream {
    lagrangian_with(input, &Options::default())
}

/// Expands `lagrangian! { ... }`.
#[must_use]
pub fn lagrangian_with(input: TokenStream, options: &Options) -> TokenStream {
    crate::front::expand(input, |input, cx| {
        let Some(decl) = parse_declaration(input, cx) else { return TokenStream::new() };
        let model = check(&decl, cx);
        match derive_model(&model, cx) {
            Some((pool, Derivation::Symbolic(system))) if !cx.has_errors() => {
                generate(&pool, &model, &system, &options.krate).0
            }
            Some((pool, Derivation::Recursive(recursive))) if !cx.has_errors() => {
                kane::emit(&pool, &model, &recursive, &options.krate).0
            }
            _ => stub(&model, &options.krate),
        }
    })
}

/// The generated code of a derived system and the operation counts of its functions.
fn generate(
    pool: &Pool,
    model: &Model<'_>,
    system: &System,
    krate: &TokenStream,
) -> (TokenStream, Vec<(&'static str, OpCount)>) {
    emit::emit(pool, model, system, &variables(model, system), krate)
}

/// The one table of the declaration's variables, which every printer and emitter reads.
fn variables(model: &Model<'_>, system: &System) -> Variables {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let parameters: Vec<String> = model.parameters.iter().map(|p| p.decl.name.to_string()).collect();
    Variables::new(&coordinates, &parameters, &system.inputs)
}

/// What a successful expansion produced, for tools and benchmarks: the code, the size of each function and the
/// derived equations.
#[derive(Clone, Debug)]
pub struct Report {
    /// The struct's name.
    pub name: String,
    /// The generated code.
    pub tokens: TokenStream,
    /// The operation counts of every generated function.
    pub counts: Vec<(&'static str, OpCount)>,
    /// The derived equations as text and LaTeX, whole: the struct's docs and `Name::equations()` show the same,
    /// each equation cut after [`equations::MAX_SHOWN_TERMS`] terms.
    pub equations: Equations,
}

/// Runs the whole pipeline on the input of `lagrangian!` and reports what it generates.
///
/// # Errors
/// The combined compile errors of the declaration.
pub fn report(input: TokenStream) -> Result<Report, syn::Error> {
    report_with(input, &Options::default())
}

/// [`report`] with options.
///
/// # Errors
/// The combined compile errors of the declaration.
pub fn report_with(input: TokenStream, options: &Options) -> Result<Report, syn::Error> {
    let cx = crate::ctxt::Ctxt::new();
    let result = match crate::stack::with_stack_for(input, |input| report_on(input, options, &cx)) {
        Ok(result) => result,
        Err(e) => {
            cx.push(e);
            None
        }
    };
    cx.check()?;
    result.ok_or_else(|| syn::Error::new(proc_macro2::Span::call_site(), "the declaration could not be read"))
}

/// The pipeline of [`report_with`], on a stack that fits the input.
fn report_on(input: TokenStream, options: &Options, cx: &crate::ctxt::Ctxt) -> Option<Report> {
    let decl = parse_declaration(input, cx)?;
    let model = check(&decl, cx);
    let (pool, derivation) = derive_model(&model, cx).filter(|_| !cx.has_errors())?;
    let system = match derivation {
        Derivation::Symbolic(system) => system,
        Derivation::Recursive(recursive) => {
            let (tokens, counts) = kane::emit(&pool, &model, &recursive, &options.krate);
            let equations = Equations { equations: Vec::new() };
            return Some(Report { name: decl.name.to_string(), tokens, counts, equations });
        }
    };
    let (tokens, counts) = generate(&pool, &model, &system, &options.krate);
    let symbols = variables(&model, &system);
    let mut equations = equations::equations(&pool, &system.derived, &symbols, usize::MAX);
    equations.equations.extend(equations::system_equations(&pool, &system, &symbols, usize::MAX));
    Some(Report { name: decl.name.to_string(), tokens, counts, equations })
}
