//! The keywords of the declaration language as typed constants: section names, functions and constants.

use std::fmt;

/// A section of a `lagrangian!` declaration, introduced by `name:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Section {
    /// `coordinates: [q1, q2]`, the generalized coordinates.
    Coordinates,
    /// `parameters: [m = 1.0, l]`, the named parameters, with optional defaults.
    Parameters,
    /// `kinetic: expr`, the kinetic energy T(q, q̇).
    Kinetic,
    /// `potential: expr`, the potential energy V(q).
    Potential,
    /// `dissipation: expr`, the Rayleigh dissipation function R(q, q̇).
    Dissipation,
}

impl Section {
    /// Every section, in the order the documentation lists them.
    pub const ALL: [Section; 5] =
        [Section::Coordinates, Section::Parameters, Section::Kinetic, Section::Potential, Section::Dissipation];

    /// The keyword that introduces the section.
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            Section::Coordinates => "coordinates",
            Section::Parameters => "parameters",
            Section::Kinetic => "kinetic",
            Section::Potential => "potential",
            Section::Dissipation => "dissipation",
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
        matches!(self, Section::Coordinates | Section::Kinetic | Section::Potential)
    }

    /// What the section holds, for messages such as "missing section `kinetic` (the kinetic energy)".
    #[must_use]
    pub fn meaning(self) -> &'static str {
        match self {
            Section::Coordinates => "the generalized coordinates",
            Section::Parameters => "the parameters",
            Section::Kinetic => "the kinetic energy",
            Section::Potential => "the potential energy",
            Section::Dissipation => "the Rayleigh dissipation function",
        }
    }

    /// An example of the section, for help messages.
    #[must_use]
    pub fn example(self) -> &'static str {
        match self {
            Section::Coordinates => "coordinates: [theta],",
            Section::Parameters => "parameters: [m = 1.0, l = 1.0],",
            Section::Kinetic => "kinetic: m / 2.0 * (l * dot(theta)).powi(2),",
            Section::Potential => "potential: -m * g * l * cos(theta),",
            Section::Dissipation => "dissipation: b / 2.0 * dot(theta).powi(2),",
        }
    }
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}

/// A function of the expression language, called as `f(x)` or as a method `x.f()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Function {
    /// `sin(x)`.
    Sin,
    /// `cos(x)`.
    Cos,
    /// `tan(x)`.
    Tan,
    /// `exp(x)`.
    Exp,
    /// `ln(x)`, the natural logarithm.
    Ln,
    /// `sqrt(x)`.
    Sqrt,
    /// `powi(x, n)` or `x.powi(n)` with an integer literal `n`.
    Powi,
    /// `powf(x, y)` or `x.powf(y)`.
    Powf,
    /// `dot(x)`, the total time derivative.
    Dot,
}

impl Function {
    /// Every function.
    pub const ALL: [Function; 9] = [
        Function::Sin,
        Function::Cos,
        Function::Tan,
        Function::Exp,
        Function::Ln,
        Function::Sqrt,
        Function::Powi,
        Function::Powf,
        Function::Dot,
    ];

    /// The function's name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Tan => "tan",
            Function::Exp => "exp",
            Function::Ln => "ln",
            Function::Sqrt => "sqrt",
            Function::Powi => "powi",
            Function::Powf => "powf",
            Function::Dot => "dot",
        }
    }

    /// The function of a name.
    #[must_use]
    pub fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The number of arguments of the call form `f(a, ...)`.
    #[must_use]
    pub fn arity(self) -> usize {
        match self {
            Function::Powi | Function::Powf => 2,
            _ => 1,
        }
    }
}

/// Named mathematical constants usable in expressions.
pub const CONSTANTS: [(&str, f64); 2] = [("PI", std::f64::consts::PI), ("TAU", std::f64::consts::TAU)];

/// The list of supported functions for messages: "`sin`, `cos`, ...".
#[must_use]
pub fn function_list() -> String {
    Function::ALL.iter().map(|f| format!("`{}`", f.name())).collect::<Vec<_>>().join(", ")
}
