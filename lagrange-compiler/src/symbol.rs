//! The keywords of the declaration language as typed constants: section names, functions and constants.

use std::fmt;

/// A section of a `lagrangian!` declaration, introduced by `name:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Section {
    /// `coordinates: [q1, q2]`, the generalized coordinates.
    Coordinates,
    /// `inputs: [u1, u2]`, the named inputs u; without it the inputs are one generalized force per coordinate.
    Inputs,
    /// `parameters: [m = 1.0, l]`, the named parameters, with optional defaults.
    Parameters,
    /// `kinetic: expr`, the kinetic energy T(q, q̇, t).
    Kinetic,
    /// `potential: expr`, the potential energy V(q, t).
    Potential,
    /// `dissipation: expr`, the Rayleigh dissipation function R(q, q̇, t).
    Dissipation,
    /// `forces: [Q1, Q2]`, one generalized force Q_i(q, q̇, t, u) per coordinate.
    Forces,
    /// `power: expr`, the power P = Q·q̇ of the applied forces, linear in q̇: Q_i = ∂P/∂q̇_i.
    Power,
    /// `constraints: [phi1, ...]`, holonomic constraints φ(q, t) = 0.
    Constraints,
    /// `velocity_constraints: [psi1, ...]`, Pfaffian constraints A(q, t) q̇ + b(q, t) = 0.
    VelocityConstraints,
    /// `baumgarte: expr`, the rate ω of Baumgarte's stabilisation of the constraints.
    Baumgarte,
}

impl Section {
    /// Every section, in the order the documentation lists them.
    pub const ALL: [Section; 11] = [
        Section::Coordinates,
        Section::Inputs,
        Section::Parameters,
        Section::Kinetic,
        Section::Potential,
        Section::Dissipation,
        Section::Forces,
        Section::Power,
        Section::Constraints,
        Section::VelocityConstraints,
        Section::Baumgarte,
    ];

    /// The keyword that introduces the section.
    #[must_use]
    pub fn keyword(self) -> &'static str {
        match self {
            Section::Coordinates => "coordinates",
            Section::Inputs => "inputs",
            Section::Parameters => "parameters",
            Section::Kinetic => "kinetic",
            Section::Potential => "potential",
            Section::Dissipation => "dissipation",
            Section::Forces => "forces",
            Section::Power => "power",
            Section::Constraints => "constraints",
            Section::VelocityConstraints => "velocity_constraints",
            Section::Baumgarte => "baumgarte",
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

    /// Whether the section's value is a list in brackets of expressions.
    #[must_use]
    pub fn is_expression_list(self) -> bool {
        matches!(self, Section::Forces | Section::Constraints | Section::VelocityConstraints)
    }

    /// What the section holds, for messages such as "missing section `kinetic` (the kinetic energy)".
    #[must_use]
    pub fn meaning(self) -> &'static str {
        match self {
            Section::Coordinates => "the generalized coordinates",
            Section::Inputs => "the inputs",
            Section::Parameters => "the parameters",
            Section::Kinetic => "the kinetic energy",
            Section::Potential => "the potential energy",
            Section::Dissipation => "the Rayleigh dissipation function",
            Section::Forces => "the generalized forces",
            Section::Power => "the power of the applied forces",
            Section::Constraints => "the holonomic constraints",
            Section::VelocityConstraints => "the velocity constraints",
            Section::Baumgarte => "the Baumgarte stabilisation rate",
        }
    }

    /// An example of the section, for help messages.
    #[must_use]
    pub fn example(self) -> &'static str {
        match self {
            Section::Coordinates => "coordinates: [theta],",
            Section::Inputs => "inputs: [torque],",
            Section::Parameters => "parameters: [m = 1.0, l = 1.0],",
            Section::Kinetic => "kinetic: m / 2.0 * (l * dot(theta)).powi(2),",
            Section::Potential => "potential: -m * g * l * cos(theta),",
            Section::Dissipation => "dissipation: b / 2.0 * dot(theta).powi(2),",
            Section::Forces => "forces: [torque],",
            Section::Power => "power: torque * dot(theta),",
            Section::Constraints => "constraints: [x.powi(2) + y.powi(2) - l.powi(2)],",
            Section::VelocityConstraints => "velocity_constraints: [dot(x) * sin(theta) - dot(y) * cos(theta)],",
            Section::Baumgarte => "baumgarte: 10.0,",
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
