//! The parsed declaration, keeping the original syntax nodes so that every error can span the offending token.

use syn::{Attribute, Expr, Ident, Visibility};

use crate::symbol::Section;

/// A `lagrangian!` declaration as written: `struct Name { sections and let bindings }`.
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
    /// `[a, b]`: the coordinates or the inputs, and the span of the brackets.
    Names(Vec<NameDecl>, proc_macro2::Span),
    /// `[m = 1.0, l]`: the parameters.
    Params(Vec<ParamDecl>),
    /// An expression: an energy, the dissipation function, the power or the Baumgarte rate.
    Expr(Box<Expr>),
    /// `[e1, e2]`: a list of expressions (forces, constraints), and the span of the brackets.
    Exprs(Vec<Expr>, proc_macro2::Span),
    /// A value that did not parse; the error is already reported, and the section counts as present.
    Invalid,
}

/// A declared name with its attributes (doc comments).
pub struct NameDecl {
    /// Attributes of the name, such as `/// the angle of link 1`.
    pub attrs: Vec<Attribute>,
    /// The name.
    pub name: Ident,
}

/// A declared parameter: `name` or `name = default`.
pub struct ParamDecl {
    /// Attributes of the parameter, such as doc comments.
    pub attrs: Vec<Attribute>,
    /// The name.
    pub name: Ident,
    /// The default value as written; validation requires a number literal.
    pub default: Option<Expr>,
}

/// A binding `let name = expr;`.
pub struct Let {
    /// The bound name.
    pub name: Ident,
    /// The bound expression.
    pub expr: Expr,
}
