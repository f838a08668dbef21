//! What generated lane code needs of its lane type ([`Lanes`]) and the functions it calls, on one `f64`
//! or on four lanes: each lane computes what the `f64` code computes, with the same function, so that lanes agree
//! with the scalar results bit for bit.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::ComplexField;

use crate::lanes::mask::{LANES, Mask4};
use crate::scalar;

/// Four `f64` lanes, as generated lane code computes with them: arithmetic lane by lane, with itself and with an
/// `f64` on the right, and the per-lane tests of the scalar code's branches.
///
/// Each operation is the IEEE operation of `f64` on each lane, so lane `l` of a result is bit for bit the `f64`
/// result of lane `l` of its operands. [`F64x4`](crate::lanes::F64x4) is the portable implementation; the batch
/// rollout has one on AVX registers of its own, which it uses where the CPU has AVX2.
pub trait Lanes:
    Copy
    + Debug
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// `value` in every lane.
    fn splat(value: f64) -> Self;

    /// The lanes from an array, lane `l` from `values[l]`.
    fn from_array(values: [f64; LANES]) -> Self;

    /// The lanes as an array.
    fn to_array(self) -> [f64; LANES];

    /// Per lane, whether `self > other`; NaN compares as unordered, so false.
    fn gt(self, other: Self) -> Mask4;

    /// Per lane, whether the value is neither NaN nor infinite.
    fn is_finite(self) -> Mask4;

    /// `f` applied to each lane.
    #[inline(always)]
    #[must_use]
    fn map(self, f: impl Fn(f64) -> f64) -> Self {
        Self::from_array(self.to_array().map(f))
    }
}

/// `value` in every lane of `L`: a constant of generated lane code, as `scalar::constant` is of the scalar code.
#[inline(always)]
#[must_use]
pub fn lanes_constant<L: Lanes>(value: f64) -> L {
    L::splat(value)
}

/// The unary functions of [`LaneMath`] for `f64` (`f64:`, the function itself) or for lanes (`lanes:`, on each).
macro_rules! unary {
    (f64: $($name:ident => $f:path;)*) => {
        $(#[inline(always)] fn $name(self) -> f64 { $f(self) })*
    };
    (lanes: $($name:ident => $f:path;)*) => {
        $(#[inline(always)] fn $name(self) -> L { self.map($f) })*
    };
}

/// Both implementations share this list of unary functions.
macro_rules! with_unary_functions {
    ($kind:ident) => {
        unary! {
            $kind:
            sin => ComplexField::sin;
            cos => ComplexField::cos;
            tan => ComplexField::tan;
            exp => ComplexField::exp;
            ln => ComplexField::ln;
            sqrt => ComplexField::sqrt;
            abs => ComplexField::abs;
            signum => ComplexField::signum;
            asin => ComplexField::asin;
            acos => ComplexField::acos;
            runtime_sin => scalar::sin;
            runtime_cos => scalar::cos;
        }
    };
}

/// The scalar functions of generated code, which calls them as `nalgebra`'s `ComplexField` methods and the
/// runtime's [`scalar::sin_cos`] family on `f64`; its lane code calls the methods of the same names here. On `f64`
/// each is the very function the scalar code calls; on [`Lanes`] it is that function on each lane.
pub trait LaneMath: Copy {
    /// `ComplexField::sin`.
    fn sin(self) -> Self;
    /// `ComplexField::cos`.
    fn cos(self) -> Self;
    /// `ComplexField::tan`.
    fn tan(self) -> Self;
    /// `ComplexField::exp`.
    fn exp(self) -> Self;
    /// `ComplexField::ln`.
    fn ln(self) -> Self;
    /// `ComplexField::sqrt`.
    fn sqrt(self) -> Self;
    /// `ComplexField::abs`.
    fn abs(self) -> Self;
    /// `ComplexField::signum`.
    fn signum(self) -> Self;
    /// `ComplexField::asin`.
    fn asin(self) -> Self;
    /// `ComplexField::acos`.
    fn acos(self) -> Self;
    /// The runtime's [`scalar::sin`] (libm's kernel).
    fn runtime_sin(self) -> Self;
    /// The runtime's [`scalar::cos`] (libm's kernel).
    fn runtime_cos(self) -> Self;
    /// `ComplexField::powi`.
    fn powi(self, n: i32) -> Self;
    /// `ComplexField::sin_cos`.
    fn sin_cos(self) -> (Self, Self);
    /// The runtime's [`scalar::sin_cos`] (libm's `sincos`).
    fn runtime_sin_cos(self) -> (Self, Self);
}

impl LaneMath for f64 {
    with_unary_functions!(f64);

    #[inline(always)]
    fn powi(self, n: i32) -> f64 {
        ComplexField::powi(self, n)
    }

    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        ComplexField::sin_cos(self)
    }

    #[inline(always)]
    fn runtime_sin_cos(self) -> (f64, f64) {
        scalar::sin_cos(self)
    }
}

impl<L: Lanes> LaneMath for L {
    with_unary_functions!(lanes);

    #[inline(always)]
    fn powi(self, n: i32) -> L {
        self.map(|x| ComplexField::powi(x, n))
    }

    #[inline(always)]
    fn sin_cos(self) -> (L, L) {
        let pairs = self.to_array().map(ComplexField::sin_cos);
        (L::from_array(pairs.map(|p| p.0)), L::from_array(pairs.map(|p| p.1)))
    }

    #[inline(always)]
    fn runtime_sin_cos(self) -> (L, L) {
        let pairs = self.to_array().map(scalar::sin_cos);
        (L::from_array(pairs.map(|p| p.0)), L::from_array(pairs.map(|p| p.1)))
    }
}

/// Per lane, whether every one of `values` is finite: the finiteness test of generated lane code.
#[inline(always)]
#[must_use]
pub fn lanes_all_finite<L: Lanes, const K: usize>(values: [L; K]) -> Mask4 {
    values.iter().fold(Mask4::ALL, |all, x| all & x.is_finite())
}
