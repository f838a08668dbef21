//! The derivation of a control system: its lowered dynamics through [`super::lie`] (Jacobians, the affine split and
//! the Lie brackets) and, for an optimal-control problem, through [`super::hamiltonian`], with every failure
//! rendered by [`super::diagnostics`].
//!
//! Invariants: `Some` only when the whole derivation succeeded and no error was reported; unused parameters and
//! `let`s are warned about once.

use super::check::{BodyItem, Model};
use super::hamiltonian::{self, Optimal};
use super::lie::{self, Derived};
use super::{diagnostics, lower};
use crate::ctxt::Ctxt;
use crate::symbolic::Pool;

/// Derives the declaration's system, and its Hamiltonian when it is an optimal-control problem, or reports why it
/// cannot be.
pub(super) fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, Derived, Option<Optimal>)> {
    let lower::Lowering { mut pool, scope, dynamics, running, terminal, bounds } = lower::lower_model(model, cx);
    let lets = model.body.iter().filter_map(|item| match item {
        BodyItem::Let(l) => Some(&l.name),
        _ => None,
    });
    crate::front::scope::warn_unused(&scope, model.parameters.iter().map(|p| p.decl), lets, cx);
    let dynamics = dynamics?;
    if cx.has_errors() {
        return None;
    }
    let length = model.brackets.map(|(_, l)| l);
    match lie::derive(&mut pool, model.inputs.len(), dynamics, length) {
        Ok(derived) if model.optimal => {
            let (running, terminal) = (running.unwrap_or_default(), terminal.unwrap_or_default());
            match hamiltonian::derive(&mut pool, &derived.dynamics, running, terminal, bounds, derived.nu) {
                Ok(optimal) => Some((pool, derived, Some(optimal))),
                Err(e) => {
                    cx.error(model.decl.name.span(), format!("the derivation of the Hamiltonian stopped: {e}"));
                    None
                }
            }
        }
        Ok(derived) => Some((pool, derived, None)),
        Err(errors) => {
            let exprs = model.body.iter().find_map(|item| match item {
                BodyItem::Dynamics { exprs, .. } => Some(*exprs),
                _ => None,
            });
            for e in errors {
                diagnostics::report(model, &mut pool, &scope, exprs.unwrap_or_default(), &e, cx);
            }
            None
        }
    }
}
