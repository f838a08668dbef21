//! Four `f64` lanes in one AVX register, for the code the batch rollout compiles for AVX2 and chooses at run time.
//!
//! The portable [`F64x4`](crate::lanes::F64x4) is an array, which LLVM splits into four scalars and vectorizes
//! back only in part across a long function (the Panda's lane forward dynamics compiled for AVX2 kept 1 786 scalar
//! multiplications beside 1 285 packed ones, and shuffles between them). [`F64x4Avx`] is the register type itself,
//! `__m256d`, whose operations are AVX instructions, so nothing is left to the vectorizer.
//!
//! # Safety
//!
//! The AVX intrinsics are unsafe to call where the compiler cannot see that the CPU has AVX, and this file's
//! operations are such places; hence its `#![allow(unsafe_code)]`, the runtime's only one besides the two calls
//! of functions compiled for AVX2 in `batch/lanes.rs`. The invariant that makes every call sound: **a value of [`F64x4Avx`] exists only on a CPU
//! with AVX2 and FMA**. The type is private to the runtime; its values are made only by [`Lanes::splat`] and
//! [`Lanes::from_array`], which the runtime calls (directly, or through generated code generic over the lane type)
//! only inside `forward_dynamics_lanes_avx2`, a function it calls after `is_x86_feature_detected!` found both
//! features. A CPU's features do not change while a process runs, so every operation on an existing value is sound.
#![allow(unsafe_code)]

use core::arch::x86_64::{
    __m256d, _CMP_GE_OQ, _CMP_GT_OQ, _CMP_LT_OQ, _CMP_UNORD_Q, _mm256_add_pd, _mm256_and_pd, _mm256_andnot_pd,
    _mm256_blendv_pd, _mm256_cmp_pd, _mm256_div_pd, _mm256_loadu_pd, _mm256_movemask_pd, _mm256_mul_pd, _mm256_or_pd,
    _mm256_set1_pd, _mm256_storeu_pd, _mm256_sub_pd, _mm256_xor_pd,
};
use core::ops::{Add, Div, Mul, Neg, Sub};

use crate::lanes::mask::{LANES, Mask4};
use crate::lanes::math::Lanes;

/// Four `f64` lanes in one AVX register; see the [module](self) documentation for the invariant.
#[derive(Clone, Copy, Debug)]
#[repr(transparent)]
pub(crate) struct F64x4Avx(__m256d);

/// One operator of [`F64x4Avx`] with itself and with an `f64` on either side, by the AVX instruction `$avx`.
macro_rules! binary {
    ($Trait:ident, $method:ident, $avx:ident) => {
        impl $Trait for F64x4Avx {
            type Output = F64x4Avx;
            #[inline(always)]
            fn $method(self, other: F64x4Avx) -> F64x4Avx {
                // SAFETY: both operands exist, so the CPU has AVX (the module's invariant).
                F64x4Avx(unsafe { $avx(self.0, other.0) })
            }
        }
        impl $Trait<f64> for F64x4Avx {
            type Output = F64x4Avx;
            #[inline(always)]
            fn $method(self, other: f64) -> F64x4Avx {
                self.$method(F64x4Avx::splat(other))
            }
        }
        impl $Trait<F64x4Avx> for f64 {
            type Output = F64x4Avx;
            #[inline(always)]
            fn $method(self, other: F64x4Avx) -> F64x4Avx {
                F64x4Avx::splat(self).$method(other)
            }
        }
    };
}

binary!(Add, add, _mm256_add_pd);
binary!(Sub, sub, _mm256_sub_pd);
binary!(Mul, mul, _mm256_mul_pd);
binary!(Div, div, _mm256_div_pd);

impl Neg for F64x4Avx {
    type Output = F64x4Avx;
    #[inline(always)]
    fn neg(self) -> F64x4Avx {
        // The sign bit flipped, as `-x` does for `f64`, NaN included.
        // SAFETY: the operand exists, so the CPU has AVX (the module's invariant).
        F64x4Avx(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
    }
}

impl F64x4Avx {
    /// `value` in every lane.
    #[inline(always)]
    fn splat(value: f64) -> F64x4Avx {
        // SAFETY: only the runtime's AVX2 path makes lanes of this type (the module's invariant).
        F64x4Avx(unsafe { _mm256_set1_pd(value) })
    }

