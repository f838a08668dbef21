//! Validation of a parsed declaration: sections present once, names unique and not reserved, defaults numeric.
//!
//! Invariants of the returned [`Model`]: there is at least one coordinate; every name among coordinates, inputs,
//! parameters and `let` bindings is distinct and is not a function, a constant or `t`; every parameter default is a
//! finite number; the required sections are present exactly once and no section twice; a list section (`inputs`,
//! `forces`, `constraints`, `velocity_constraints`) is not empty; `baumgarte` comes with some constraint. Errors are recorded in the context; a model is
//! still returned where possible so later passes can report independent errors too.

use std::collections::{HashMap, HashSet};

use proc_macro2::Span;
use syn::{Expr, ExprLit, ExprUnary, Ident, Lit, UnOp};

use crate::ast::{Declaration, Item, Let, NameDecl, ParamDecl, SectionItem, SectionValue};
use crate::ctxt::Ctxt;
use crate::symbol::{CONSTANTS, Function, Section};
use crate::symbolic::Coeff;

/// A validated declaration, borrowing the syntax it came from.
pub struct Model<'a> {
    /// The declaration.
    pub decl: &'a Declaration,
    /// The generalized coordinates, in order.
    pub coordinates: Vec<&'a NameDecl>,
    /// The declared inputs, in order; empty without an `inputs` section.
    pub inputs: Vec<&'a NameDecl>,
    /// Whether an `inputs` section is present (even if it did not parse).
    pub has_inputs: bool,
    /// The sections present, each once.
    pub sections: HashSet<Section>,
    /// The parameters, in order.
    pub parameters: Vec<Param<'a>>,
    /// The `let` bindings and expression sections, in source order.
    pub body: Vec<BodyItem<'a>>,
    /// Names whose declaration was rejected; their uses report nothing more.
    pub rejected: HashSet<String>,
    /// Whether the coordinates section was present and parsed; without it nothing can be lowered.
    pub coordinates_valid: bool,
}

/// A validated parameter.
pub struct Param<'a> {
    /// Its declaration.
    pub decl: &'a ParamDecl,
    /// Its default value, when it has one: the value and its literal text.
    pub default: Option<(f64, String)>,
}

/// A `let` binding or an expression section, in source order.
pub enum BodyItem<'a> {
    /// `let name = expr;`.
    Let(&'a Let),
    /// `kinetic: expr` and the other expression sections.
    Expr {
        /// The section's keyword token.
        keyword: &'a Ident,
        /// The section.
        section: Section,
        /// The expression.
        expr: &'a Expr,
    },
    /// `forces: [...]` and the other sections that list expressions.
    List {
        /// The section's keyword token.
        keyword: &'a Ident,
        /// The section.
        section: Section,
        /// The expressions, in order.
        exprs: &'a [Expr],
        /// The span of the brackets.
        brackets: Span,
    },
}

/// The names no declaration may bind: functions, constants and time.
pub(crate) fn reserved(name: &str) -> Option<String> {
    if Function::from_name(name).is_some() {
        return Some(format!("`{name}` is a function of the expression language"));
    }
    if CONSTANTS.iter().any(|(c, _)| *c == name) {
        return Some(format!("`{name}` is a mathematical constant"));
    }
    if name == "t" {
        return Some("`t` is reserved for time".to_owned());
    }
    None
}

/// The indefinite article of a kind of name: "an input", "a coordinate".
fn article(kind: &str) -> &'static str {
    if kind.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" }
}

