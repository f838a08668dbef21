//! Lowering the dynamics of a control system to the symbolic normal form with the shared lowering
//! ([`crate::front::lower`]): the states as [`Var::Coord`], the inputs as [`Var::Input`], in a scope without time
//! and without `dot`.
//!
//! Invariants: a name that is not a state, input, parameter, `let` or constant is reported at every use with the
//! names of this declaration in their own words (states and inputs); `t` and `dot` are reported as such, and an
//! expression using `dot` is not lowered further (a `let` using it is poisoned), so no second message follows;
//! every other error is the lowering's own, at the offending token. The returned dynamics depend only on
//! [`Var::Coord`] for states, [`Var::Input`] and [`Var::Param`].
//!
//! [`Var::Coord`]: crate::symbolic::Var::Coord
//! [`Var::Input`]: crate::symbolic::Var::Input
//! [`Var::Param`]: crate::symbolic::Var::Param

use super::check::{BodyItem, Model};
use crate::ctxt::Ctxt;
use crate::front::lower::{lower, lower_value};
use crate::front::namespace::NameKind;
use crate::front::scope::Scope;
use crate::symbolic::{Pool, Series};

/// The declaration after lowering.
pub(crate) struct Lowering {
    /// The pool owning every series.
    pub(crate) pool: Pool,
    /// The names, with every `let` bound (or poisoned), for locating errors later.
    pub(crate) scope: Scope,
    /// The dynamics in normal form, one per state, when the declaration is complete and every expression lowered.
    pub(crate) dynamics: Option<Vec<Series>>,
}

const NO_TIME: &str = "explicit time `t` is not supported: the dynamics are time-invariant, ẋ = f(x, u); make time a \
                       state whose derivative is `1.0`";

const NO_DOT: &str = "`dot` is not part of a control system's expressions: `dynamics` lists the state derivatives \
                      themselves, ẋ = f(x, u), as expressions of the states and inputs";

/// The scope of a control system's expressions: its states, inputs, parameters and `let` bindings.
pub(crate) fn scope(model: &Model<'_>) -> Scope {
    let lets = model
        .body
        .iter()
        .filter_map(|item| match item {
            BodyItem::Let(l) => Some(l.name.to_string()),
            BodyItem::Dynamics { .. } => None,
        })
        .collect();
    let mut scope = Scope::new(
        model.states.iter().map(|n| n.name.to_string()).collect(),
        model.parameters.iter().map(|p| p.decl.name.to_string()).collect(),
        lets,
    )
    .with_primary(NameKind::State)
    .with_inputs(model.inputs.iter().map(|n| n.name.to_string()).collect())
    .rejecting_time(NO_TIME)
    .rejecting_dot(NO_DOT);
    for name in &model.rejected {
        scope.poison(name.clone());
    }
    scope
}

/// Lowers the `let` bindings and the dynamics of a checked model.
pub(crate) fn lower_model(model: &Model<'_>, cx: &Ctxt) -> Lowering {
    let mut pool = Pool::new();
    let mut scope = scope(model);
    if !model.names_valid {
        // Every use of a state or an input would be an unknown symbol: the one error about them is enough.
        return Lowering { pool, scope, dynamics: None };
    }
    let mut dynamics = None;
    for item in &model.body {
        match item {
            BodyItem::Let(l) => match lower_value(&mut pool, &scope, &l.expr, cx) {
                Some(value) => scope.bind(l.name.to_string(), value),
                None => scope.poison(l.name.to_string()),
            },
            BodyItem::Dynamics { exprs, .. } => {
                let lowered: Vec<Option<Series>> =
                    exprs.iter().map(|e| lower(&mut pool, &scope, e, cx).map(|v| v.series)).collect();
                dynamics = lowered.into_iter().collect::<Option<Vec<Series>>>();
            }
        }
    }
    let dynamics = dynamics.filter(|_| model.complete);
    Lowering { pool, scope, dynamics }
}
