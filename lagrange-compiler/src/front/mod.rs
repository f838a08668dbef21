//! The one front end of every declaration macro: syntax tree, parser, namespace and lowering scope.
//!
//! A declaration macro describes its sections once, as a [`Vocabulary`]; everything else here is shared:
//!
//! 1. [`parse`]: syn syntax to the generic [`ast`], recovering after errors;
//! 2. [`namespace`]: the one item loop, binding every declared name (reserved names, duplicates), sections present
//!    once, required sections present, parameter defaults numeric, user derives that would conflict;
//! 3. [`lower`]: expressions to the symbolic normal form in a [`scope::Scope`] built from the declared name classes.
//!
//! A macro then keeps only the meaning of its own sections (its `check` pass), its derivation and its emission.

pub(crate) mod ast;
pub(crate) mod depth;
pub(crate) mod geometry;
pub(crate) mod lower;
pub(crate) mod lowered;
pub(crate) mod namespace;
mod nonsmooth;
pub(crate) mod parse;
pub(crate) mod scope;
pub(crate) mod symbol;
pub(crate) mod tensor;
pub(crate) mod variables;

use std::fmt::Display;
use std::hash::Hash;

/// How the value of a section is written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ValueKind {
    /// `[a, b]`: names.
    Names,
    /// `[a, b]` or `[player: [a], other: [b]]`: names, optionally grouped by player.
    GroupedNames,
    /// `[m = 1.0, l]`: parameters with optional defaults.
    Params,
    /// One expression.
    Expr,
    /// `[e1, e2]`: expressions.
    Exprs,
    /// An integer literal.
    Length,
}

/// The sections of one declaration macro, as typed constants: every fact the shared front end needs of them.
pub(crate) trait Vocabulary: Copy + Eq + Hash + Display + 'static {
    /// The macro, for messages: "`lagrangian!`".
    const MACRO: &'static str;
    /// Every section, in the order the documentation lists them.
    const ALL: &'static [Self];
    /// The start of a body, for the message about a missing body: "coordinates: [...], ...".
    const BODY_EXAMPLE: &'static str;
    /// An item, for the message about a token that starts none: "`kinetic: <expression>`".
    const ITEM_EXAMPLE: &'static str;

    /// The keyword that introduces the section.
    fn keyword(self) -> &'static str;
    /// How the section's value is written.
    fn value_kind(self) -> ValueKind;
    /// Whether a declaration must have this section.
    fn is_required(self) -> bool;
    /// A section that supplies what this required one holds, so that either may be written: `bodies` for
    /// `kinetic` and `potential`.
    fn supplied_by(self) -> Option<Self> {
        None
    }
    /// What the section holds, for messages such as "missing section `kinetic` (the kinetic energy)".
    fn meaning(self) -> &'static str;
    /// Whether [`meaning`](Self::meaning) is plural, for "… are already declared".
    fn meaning_is_plural(self) -> bool;
    /// An example of the section, for help messages.
    fn example(self) -> &'static str;

    /// A keyword of another macro's vocabulary that this one does not have: what to write instead, and the section
    /// of this vocabulary it most likely stands for.
    fn foreign(word: &str) -> Option<(&'static str, Option<Self>)> {
        let _ = word;
        None
    }

    /// The section a keyword introduces.
    fn from_keyword(word: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|s| s.keyword() == word)
    }
}

/// Options of an expansion, for every declaration macro.
#[derive(Clone, Debug)]
pub struct Options {
    /// The path of the facade crate the generated code refers to, `::lagrange` by default.
    pub krate: proc_macro2::TokenStream,
    /// The directory that relative paths in a declaration (a robot's description file) are resolved against;
    /// `None` for the expanding crate's `CARGO_MANIFEST_DIR`, as in a build.
    pub manifest_dir: Option<std::path::PathBuf>,
}

impl Default for Options {
    fn default() -> Self {
        Options { krate: quote::quote!(::lagrange), manifest_dir: None }
    }
}

/// Runs a macro's pipeline on `input` under one error context, on a stack that fits the input's nesting
/// ([`crate::stack`]): its output, preceded by every recorded error as a `compile_error!`.
pub(crate) fn expand(
    input: proc_macro2::TokenStream,
    pipeline: impl FnOnce(proc_macro2::TokenStream, &crate::ctxt::Ctxt) -> proc_macro2::TokenStream,
) -> proc_macro2::TokenStream {
    let cx = crate::ctxt::Ctxt::new();
    let mut output = match crate::stack::with_stack_for(input, |input| pipeline(input, &cx)) {
        Ok(output) => output,
        Err(e) => {
            cx.push(e);
            proc_macro2::TokenStream::new()
        }
    };
    // Warnings only where there is no error: after an error they would add noise to a declaration being fixed.
    let warnings = cx.warnings();
    match cx.check() {
        Ok(()) => {
            output.extend(warnings);
            output
        }
        Err(e) => {
            let errors = e.to_compile_error();
            quote::quote!(#errors #output)
        }
    }
}
