//! The one item loop of every declaration: names bound once, sections present once, required sections present,
//! parameter defaults numeric, user derives that would conflict with the generated ones.
//!
//! Invariants: every name a declaration binds, whatever its class ([`NameKind`]), is distinct from every other and
//! is not a function, a constant or `t`; a rejected name is remembered in [`Namespace::rejected`] so that its uses
//! report nothing more; a section appearing twice is reported at its second keyword and only its first appearance
//! reaches the macro's own check ([`Checker`]); a required section is reported missing only when no misspelt
//! keyword most likely meant it. Errors are recorded in the context and the loop goes on.

use std::collections::{HashMap, HashSet};

use syn::{Expr, ExprLit, ExprUnary, Ident, Lit, UnOp};

use super::Vocabulary;
use super::ast::{Declaration, Item, Let, ParamDecl, SectionItem};
use super::symbol::{CONSTANTS, Function};
use crate::ctxt::{Ctxt, name_list};
use crate::symbolic::Coeff;

/// The class of a declared name, for messages and for the lowering scope.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum NameKind {
    /// A generalized coordinate of `lagrangian!`.
    Coordinate,
    /// A state of `control_system!`.
    State,
    /// An input.
    Input,
    /// A parameter.
    Parameter,
    /// A `let` binding.
    Let,
}

impl NameKind {
    /// The class with its indefinite article: "a coordinate", "an input".
    pub(crate) fn with_article(self) -> &'static str {
        match self {
            NameKind::Coordinate => "a coordinate",
            NameKind::State => "a state",
            NameKind::Input => "an input",
            NameKind::Parameter => "a parameter",
            NameKind::Let => "a `let` binding",
        }
    }

    /// The plural, for lists: "coordinates are `x` and `y`".
    pub(crate) fn plural(self) -> &'static str {
        match self {
            NameKind::Coordinate => "coordinates",
            NameKind::State => "states",
            NameKind::Input => "inputs",
            NameKind::Parameter => "parameters",
            NameKind::Let => "bindings",
        }
    }
}

/// A validated parameter.
pub(crate) struct Param<'a> {
    /// Its declaration.
    pub(crate) decl: &'a ParamDecl,
    /// Its default value, when it has one: the value and its literal text.
    pub(crate) default: Option<(f64, String)>,
}

/// The traits every generated struct derives; a user derive of one of them would conflict.
pub(crate) const DERIVED: [&str; 4] = ["Clone", "Copy", "Debug", "PartialEq"];

/// The names no declaration may bind: functions, constants and time; `None` for a name that may be bound.
fn reserved(name: &str) -> Option<String> {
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

/// The names bound so far and the sections seen so far, handed to the macro's [`Checker`].
pub(crate) struct Namespace<'a, 'c, S: Vocabulary> {
    cx: &'c Ctxt,
    names: HashMap<String, NameKind>,
    /// Names whose declaration was rejected; their uses report nothing more.
    rejected: HashSet<String>,
    seen: HashMap<S, &'a SectionItem<S>>,
}

impl<'a, S: Vocabulary> Namespace<'a, '_, S> {
    /// The error context, for the checker's own messages.
    pub(crate) fn cx(&self) -> &Ctxt {
        self.cx
    }

    /// Binds a name of a class; `false` (after reporting why) when it is reserved or already bound.
    pub(crate) fn bind(&mut self, ident: &Ident, kind: NameKind) -> bool {
        let name = ident.to_string();
        if let Some(why) = reserved(&name) {
            self.cx
                .error(ident.span(), format!("`{name}` cannot be {}: {why}; choose another name", kind.with_article()));
            self.rejected.insert(name);
            return false;
        }
        if let Some(previous) = self.names.get(&name) {
            let message = if *previous == kind {
                format!("`{name}` is declared twice as {}", kind.with_article())
            } else {
                format!(
                    "`{name}` is declared as {} and again as {}; every name must be distinct",
                    previous.with_article(),
                    kind.with_article()
                )
            };
            self.cx.error(ident.span(), message);
            return false;
        }
        self.names.insert(name, kind);
        true
    }

    /// Binds the parameters of a `parameters` list, checking that each default is a number literal.
    pub(crate) fn parameters(&mut self, list: &'a [ParamDecl]) -> Vec<Param<'a>> {
        let mut parameters = Vec::new();
        for p in list {
            let default = p.default.as_ref().and_then(|e| {
                let value = number_literal(e);
                if value.is_none() {
                    self.cx.error_spanned_by(
                        e,
                        format!(
                            "the default of parameter `{}` must be a number literal such as `1.0` or `-9.81`",
                            p.name
                        ),
                    );
                }
                value
            });
            if self.bind(&p.name, NameKind::Parameter) {
                parameters.push(Param { decl: p, default });
            }
        }
        parameters
    }
}

/// What the shared item loop found, beyond what the macro's checker recorded.
pub(crate) struct Checked<S> {
    /// The sections present, each once.
    pub(crate) sections: HashSet<S>,
    /// Names whose declaration was rejected; their uses report nothing more.
    pub(crate) rejected: HashSet<String>,
}

/// The meaning of one macro's sections, called by the shared item loop.
pub(crate) trait Checker<'a, S: Vocabulary> {
    /// The first appearance of a section.
    fn section(&mut self, ns: &mut Namespace<'a, '_, S>, item: &'a SectionItem<S>);
    /// A `let` binding whose name was bound.
    fn binding(&mut self, binding: &'a Let);
}

/// The one item loop: every item of the declaration in source order, then the missing sections and the derives.
pub(crate) fn check_items<'a, S: Vocabulary>(
    decl: &'a Declaration<S>,
    cx: &Ctxt,
    checker: &mut impl Checker<'a, S>,
) -> Checked<S> {
    let mut ns = Namespace { cx, names: HashMap::new(), rejected: HashSet::new(), seen: HashMap::new() };
    for item in &decl.items {
        match item {
            Item::Let(l) => {
                if ns.bind(&l.name, NameKind::Let) {
                    checker.binding(l);
                }
            }
            Item::Section(s) => {
                if ns.seen.contains_key(&s.section) {
                    let verb = if s.section.meaning_is_plural() { "are" } else { "is" };
                    cx.error(
                        s.keyword.span(),
                        format!("duplicate section `{}`: {} {verb} already declared", s.section, s.section.meaning()),
                    );
                    continue;
                }
                ns.seen.insert(s.section, s);
                checker.section(&mut ns, s);
            }
        }
    }
    for &section in S::ALL {
        // A misspelt keyword that most likely meant this section has been reported already.
        let misspelt = decl.unknown_sections.iter().any(|(_, guess)| *guess == Some(section));
        let supplied = section.supplied_by().is_some_and(|s| ns.seen.contains_key(&s));
        if section.is_required() && !ns.seen.contains_key(&section) && !misspelt && !supplied {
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
    check_derives(decl, cx);
    Checked { sections: ns.seen.keys().copied().collect(), rejected: ns.rejected }
}

/// Reports user derives of the traits the generated struct derives already.
fn check_derives<S: Vocabulary>(decl: &Declaration<S>, cx: &Ctxt) {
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
                        "`{}` is already derived: `{}` derives {} for every system",
                        last.ident,
                        S::MACRO,
                        name_list(&DERIVED)
                    ),
                );
            }
        }
    }
}

/// The value and text of a number literal, optionally negated; `None` for anything else or a non-finite value.
pub(crate) fn number_literal(expr: &Expr) -> Option<(f64, String)> {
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