    /// The lanes whose comparison mask `bits` (bit `l` for lane `l`) sets.
    #[inline(always)]
    fn mask(bits: i32) -> Mask4 {
        Mask4(core::array::from_fn(|l| bits & (1 << l) != 0))
    }
}

impl Lanes for F64x4Avx {
    #[inline(always)]
    fn splat(value: f64) -> F64x4Avx {
        F64x4Avx::splat(value)
    }

    #[inline(always)]
    fn from_array(values: [f64; LANES]) -> F64x4Avx {
        // SAFETY: only the runtime's AVX2 path makes lanes of this type (the module's invariant); the load reads
        // the four values of the array the reference points at.
        F64x4Avx(unsafe { _mm256_loadu_pd(values.as_ptr()) })
    }

    #[inline(always)]
    fn to_array(self) -> [f64; LANES] {
        let mut values = [0.0; LANES];
        // SAFETY: the operand exists, so the CPU has AVX (the module's invariant); the store writes the four
        // values of the local array.
        unsafe { _mm256_storeu_pd(values.as_mut_ptr(), self.0) };
        values
    }

    #[inline(always)]
    fn gt(self, other: F64x4Avx) -> Mask4 {
        // Ordered and quiet: false where either lane is NaN, as `>` on `f64`.
        // SAFETY: both operands exist, so the CPU has AVX (the module's invariant).
        F64x4Avx::mask(unsafe { _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_GT_OQ>(self.0, other.0)) })
    }

