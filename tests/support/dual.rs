//! A forward-mode dual number `re + eps·ε` with ε² = 0, implementing nalgebra's `RealField`.
//!
//! Evaluating a function on `Dual { re: x, eps: v }` yields `Dual { re: f(x), eps: f'(x)·v }`, so the ε-part of any
//! generated quantity is its exact directional derivative (up to rounding). It exists to prove that the code
//! `lagrangian!` emits is generic over any `RealField`, not only `f32` and `f64`, and to differentiate that code.
//!
//! Conventions:
//! - Comparisons (`==`, `<`, `max`, `min`, the approx traits) look at the real part only, as derivatives do not
//!   change which branch a function takes; [`Zero::is_zero`] is structural (both parts zero).
//! - A zero ε-part stays exactly zero through every unary function, so a constant never picks up a NaN from
//!   `0·∞` (for example `sqrt(0)` or `ln(0)` of a constant).
//! - Converting to `f64` or `f32` (simba's `SubsetOf`) keeps the real part and drops the ε-part, as `f64` to `f32`
//!   drops precision; this is what error reports and `to_subset` see.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Rem, RemAssign, Sub, SubAssign};

use approx::{AbsDiffEq, RelativeEq, UlpsEq};
use nalgebra::{ComplexField, Field, RealField, SimdValue};
use num_traits::{FromPrimitive, Num, One, Signed, Zero};
use simba::scalar::SubsetOf;

/// A dual number `re + eps·ε` with ε² = 0: a value and its derivative along one direction.
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct Dual {
    /// The real part: the value.
    pub(crate) re: f64,
    /// The infinitesimal part: the derivative.
    pub(crate) eps: f64,
}

impl Dual {
    /// The dual number `re + eps·ε`.
    #[must_use]
    pub(crate) const fn new(re: f64, eps: f64) -> Dual {
        Dual { re, eps }
    }

    /// A constant: a value whose derivative is zero.
    #[must_use]
    pub(crate) const fn constant(re: f64) -> Dual {
        Dual { re, eps: 0.0 }
    }

    /// Applies a unary function with value `value` and derivative `derivative` at `self.re` (chain rule).
    ///
    /// The derivative is only evaluated when the ε-part is nonzero, so a constant stays a constant.
    #[inline]
    fn chain(self, value: f64, derivative: impl FnOnce() -> f64) -> Dual {
        let eps = if self.eps == 0.0 { 0.0 } else { self.eps * derivative() };
        Dual { re: value, eps }
    }
}

impl fmt::Display for Dual {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(&self.re, f)?;
        f.write_str(if self.eps.is_sign_negative() { " - " } else { " + " })?;
        fmt::Display::fmt(&self.eps.abs(), f)?;
        f.write_str("ε")
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Comparisons: by the real part.

impl PartialEq for Dual {
    fn eq(&self, other: &Dual) -> bool {
        self.re == other.re
    }
}

impl PartialOrd for Dual {
    fn partial_cmp(&self, other: &Dual) -> Option<Ordering> {
        self.re.partial_cmp(&other.re)
    }
}

impl AbsDiffEq for Dual {
    type Epsilon = Dual;

    fn default_epsilon() -> Dual {
        Dual::constant(f64::EPSILON)
    }

    fn abs_diff_eq(&self, other: &Dual, epsilon: Dual) -> bool {
        self.re.abs_diff_eq(&other.re, epsilon.re)
    }
}

impl RelativeEq for Dual {
    fn default_max_relative() -> Dual {
        Dual::constant(f64::default_max_relative())
    }

    fn relative_eq(&self, other: &Dual, epsilon: Dual, max_relative: Dual) -> bool {
        self.re.relative_eq(&other.re, epsilon.re, max_relative.re)
    }
}

impl UlpsEq for Dual {
    fn default_max_ulps() -> u32 {
        f64::default_max_ulps()
    }

