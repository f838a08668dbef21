//! Numeric coefficients of the normal form: exact rationals while they fit, `f64` beyond.
//!
//! Invariants: a rational is reduced, its denominator is positive, and an arithmetic result that would overflow
//! `i64` silently becomes a float (never a wrong rational). Arithmetic is total: a float may become infinite or NaN
//! (from literals such as `1e400`), and the compiler reports any non-finite coefficient of a derived quantity as an
//! error instead of emitting it.

use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};
use std::ops::{Add, Mul, Neg};

/// A numeric coefficient: an exact rational `num / den` or a float.
#[derive(Clone, Copy, Debug)]
pub enum Coeff {
    /// An exact rational, reduced, with a positive denominator.
    Rational {
        /// The numerator.
        num: i64,
        /// The denominator, positive.
        den: i64,
    },
    /// A float that is not an integer of moderate size; `-0.0` is normalised to `0.0` and NaN to one bit pattern.
    Float(f64),
}

impl Coeff {
    /// The coefficient zero.
    pub const ZERO: Coeff = Coeff::Rational { num: 0, den: 1 };
    /// The coefficient one.
    pub const ONE: Coeff = Coeff::Rational { num: 1, den: 1 };
    /// The coefficient one half.
    pub const HALF: Coeff = Coeff::Rational { num: 1, den: 2 };
    /// The coefficient minus one.
    pub const MINUS_ONE: Coeff = Coeff::Rational { num: -1, den: 1 };

    /// An integer coefficient.
    #[must_use]
    pub fn int(n: i64) -> Coeff {
        Coeff::Rational { num: n, den: 1 }
    }

    /// The rational `num / den`, reduced; `None` when `den` is zero.
    #[must_use]
    pub fn ratio(num: i64, den: i64) -> Option<Coeff> {
        if den == 0 {
            return None;
        }
        Some(Self::from_i128(i128::from(num), i128::from(den)))
    }

    /// A float coefficient. Floats that are integers of magnitude below 2^53 become exact.
    #[must_use]
    pub fn float(value: f64) -> Coeff {
        if value.is_nan() {
            return Coeff::Float(f64::NAN);
        }
        if value.fract() == 0.0 && value.abs() < 9.0e15 {
            // The cast is exact: the value is an integer of magnitude below 2^53.
            return Coeff::int(value as i64);
        }
        Coeff::Float(value)
    }

    /// Whether the value is finite (rationals always are).
    #[must_use]
    pub fn is_finite(self) -> bool {
        self.to_f64().is_finite()
    }

    /// Parses a decimal literal such as `9.81`, `1e-3` or `2` exactly when it is a short rational.
    #[must_use]
    pub fn parse_decimal(text: &str) -> Option<Coeff> {
        let text = text.replace('_', "");
        let (mantissa, exponent) = match text.find(['e', 'E']) {
            Some(i) => (&text[..i], text[i + 1..].parse::<i32>().ok()?),
            None => (text.as_str(), 0),
        };
        let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        let digits = format!("{int_part}{frac_part}");
        let scale = exponent - i32::try_from(frac_part.len()).ok()?;
        let exact = digits.parse::<i64>().ok().and_then(|n| {
            if scale >= 0 {
                10i64.checked_pow(scale.unsigned_abs()).and_then(|p| n.checked_mul(p)).map(Coeff::int)
            } else {
                10i64.checked_pow(scale.unsigned_abs()).and_then(|p| Coeff::ratio(n, p))
            }
        });
        exact.or_else(|| text.parse::<f64>().ok().map(Coeff::float))
    }

    fn from_i128(num: i128, den: i128) -> Coeff {
        let g = gcd(num.unsigned_abs(), den.unsigned_abs()) as i128;
        let (mut n, mut d) = (num / g.max(1), den / g.max(1));
        if d < 0 {
            n = -n;
            d = -d;
        }
        match (i64::try_from(n), i64::try_from(d)) {
            (Ok(num), Ok(den)) => Coeff::Rational { num, den },
            _ => Coeff::float(n as f64 / d as f64),
        }
    }

    /// The value as `f64`.
    #[must_use]
    pub fn to_f64(self) -> f64 {
        match self {
            Coeff::Rational { num, den } => num as f64 / den as f64,
            Coeff::Float(x) => x,
        }
    }

    /// Whether this is exactly zero.
    #[must_use]
    pub fn is_zero(self) -> bool {
        match self {
            Coeff::Rational { num, .. } => num == 0,
            Coeff::Float(x) => x == 0.0,
        }
    }

    /// Whether this is exactly one.
    #[must_use]
    pub fn is_one(self) -> bool {
        matches!(self, Coeff::Rational { num: 1, den: 1 })
    }

    /// Whether this is negative.
    #[must_use]
    pub fn is_negative(self) -> bool {
        self.to_f64() < 0.0
    }

    /// The integer value, when this is an exact integer.
    #[must_use]
    pub fn as_integer(self) -> Option<i64> {
        match self {
            Coeff::Rational { num, den: 1 } => Some(num),
            _ => None,
        }
    }

