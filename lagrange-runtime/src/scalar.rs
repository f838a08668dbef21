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
