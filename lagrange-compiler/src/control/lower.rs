//! Lowering the dynamics of a control system to the symbolic normal form with the shared lowering
//! ([`crate::front::lower`]): the states as [`Var::Coord`], the inputs as [`Var::Input`], in a scope without time
//! and without `dot`.
//!
//! Invariants: a name that is not a state, input, parameter, `let` or constant is reported at every use with the
//! names of this declaration in their own words (states and inputs); `t` and `dot` are reported as such, and an
//! expression using `dot` is not lowered further (a `let` using it is poisoned), so no second message follows;
//! every other error is the lowering's own, at the offending token. The returned dynamics and running cost depend
//! only on [`Var::Coord`] for states, [`Var::Input`] and [`Var::Param`]; the terminal cost is free of the inputs
//! and the bounds are free of the states and inputs, each reported at the token that breaks it otherwise.
//!
//! [`Var::Coord`]: crate::symbolic::Var::Coord
//! [`Var::Input`]: crate::symbolic::Var::Input
//! [`Var::Param`]: crate::symbolic::Var::Param

use super::check::{BodyItem, Model};
use crate::ctxt::Ctxt;
use crate::front::lower::{lower, lower_value};
use crate::front::namespace::NameKind;
use crate::front::scope::Scope;
use crate::symbolic::{Pool, Series, Var};

/// The declaration after lowering.
pub(crate) struct Lowering {
    /// The pool owning every series.
    pub(crate) pool: Pool,
    /// The names, with every `let` bound (or poisoned), for locating errors later.
    pub(crate) scope: Scope,
    /// The dynamics in normal form, one per state, when the declaration is complete and every expression lowered.
    pub(crate) dynamics: Option<Vec<Series>>,
    /// The running cost L(x, u), when declared and lowered.
    pub(crate) running: Option<Series>,
    /// The terminal cost φ(x), when declared, lowered and free of the inputs.
    pub(crate) terminal: Option<Series>,
    /// The lower and upper bound of each input (`None` for an unbounded side), when declared and lowered.
    pub(crate) bounds: Option<Vec<(Option<Series>, Option<Series>)>>,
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
            _ => None,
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
        return Lowering { pool, scope, dynamics: None, running: None, terminal: None, bounds: None };
    }
    let (mut dynamics, mut running, mut terminal) = (None, None, None);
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
            BodyItem::RunningCost(expr) => running = lower(&mut pool, &scope, expr, cx).map(|v| v.series),
            BodyItem::TerminalCost(expr) => {
                terminal = lower(&mut pool, &scope, expr, cx).and_then(|v| match &v.input {
                    Some(w) if pool.depends_on_any(&v.series, |v| matches!(v, Var::Input(_))) => {
                        let via = w.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
                        cx.error(
                            w.span,
                            format!(
                                "the terminal cost must not depend on an input{via}: it is φ(x(T)), a function of \
                                 the final state"
                            ),
                        );
                        None
                    }
                    _ => Some(v.series),
                });
            }
        }
    }
    let bounds = model.bounds.as_ref().and_then(|ranges| {
        // Every range is lowered, so that each bad end is reported.
        let mut out = Vec::new();
        let mut valid = true;
        for range in ranges {
            let lo = range.start.as_deref().map(|e| lower_bound(&mut pool, &scope, e, cx)).transpose();
            let hi = range.end.as_deref().map(|e| lower_bound(&mut pool, &scope, e, cx)).transpose();
            match (lo, hi) {
                (Ok(lo), Ok(hi)) => {
                    // Two numbers are compared now; bounds of parameters are checked by the solver at run time.
                    let number = |b: &Option<Series>| b.as_ref().and_then(Series::as_constant).map(|c| c.to_f64());
                    if let (Some(l), Some(h)) = (number(&lo), number(&hi))
                        && l > h
                    {
                        cx.error_spanned_by(
                            range,
                            format!("an empty bound: the lower end {l} is above the upper end {h}"),
                        );
                        valid = false;
                    }
                    out.push((lo, hi));
                }
                _ => valid = false,
            }
        }
        valid.then_some(out)
    });
    let dynamics = dynamics.filter(|_| model.complete);
    Lowering { pool, scope, dynamics, running, terminal, bounds }
}

/// One end of a bound, which may depend on the parameters only; `Err` when it does not lower or depends on more.
fn lower_bound(pool: &mut Pool, scope: &Scope, expr: &syn::Expr, cx: &Ctxt) -> Result<Series, ()> {
    let v = lower(pool, scope, expr, cx).ok_or(())?;
    let witness = v.coordinate.as_ref().or(v.input.as_ref());
    if let Some(w) = witness.filter(|_| pool.depends_on_any(&v.series, |v| matches!(v, Var::Coord(_) | Var::Input(_))))
    {
        let via = w.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
        cx.error(
            w.span,
            format!("a bound is a constant: it may depend on parameters only, not on a state or an input{via}"),
        );
        return Err(());
    }
    Ok(v.series)
}
