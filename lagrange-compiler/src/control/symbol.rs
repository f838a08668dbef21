//! The keywords of the `control_system!` declaration as typed constants: its sections and their meaning.

use std::fmt;

/// The longest bracket length `brackets:` accepts; the number of brackets grows about as mᴸ/L for m generators.
pub const MAX_BRACKET_LENGTH: usize = 6;

/// The most brackets one declaration may generate, generators included: each is a vector field of straight-line
/// code, and beyond this the generated functions grow faster than any rank test needs.
pub const MAX_BRACKETS: usize = 64;

/// A section of a `control_system!` declaration, introduced by `name:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Section {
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
}

impl Section {
    /// Every section, in the order the documentation lists them.
    pub const ALL: [Section; 5] =
        [Section::States, Section::Inputs, Section::Parameters, Section::Dynamics, Section::Brackets];

    /// The keyword that introduces the section.
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            Section::States => "states",
            Section::Inputs => "inputs",
            Section::Parameters => "parameters",
            Section::Dynamics => "dynamics",
            Section::Brackets => "brackets",
        }
    }

    /// The section a keyword introduces.
    #[must_use]
    pub fn from_keyword(word: &str) -> Option<Section> {
        Section::ALL.into_iter().find(|s| s.keyword() == word)
    }

    /// Whether a declaration must have this section.
    #[must_use]
    pub fn is_required(self) -> bool {
        matches!(self, Section::States | Section::Inputs | Section::Dynamics)
    }

    /// What the section holds, for messages such as "missing section `dynamics` (the state derivatives)".
    #[must_use]
    pub fn meaning(self) -> &'static str {
        match self {
            Section::States => "the state variables",
            Section::Inputs => "the control inputs",
            Section::Parameters => "the parameters",
            Section::Dynamics => "the state derivatives",
            Section::Brackets => "the longest Lie bracket",
        }
    }

    /// An example of the section, for help messages.
    #[must_use]
    pub fn example(self) -> &'static str {
        match self {
            Section::States => "states: [x, y, theta],",
            Section::Inputs => "inputs: [v, omega],",
            Section::Parameters => "parameters: [l = 1.0],",
            Section::Dynamics => "dynamics: [v * cos(theta), v * sin(theta), omega],",
            Section::Brackets => "brackets: 2,",
        }
    }
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}

/// Sections of `lagrangian!` that a control system does not have, with what to write instead.
pub const LAGRANGIAN_SECTIONS: [(&str, &str); 4] = [
    ("coordinates", "a control system declares `states: [...]`"),
    ("kinetic", "a control system declares its `dynamics: [...]`, not energies"),
    ("potential", "a control system declares its `dynamics: [...]`, not energies"),
    ("dissipation", "a control system declares its `dynamics: [...]`, not energies"),
];