    /// The reciprocal; `None` for zero.
    #[must_use]
    pub fn recip(self) -> Option<Coeff> {
        match self {
            Coeff::Rational { num: 0, .. } => None,
            Coeff::Rational { num, den } => Some(Self::from_i128(i128::from(den), i128::from(num))),
            Coeff::Float(x) => Some(Coeff::float(1.0 / x)),
        }
    }

    /// The integer power; `None` for a negative power of zero.
    #[must_use]
    pub fn powi(self, n: i32) -> Option<Coeff> {
        if n < 0 {
            return self.recip()?.powi(n.checked_neg()?);
        }
        let (mut acc, mut base, mut n) = (Coeff::ONE, self, n);
        while n > 0 {
            if n & 1 == 1 {
                acc = acc.mul(base);
            }
            base = base.mul(base);
            n >>= 1;
        }
        Some(acc)
    }

    /// The magnitude.
    #[must_use]
    pub fn abs(self) -> Coeff {
        if self.is_negative() { self.neg() } else { self }
    }
}

impl Add for Coeff {
    type Output = Coeff;

    /// The sum, exact for rationals unless it overflows.
    fn add(self, other: Coeff) -> Coeff {
        match (self, other) {
            (Coeff::Rational { num: a, den: b }, Coeff::Rational { num: c, den: d }) => Coeff::from_i128(
                i128::from(a) * i128::from(d) + i128::from(c) * i128::from(b),
                i128::from(b) * i128::from(d),
            ),
            _ => Coeff::float(self.to_f64() + other.to_f64()),
        }
    }
}

impl Mul for Coeff {
    type Output = Coeff;

    /// The product, exact for rationals unless it overflows.
    fn mul(self, other: Coeff) -> Coeff {
        match (self, other) {
            (Coeff::Rational { num: a, den: b }, Coeff::Rational { num: c, den: d }) => {
                Coeff::from_i128(i128::from(a) * i128::from(c), i128::from(b) * i128::from(d))
            }
            _ => Coeff::float(self.to_f64() * other.to_f64()),
        }
    }
}

impl Neg for Coeff {
    type Output = Coeff;

    fn neg(self) -> Coeff {
        match self {
            Coeff::Rational { num, den } => Coeff::from_i128(-i128::from(num), i128::from(den)),
            Coeff::Float(x) => Coeff::Float(-x),
        }
    }
}

fn gcd(mut a: u128, mut b: u128) -> u128 {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

impl PartialEq for Coeff {
    fn eq(&self, other: &Coeff) -> bool {
        match (self, other) {
            (Coeff::Rational { num: a, den: b }, Coeff::Rational { num: c, den: d }) => a == c && b == d,
            (Coeff::Float(a), Coeff::Float(b)) => a.to_bits() == b.to_bits(),
            _ => false,
        }
    }
}

impl Eq for Coeff {}

impl Hash for Coeff {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match self {
            Coeff::Rational { num, den } => (0u8, num, den).hash(state),
            Coeff::Float(x) => (1u8, x.to_bits()).hash(state),
        }
    }
}

impl PartialOrd for Coeff {
    fn partial_cmp(&self, other: &Coeff) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Coeff {
    /// Orders by value; ties between equal values of different kinds put rationals first.
    fn cmp(&self, other: &Coeff) -> Ordering {
        self.to_f64()
            .total_cmp(&other.to_f64())
            .then_with(|| matches!(self, Coeff::Float(_)).cmp(&matches!(other, Coeff::Float(_))))
    }
}

impl fmt::Display for Coeff {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Coeff::Rational { num, den: 1 } => write!(f, "{num}"),
            Coeff::Rational { num, den } => write!(f, "{num}/{den}"),
            Coeff::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Coeff::parse_decimal("9.81"), Coeff::ratio(981, 100));
        assert_eq!(Coeff::parse_decimal("1e-3"), Coeff::ratio(1, 1000));
        assert_eq!(Coeff::parse_decimal("2.5E2"), Some(Coeff::int(250)));
        assert_eq!(Coeff::parse_decimal("1_000.0"), Some(Coeff::int(1000)));
        assert_eq!(Coeff::parse_decimal("0.5"), Some(Coeff::HALF));
        assert_eq!(Coeff::parse_decimal("1e400"), Some(Coeff::Float(f64::INFINITY)));
    }

    #[test]
    fn arithmetic_reduces_and_overflows_into_floats() {
        let third = Coeff::ratio(1, 3).unwrap();
        assert_eq!(third.mul(Coeff::int(3)), Coeff::ONE);
        assert_eq!(Coeff::HALF.add(Coeff::HALF), Coeff::ONE);
        assert_eq!(Coeff::ratio(2, -4), Some(Coeff::ratio(-1, 2).unwrap()));
        let big = Coeff::int(i64::MAX);
        let product = big.mul(big);
        assert!(matches!(product, Coeff::Float(_)));
        assert!((product.to_f64() / (i64::MAX as f64).powi(2) - 1.0).abs() < 1e-15);
        assert_eq!(Coeff::ZERO.recip(), None);
        assert!(!Coeff::float(f64::INFINITY).mul(Coeff::ZERO).is_finite());
        assert_eq!(Coeff::int(3).powi(-2), Coeff::ratio(1, 9));
    }
}
