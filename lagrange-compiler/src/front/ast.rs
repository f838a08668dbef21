//! The parsed declaration of every declaration macro, keeping the original syntax nodes so that every error can
//! span the offending token.
//!
//! The tree is generic over the macro's section vocabulary `S` ([`Vocabulary`]): one item loop, one set of
//! section values, whatever the macro.

use proc_macro2::Span;
use syn::{Attribute, Expr, Ident, LitInt, Visibility};

use super::Vocabulary;

/// A declaration as written: `struct Name { sections and let bindings }`.
pub(crate) struct Declaration<S: Vocabulary> {
    /// Outer attributes, doc comments included; they are passed on to the generated struct.
    pub(crate) attrs: Vec<Attribute>,
    /// The struct's visibility.
    pub(crate) vis: Visibility,
    /// The struct's name.
    pub(crate) name: Ident,
    /// The sections and `let` bindings in source order (a `let` is visible to the items after it).
    pub(crate) items: Vec<Item<S>>,
    /// Section keywords that were not recognised, with the section each most likely meant.
    pub(crate) unknown_sections: Vec<(Ident, Option<S>)>,
}

/// One item of the declaration body.
pub(crate) enum Item<S: Vocabulary> {
    /// A section `keyword: value`.
    Section(SectionItem<S>),
    /// A binding `let name = expr;`.
    Let(Let),
}

/// A section: its keyword as written and its value.
pub(crate) struct SectionItem<S: Vocabulary> {
    /// The keyword token, for spans.
    pub(crate) keyword: Ident,
    /// Which section it is.
    pub(crate) section: S,
    /// The value.
    pub(crate) value: SectionValue,
    /// The closing bracket of a list value, where a missing `,` after the section belongs.
    pub(crate) close: Option<Span>,
}

/// The value of a section, in the form its vocabulary entry's [`ValueKind`](super::ValueKind) asks for.
pub(crate) enum SectionValue {
    /// `[a, b]`: declared names (coordinates, states, inputs), and the span of the brackets.
    Names(Vec<NameDecl>, Span),
    /// `[pursuer: [phi], evader: [psi]]`: inputs grouped by player.
    Players(Vec<PlayerGroup>),
    /// `[m = 1.0, l]`: the parameters.
    Params(Vec<ParamDecl>),
    /// An expression: an energy, the dissipation function, the power or the Baumgarte rate.
    Expr(Box<Expr>),
    /// `[e1, e2]`: a list of expressions (forces, constraints, dynamics), and the span of the brackets.
    Exprs(Vec<Expr>, Span),
    /// `2`: an integer literal (the longest Lie bracket).
    Length(LitInt),
    /// A value that did not parse; the error is already reported, and the section counts as present.
    Invalid,
}

/// A declared name. Attributes written before it (doc comments such as `/// the angle of link 1`) are accepted
/// and read by nothing yet.
pub(crate) struct NameDecl {
    /// The name.
    pub(crate) name: Ident,
}

/// A declared parameter: `name` or `name = default`.
pub(crate) struct ParamDecl {
    /// Attributes of the parameter, such as doc comments.
    pub(crate) attrs: Vec<Attribute>,
    /// The name.
    pub(crate) name: Ident,
    /// The default value as written; validation requires a number literal.
    pub(crate) default: Option<Expr>,
}

/// A binding `let name = expr;`.
pub(crate) struct Let {
    /// The bound name.
    pub(crate) name: Ident,
    /// The bound expression.
    pub(crate) expr: Expr,
}

/// One player's group of inputs, `name: [inputs]`, in an `inputs` section of a game.
pub(crate) struct PlayerGroup {
    /// The player's name.
    pub(crate) name: Ident,
    /// The player's inputs, in order.
    pub(crate) inputs: Vec<NameDecl>,
    /// The span of the brackets around the inputs.
    pub(crate) span: Span,
    /// Whether the group was written as a bare input in a list of groups, which is an error already reported: the
    /// group stands for that input alone, named after it, so that later passes see the input.
    pub(crate) implicit: bool,
}
