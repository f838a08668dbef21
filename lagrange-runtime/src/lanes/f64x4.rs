//! Four `f64` lanes in an array: the portable arithmetic of generated lane code, lane by lane.

use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::lanes::mask::{LANES, Mask4};
use crate::lanes::math::Lanes;

/// Four `f64` values computed together: every operation acts on each lane alone, with the same IEEE operation as
/// on one `f64`, so lane `l` of a result is bit for bit the `f64` result of lane `l` of the operands.
///
/// This is the portable implementation of [`Lanes`]: a plain array aligned to 32 bytes, each operation four scalar
/// operations, which LLVM's vectorizer packs into vector instructions only in part across a long function (see
/// `lanes/avx.rs` for the rollout's AVX register type). No fused multiply-add is formed: Rust does not contract
/// `a * b + c`, so the lanes keep the rounding of the scalar code.
///
/// Arithmetic with an `f64` on either side applies it to every lane.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct F64x4(pub [f64; LANES]);

impl F64x4 {
    /// `value` in every lane.
    #[inline(always)]
    #[must_use]
    pub const fn splat(value: f64) -> F64x4 {
        F64x4([value; LANES])
    }

    /// Lane `l`; panics when `l` is not below [`LANES`], as indexing an array does.
    #[inline(always)]
    #[must_use]
    pub const fn lane(self, l: usize) -> f64 {
        self.0[l]
    }
}

impl Lanes for F64x4 {
    #[inline(always)]
    fn splat(value: f64) -> F64x4 {
        F64x4::splat(value)
    }

    #[inline(always)]
    fn from_array(values: [f64; LANES]) -> F64x4 {
        F64x4(values)
    }

    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        self.0
    }

    #[inline(always)]
    fn gt(self, other: F64x4) -> Mask4 {
        let ([a, b, c, d], [e, g, h, i]) = (self.0, other.0);
        Mask4([a > e, b > g, c > h, d > i])
    }

    #[inline(always)]
    fn is_finite(self) -> Mask4 {
        let [a, b, c, d] = self.0;
        Mask4([a.is_finite(), b.is_finite(), c.is_finite(), d.is_finite()])
    }
}

impl From<f64> for F64x4 {
    #[inline(always)]
    fn from(value: f64) -> F64x4 {
        F64x4::splat(value)
    }
}

/// One operator of [`F64x4`] with itself and with an `f64` on either side.
macro_rules! binary {
    ($Trait:ident, $method:ident, $op:tt) => {
        impl $Trait for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, other: F64x4) -> F64x4 {
                let ([a, b, c, d], [e, g, h, i]) = (self.0, other.0);
                F64x4([a $op e, b $op g, c $op h, d $op i])
            }
        }
        impl $Trait<f64> for F64x4 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, other: f64) -> F64x4 {
                let [a, b, c, d] = self.0;
                F64x4([a $op other, b $op other, c $op other, d $op other])
            }
        }
        impl $Trait<F64x4> for f64 {
            type Output = F64x4;
            #[inline(always)]
            fn $method(self, other: F64x4) -> F64x4 {
                let [e, g, h, i] = other.0;
                F64x4([self $op e, self $op g, self $op h, self $op i])
            }
        }
    };
}

binary!(Add, add, +);
binary!(Sub, sub, -);
binary!(Mul, mul, *);
binary!(Div, div, /);

impl Neg for F64x4 {
    type Output = F64x4;
    #[inline(always)]
    fn neg(self) -> F64x4 {
        let [a, b, c, d] = self.0;
        F64x4([-a, -b, -c, -d])
    }
}
