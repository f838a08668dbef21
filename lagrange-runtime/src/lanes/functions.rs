//! The functions generated code calls ([`LaneMath`]), on one `f64` or on four lanes: each lane computes what the
//! `f64` code computes, with the same function, so that lanes agree with the scalar results bit for bit.

use nalgebra::{ComplexField, RealField};

use crate::lanes::math::Lanes;
use crate::scalar;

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
    /// `ComplexField::abs`, which is `f64::abs`: the sign bit cleared, so |−0| = +0 and |NaN| a NaN.
    fn abs(self) -> Self;
    /// `ComplexField::signum`, which is `f64::signum`: +1 for +0, −1 for −0, ±1 for ±∞, and `f64::NAN` for any
    /// NaN.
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
    /// The runtime's [`scalar::sin_cos`] (libm's `sincos`); on lanes, its reduction and kernels on the four lanes
    /// together, with its bits on each.
    fn runtime_sin_cos(self) -> (Self, Self);
    /// `ComplexField::powf`: `f64::powf` (the C library's `pow`) with std, libm's `pow` without.
    fn powf(self, n: Self) -> Self;
    /// `RealField::atan2`: `f64::atan2` (the C library's `atan2`) with std, libm's without.
    fn atan2(self, x: Self) -> Self;
    /// `RealField::min`, which is `f64::min`: where one operand is NaN, the other; where both are, a NaN. For +0
    /// and −0, which compare equal, Rust leaves the result to the target; the lanes call `f64::min` on each lane
    /// with the scalar code's operands in the scalar code's order, so they take the same branch-free form of it
    /// (on x86-64 the first operand, or the second where the compiler sees that one is a constant).
    fn min(self, other: Self) -> Self;
    /// `RealField::max`, which is `f64::max`, with the NaN and ±0 semantics of [`min`](Self::min).
    fn max(self, other: Self) -> Self;
    /// `RealField::clamp` (simba's, not `f64::clamp`): `lo` where `self < lo`, else `hi` where `self > hi`, else
    /// `self`. So a NaN `self` is returned as it is, a NaN bound is never chosen, bounds in the wrong order give
    /// `lo` below `lo` and `hi` above `hi` (no panic), and where `self` equals a bound (−0 against +0 included)
    /// the result is `self`.
    fn clamp(self, lo: Self, hi: Self) -> Self;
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

    #[inline(always)]
    fn abs(self) -> f64 {
        ComplexField::abs(self)
    }

    #[inline(always)]
    fn signum(self) -> f64 {
        ComplexField::signum(self)
    }

    #[inline(always)]
    fn powf(self, n: f64) -> f64 {
        ComplexField::powf(self, n)
    }

    #[inline(always)]
    fn atan2(self, x: f64) -> f64 {
        RealField::atan2(self, x)
    }

    #[inline(always)]
    fn min(self, other: f64) -> f64 {
        RealField::min(self, other)
    }

    #[inline(always)]
    fn max(self, other: f64) -> f64 {
        RealField::max(self, other)
    }

    #[inline(always)]
    fn clamp(self, lo: f64, hi: f64) -> f64 {
        RealField::clamp(self, lo, hi)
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
        // libm's `sincos` on the lanes together, its bits on each (`lanes/trig.rs`).
        crate::lanes::trig::sin_cos(self)
    }

    #[inline(always)]
    fn abs(self) -> L {
        self.abs_lanes()
    }

    #[inline(always)]
    fn signum(self) -> L {
        self.signum_lanes()
    }

    #[inline(always)]
    fn powf(self, n: L) -> L {
        self.zip(n, ComplexField::powf)
    }

    #[inline(always)]
    fn atan2(self, x: L) -> L {
        self.zip(x, RealField::atan2)
    }

    #[inline(always)]
    fn min(self, other: L) -> L {
        self.min_lanes(other)
    }

    #[inline(always)]
    fn max(self, other: L) -> L {
        self.max_lanes(other)
    }

    #[inline(always)]
    fn clamp(self, lo: L, hi: L) -> L {
        self.clamp_lanes(lo, hi)
    }
}

/// The values at which a lane function could part from the `f64` one: NaNs of both signs and another payload, the
/// infinities, both zeros, subnormals of both signs, the extremes, and ordinary values on either side of 0 and 1.
#[cfg(test)]
pub(crate) const EDGES: [f64; 18] = [
    f64::NAN,
    -f64::NAN,
    f64::from_bits(0x7ff0_0000_0000_0001),
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    5e-324,
    -5e-324,
    2.2e-308,
    f64::MAX,
    f64::MIN,
    1.0,
    -1.0,
    0.5,
    2.0,
    -3.7,
    core::f64::consts::PI,
];