    fn ulps_eq(&self, other: &Dual, epsilon: Dual, max_ulps: u32) -> bool {
        self.re.ulps_eq(&other.re, epsilon.re, max_ulps)
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Arithmetic.

impl Neg for Dual {
    type Output = Dual;

    #[inline]
    fn neg(self) -> Dual {
        Dual { re: -self.re, eps: -self.eps }
    }
}

impl Add for Dual {
    type Output = Dual;

    #[inline]
    fn add(self, rhs: Dual) -> Dual {
        Dual { re: self.re + rhs.re, eps: self.eps + rhs.eps }
    }
}

impl Sub for Dual {
    type Output = Dual;

    #[inline]
    fn sub(self, rhs: Dual) -> Dual {
        Dual { re: self.re - rhs.re, eps: self.eps - rhs.eps }
    }
}

impl Mul for Dual {
    type Output = Dual;

    #[inline]
    fn mul(self, rhs: Dual) -> Dual {
        Dual { re: self.re * rhs.re, eps: self.eps * rhs.re + self.re * rhs.eps }
    }
}

impl Div for Dual {
    type Output = Dual;

    #[inline]
    fn div(self, rhs: Dual) -> Dual {
        // (a + a'ε) / (b + b'ε) = a/b + (a' b − a b') / b² ε = a/b + (a' − (a/b) b') / b ε.
        let re = self.re / rhs.re;
        Dual { re, eps: (self.eps - re * rhs.eps) / rhs.re }
    }
}

impl Rem for Dual {
    type Output = Dual;

    #[inline]
    fn rem(self, rhs: Dual) -> Dual {
        // a mod b = a − trunc(a / b) b, with trunc(a / b) locally constant.
        let quotient = (self.re / rhs.re).trunc();
        Dual { re: self.re % rhs.re, eps: self.eps - quotient * rhs.eps }
    }
}

macro_rules! assign_ops {
    ($($trait:ident :: $method:ident => $op:tt;)*) => {$(
        impl $trait for Dual {
            #[inline]
            fn $method(&mut self, rhs: Dual) {
                *self = *self $op rhs;
            }
        }
    )*};
}

assign_ops! {
    AddAssign::add_assign => +;
    SubAssign::sub_assign => -;
    MulAssign::mul_assign => *;
    DivAssign::div_assign => /;
    RemAssign::rem_assign => %;
}

impl Zero for Dual {
    #[inline]
    fn zero() -> Dual {
        Dual::constant(0.0)
    }

    #[inline]
    fn is_zero(&self) -> bool {
        self.re == 0.0 && self.eps == 0.0
    }
}

impl One for Dual {
    #[inline]
    fn one() -> Dual {
        Dual::constant(1.0)
    }
}

impl Num for Dual {
    type FromStrRadixErr = <f64 as Num>::FromStrRadixErr;

    fn from_str_radix(text: &str, radix: u32) -> Result<Dual, Self::FromStrRadixErr> {
        <f64 as Num>::from_str_radix(text, radix).map(Dual::constant)
    }
}

impl Signed for Dual {
    #[inline]
    fn abs(&self) -> Dual {
        if self.re.is_sign_negative() { -*self } else { *self }
    }

    #[inline]
    fn abs_sub(&self, other: &Dual) -> Dual {
        if self.re <= other.re { Dual::zero() } else { *self - *other }
    }

    #[inline]
    fn signum(&self) -> Dual {
        Dual::constant(Signed::signum(&self.re))
    }

    #[inline]
    fn is_positive(&self) -> bool {
        Signed::is_positive(&self.re)
    }

    #[inline]
    fn is_negative(&self) -> bool {
        Signed::is_negative(&self.re)
    }
}

impl FromPrimitive for Dual {
    #[inline]
    fn from_i64(n: i64) -> Option<Dual> {
        f64::from_i64(n).map(Dual::constant)
    }

    #[inline]
    fn from_u64(n: u64) -> Option<Dual> {
        f64::from_u64(n).map(Dual::constant)
    }

    #[inline]
    fn from_f32(n: f32) -> Option<Dual> {
        Some(Dual::constant(f64::from(n)))
    }

    #[inline]
    fn from_f64(n: f64) -> Option<Dual> {
        Some(Dual::constant(n))
    }
}

// ---------------------------------------------------------------------------------------------------------------
// simba's structure: a scalar SIMD value of one lane, a field, and conversions from f32 and f64.

// `SimdValue` declares `unsafe fn`s; these implementations are safe (one lane, nothing to check), but implementing
// an `unsafe fn` at all is what the `unsafe_code` lint reports.
#[allow(unsafe_code)]
impl SimdValue for Dual {
    const LANES: usize = 1;
    type Element = Dual;
    type SimdBool = bool;

    #[inline(always)]
    fn splat(val: Dual) -> Dual {
        val
    }

    #[inline(always)]
    fn extract(&self, _: usize) -> Dual {
        *self
    }

    #[inline(always)]
    unsafe fn extract_unchecked(&self, _: usize) -> Dual {
        *self
    }

    #[inline(always)]
    fn replace(&mut self, _: usize, val: Dual) {
        *self = val;
    }

    #[inline(always)]
    unsafe fn replace_unchecked(&mut self, _: usize, val: Dual) {
        *self = val;
    }

    #[inline(always)]
    fn select(self, cond: bool, other: Dual) -> Dual {
        if cond { self } else { other }
    }
}

impl Field for Dual {}

impl SubsetOf<Dual> for Dual {
    #[inline]
    fn to_superset(&self) -> Dual {
        *self
    }

    #[inline]
    fn from_superset_unchecked(element: &Dual) -> Dual {
        *element
    }

    #[inline]
    fn is_in_subset(_: &Dual) -> bool {
        true
    }
}

impl SubsetOf<Dual> for f64 {
    #[inline]
    fn to_superset(&self) -> Dual {
        Dual::constant(*self)
    }

    #[inline]
    fn from_superset_unchecked(element: &Dual) -> f64 {
        element.re
    }

    #[inline]
    fn is_in_subset(_: &Dual) -> bool {
        true
    }
}

impl SubsetOf<Dual> for f32 {
    #[inline]
    fn to_superset(&self) -> Dual {
        Dual::constant(f64::from(*self))
    }

    #[inline]
    fn from_superset_unchecked(element: &Dual) -> f32 {
        element.re as f32
    }

    #[inline]
    fn is_in_subset(_: &Dual) -> bool {
        true
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Elementary functions, each by the chain rule.

impl ComplexField for Dual {
    type RealField = Dual;

    #[inline]
    fn from_real(re: Dual) -> Dual {
        re
    }

    #[inline]
    fn real(self) -> Dual {
        self
    }

    #[inline]
    fn imaginary(self) -> Dual {
        Dual::zero()
    }

    #[inline]
    fn modulus(self) -> Dual {
        Signed::abs(&self)
    }

    #[inline]
    fn modulus_squared(self) -> Dual {
        self * self
    }

    #[inline]
    fn argument(self) -> Dual {
        if self.re >= 0.0 { Dual::zero() } else { Dual::pi() }
    }

    #[inline]
    fn norm1(self) -> Dual {
        Signed::abs(&self)
    }

    #[inline]
    fn scale(self, factor: Dual) -> Dual {
        self * factor
    }

    #[inline]
    fn unscale(self, factor: Dual) -> Dual {
        self / factor
    }

    #[inline]
    fn to_exp(self) -> (Dual, Dual) {
        if self.re >= 0.0 { (self, Dual::one()) } else { (-self, -Dual::one()) }
    }

    #[inline]
    fn signum(self) -> Dual {
        Signed::signum(&self)
    }

    #[inline]
    fn floor(self) -> Dual {
        Dual::constant(self.re.floor())
    }

    #[inline]
    fn ceil(self) -> Dual {
        Dual::constant(self.re.ceil())
    }

    #[inline]
    fn round(self) -> Dual {
        Dual::constant(self.re.round())
    }

    #[inline]
    fn trunc(self) -> Dual {
        Dual::constant(self.re.trunc())
    }

    #[inline]
    fn fract(self) -> Dual {
        // x − trunc(x): derivative 1 away from the integers.
        Dual { re: self.re.fract(), eps: self.eps }
    }

    #[inline]
    fn mul_add(self, a: Dual, b: Dual) -> Dual {
        Dual { re: self.re.mul_add(a.re, b.re), eps: self.eps * a.re + self.re * a.eps + b.eps }
    }

    #[inline]
    fn abs(self) -> Dual {
        Signed::abs(&self)
    }

    #[inline]
    fn hypot(self, other: Dual) -> Dual {
        let h = self.re.hypot(other.re);
        let eps =
            if self.eps == 0.0 && other.eps == 0.0 { 0.0 } else { (self.re * self.eps + other.re * other.eps) / h };
        Dual { re: h, eps }
    }

    #[inline]
    fn recip(self) -> Dual {
        let r = self.re.recip();
        self.chain(r, || -r * r)
    }

    #[inline]
    fn conjugate(self) -> Dual {
        self
    }

    #[inline]
    fn sin(self) -> Dual {
        let (s, c) = self.re.sin_cos();
        self.chain(s, || c)
    }

    #[inline]
    fn cos(self) -> Dual {
        let (s, c) = self.re.sin_cos();
        self.chain(c, || -s)
    }

    #[inline]
    fn sin_cos(self) -> (Dual, Dual) {
        let (s, c) = self.re.sin_cos();
        (self.chain(s, || c), self.chain(c, || -s))
    }

    #[inline]
    fn sinh_cosh(self) -> (Dual, Dual) {
        let (s, c) = (self.re.sinh(), self.re.cosh());
        (self.chain(s, || c), self.chain(c, || s))
    }

    #[inline]
    fn tan(self) -> Dual {
        let t = self.re.tan();
        self.chain(t, || 1.0 + t * t)
    }

    #[inline]
    fn asin(self) -> Dual {
        let x = self.re;
        self.chain(x.asin(), || 1.0 / (1.0 - x * x).sqrt())
    }

    #[inline]
    fn acos(self) -> Dual {
        let x = self.re;
        self.chain(x.acos(), || -1.0 / (1.0 - x * x).sqrt())
    }

    #[inline]
    fn atan(self) -> Dual {
        let x = self.re;
        self.chain(x.atan(), || 1.0 / (1.0 + x * x))
    }

    #[inline]
    fn sinh(self) -> Dual {
        let x = self.re;
        self.chain(x.sinh(), || x.cosh())
    }

    #[inline]
    fn cosh(self) -> Dual {
        let x = self.re;
        self.chain(x.cosh(), || x.sinh())
    }

    #[inline]
    fn tanh(self) -> Dual {
        let t = self.re.tanh();
        self.chain(t, || 1.0 - t * t)
    }

    #[inline]
    fn asinh(self) -> Dual {
        let x = self.re;
        self.chain(x.asinh(), || 1.0 / (x * x + 1.0).sqrt())
    }

    #[inline]
    fn acosh(self) -> Dual {
        let x = self.re;
        self.chain(x.acosh(), || 1.0 / (x * x - 1.0).sqrt())
    }

    #[inline]
    fn atanh(self) -> Dual {
        let x = self.re;
        self.chain(x.atanh(), || 1.0 / (1.0 - x * x))
    }

    #[inline]
    fn log(self, base: Dual) -> Dual {
        self.ln() / base.ln()
    }

    #[inline]
    fn log2(self) -> Dual {
        let x = self.re;
        self.chain(x.log2(), || 1.0 / (x * std::f64::consts::LN_2))
    }

    #[inline]
    fn log10(self) -> Dual {
        let x = self.re;
        self.chain(x.log10(), || 1.0 / (x * std::f64::consts::LN_10))
    }

    #[inline]
    fn ln(self) -> Dual {
        let x = self.re;
        self.chain(x.ln(), || 1.0 / x)
    }

    #[inline]
    fn ln_1p(self) -> Dual {
        let x = self.re;
        self.chain(x.ln_1p(), || 1.0 / (1.0 + x))
    }

    #[inline]
    fn sqrt(self) -> Dual {
        let s = self.re.sqrt();
        self.chain(s, || 0.5 / s)
    }

    #[inline]
    fn exp(self) -> Dual {
        let e = self.re.exp();
        self.chain(e, || e)
    }

    #[inline]
    fn exp2(self) -> Dual {
        let e = self.re.exp2();
        self.chain(e, || e * std::f64::consts::LN_2)
    }

    #[inline]
    fn exp_m1(self) -> Dual {
        let x = self.re;
        self.chain(x.exp_m1(), || x.exp())
    }

    #[inline]
    fn powi(self, n: i32) -> Dual {
        let x = self.re;
        // d/dx xⁿ = n xⁿ⁻¹, and x⁰ = 1 is a constant even at x = 0.
        self.chain(x.powi(n), || if n == 0 { 0.0 } else { f64::from(n) * x.powi(n - 1) })
    }

    #[inline]
    fn powf(self, n: Dual) -> Dual {
        // d(xⁿ) = n xⁿ⁻¹ dx + xⁿ ln(x) dn; each term only when its differential is nonzero, so that a constant
        // exponent works for negative x and a constant base for x = 0.
        let (x, p) = (self.re, self.re.powf(n.re));
        let from_base = if self.eps == 0.0 { 0.0 } else { n.re * x.powf(n.re - 1.0) * self.eps };
        let from_exponent = if n.eps == 0.0 { 0.0 } else { p * x.ln() * n.eps };
        Dual { re: p, eps: from_base + from_exponent }
    }

    #[inline]
    fn powc(self, n: Dual) -> Dual {
        self.powf(n)
    }

    #[inline]
    fn cbrt(self) -> Dual {
        let c = self.re.cbrt();
        self.chain(c, || 1.0 / (3.0 * c * c))
    }

    #[inline]
    fn is_finite(&self) -> bool {
        self.re.is_finite() && self.eps.is_finite()
    }

    #[inline]
    fn try_sqrt(self) -> Option<Dual> {
        (self.re >= 0.0).then(|| self.sqrt())
    }
}

impl RealField for Dual {
    #[inline]
    fn is_sign_positive(&self) -> bool {
        self.re.is_sign_positive()
    }

    #[inline]
    fn is_sign_negative(&self) -> bool {
        self.re.is_sign_negative()
    }

    #[inline]
    fn copysign(self, sign: Dual) -> Dual {
        if self.re.is_sign_negative() == sign.re.is_sign_negative() { self } else { -self }
    }

    #[inline]
    fn max(self, other: Dual) -> Dual {
        // As `f64::max`: a NaN loses.
        if self.re >= other.re || other.re.is_nan() { self } else { other }
    }

    #[inline]
    fn min(self, other: Dual) -> Dual {
        if self.re <= other.re || other.re.is_nan() { self } else { other }
    }

    #[inline]
    fn clamp(self, min: Dual, max: Dual) -> Dual {
        if self.re < min.re {
            min
        } else if self.re > max.re {
            max
        } else {
            self
        }
    }

    #[inline]
    fn atan2(self, other: Dual) -> Dual {
        // atan2(y, x): d = (x dy − y dx) / (x² + y²).
        let (y, x) = (self.re, other.re);
        let eps =
            if self.eps == 0.0 && other.eps == 0.0 { 0.0 } else { (x * self.eps - y * other.eps) / (x * x + y * y) };
        Dual { re: y.atan2(x), eps }
    }

    #[inline]
    fn min_value() -> Option<Dual> {
        Some(Dual::constant(f64::MIN))
    }

    #[inline]
    fn max_value() -> Option<Dual> {
        Some(Dual::constant(f64::MAX))
    }

    #[inline]
    fn pi() -> Dual {
        Dual::constant(std::f64::consts::PI)
    }

    #[inline]
    fn two_pi() -> Dual {
        Dual::constant(std::f64::consts::TAU)
    }

    #[inline]
    fn frac_pi_2() -> Dual {
        Dual::constant(std::f64::consts::FRAC_PI_2)
    }

    #[inline]
    fn frac_pi_3() -> Dual {
        Dual::constant(std::f64::consts::FRAC_PI_3)
    }

    #[inline]
    fn frac_pi_4() -> Dual {
        Dual::constant(std::f64::consts::FRAC_PI_4)
    }

    #[inline]
    fn frac_pi_6() -> Dual {
        Dual::constant(std::f64::consts::FRAC_PI_6)
    }

    #[inline]
    fn frac_pi_8() -> Dual {
        Dual::constant(std::f64::consts::FRAC_PI_8)
    }

    #[inline]
    fn frac_1_pi() -> Dual {
        Dual::constant(std::f64::consts::FRAC_1_PI)
    }

    #[inline]
    fn frac_2_pi() -> Dual {
        Dual::constant(std::f64::consts::FRAC_2_PI)
    }

    #[inline]
    fn frac_2_sqrt_pi() -> Dual {
        Dual::constant(std::f64::consts::FRAC_2_SQRT_PI)
    }

    #[inline]
    fn e() -> Dual {
        Dual::constant(std::f64::consts::E)
    }

    #[inline]
    fn log2_e() -> Dual {
        Dual::constant(std::f64::consts::LOG2_E)
    }

    #[inline]
    fn log10_e() -> Dual {
        Dual::constant(std::f64::consts::LOG10_E)
    }

    #[inline]
    fn ln_2() -> Dual {
        Dual::constant(std::f64::consts::LN_2)
    }

    #[inline]
    fn ln_10() -> Dual {
        Dual::constant(std::f64::consts::LN_10)
    }
}
