//! What generated lane code needs of its lane type ([`Lanes`]): arithmetic, the tests of the scalar code's
//! branches and the lane forms of its selections and non-smooth functions, each lane computing what the `f64` code
//! computes, so that lanes agree with the scalar results bit for bit.

use core::fmt::Debug;
use core::ops::{Add, Div, Mul, Neg, Sub};

use nalgebra::{ComplexField, RealField};

use crate::lanes::mask::{LANES, Mask4};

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

    /// `f` applied to each lane of `self` and the same lane of `other`.
    #[inline(always)]
    #[must_use]
    fn zip(self, other: Self, f: impl Fn(f64, f64) -> f64) -> Self {
        let (a, b) = (self.to_array(), other.to_array());
        Self::from_array(core::array::from_fn(|l| f(a[l], b[l])))
    }

    /// Per lane, `if self > bound { then } else { otherwise }`: the selection of the scalar code (a piecewise `if`
    /// with `>`), the chosen lane's bits unchanged. A NaN `self` or `bound` selects `otherwise`, as `>` is false
    /// there. Both branches are computed before, as the scalar code computes them; the branch a lane does not
    /// select, NaN or not, has no effect on that lane.
    #[inline(always)]
    #[must_use]
    fn select_gt(self, bound: Self, then: Self, otherwise: Self) -> Self {
        let (d, b, t, o) = (self.to_array(), bound.to_array(), then.to_array(), otherwise.to_array());
        Self::from_array(core::array::from_fn(|l| if d[l] > b[l] { t[l] } else { o[l] }))
    }

    /// Per lane, `if self >= bound { then } else { otherwise }`, as [`select_gt`](Self::select_gt) for `>=`.
    #[inline(always)]
    #[must_use]
    fn select_ge(self, bound: Self, then: Self, otherwise: Self) -> Self {
        let (d, b, t, o) = (self.to_array(), bound.to_array(), then.to_array(), otherwise.to_array());
        Self::from_array(core::array::from_fn(|l| if d[l] >= b[l] { t[l] } else { o[l] }))
    }

    /// `ComplexField::abs` on each lane: the sign bit cleared, NaN included (`f64::abs`).
    #[inline(always)]
    #[must_use]
    fn abs_lanes(self) -> Self {
        self.map(ComplexField::abs)
    }

    /// `ComplexField::signum` on each lane: 1 for +0 and every positive value, −1 for −0 and every negative
    /// value, ±∞ included, and `f64::NAN` (the positive quiet NaN, whatever the operand's payload) for a NaN.
    #[inline(always)]
    #[must_use]
    fn signum_lanes(self) -> Self {
        self.map(ComplexField::signum)
    }

    /// `RealField::min` (`f64::min`) on each lane; see `LaneMath::min` for what it returns on NaN and ±0.
    #[inline(always)]
    #[must_use]
    fn min_lanes(self, other: Self) -> Self {
        self.zip(other, RealField::min)
    }

    /// `RealField::max` (`f64::max`) on each lane; see `LaneMath::max`.
    #[inline(always)]
    #[must_use]
    fn max_lanes(self, other: Self) -> Self {
        self.zip(other, RealField::max)
    }

    /// `RealField::clamp` on each lane: `lo` where `self < lo`, else `hi` where `self > hi`, else `self` (see
    /// `LaneMath::clamp`).
    #[inline(always)]
    #[must_use]
    fn clamp_lanes(self, lo: Self, hi: Self) -> Self {
        let (x, a, b) = (self.to_array(), lo.to_array(), hi.to_array());
        Self::from_array(core::array::from_fn(|l| RealField::clamp(x[l], a[l], b[l])))
    }
}

/// `value` in every lane of `L`: a constant of generated lane code, as `scalar::constant` is of the scalar code.
#[inline(always)]
#[must_use]
pub fn lanes_constant<L: Lanes>(value: f64) -> L {
    L::splat(value)
}

/// Per lane, whether every one of `values` is finite: the finiteness test of generated lane code.
#[inline(always)]
#[must_use]
pub fn lanes_all_finite<L: Lanes, const K: usize>(values: [L; K]) -> Mask4 {
    values.iter().fold(Mask4::ALL, |all, x| all & x.is_finite())
}
