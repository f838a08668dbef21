//! The parsed `control_system!` declaration, keeping the original syntax nodes so that every error can span the
//! offending token. Names, parameters and `let` bindings are those of `lagrangian!` ([`crate::ast`]).

use proc_macro2::Span;
use syn::{Attribute, Expr, Ident, LitInt, Visibility};

use super::symbol::Section;
use crate::ast::{Let, NameDecl, ParamDecl};

/// A `control_system!` declaration as written: `struct Name { sections and let bindings }`.
pub struct Declaration {
    /// Outer attributes, doc comments included; they are passed on to the generated struct.
    pub attrs: Vec<Attribute>,
    /// The struct's visibility.
    pub vis: Visibility,
    /// The struct's name.
    pub name: Ident,
    /// The sections and `let` bindings in source order (a `let` is visible to the items after it).
    pub items: Vec<Item>,
    /// Section keywords that were not recognised, with the section each most likely meant.
    pub unknown_sections: Vec<(Ident, Option<Section>)>,
}

/// One item of the declaration body.
pub enum Item {
    /// A section `keyword: value`.
    Section(SectionItem),
    /// A binding `let name = expr;`.
    Let(Let),
}

/// A section: its keyword as written and its value.
pub struct SectionItem {
    /// The keyword token, for spans.
    pub keyword: Ident,
    /// Which section it is.
    pub section: Section,
    /// The value.
    pub value: SectionValue,
}

/// The value of a section.
pub enum SectionValue {
    /// `[x, y]`: the states or the inputs, and the span of the brackets.
    Names(Vec<NameDecl>, Span),
    /// `[pursuer: [phi], evader: [psi]]`: the inputs grouped by player, and the span of the brackets.
    Players(Vec<PlayerGroup>, Span),
    /// `[l = 1.0, m]`: the parameters.
    Params(Vec<ParamDecl>),
    /// `[e1, e2]`: the dynamics, and the span of the brackets.
    Exprs(Vec<Expr>, Span),
    /// `2`: the longest bracket.
    Length(LitInt),
    /// A value that did not parse; the error is already reported, and the section counts as present.
    Invalid,
}

/// One player's group of inputs, `name: [inputs]`, in an `inputs` section of a game.
pub struct PlayerGroup {
    /// The player's name.
    pub name: Ident,
    /// The player's inputs, in order.
    pub inputs: Vec<NameDecl>,
    /// The span of the brackets around the inputs.
    pub span: Span,
    /// Whether the group was written as a bare input in a list of groups, which is an error already reported: the
    /// group stands for that input alone, named after it, so that later passes see the input.
    pub implicit: bool,
}
