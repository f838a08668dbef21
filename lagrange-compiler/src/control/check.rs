//! Validation of a parsed `control_system!` declaration: sections present once, names unique and not reserved,
//! one dynamics expression per state, defaults numeric, the bracket length in range.
//!
//! Invariants of the returned [`Model`]: every name among states, inputs, parameters and `let` bindings is distinct
//! and is not a function, a constant or `t` (as for `lagrangian!`); every parameter default is a finite number;
//! `brackets`, when present and valid, is from 1 to [`MAX_BRACKET_LENGTH`]; when the inputs are grouped by player,
//! [`Model::players`] has one entry per group, with consecutive input ranges covering the declared inputs, and
//! every player name other than a reported duplicate is distinct; [`Model::complete`] holds only when
//! there is at least one state and one input and the dynamics have one expression per state; [`Model::bounds`] has
//! one range per input, each `lo..=hi`, `lo..`, `..=hi` or `..`, and only next to a running or terminal cost.
//! Errors are recorded
//! in the context; a model is still returned so later passes can report independent errors too.

use std::collections::HashSet;

use proc_macro2::Span;
use syn::{Expr, Ident, LitInt};

use super::sections::{MAX_BRACKET_LENGTH, Section};
use crate::ctxt::{Ctxt, name_list};
use crate::front::ast::{Declaration, Let, NameDecl, SectionItem, SectionValue};
use crate::front::namespace::{Checker, NameKind, Namespace, Param, check_items};

/// The parsed declaration of `control_system!`.
pub(crate) type Decl = Declaration<Section>;

/// A validated declaration, borrowing the syntax it came from.
pub(crate) struct Model<'a> {
    /// The declaration.
    pub(crate) decl: &'a Decl,
    /// The states, in order.
    pub(crate) states: Vec<&'a NameDecl>,
    /// The inputs, in order.
    pub(crate) inputs: Vec<&'a NameDecl>,
    /// The players of a game, in order, when the inputs are grouped by player; empty otherwise.
    pub(crate) players: Vec<PlayerModel<'a>>,
    /// The parameters, in order.
    pub(crate) parameters: Vec<Param<'a>>,
    /// The `let` bindings and the dynamics, in source order.
    pub(crate) body: Vec<BodyItem<'a>>,
    /// The `brackets` section: its keyword and the longest length, when present and valid.
    pub(crate) brackets: Option<(&'a Ident, usize)>,
    /// The `bounds` section: one range per input, when present and valid.
    pub(crate) bounds: Option<Vec<&'a syn::ExprRange>>,
    /// Whether the declaration has a running or a terminal cost: an optimal-control problem, whose Hamiltonian is
    /// derived.
    pub(crate) optimal: bool,
    /// Names whose declaration was rejected; their uses report nothing more.
    pub(crate) rejected: HashSet<String>,
    /// The number of states as declared, rejected names included.
    pub(crate) nx: usize,
    /// The number of inputs as declared, rejected names included.
    pub(crate) nu: usize,
    /// Whether the states and the inputs were declared and are not empty, so expressions can be lowered.
    pub(crate) names_valid: bool,
    /// Whether, in addition, every state and input was accepted and the dynamics have one expression per state.
    pub(crate) complete: bool,
}

/// One player of a game: its name and the positions of its inputs among all the inputs.
pub(crate) struct PlayerModel<'a> {
    /// The player's name.
    pub(crate) name: &'a Ident,
    /// The positions of its inputs as declared, rejected names included, so that the ranges of the players are
    /// consecutive and cover the declared inputs.
    pub(crate) inputs: std::ops::Range<usize>,
}