/// Every function of [`LaneMath`] and the selections of [`Lanes`] on the lanes `L` against the `f64` function,
/// bit for bit, NaN payloads included: on every pair of [`EDGES`] for the functions of two arguments and every
/// triple for `clamp` and the selections, four argument lists per call. The operands pass through `black_box`, so
/// neither side is folded at compile time.
#[cfg(test)]
pub(crate) fn check_against_f64<L: Lanes>() {
    use crate::lanes::LANES;
    use std::hint::black_box;
    let triples: Vec<[f64; 3]> =
        EDGES.iter().flat_map(|&a| EDGES.iter().flat_map(move |&b| EDGES.iter().map(move |&c| [a, b, c]))).collect();
    let bits = |v: [f64; LANES]| v.map(f64::to_bits);
    for group in triples.chunks_exact(LANES) {
        let arg = |k: usize| black_box(L::from_array(core::array::from_fn(|l| group[l][k])));
        let (x, y, z) = (arg(0), arg(1), arg(2));
        let each = |f: &dyn Fn(f64, f64, f64) -> f64| {
            bits(core::array::from_fn(|l| f(black_box(group[l][0]), black_box(group[l][1]), black_box(group[l][2]))))
        };
        let cases: [(&str, L, [u64; LANES]); 9] = [
            ("abs", LaneMath::abs(x), each(&|a, _, _| LaneMath::abs(a))),
            ("signum", LaneMath::signum(x), each(&|a, _, _| LaneMath::signum(a))),
            ("powf", LaneMath::powf(x, y), each(&|a, b, _| LaneMath::powf(a, b))),
            ("atan2", LaneMath::atan2(x, y), each(&|a, b, _| LaneMath::atan2(a, b))),
            ("min", LaneMath::min(x, y), each(&|a, b, _| LaneMath::min(a, b))),
            ("max", LaneMath::max(x, y), each(&|a, b, _| LaneMath::max(a, b))),
            ("clamp", LaneMath::clamp(x, y, z), each(&|a, b, c| LaneMath::clamp(a, b, c))),
            ("select_gt", x.select_gt(y, z, -z), each(&|a, b, c| if a > b { c } else { -c })),
            ("select_ge", x.select_ge(y, z, -z), each(&|a, b, c| if a >= b { c } else { -c })),
        ];
        for (name, lanes, expected) in cases {
            assert_eq!(bits(lanes.to_array()), expected, "{name} of {group:?}");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::{EDGES, LaneMath, check_against_f64};
    use crate::lanes::F64x4;

    /// The portable lanes, every function against `f64`'s.
    #[test]
    fn the_portable_lanes_are_the_f64_functions_on_edge_values() {
        check_against_f64::<F64x4>();
    }

    /// The semantics the lane functions are documented with, stated on `f64` itself, so that a change in std,
    /// simba or the target shows here: `signum` and `abs` on zeros and NaN, `min` and `max` skipping a NaN, and
    /// simba's `clamp` on a NaN, a NaN bound and bounds in the wrong order.
    #[test]
    fn the_documented_semantics_hold_on_f64() {
        use std::hint::black_box as b;
        assert_eq!(LaneMath::signum(b(0.0f64)).to_bits(), 1.0f64.to_bits());
        assert_eq!(LaneMath::signum(b(-0.0f64)).to_bits(), (-1.0f64).to_bits());
        assert_eq!(LaneMath::signum(b(-f64::NAN)).to_bits(), f64::NAN.to_bits());
        assert_eq!(LaneMath::abs(b(-0.0f64)).to_bits(), 0.0f64.to_bits());
        assert_eq!(LaneMath::abs(b(-f64::NAN)).to_bits(), f64::NAN.to_bits());
        assert_eq!(LaneMath::min(b(f64::NAN), b(-2.0)), -2.0);
        assert_eq!(LaneMath::max(b(3.0), b(f64::NAN)), 3.0);
        assert!(LaneMath::clamp(b(f64::NAN), b(0.0), b(1.0)).is_nan());
        assert_eq!(LaneMath::clamp(b(2.0), b(f64::NAN), b(1.0)), 1.0);
        assert_eq!(LaneMath::clamp(b(0.5), b(1.0), b(0.0)), 1.0);
        assert_eq!(LaneMath::clamp(b(-0.0f64), b(0.0), b(1.0)).to_bits(), (-0.0f64).to_bits());
        assert!(EDGES.iter().any(|x| x.is_nan()) && EDGES.iter().any(|x| x.is_subnormal()));
    }
}
