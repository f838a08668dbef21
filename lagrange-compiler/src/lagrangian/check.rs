//! The meaning of `lagrangian!`'s sections, checked on top of the shared item loop ([`crate::front::namespace`]).
//!
//! Invariants of the returned [`Model`]: everything the shared loop guarantees (names distinct and not reserved,
//! sections once, required sections present, defaults numeric); a list section (`inputs`, `forces`,
//! `constraints`, `velocity_constraints`) is not empty; `baumgarte` comes with some constraint. Errors are recorded
//! in the context; a model is still returned where possible so later passes can report independent errors too.

use std::collections::HashSet;

use proc_macro2::Span;
use syn::{Expr, Ident};

use super::sections::Section;
use crate::ctxt::Ctxt;
use crate::front::Vocabulary;
use crate::front::ast::{Declaration, Let, NameDecl, SectionItem, SectionValue};
use crate::front::namespace::{Checker, NameKind, Namespace, Param, check_items};

/// The parsed declaration of `lagrangian!`.
pub(crate) type Decl = Declaration<Section>;

/// A validated declaration, borrowing the syntax it came from.
pub(crate) struct Model<'a> {
    /// The declaration.
    pub(crate) decl: &'a Decl,
    /// The generalized coordinates, in order.
    pub(crate) coordinates: Vec<&'a NameDecl>,
    /// The declared inputs, in order; empty without an `inputs` section.
    pub(crate) inputs: Vec<&'a NameDecl>,
    /// Whether an `inputs` section is present (even if it did not parse).
    pub(crate) has_inputs: bool,
    /// The sections present, each once.
    pub(crate) sections: HashSet<Section>,
    /// The parameters, in order.
    pub(crate) parameters: Vec<Param<'a>>,
    /// The `let` bindings and expression sections, in source order.
    pub(crate) body: Vec<BodyItem<'a>>,
    /// Names whose declaration was rejected; their uses report nothing more.
    pub(crate) rejected: HashSet<String>,
    /// Whether the coordinates section was present and parsed; without it nothing can be lowered.
    pub(crate) coordinates_valid: bool,
}

impl<'a> Model<'a> {
    /// The keyword token of a section, if the declaration has it.
    pub(super) fn section_keyword(&self, section: Section) -> Option<&'a syn::Ident> {
        self.decl.items.iter().find_map(|item| match item {
            crate::front::ast::Item::Section(s) if s.section == section => Some(&s.keyword),
            _ => None,
        })
    }
}

/// A `let` binding or an expression section, in source order.
pub(crate) enum BodyItem<'a> {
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

/// Validates a declaration.
pub(crate) fn check<'a>(decl: &'a Decl, cx: &Ctxt) -> Model<'a> {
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
    let checked = check_items(decl, cx, &mut model);
    if checked.sections.contains(&Section::Baumgarte)
        && !checked.sections.contains(&Section::Constraints)
        && !checked.sections.contains(&Section::VelocityConstraints)
        && let Some(keyword) = decl.items.iter().find_map(|item| match item {
            crate::front::ast::Item::Section(s) if s.section == Section::Baumgarte => Some(&s.keyword),
            _ => None,
        })
    {
        cx.error(
            keyword.span(),
            "`baumgarte` stabilises constraints, but there are none: add `constraints` or `velocity_constraints`, or \
             remove it",
        );
    }
    model.has_inputs = checked.sections.contains(&Section::Inputs);
    model.sections = checked.sections;
    model.rejected = checked.rejected;
    model
}

impl<'a> Checker<'a, Section> for Model<'a> {
    fn section(&mut self, ns: &mut Namespace<'a, '_, Section>, s: &'a SectionItem<Section>) {
        match &s.value {
            SectionValue::Names(list, brackets) if s.section == Section::Inputs => {
                if list.is_empty() {
                    ns.cx().error(*brackets, "no inputs: list at least one input, such as `inputs: [torque]`, or remove the section to have one generalized force per coordinate");
                }
                for n in list {
                    if ns.bind(&n.name, NameKind::Input) {
                        self.inputs.push(n);
                    }
                }
            }
            SectionValue::Names(list, brackets) => {
                self.coordinates_valid = !list.is_empty();
                if list.is_empty() {
                    ns.cx().error(
                        *brackets,
                        "no coordinates: declare at least one generalized coordinate, such as `coordinates: [theta]`",
                    );
                }
                for n in list {
                    if ns.bind(&n.name, NameKind::Coordinate) {
                        self.coordinates.push(n);
                    }
                }
            }
            SectionValue::Exprs(exprs, brackets) => {
                if exprs.is_empty() {
                    ns.cx().error(
                        *brackets,
                        format!("`{}` is empty: list {} or remove the section", s.section, s.section.meaning()),
                    );
                } else {
                    self.body.push(BodyItem::List {
                        keyword: &s.keyword,
                        section: s.section,
                        exprs,
                        brackets: *brackets,
                    });
                }
            }
            SectionValue::Params(list) => {
                let parameters = ns.parameters(list);
                self.parameters.extend(parameters);
            }
            SectionValue::Expr(expr) => {
                self.body.push(BodyItem::Expr { keyword: &s.keyword, section: s.section, expr })
            }
            SectionValue::Players(..) | SectionValue::Length(_) | SectionValue::Invalid => {}
        }
    }

    fn binding(&mut self, binding: &'a Let) {
        self.body.push(BodyItem::Let(binding));
    }
}