/// A `let` binding or the dynamics, in source order.
pub(crate) enum BodyItem<'a> {
    /// `let name = expr;`.
    Let(&'a Let),
    /// `dynamics: [...]`.
    Dynamics {
        /// One expression per state.
        exprs: &'a [Expr],
    },
    /// `running_cost: ...`.
    RunningCost(&'a Expr),
    /// `terminal_cost: ...`.
    TerminalCost(&'a Expr),
}

/// Validates a declaration.
pub(crate) fn check<'a>(decl: &'a Decl, cx: &Ctxt) -> Model<'a> {
    let mut checker = ControlChecker {
        model: Model {
            decl,
            states: Vec::new(),
            inputs: Vec::new(),
            players: Vec::new(),
            parameters: Vec::new(),
            body: Vec::new(),
            brackets: None,
            bounds: None,
            optimal: false,
            rejected: HashSet::new(),
            nx: 0,
            nu: 0,
            names_valid: false,
            complete: false,
        },
        states_ok: false,
        inputs_ok: false,
        dynamics: None,
        bounds: None,
        declared_states: &[],
    };
    let checked = check_items(decl, cx, &mut checker);
    let ControlChecker { mut model, states_ok, inputs_ok, dynamics, bounds, declared_states } = checker;
    let matches = match dynamics {
        Some((exprs, span)) if states_ok => dynamics_match(declared_states, exprs, span, cx),
        _ => false,
    };
    model.names_valid = states_ok && inputs_ok;
    model.complete = model.names_valid && matches && model.states.len() == model.nx && model.inputs.len() == model.nu;
    model.rejected = checked.rejected;
    if let Some((keyword, exprs, span)) = bounds {
        model.bounds = check_bounds(keyword, exprs, span, &model, cx);
    }
    model
}

/// The ranges of `bounds: [...]`: one per input, closed, and only in an optimal-control problem.
fn check_bounds<'a>(
    keyword: &Ident,
    exprs: &'a [Expr],
    span: Span,
    model: &Model<'a>,
    cx: &Ctxt,
) -> Option<Vec<&'a syn::ExprRange>> {
    if !model.optimal {
        cx.error(
            keyword.span(),
            "`bounds` limits the inputs of an optimal-control problem: declare its `running_cost: ...` (or its \
             `terminal_cost: ...`) too",
        );
        return None;
    }
    let mut ranges = Vec::new();
    for expr in exprs {
        match expr {
            Expr::Range(range) if matches!(range.limits, syn::RangeLimits::HalfOpen(_)) && range.end.is_some() => {
                cx.error_spanned_by(
                    range,
                    "a bound is closed, lower ≤ u ≤ upper: write it `lo..=hi`, not the half-open `lo..hi`",
                );
            }
            Expr::Range(range) => ranges.push(range),
            other => cx.error_spanned_by(
                other,
                "a bound is a range, `lo..=hi` (or `lo..`, `..=hi` for one side, `..` for none), one per input",
            ),
        }
    }
    let nu = model.nu;
    if model.names_valid && exprs.len() != nu {
        let names: Vec<String> = model.inputs.iter().map(|n| n.name.to_string()).collect();
        cx.error(
            span,
            format!(
                "expected {nu} range{} in `bounds`, one per input ({}), found {}",
                if nu == 1 { "" } else { "s" },
                name_list(&names),
                exprs.len()
            ),
        );
        return None;
    }
    (ranges.len() == exprs.len()).then_some(ranges)
}

/// The model under construction and what the checks after the item loop need.
struct ControlChecker<'a> {
    model: Model<'a>,
    states_ok: bool,
    inputs_ok: bool,
    dynamics: Option<(&'a [Expr], Span)>,
    bounds: Option<(&'a Ident, &'a [Expr], Span)>,
    declared_states: &'a [NameDecl],
}

