//! The value of a lowered expression: its normal form and the witnesses of what it depends on, shared by the
//! lowering ([`super::lower`]) and the scope that binds `let`s to such values ([`super::scope`]).

use proc_macro2::Span;

use super::tensor::Tensor;
use crate::symbolic::Series;

/// Where an expression first depends on a velocity.
#[derive(Clone, Debug)]
pub struct Witness {
    /// The `dot` token, or the name of the `let` binding that depends on a velocity.
    pub span: Span,
    /// The `let` binding through which the dependence comes, if any.
    pub via: Option<String>,
}

/// Where an expression first uses a function with a kink or a jump (`abs`, `signum`, `min`, `max`, `clamp`, an
/// `if`), which the energies must not contain.
#[derive(Clone, Debug)]
pub struct Kink {
    /// The function's token, or the name of the `let` binding that uses it.
    pub span: Span,
    /// The `let` binding through which the function comes, if any.
    pub via: Option<String>,
    /// The function, as written: `abs`, `if`.
    pub function: &'static str,
}

/// A lowered expression.
#[derive(Clone, Debug)]
pub struct Lowered {
    /// The expression in normal form.
    pub series: Series,
    /// Where it first depends on a velocity, if it does.
    pub velocity: Option<Witness>,
    /// Where it first depends on time `t`, if it does.
    pub time: Option<Witness>,
    /// Where it first depends on an input, if it does.
    pub input: Option<Witness>,
    /// Where it first depends on a coordinate, if it does.
    pub coordinate: Option<Witness>,
    /// Where it first uses a function with a kink or a jump, if it does.
    pub nonsmooth: Option<Kink>,
}

/// A lowered expression of any shape, a scalar, a vector or a matrix: the value of a `let` and of every
/// subexpression.
#[derive(Clone, Debug)]
pub struct Value {
    /// The entries in normal form.
    pub(crate) tensor: Tensor,
    /// Where it first depends on what.
    pub(crate) deps: Deps,
}

impl Value {
    /// The scalar value, `None` for a vector or matrix.
    pub(crate) fn to_scalar(&self) -> Option<Lowered> {
        Some(self.deps.clone().with(self.tensor.as_scalar()?.clone()))
    }

    /// Every entry.
    pub(crate) fn entries(&self) -> &[Series] {
        &self.tensor.entries
    }

    /// Where it first depends on a velocity, if it does.
    pub(crate) fn velocity(&self) -> Option<&Witness> {
        self.deps.velocity.as_ref()
    }
}

/// The witnesses of a lowered expression, without its value.
#[derive(Clone, Debug, Default)]
pub(crate) struct Deps {
    pub(crate) velocity: Option<Witness>,
    pub(crate) time: Option<Witness>,
    pub(crate) input: Option<Witness>,
    pub(crate) coordinate: Option<Witness>,
    pub(crate) nonsmooth: Option<Kink>,
}

impl Deps {
    /// The first witness of each kind, from `self` before `other`.
    pub(super) fn or(self, other: Deps) -> Deps {
        Deps {
            velocity: self.velocity.or(other.velocity),
            time: self.time.or(other.time),
            input: self.input.or(other.input),
            coordinate: self.coordinate.or(other.coordinate),
            nonsmooth: self.nonsmooth.or(other.nonsmooth),
        }
    }

    pub(super) fn with(self, series: Series) -> Lowered {
        Lowered {
            series,
            velocity: self.velocity,
            time: self.time,
            input: self.input,
            coordinate: self.coordinate,
            nonsmooth: self.nonsmooth,
        }
    }

    pub(super) fn holding(self, tensor: Tensor) -> Value {
        Value { tensor, deps: self }
    }
}
