//! Validation of a parsed `control_system!` declaration: sections present once, names unique and not reserved,
//! one dynamics expression per state, defaults numeric, the bracket length in range.
//!
//! Invariants of the returned [`Model`]: every name among states, inputs, parameters and `let` bindings is distinct
//! and is not a function, a constant or `t` (as for `lagrangian!`); every parameter default is a finite number;
//! `brackets`, when present and valid, is from 1 to [`MAX_BRACKET_LENGTH`]; when the inputs are grouped by player,
//! [`Model::players`] has one entry per group, with consecutive input ranges covering the declared inputs, and
//! every player name other than a reported duplicate is distinct; [`Model::complete`] holds only when
//! there is at least one state and one input and the dynamics have one expression per state. Errors are recorded
//! in the context; a model is still returned so later passes can report independent errors too.

use std::collections::{HashMap, HashSet};

use proc_macro2::Span;
use syn::{Expr, Ident, LitInt};

use super::ast::{Declaration, Item, SectionItem, SectionValue};
use super::symbol::{MAX_BRACKET_LENGTH, Section};
use crate::ast::{Let, NameDecl};
use crate::check::{DERIVED, Param, number_literal, reserved};
use crate::ctxt::{Ctxt, name_list};

/// A validated declaration, borrowing the syntax it came from.
pub struct Model<'a> {
    /// The declaration.
    pub decl: &'a Declaration,
    /// The states, in order.
    pub states: Vec<&'a NameDecl>,
    /// The inputs, in order.
    pub inputs: Vec<&'a NameDecl>,
    /// The players of a game, in order, when the inputs are grouped by player; empty otherwise.
    pub players: Vec<PlayerModel<'a>>,
    /// The parameters, in order.
    pub parameters: Vec<Param<'a>>,
    /// The `let` bindings and the dynamics, in source order.
    pub body: Vec<BodyItem<'a>>,
    /// The `brackets` section: its keyword and the longest length, when present and valid.
    pub brackets: Option<(&'a Ident, usize)>,
    /// Names whose declaration was rejected; their uses report nothing more.
    pub rejected: HashSet<String>,
    /// The number of states as declared, rejected names included.
    pub nx: usize,
    /// The number of inputs as declared, rejected names included.
    pub nu: usize,
    /// Whether the states and the inputs were declared and are not empty, so expressions can be lowered.
    pub names_valid: bool,
    /// Whether, in addition, every state and input was accepted and the dynamics have one expression per state.
    pub complete: bool,
}

/// One player of a game: its name and the positions of its inputs among all the inputs.
pub struct PlayerModel<'a> {
    /// The player's name.
    pub name: &'a Ident,
    /// The positions of its inputs as declared, rejected names included, so that the ranges of the players are
    /// consecutive and cover the declared inputs.
    pub inputs: std::ops::Range<usize>,
}

/// A `let` binding or the dynamics, in source order.
pub enum BodyItem<'a> {
    /// `let name = expr;`.
    Let(&'a Let),
    /// `dynamics: [...]`.
    Dynamics {
        /// The section's keyword token.
        keyword: &'a Ident,
        /// One expression per state.
        exprs: &'a [Expr],
    },
}

