//! The sections of `control_system!` as typed constants: its vocabulary for the shared front end.

use std::fmt;

use crate::front::{ValueKind, Vocabulary};

/// The longest bracket length `brackets:` accepts; the number of brackets grows about as mᴸ/L for m generators.
pub(crate) const MAX_BRACKET_LENGTH: usize = 6;

/// The most brackets one declaration may generate, generators included: each is a vector field of straight-line
/// code, and beyond this the generated functions grow faster than any rank test needs.
pub(crate) const MAX_BRACKETS: usize = 64;

/// A section of a `control_system!` declaration, introduced by `name:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Section {
    /// `states: [x, y]`, the state variables.
    States,
    /// `inputs: [u]`, the control inputs.
    Inputs,
    /// `parameters: [l = 1.0]`, the named parameters, with optional defaults.
    Parameters,
    /// `dynamics: [e1, e2]`, the state derivatives, one expression per state.
    Dynamics,
    /// `brackets: 2`, the longest iterated Lie bracket to derive.
    Brackets,
    /// `running_cost: x * x + u * u`, the running cost L(x, u) of an optimal-control problem.
    RunningCost,
    /// `terminal_cost: 10.0 * x * x`, the terminal cost φ(x(T)) of an optimal-control problem.
    TerminalCost,
    /// `bounds: [0.0..=1.0]`, one closed range per input, for the optimal-control problem.
    Bounds,
}

impl Vocabulary for Section {
    const MACRO: &'static str = "control_system!";
    const ALL: &'static [Section] = &[
        Section::States,
        Section::Inputs,
        Section::Parameters,
        Section::Dynamics,
        Section::Brackets,
        Section::RunningCost,
        Section::TerminalCost,
        Section::Bounds,
    ];
    const BODY_EXAMPLE: &'static str = "states: [...], ...";
    const ITEM_EXAMPLE: &'static str = "`dynamics: [...]`";

    fn keyword(self) -> &'static str {
        match self {
            Section::States => "states",
            Section::Inputs => "inputs",
            Section::Parameters => "parameters",
            Section::Dynamics => "dynamics",
            Section::Brackets => "brackets",
            Section::RunningCost => "running_cost",
            Section::TerminalCost => "terminal_cost",
            Section::Bounds => "bounds",
        }
    }

    fn value_kind(self) -> ValueKind {
        match self {
            Section::States => ValueKind::Names,
            Section::Inputs => ValueKind::GroupedNames,
            Section::Parameters => ValueKind::Params,
            Section::Dynamics => ValueKind::Exprs,
            Section::Brackets => ValueKind::Length,
            Section::RunningCost | Section::TerminalCost => ValueKind::Expr,
            Section::Bounds => ValueKind::Exprs,
        }
    }

    fn is_required(self) -> bool {
        matches!(self, Section::States | Section::Inputs | Section::Dynamics)
    }

    fn meaning(self) -> &'static str {
        match self {
            Section::States => "the state variables",
            Section::Inputs => "the control inputs",
            Section::Parameters => "the parameters",
            Section::Dynamics => "the state derivatives",
            Section::Brackets => "the longest bracket length",
            Section::RunningCost => "the running cost",
            Section::TerminalCost => "the terminal cost",
            Section::Bounds => "the bounds of the inputs",
        }
    }

    fn meaning_is_plural(self) -> bool {
        matches!(self, Section::States | Section::Inputs | Section::Parameters | Section::Dynamics | Section::Bounds)
    }

    fn example(self) -> &'static str {
        match self {
            Section::States => "states: [x, y, theta],",
            Section::Inputs => "inputs: [v, omega],",
            Section::Parameters => "parameters: [l = 1.0],",
            Section::Dynamics => "dynamics: [v * cos(theta), v * sin(theta), omega],",
            Section::Brackets => "brackets: 2,",
            Section::RunningCost => "running_cost: x * x + u * u,",
            Section::TerminalCost => "terminal_cost: 10.0 * x * x,",
            Section::Bounds => "bounds: [-1.0..=1.0],",
        }
    }

    fn foreign(word: &str) -> Option<(&'static str, Option<Section>)> {
        let instead = match word {
            "coordinates" => "a control system declares `states: [...]`",
            "kinetic" | "potential" | "dissipation" => "a control system declares its `dynamics: [...]`, not energies",
            _ => return None,
        };
        let meant = match word {
            "coordinates" => Some(Section::States),
            "kinetic" | "potential" => Some(Section::Dynamics),
            _ => None,
        };
        Some((instead, meant))
    }
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}
