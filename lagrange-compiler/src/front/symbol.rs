//! The functions and constants of the expression language every declaration macro shares, as typed constants.

/// A function of the expression language, called as `f(x)` or as a method `x.f()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Function {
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
    /// `sinh(x)`, (eˣ − e⁻ˣ)/2.
    Sinh,
    /// `cosh(x)`, (eˣ + e⁻ˣ)/2.
    Cosh,
    /// `tanh(x)`, sinh x / cosh x.
    Tanh,
    /// `powi(x, n)` or `x.powi(n)` with an integer literal `n`.
    Powi,
    /// `powf(x, y)` or `x.powf(y)`.
    Powf,
    /// `dot(x)`, the total time derivative.
    Dot,
}

impl Function {
    /// Every function.
    pub(crate) const ALL: [Function; 12] = [
        Function::Sin,
        Function::Cos,
        Function::Tan,
        Function::Exp,
        Function::Ln,
        Function::Sqrt,
        Function::Sinh,
        Function::Cosh,
        Function::Tanh,
        Function::Powi,
        Function::Powf,
        Function::Dot,
    ];

    /// The function's name.
    #[must_use]
    pub(crate) fn name(self) -> &'static str {
        match self {
            Function::Sin => "sin",
            Function::Cos => "cos",
            Function::Tan => "tan",
            Function::Exp => "exp",
            Function::Ln => "ln",
            Function::Sqrt => "sqrt",
            Function::Sinh => "sinh",
            Function::Cosh => "cosh",
            Function::Tanh => "tanh",
            Function::Powi => "powi",
            Function::Powf => "powf",
            Function::Dot => "dot",
        }
    }

    /// The function of a name.
    #[must_use]
    pub(crate) fn from_name(name: &str) -> Option<Function> {
        Function::ALL.into_iter().find(|f| f.name() == name)
    }

    /// The number of arguments of the call form `f(a, ...)`.
    #[must_use]
    pub(crate) fn arity(self) -> usize {
        match self {
            Function::Powi | Function::Powf => 2,
            _ => 1,
        }
    }
}

/// Named mathematical constants usable in expressions.
pub(crate) const CONSTANTS: [(&str, f64); 2] = [("PI", std::f64::consts::PI), ("TAU", std::f64::consts::TAU)];

/// The list of supported functions for messages: "`sin`, `cos`, ...".
#[must_use]
pub(crate) fn function_list() -> String {
    Function::ALL.iter().map(|f| format!("`{}`", f.name())).collect::<Vec<_>>().join(", ")
}
