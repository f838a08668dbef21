//! The functions generated code calls, on one `f64` or on four lanes: each lane computes what the `f64` code
//! computes, with the same function, so lanes agree with the scalar results bit for bit.

use nalgebra::{ComplexField, RealField};

use crate::lanes::f64x4::{F64x4, Mask4};
use crate::scalar;

/// A value that generated lane code can widen to four lanes: an `f64` (a parameter, a constant or what depends on
/// them only, computed once per call) or an [`F64x4`].
pub trait IntoLanes: Copy {
    /// The value in four lanes: an `f64` in every lane, an [`F64x4`] itself.
    fn lanes(self) -> F64x4;
}

impl IntoLanes for f64 {
    #[inline(always)]
    fn lanes(self) -> F64x4 {
        F64x4::splat(self)
    }
}

impl IntoLanes for F64x4 {
    #[inline(always)]
    fn lanes(self) -> F64x4 {
        self
    }
}

/// One unary function of [`LaneMath`]: for `f64` the function `$f64`, for lanes the same on each lane.
macro_rules! unary {
    ($($(#[$doc:meta])* $name:ident => $f64:path;)*) => {
        $($(#[$doc])* fn $name(self) -> Self;)*
    };
}

/// The scalar functions of generated code, which calls them as `nalgebra`'s `ComplexField` and `RealField`
/// methods and the runtime's [`scalar::sin_cos`] family on `f64`; its lane code calls the methods of the same names
/// here. On `f64` each is the very function the scalar code calls; on [`F64x4`] it is that function on each lane.
///
/// A function of two or three arguments returns lanes, whatever its arguments are.
pub trait LaneMath: IntoLanes {
    unary! {
        /// `ComplexField::sin`.
        sin => ComplexField::sin;
        /// `ComplexField::cos`.
        cos => ComplexField::cos;
        /// `ComplexField::tan`.
        tan => ComplexField::tan;
        /// `ComplexField::exp`.
        exp => ComplexField::exp;
        /// `ComplexField::ln`.
        ln => ComplexField::ln;
        /// `ComplexField::sqrt`.
        sqrt => ComplexField::sqrt;
        /// `ComplexField::abs`.
        abs => ComplexField::abs;
        /// `ComplexField::signum`.
        signum => ComplexField::signum;
        /// `ComplexField::asin`.
        asin => ComplexField::asin;
        /// `ComplexField::acos`.
        acos => ComplexField::acos;
        /// The runtime's [`scalar::sin`] (libm's kernel).
        runtime_sin => scalar::sin;
        /// The runtime's [`scalar::cos`] (libm's kernel).
        runtime_cos => scalar::cos;
    }

    /// `ComplexField::powi`.
    fn powi(self, n: i32) -> Self;

    /// `ComplexField::sin_cos`.
    fn sin_cos(self) -> (Self, Self);

    /// The runtime's [`scalar::sin_cos`] (libm's `sincos`).
    fn runtime_sin_cos(self) -> (Self, Self);

    /// `ComplexField::powf`, lane by lane.
    #[inline(always)]
    fn powf(self, b: impl IntoLanes) -> F64x4 {
        self.lanes().zip(b.lanes(), ComplexField::powf)
    }

    /// `RealField::atan2` of `self` over `x`, lane by lane.
    #[inline(always)]
    fn atan2(self, x: impl IntoLanes) -> F64x4 {
        self.lanes().zip(x.lanes(), RealField::atan2)
    }

    /// `RealField::min`, lane by lane.
    #[inline(always)]
    fn min(self, b: impl IntoLanes) -> F64x4 {
        self.lanes().zip(b.lanes(), RealField::min)
    }

    /// `RealField::max`, lane by lane.
    #[inline(always)]
    fn max(self, b: impl IntoLanes) -> F64x4 {
        self.lanes().zip(b.lanes(), RealField::max)
    }

    /// `RealField::clamp`, lane by lane.
    #[inline(always)]
    fn clamp(self, lo: impl IntoLanes, hi: impl IntoLanes) -> F64x4 {
        let (x, lo, hi) = (self.lanes().0, lo.lanes().0, hi.lanes().0);
        F64x4(core::array::from_fn(|l| RealField::clamp(x[l], lo[l], hi[l])))
    }
}

/// The unary functions of [`LaneMath`] for `f64` (the function itself) or for [`F64x4`] (on each lane).
macro_rules! unary_impl {
    (f64: $($name:ident => $f:path;)*) => {
        $(#[inline(always)] fn $name(self) -> f64 { $f(self) })*
    };
    (lanes: $($name:ident => $f:path;)*) => {
        $(#[inline(always)] fn $name(self) -> F64x4 { self.map($f) })*
    };
}

/// Both implementations share this list of unary functions.
macro_rules! with_unary_functions {
    ($kind:ident) => {
        unary_impl! {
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

impl LaneMath for F64x4 {
    with_unary_functions!(lanes);

    #[inline(always)]
    fn powi(self, n: i32) -> F64x4 {
        self.map(|x| ComplexField::powi(x, n))
    }

    #[inline(always)]
    fn sin_cos(self) -> (F64x4, F64x4) {
        let pairs = self.0.map(ComplexField::sin_cos);
        (F64x4(pairs.map(|p| p.0)), F64x4(pairs.map(|p| p.1)))
    }

    #[inline(always)]
    fn runtime_sin_cos(self) -> (F64x4, F64x4) {
        let pairs = self.0.map(scalar::sin_cos);
        (F64x4(pairs.map(|p| p.0)), F64x4(pairs.map(|p| p.1)))
    }
}

/// Per lane, whether `a > b`: the pivot test of generated lane code, NaN failing it as in the scalar code.
#[inline(always)]
#[must_use]
pub fn lanes_gt(a: impl IntoLanes, b: impl IntoLanes) -> Mask4 {
    a.lanes().gt(b.lanes())
}

/// Per lane, whether every one of `values` is finite: the finiteness test of generated lane code.
#[inline(always)]
#[must_use]
pub fn lanes_all_finite<const K: usize>(values: [F64x4; K]) -> Mask4 {
    values.iter().fold(Mask4::ALL, |all, x| all & x.is_finite())
}