/// Validates a declaration.
pub fn check<'a>(decl: &'a Declaration, cx: &Ctxt) -> Model<'a> {
    let mut model = Model {
        decl,
        states: Vec::new(),
        inputs: Vec::new(),
        players: Vec::new(),
        parameters: Vec::new(),
        body: Vec::new(),
        brackets: None,
        rejected: HashSet::new(),
        nx: 0,
        nu: 0,
        names_valid: false,
        complete: false,
    };
    let mut seen: HashMap<Section, &SectionItem> = HashMap::new();
    let mut rejected = HashSet::new();
    let mut names: HashMap<String, &'static str> = HashMap::new();
    let mut bind = |ident: &Ident, kind: &'static str| {
        let name = ident.to_string();
        if let Some(why) = reserved(&name) {
            cx.error(ident.span(), format!("`{name}` cannot be {kind}: {why}; choose another name"));
            rejected.insert(name);
            return false;
        }
        if let Some(previous) = names.get(&name) {
            let message = if *previous == kind {
                format!("`{name}` is declared twice as {kind}")
            } else {
                format!("`{name}` is declared as {previous} and again as {kind}; every name must be distinct")
            };
            cx.error(ident.span(), message);
            return false;
        }
        names.insert(name, kind);
        true
    };
    let (mut states_ok, mut inputs_ok) = (false, false);
    let mut dynamics: Option<(&[Expr], Span)> = None;
    let mut declared_states: &[NameDecl] = &[];
    for item in &decl.items {
        let s = match item {
            Item::Let(l) => {
                if bind(&l.name, "a `let` binding") {
                    model.body.push(BodyItem::Let(l));
                }
                continue;
            }
            Item::Section(s) => s,
        };
        if seen.contains_key(&s.section) {
            cx.error(
                s.keyword.span(),
                format!("duplicate section `{}`: {} are already declared", s.section, s.section.meaning()),
            );
            continue;
        }
        seen.insert(s.section, s);
        match (&s.value, s.section) {
            (SectionValue::Names(list, brackets), Section::States | Section::Inputs) => {
                let (kind, article, example) = if s.section == Section::States {
                    states_ok = !list.is_empty();
                    declared_states = list;
                    model.nx = list.len();
                    ("state", "a state", "states: [x]")
                } else {
                    inputs_ok = !list.is_empty();
                    model.nu = list.len();
                    ("input", "an input", "inputs: [u]")
                };
                if list.is_empty() {
                    cx.error(*brackets, format!("no {kind}s: declare at least one {kind}, such as `{example}`"));
                }
                let target = if s.section == Section::States { &mut model.states } else { &mut model.inputs };
                for n in list {
                    if bind(&n.name, article) {
                        target.push(n);
                    }
                }
            }
            (SectionValue::Players(groups, _), Section::Inputs) => {
                let mut players: HashSet<String> = HashSet::new();
                for group in groups {
                    let start = model.nu;
                    model.nu += group.inputs.len();
                    if group.implicit {
                        // A bare input in a list of groups, reported by the parser.
                    } else if !players.insert(group.name.to_string()) {
                        cx.error(group.name.span(), format!("player `{}` is declared twice", group.name));
                    } else if group.inputs.is_empty() {
                        cx.error(
                            group.span,
                            format!(
                                "player `{0}` has no inputs: give every player at least one, such as `{0}: [u]`",
                                group.name
                            ),
                        );
                    }
                    for n in &group.inputs {
                        if bind(&n.name, "an input") {
                            model.inputs.push(n);
                        }
                    }
                    model.players.push(PlayerModel { name: &group.name, inputs: start..model.nu });
                }
                inputs_ok = model.nu > 0;
            }
            (SectionValue::Params(list), _) => {
                for p in list {
                    let default = p.default.as_ref().and_then(|e| {
                        let value = number_literal(e);
                        if value.is_none() {
                            cx.error_spanned_by(
                                e,
                                format!(
                                    "the default of parameter `{}` must be a number literal such as `1.0` or `-9.81`",
                                    p.name
                                ),
                            );
                        }
                        value
                    });
                    if bind(&p.name, "a parameter") {
                        model.parameters.push(Param { decl: p, default });
                    }
                }
            }
            (SectionValue::Exprs(exprs, span), _) => {
                dynamics = Some((exprs, *span));
                model.body.push(BodyItem::Dynamics { keyword: &s.keyword, exprs });
            }
            (SectionValue::Length(lit), _) => model.brackets = bracket_length(lit, cx).map(|l| (&s.keyword, l)),
            _ => {}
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
    let matches = match dynamics {
        Some((exprs, span)) if states_ok => dynamics_match(declared_states, exprs, span, cx),
        _ => false,
    };
    check_derives(decl, cx);
    model.names_valid = states_ok && inputs_ok;
    model.complete = model.names_valid && matches && model.states.len() == model.nx && model.inputs.len() == model.nu;
    model.rejected = rejected;
    model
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
                        "`{}` is already derived: `control_system!` derives {} for every system",
                        last.ident,
                        name_list(&DERIVED)
                    ),
                );
            }
        }
    }
}