/// Validates a declaration.
pub fn check<'a>(decl: &'a Declaration, cx: &Ctxt) -> Model<'a> {
    let mut seen: HashMap<Section, &SectionItem> = HashMap::new();
    // Every name bound so far, with what kind of name it is.
    let mut model = Model {
        decl,
        coordinates: Vec::new(),
        inputs: Vec::new(),
        has_inputs: false,
        sections: HashSet::new(),
        parameters: Vec::new(),
        body: Vec::new(),
        rejected: HashSet::new(),
        coordinates_valid: false,
    };
    let mut rejected = HashSet::new();
    let mut names: HashMap<String, (&'static str, Span)> = HashMap::new();
    let mut bind = |ident: &Ident, kind: &'static str| {
        let name = ident.to_string();
        if let Some(why) = reserved(&name) {
            cx.error(ident.span(), format!("`{name}` cannot be {} {kind}: {why}; choose another name", article(kind)));
            rejected.insert(name);
            return false;
        }
        if let Some((previous, _)) = names.get(&name) {
            let message = if *previous == kind {
                format!("`{name}` is declared twice as {} {kind}", article(kind))
            } else {
                format!(
                    "`{name}` is declared as {} {previous} and again as {} {kind}; every name must be distinct",
                    article(previous),
                    article(kind)
                )
            };
            cx.error(ident.span(), message);
            return false;
        }
        names.insert(name, (kind, ident.span()));
        true
    };

    for item in &decl.items {
        match item {
            Item::Section(s) => {
                if seen.contains_key(&s.section) {
                    cx.error(
                        s.keyword.span(),
                        format!("duplicate section `{}`: {} is already declared", s.section, s.section.meaning()),
                    );
                    continue;
                }
                seen.insert(s.section, s);
                match &s.value {
                    SectionValue::Names(list, brackets) if s.section == Section::Inputs => {
                        if list.is_empty() {
                            cx.error(*brackets, "no inputs: list at least one input, such as `inputs: [torque]`, or remove the section to have one generalized force per coordinate");
                        }
                        for n in list {
                            if bind(&n.name, "input") {
                                model.inputs.push(n);
                            }
                        }
                    }
                    SectionValue::Names(list, brackets) => {
                        model.coordinates_valid = !list.is_empty();
                        if list.is_empty() {
                            cx.error(*brackets, "no coordinates: declare at least one generalized coordinate, such as `coordinates: [theta]`");
                        }
                        for n in list {
                            if bind(&n.name, "coordinate") {
                                model.coordinates.push(n);
                            }
                        }
                    }
                    SectionValue::Exprs(exprs, brackets) => {
                        if exprs.is_empty() {
                            cx.error(
                                *brackets,
                                format!("`{}` is empty: list {} or remove the section", s.section, s.section.meaning()),
                            );
                        } else {
                            model.body.push(BodyItem::List {
                                keyword: &s.keyword,
                                section: s.section,
                                exprs,
                                brackets: *brackets,
                            });
                        }
                    }
                    SectionValue::Params(list) => {
                        for p in list {
                            let default = p.default.as_ref().and_then(|e| {
                                let value = number_literal(e);
                                if value.is_none() {
                                    cx.error_spanned_by(e, format!("the default of parameter `{}` must be a number literal such as `1.0` or `-9.81`", p.name));
                                }
                                value
                            });
                            if bind(&p.name, "parameter") {
                                model.parameters.push(Param { decl: p, default });
                            }
                        }
                    }
                    SectionValue::Expr(expr) => {
                        model.body.push(BodyItem::Expr { keyword: &s.keyword, section: s.section, expr })
                    }
                    SectionValue::Invalid => {}
                }
            }
            Item::Let(l) => {
                if bind(&l.name, "`let` binding") {
                    model.body.push(BodyItem::Let(l));
                }
            }
        }
    }
    for section in Section::ALL {
        // A misspelt keyword that most likely meant this section has been reported already.
        let misspelt = decl.unknown_sections.iter().any(|(_, guess)| *guess == Some(section));
        if section.is_required() && !seen.contains_key(&section) && !misspelt {
            cx.error(
                decl.name.span(),
                format!(
                    "missing section `{section}` ({}) in `{}`: add `{}`",
                    section.meaning(),
                    decl.name,
                    section.example()
                ),
            );
        }
    }
    if let Some(item) = seen.get(&Section::Baumgarte)
        && !seen.contains_key(&Section::Constraints)
        && !seen.contains_key(&Section::VelocityConstraints)
    {
        cx.error(
            item.keyword.span(),
            "`baumgarte` stabilises constraints, but there are none: add `constraints` or `velocity_constraints`, or \
             remove it",
        );
    }
    model.has_inputs = seen.contains_key(&Section::Inputs);
    model.sections = seen.keys().copied().collect();
    check_derives(decl, cx);
    model.rejected = rejected;
    model
}

/// The traits the generated struct always derives; a user derive of one of them would conflict.
pub const DERIVED: [&str; 4] = ["Clone", "Copy", "Debug", "PartialEq"];

/// Reports user derives of the traits the generated struct derives already.
fn check_derives(decl: &Declaration, cx: &Ctxt) {
    for attr in decl.attrs.iter().filter(|a| a.path().is_ident("derive")) {
        let Ok(paths) =
            attr.parse_args_with(syn::punctuated::Punctuated::<syn::Path, syn::Token![,]>::parse_terminated)
        else {
            continue;
        };
        for path in paths {
            let Some(last) = path.segments.last() else { continue };
            if DERIVED.contains(&last.ident.to_string().as_str()) {
                cx.error_spanned_by(
                    &path,
                    format!(
                        "`{}` is already derived: `lagrangian!` derives {} for every system",
                        last.ident,
                        crate::ctxt::name_list(&DERIVED)
                    ),
                );
            }
        }
    }
}

/// The value and text of a number literal, optionally negated; `None` for anything else or a non-finite value.
#[must_use]
pub fn number_literal(expr: &Expr) -> Option<(f64, String)> {
    match expr {
        Expr::Lit(ExprLit { lit, .. }) => {
            let digits = match lit {
                Lit::Float(f) if matches!(f.suffix(), "" | "f64" | "f32") => f.base10_digits().to_owned(),
                Lit::Int(i) if matches!(i.suffix(), "" | "f64" | "f32") => i.base10_digits().to_owned(),
                _ => return None,
            };
            let value = Coeff::parse_decimal(&digits)?.to_f64();
            value.is_finite().then_some((value, digits))
        }
        Expr::Unary(ExprUnary { op: UnOp::Neg(_), expr, .. }) => {
            let (value, text) = number_literal(expr)?;
            Some((-value, format!("-{text}")))
        }
        Expr::Paren(p) => number_literal(&p.expr),
        Expr::Group(g) => number_literal(&g.expr),
        _ => None,
    }
}