impl<'a> Checker<'a, Section> for ControlChecker<'a> {
    fn section(&mut self, ns: &mut Namespace<'a, '_, Section>, s: &'a SectionItem<Section>) {
        let model = &mut self.model;
        match (&s.value, s.section) {
            (SectionValue::Names(list, brackets), Section::States | Section::Inputs) => {
                let (kind, example) = if s.section == Section::States {
                    self.states_ok = !list.is_empty();
                    self.declared_states = list;
                    model.nx = list.len();
                    (NameKind::State, "states: [x]")
                } else {
                    self.inputs_ok = !list.is_empty();
                    model.nu = list.len();
                    (NameKind::Input, "inputs: [u]")
                };
                if list.is_empty() {
                    let plural = kind.plural();
                    let one = &plural[..plural.len() - 1];
                    ns.cx().error(*brackets, format!("no {plural}: declare at least one {one}, such as `{example}`"));
                }
                let target = if s.section == Section::States { &mut model.states } else { &mut model.inputs };
                for n in list {
                    if ns.bind(&n.name, kind) {
                        target.push(n);
                    }
                }
            }
            (SectionValue::Players(groups), Section::Inputs) => {
                let mut players: HashSet<String> = HashSet::new();
                for group in groups {
                    let start = model.nu;
                    model.nu += group.inputs.len();
                    if group.implicit {
                        // A bare input in a list of groups, reported by the parser.
                    } else if !players.insert(group.name.to_string()) {
                        ns.cx().error(group.name.span(), format!("player `{}` is declared twice", group.name));
                    } else if group.inputs.is_empty() {
                        ns.cx().error(
                            group.span,
                            format!(
                                "player `{0}` has no inputs: give every player at least one, such as `{0}: [u]`",
                                group.name
                            ),
                        );
                    }
                    for n in &group.inputs {
                        if ns.bind(&n.name, NameKind::Input) {
                            model.inputs.push(n);
                        }
                    }
                    model.players.push(PlayerModel { name: &group.name, inputs: start..model.nu });
                }
                self.inputs_ok = model.nu > 0;
            }
            (SectionValue::Params(list), _) => {
                let parameters = ns.parameters(list);
                model.parameters.extend(parameters);
            }
            (SectionValue::Exprs(exprs, span), Section::Bounds) => {
                self.bounds = Some((&s.keyword, exprs, *span));
            }
            (SectionValue::Exprs(exprs, span), _) => {
                self.dynamics = Some((exprs, *span));
                model.body.push(BodyItem::Dynamics { exprs });
            }
            (SectionValue::Expr(expr), Section::RunningCost) => {
                model.optimal = true;
                model.body.push(BodyItem::RunningCost(expr));
            }
            (SectionValue::Expr(expr), _) => {
                model.optimal = true;
                model.body.push(BodyItem::TerminalCost(expr));
            }
            // A cost that did not parse still makes the declaration an optimal-control problem, so that `bounds`
            // adds no second error and the stub has the Hamiltonian's trait.
            (SectionValue::Invalid, Section::RunningCost | Section::TerminalCost) => model.optimal = true,
            (SectionValue::Length(lit), _) => {
                model.brackets = bracket_length(lit, ns.cx()).map(|l| (&s.keyword, l));
            }
            _ => {}
        }
    }

    fn binding(&mut self, binding: &'a Let) {
        self.model.body.push(BodyItem::Let(binding));
    }
}

/// Reports a dynamics list whose length is not the number of states.
fn dynamics_match(states: &[NameDecl], exprs: &[Expr], span: Span, cx: &Ctxt) -> bool {
    let names: Vec<String> = states.iter().map(|s| s.name.to_string()).collect();
    let (n, found) = (names.len(), exprs.len());
    let plural = |k: usize| if k == 1 { "" } else { "s" };
    if found < n {
        let missing = name_list(&names[found..]);
        cx.error(
            span,
            format!(
                "expected {n} expression{} in `dynamics`, one per state, found {found}: the derivative{} of {missing} \
                 {} missing",
                plural(n),
                plural(n - found),
                if n - found == 1 { "is" } else { "are" }
            ),
        );
    } else if found > n {
        cx.error_spanned_by(
            &exprs[n],
            format!(
                "unexpected expression: `dynamics` has one expression per state, and there {} {n} ({})",
                if n == 1 { "is" } else { "are" },
                name_list(&names)
            ),
        );
    }
    found == n
}

/// The value of `brackets: L`, reported unless it is from 1 to [`MAX_BRACKET_LENGTH`].
fn bracket_length(lit: &LitInt, cx: &Ctxt) -> Option<usize> {
    match lit.base10_parse::<usize>() {
        Ok(l) if (1..=MAX_BRACKET_LENGTH).contains(&l) => Some(l),
        _ => {
            cx.error(
                lit.span(),
                format!(
                    "the longest bracket length must be from 1 (the vector fields alone) to {MAX_BRACKET_LENGTH}, \
                     found `{lit}`"
                ),
            );
            None
        }
    }
}
