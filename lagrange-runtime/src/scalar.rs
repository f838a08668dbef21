//! The scalar types generated code and integrators compute with.

use nalgebra::RealField;

/// A real scalar that generated dynamics and the integrators compute with.
///
/// This is nalgebra's [`RealField`] plus [`Copy`], so `f64`, `f32` and any `Copy` dual-number type that implements
/// `RealField` work. The blanket implementation means users never implement it themselves.
pub trait Real: RealField + Copy {}

impl<T: RealField + Copy> Real for T {}

/// Converts an `f64` constant into the scalar type `T`.
///
/// Generated code calls this for every numeric literal of a declaration, once per evaluation, so that the same
/// code serves `f64`, `f32` and dual numbers.
#[inline(always)]
#[must_use]
pub fn constant<T: Real>(value: f64) -> T {
    nalgebra::convert::<f64, T>(value)
}

/// Converts a scalar to `f64` for error reports; a scalar with no `f64` view reports NaN.
#[inline]
#[must_use]
pub fn to_f64<T: Real>(value: T) -> f64 {
    value.to_subset().unwrap_or(f64::NAN)
}

/// The machine epsilon of the scalar type `T`, for tolerances that scale with its precision.
#[inline(always)]
#[must_use]
pub fn epsilon<T: Real>() -> T {
    T::default_epsilon()
}

/// The sine and cosine of `x`, as generated code computes them: for `f64` with [`libm::sincos`], otherwise with
/// nalgebra's [`ComplexField::sin_cos`](nalgebra::ComplexField::sin_cos).
///
/// Every generated function spends most of its time here (a chain's mass matrix is one `sin_cos` per angle and a
/// few products per entry). For `f64`, std calls glibc's `sincos` through the dynamic linker and returns through
/// memory; libm's port of musl's kernels is within one ulp too, inlines, and measured 6.4 ns against 9.5 ns per call
/// here. The type test is on `TypeId` and folds away when optimised, so `f32` and dual numbers keep their own.
#[inline(always)]
#[must_use]
pub fn sin_cos<T: Real>(x: T) -> (T, T) {
    match as_f64(&x) {
        Some(v) => {
            let (s, c) = libm::sincos(v);
            (constant(s), constant(c))
        }
        None => x.sin_cos(),
    }
}

/// The sine of `x`, as generated code computes it: see [`sin_cos`].
#[inline(always)]
#[must_use]
pub fn sin<T: Real>(x: T) -> T {
    match as_f64(&x) {
        Some(v) => constant(libm::sin(v)),
        None => x.sin(),
    }
}

/// The cosine of `x`, as generated code computes it: see [`sin_cos`].
#[inline(always)]
#[must_use]
pub fn cos<T: Real>(x: T) -> T {
    match as_f64(&x) {
        Some(v) => constant(libm::cos(v)),
        None => x.cos(),
    }
}

/// `x` itself when `T` is `f64`. The test compares two `TypeId` constants, which the compiler folds, and both
/// conversions are then the identity, so the round trip through `f64` is exact and free.
#[inline(always)]
fn as_f64<T: Real>(x: &T) -> Option<f64> {
    (core::any::TypeId::of::<T>() == core::any::TypeId::of::<f64>()).then(|| x.to_subset_unchecked())
}

#[cfg(test)]
mod tests {
    use super::{cos, sin, sin_cos};

    /// The distance of `a` from `b` in units in the last place of `b`.
    fn ulps(a: f64, b: f64) -> f64 {
        if a == b {
            return 0.0;
        }
        let ulp = f64::from_bits(b.abs().to_bits() + 1) - b.abs();
        (a - b).abs() / ulp
    }

    /// libm and glibc (through std) are each within one ulp of the true value, so they agree to two; checked on a
    /// dense grid, near the multiples of π/2 where the reduction loses digits, and at large arguments where the
    /// reduction takes its slow path.
    #[test]
    fn f64_trigonometry_agrees_with_std_to_two_ulps() {
        let grid = (-20_000..=20_000).map(|i| f64::from(i) * 1.0e-3);
        let near_quarter_turns = (-200..=200).flat_map(|k| {
            let x = f64::from(k) * core::f64::consts::FRAC_PI_2;
            [x, f64::from_bits(x.to_bits() + 1), x - 1e-9, x + 1e-9]
        });
        let large = [1e6, -3.3e9, 1e22, 1.7e308, 123_456_789.123, f64::MIN_POSITIVE, 1e-300, -0.0];
        let mut worst = 0.0f64;
        for x in grid.chain(near_quarter_turns).chain(large) {
            let (s, c) = sin_cos(x);
            let (es, ec) = x.sin_cos();
            // Near a zero of sin or cos an absolute bound is the meaningful one.
            let err = |a: f64, b: f64| if b.abs() < 1e-8 { (a - b).abs() / f64::EPSILON } else { ulps(a, b) };
            worst = worst.max(err(s, es)).max(err(c, ec));
            assert_eq!(s.to_bits(), sin(x).to_bits(), "sin_cos and sin differ at {x}");
            assert_eq!(c.to_bits(), cos(x).to_bits(), "sin_cos and cos differ at {x}");
        }
        assert!(worst <= 2.0, "worst disagreement with std: {worst} ulp");
    }

    #[test]
    fn non_finite_arguments_give_nan() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sin_cos(x);
            assert!(s.is_nan() && c.is_nan() && sin(x).is_nan() && cos(x).is_nan());
        }
    }

    /// Other scalar types go through nalgebra, bit for bit.
    #[test]
    fn f32_uses_its_own_functions() {
        for i in -100..=100 {
            let x = i as f32 * 0.37;
            assert_eq!(sin_cos(x), (x.sin(), x.cos()));
        }
    }
}
