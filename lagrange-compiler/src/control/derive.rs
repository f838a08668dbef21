//! The derivation of a control system: its lowered dynamics through [`super::lie`] (Jacobians, the affine split and
//! the Lie brackets), with every failure rendered by [`super::diagnostics`].
//!
//! Invariants: `Some` only when the whole derivation succeeded and no error was reported; unused parameters and
//! `let`s are warned about once.

use super::check::{BodyItem, Model};
use super::lie::{self, Derived};
use super::{diagnostics, lower};
use crate::ctxt::Ctxt;
use crate::symbolic::Pool;

/// Derives the declaration's system, or reports why it cannot be.
pub(super) fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, Derived)> {
    let lower::Lowering { mut pool, scope, dynamics } = lower::lower_model(model, cx);
    let lets = model.body.iter().filter_map(|item| match item {
        BodyItem::Let(l) => Some(&l.name),
        BodyItem::Dynamics { .. } => None,
    });
    crate::front::scope::warn_unused(&scope, model.parameters.iter().map(|p| p.decl), lets, cx);
    let dynamics = dynamics?;
    if cx.has_errors() {
        return None;
    }
    let length = model.brackets.map(|(_, l)| l);
    match lie::derive(&mut pool, model.inputs.len(), dynamics, length) {
        Ok(derived) => Some((pool, derived)),
        Err(errors) => {
            let exprs = model.body.iter().find_map(|item| match item {
                BodyItem::Dynamics { exprs, .. } => Some(*exprs),
                BodyItem::Let(_) => None,
            });
            for e in errors {
                diagnostics::report(model, &mut pool, &scope, exprs.unwrap_or_default(), &e, cx);
            }
            None
        }
    }
}
