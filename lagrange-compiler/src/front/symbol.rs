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
    /// `abs(x)`, the absolute value.
    Abs,
    /// `signum(x)`, the sign as Rust's `f64::signum` gives it.
    Signum,
    /// `min(x, y)` or `x.min(y)`.
    Min,
    /// `max(x, y)` or `x.max(y)`.
    Max,
    /// `clamp(x, lo, hi)` or `x.clamp(lo, hi)`.
    Clamp,
    /// `atan2(y, x)` or `y.atan2(x)`, the angle of the point (x, y).
    Atan2,
    /// `asin(x)`, the arcsine.
    Asin,
    /// `acos(x)`, the arccosine.
    Acos,
    /// `powi(x, n)` or `x.powi(n)` with an integer literal `n`.
    Powi,
    /// `powf(x, y)` or `x.powf(y)`.
    Powf,
    /// `dot(x)`, the total time derivative.
    Dot,
}

impl Function {
    /// Every function.
    pub(crate) const ALL: [Function; 20] = [
        Function::Sin,
        Function::Cos,
        Function::Tan,
        Function::Exp,
        Function::Ln,
        Function::Sqrt,
        Function::Sinh,
        Function::Cosh,
        Function::Tanh,
        Function::Abs,
        Function::Signum,
        Function::Min,
        Function::Max,
        Function::Clamp,
        Function::Atan2,
        Function::Asin,
        Function::Acos,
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
            Function::Abs => "abs",
            Function::Signum => "signum",
            Function::Min => "min",
            Function::Max => "max",
            Function::Clamp => "clamp",
            Function::Atan2 => "atan2",
            Function::Asin => "asin",
            Function::Acos => "acos",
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
            Function::Powi | Function::Powf | Function::Min | Function::Max | Function::Atan2 => 2,
            Function::Clamp => 3,
            _ => 1,
        }
    }

    /// Whether the function is lowered by [`super::nonsmooth`]: the functions with a kink or a jump and the
    /// inverse trigonometric ones.
    #[must_use]
    pub(crate) fn is_nonsmooth_family(self) -> bool {
        matches!(
            self,
            Function::Abs
                | Function::Signum
                | Function::Min
                | Function::Max
                | Function::Clamp
                | Function::Atan2
                | Function::Asin
                | Function::Acos
        )
    }
}

/// Named mathematical constants usable in expressions.
pub(crate) const CONSTANTS: [(&str, f64); 2] = [("PI", std::f64::consts::PI), ("TAU", std::f64::consts::TAU)];

/// The list of supported functions for messages: "`sin`, `cos`, ...".
#[must_use]
pub(crate) fn function_list() -> String {
    Function::ALL.iter().map(|f| format!("`{}`", f.name())).collect::<Vec<_>>().join(", ")
}