    #[inline(always)]
    fn is_finite(self) -> Mask4 {
        // |x| < ∞, ordered: false for ±∞ and for NaN, as `f64::is_finite`. The sign bit is cleared for |x|.
        // SAFETY: the operand exists, so the CPU has AVX (the module's invariant).
        let bits = unsafe {
            let magnitude = _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0);
            _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_LT_OQ>(magnitude, _mm256_set1_pd(f64::INFINITY)))
        };
        F64x4Avx::mask(bits)
    }

    #[inline(always)]
    fn select_gt(self, bound: F64x4Avx, then: F64x4Avx, otherwise: F64x4Avx) -> F64x4Avx {
        // Ordered and quiet: false where either is NaN, so `otherwise` there, as the scalar `if` chooses.
        // SAFETY: the operands exist, so the CPU has AVX (the module's invariant).
        F64x4Avx(unsafe { _mm256_blendv_pd(otherwise.0, then.0, _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, bound.0)) })
    }

    #[inline(always)]
    fn select_ge(self, bound: F64x4Avx, then: F64x4Avx, otherwise: F64x4Avx) -> F64x4Avx {
        // SAFETY: the operands exist, so the CPU has AVX (the module's invariant).
        F64x4Avx(unsafe { _mm256_blendv_pd(otherwise.0, then.0, _mm256_cmp_pd::<_CMP_GE_OQ>(self.0, bound.0)) })
    }

    #[inline(always)]
    fn abs_lanes(self) -> F64x4Avx {
        // The sign bit cleared, as `f64::abs` does, NaN included.
        // SAFETY: the operand exists, so the CPU has AVX (the module's invariant).
        F64x4Avx(unsafe { _mm256_andnot_pd(_mm256_set1_pd(-0.0), self.0) })
    }

    #[inline(always)]
    fn signum_lanes(self) -> F64x4Avx {
        // 1 with the operand's sign bit (`1.0_f64.copysign(x)`), and `f64::NAN` where the operand is NaN, as
        // `f64::signum`.
        // SAFETY: the operand exists, so the CPU has AVX (the module's invariant).
        F64x4Avx(unsafe {
            let sign = _mm256_and_pd(_mm256_set1_pd(-0.0), self.0);
            let one = _mm256_or_pd(sign, _mm256_set1_pd(1.0));
            _mm256_blendv_pd(one, _mm256_set1_pd(f64::NAN), _mm256_cmp_pd::<_CMP_UNORD_Q>(self.0, self.0))
        })
    }

    #[inline(always)]
    fn clamp_lanes(self, lo: F64x4Avx, hi: F64x4Avx) -> F64x4Avx {
        // `if x < lo { lo } else if x > hi { hi } else { x }`: `hi` where x > hi, then `lo` over it where x < lo,
        // both comparisons ordered (false with a NaN), as simba's `RealField::clamp`.
        // SAFETY: the operands exist, so the CPU has AVX (the module's invariant).
        F64x4Avx(unsafe {
            let above = _mm256_blendv_pd(self.0, hi.0, _mm256_cmp_pd::<_CMP_GT_OQ>(self.0, hi.0));
            _mm256_blendv_pd(above, lo.0, _mm256_cmp_pd::<_CMP_LT_OQ>(self.0, lo.0))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::F64x4Avx;
    use crate::lanes::{LANES, Lanes};

    /// Values where the AVX instructions could part from `f64`'s operators: NaN, the infinities, both zeros, a
    /// subnormal, the extremes.
    const SPECIAL: [f64; 12] = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        0.0,
        -0.0,
        5e-324,
        f64::MAX,
        f64::MIN_POSITIVE,
        1e300,
        -3.7,
        1.0,
        0.1,
    ];

    /// The functions of `LaneMath` and the selections on AVX registers, against `f64`'s on edge values.
    #[test]
    fn every_function_is_the_f64_function_on_each_lane() {
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            crate::lanes::functions::check_against_f64::<F64x4Avx>();
        }
    }

    /// The lanes' `sincos` on AVX registers against libm's.
    #[test]
    fn the_sin_cos_is_libms_bit_for_bit() {
        if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
            crate::lanes::trig::check_against_libm::<F64x4Avx>(&crate::lanes::trig::test_values());
        }
    }

    /// Every operation lane by lane against `f64`'s, bit for bit, on every pair of special values; on a CPU
    /// without AVX2 the type cannot exist and there is nothing to test.
    #[test]
    fn every_operation_is_the_f64_operation_on_each_lane() {
        if !(std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")) {
            return;
        }
        for chunk in SPECIAL.chunks(LANES) {
            let a: [f64; LANES] = core::array::from_fn(|l| chunk[l % chunk.len()]);
            for &y in &SPECIAL {
                let b: [f64; LANES] = core::array::from_fn(|l| SPECIAL[(l * 5 + y.to_bits() as usize) % SPECIAL.len()]);
                let (x, z) = (F64x4Avx::from_array(a), F64x4Avx::from_array(b));
                let bits = |v: [f64; LANES]| v.map(f64::to_bits);
                let each = |f: fn(f64, f64) -> f64| bits(core::array::from_fn(|l| f(a[l], b[l])));
                assert_eq!(bits((x + z).to_array()), each(|p, q| p + q), "{a:?} + {b:?}");
                assert_eq!(bits((x - z).to_array()), each(|p, q| p - q), "{a:?} - {b:?}");
                assert_eq!(bits((x * z).to_array()), each(|p, q| p * q), "{a:?} * {b:?}");
                assert_eq!(bits((x / z).to_array()), each(|p, q| p / q), "{a:?} / {b:?}");
                assert_eq!(bits((x * y).to_array()), bits(a.map(|p| p * y)), "{a:?} * {y}");
                assert_eq!(bits((y - x).to_array()), bits(a.map(|p| y - p)), "{y} - {a:?}");
                assert_eq!(bits((-x).to_array()), bits(a.map(|p| -p)), "-{a:?}");
                assert_eq!(x.gt(z).0, core::array::from_fn(|l| a[l] > b[l]), "{a:?} > {b:?}");
                assert_eq!(x.is_finite().0, a.map(f64::is_finite), "{a:?}");
            }
        }
    }
}
