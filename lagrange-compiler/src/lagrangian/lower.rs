//! Lowering a checked `lagrangian!` declaration: every `let` and section to the symbolic normal form, in source
//! order, with the declared name classes in scope.
//!
//! Invariants: a `let` whose expression failed is poisoned, so its uses add no error; nothing is lowered without
//! valid coordinates (every use would be an unknown symbol, and the one error about the coordinates is enough).

use std::collections::HashSet;

use syn::Expr;

use super::bodies::{LoweredBody, lower_body};
use super::check::{BodyItem, Model};
use super::outputs::{LoweredOutput, lower_output};
use super::sections::Section;
use crate::ctxt::Ctxt;
use crate::front::lower::{lower, lower_value};
use crate::front::lowered::{Lowered, Value};
use crate::front::scope::Scope;
use crate::symbolic::{Pool, Series};

/// A lowered expression section.
pub(super) type LoweredSection<'a> = (&'a syn::Ident, Section, &'a Expr, Lowered);

/// A lowered list section: its keyword, section, brackets and entries (`None` where lowering failed).
pub(super) struct LoweredList<'a> {
    pub(super) keyword: &'a syn::Ident,
    pub(super) section: Section,
    pub(super) brackets: proc_macro2::Span,
    pub(super) entries: Vec<(&'a Expr, Option<Lowered>)>,
}

impl LoweredList<'_> {
    /// The entries' series when every entry lowered.
    pub(super) fn series(&self) -> Option<Vec<Series>> {
        self.entries.iter().map(|(_, l)| l.as_ref().map(|l| l.series.clone())).collect()
    }
}

/// The sections of a declaration after lowering.
pub(super) struct Lowering<'a> {
    pub(super) pool: Pool,
    pub(super) scope: Scope,
    pub(super) sections: Vec<LoweredSection<'a>>,
    pub(super) lists: Vec<LoweredList<'a>>,
    /// The rigid bodies, `None` where one failed.
    pub(super) bodies: Vec<Option<LoweredBody<'a>>>,
    /// The gravity vector, with its keyword and expression.
    pub(super) gravity: Option<(&'a syn::Ident, &'a Expr, Option<Value>)>,
    /// The outputs, `None` where one failed.
    pub(super) outputs: Vec<Option<LoweredOutput<'a>>>,
}

pub(super) fn lower_model<'a>(model: &Model<'a>, cx: &Ctxt) -> Lowering<'a> {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let parameters: Vec<String> = model.parameters.iter().map(|p| p.decl.name.to_string()).collect();
    let inputs: Vec<String> = model.inputs.iter().map(|u| u.name.to_string()).collect();
    let lets: HashSet<String> = model
        .body
        .iter()
        .filter_map(|item| match item {
            BodyItem::Let(l) => Some(l.name.to_string()),
            BodyItem::Expr { .. } | BodyItem::List { .. } => None,
        })
        .collect();
    let defaults: Vec<Option<f64>> = model.parameters.iter().map(|p| p.default.as_ref().map(|d| d.0)).collect();
    let mut pool = Pool::new();
    let mut scope = Scope::new(coordinates, parameters, lets).with_inputs(inputs).with_time();
    for name in &model.rejected {
        scope.poison(name.clone());
    }
    let (mut sections, mut lists) = (Vec::new(), Vec::new());
    let (mut bodies, mut gravity, mut outputs) = (Vec::new(), None, Vec::new());
    if !model.coordinates_valid {
        // Every use of a coordinate would be an unknown symbol: the one error about the coordinates is enough.
        return Lowering { pool, scope, sections, lists, bodies, gravity, outputs };
    }
    for item in &model.body {
        match item {
            BodyItem::Let(l) => match lower_value(&mut pool, &scope, &l.expr, cx) {
                Some(value) => scope.bind(l.name.to_string(), value),
                None => scope.poison(l.name.to_string()),
            },
            BodyItem::Expr { keyword, section: Section::Gravity, expr } => {
                gravity = Some((*keyword, *expr, lower_value(&mut pool, &scope, expr, cx)));
            }
            BodyItem::List { section: Section::Bodies, exprs, .. } => {
                bodies.extend(exprs.iter().map(|e| lower_body(&mut pool, &scope, &defaults, e, cx)));
            }
            BodyItem::List { section: Section::Outputs, exprs, .. } => {
                let mut claimed = std::collections::HashSet::new();
                outputs.extend(exprs.iter().map(|e| lower_output(&mut pool, &scope, e, &mut claimed, cx)));
            }
            BodyItem::Expr { keyword, section, expr } => {
                if let Some(value) = lower(&mut pool, &scope, expr, cx) {
                    sections.push((*keyword, *section, *expr, value));
                }
            }
            BodyItem::List { keyword, section, exprs, brackets } => {
                let entries = exprs.iter().map(|e| (e, lower(&mut pool, &scope, e, cx))).collect();
                lists.push(LoweredList { keyword, section: *section, brackets: *brackets, entries });
            }
        }
    }
    Lowering { pool, scope, sections, lists, bodies, gravity, outputs }
}
