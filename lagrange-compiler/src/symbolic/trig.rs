//! Fourier factors `cos(k·v)` and `sin(k·v)` and their product-to-sum reduction.
//!
//! Invariants: a frequency vector is sorted by variable, has no zero entry, and a canonical factor's first entry is
//! positive. The product of two factors is a sum of at most two factors with coefficient ±½, so a monomial never
//! holds more than one Fourier factor.

use super::{Coeff, Var};
use std::ops::Add as _;

/// An integer frequency vector `k`: the argument `k·v = Σ kᵢ vᵢ`, sorted by variable, without zero entries.
pub(crate) type Freq = Box<[(Var, i32)]>;

/// Which trigonometric function a Fourier factor is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum TrigKind {
    /// The cosine.
    Cos,
    /// The sine.
    Sin,
}

/// A Fourier factor `cos(k·v)` or `sin(k·v)` with a canonical frequency vector.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Trig {
    /// The function.
    pub kind: TrigKind,
    /// The frequency vector, whose first entry is positive.
    pub freq: Freq,
}

/// The value of a trigonometric function of an integer combination: zero, or a sign times one or a factor.
pub(crate) enum TrigValue {
    /// `sin(0)`.
    Zero,
    /// `sign · 1` (for `cos(0)`) or `sign · factor`.
    Signed(i32, Option<Trig>),
}

/// Brings `kind(k·v)` into canonical form: `cos(0) = 1`, `sin(0) = 0`, `cos(−a) = cos a`, `sin(−a) = −sin a`.
pub(crate) fn canonical(kind: TrigKind, freq: Vec<(Var, i32)>) -> TrigValue {
    let Some(&(_, first)) = freq.first() else {
        return match kind {
            TrigKind::Cos => TrigValue::Signed(1, None),
            TrigKind::Sin => TrigValue::Zero,
        };
    };
    if first > 0 {
        return TrigValue::Signed(1, Some(Trig { kind, freq: freq.into() }));
    }
    let freq: Freq = freq.into_iter().map(|(v, k)| (v, -k)).collect();
    let sign = if kind == TrigKind::Sin { -1 } else { 1 };
    TrigValue::Signed(sign, Some(Trig { kind, freq }))
}

/// `a + sign · b` for sorted frequency vectors, dropping entries that cancel.
pub(crate) fn combine(a: &[(Var, i32)], b: &[(Var, i32)], sign: i32) -> Vec<(Var, i32)> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let take_a = j == b.len() || (i < a.len() && a[i].0 < b[j].0);
        let take_b = i == a.len() || (j < b.len() && b[j].0 < a[i].0);
        if take_a {
            out.push(a[i]);
            i += 1;
        } else if take_b {
            out.push((b[j].0, sign * b[j].1));
            j += 1;
        } else {
            let k = a[i].1 + sign * b[j].1;
            if k != 0 {
                out.push((a[i].0, k));
            }
            i += 1;
            j += 1;
        }
    }
    out
}

/// The product of two Fourier factors as a sum of at most two signed factors, by the product-to-sum formulas:
///
/// ```text
/// cos a cos b = ½ cos(a − b) + ½ cos(a + b)
/// sin a sin b = ½ cos(a − b) − ½ cos(a + b)
/// sin a cos b = ½ sin(a + b) + ½ sin(a − b)
/// cos a sin b = ½ sin(a + b) − ½ sin(a − b)
/// ```
pub(crate) fn product(a: &Trig, b: &Trig) -> Vec<(Coeff, Option<Trig>)> {
    use TrigKind::{Cos, Sin};
    let sum = combine(&a.freq, &b.freq, 1);
    let diff = combine(&a.freq, &b.freq, -1);
    let (kind, sign_diff) = match (a.kind, b.kind) {
        (Cos, Cos) => (Cos, 1),
        (Sin, Sin) => (Cos, 1),
        (Sin, Cos) => (Sin, 1),
        (Cos, Sin) => (Sin, -1),
    };
    let sign_sum = if (a.kind, b.kind) == (Sin, Sin) { -1 } else { 1 };
    let mut out = Vec::with_capacity(2);
    for (freq, sign) in [(diff, sign_diff), (sum, sign_sum)] {
        if let TrigValue::Signed(s, factor) = canonical(kind, freq) {
            let c = Coeff::ratio(i64::from(sign * s), 2).expect("nonzero denominator");
            match out.iter_mut().find(|(_, f): &&mut (Coeff, Option<Trig>)| *f == factor) {
                Some((existing, _)) => *existing = existing.add(c),
                None => out.push((c, factor)),
            }
        }
    }
    out.retain(|(c, _)| !c.is_zero());
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cos(freq: &[(Var, i32)]) -> Trig {
        Trig { kind: TrigKind::Cos, freq: freq.into() }
    }

    fn sin(freq: &[(Var, i32)]) -> Trig {
        Trig { kind: TrigKind::Sin, freq: freq.into() }
    }

    const X: Var = Var::Coord(0);
    const Y: Var = Var::Coord(1);

    #[test]
    fn squares_reduce_to_double_angles() {
        // cos²x = ½ + ½ cos 2x and sin²x = ½ − ½ cos 2x, so their sum is 1.
        let half = Coeff::HALF;
        assert_eq!(product(&cos(&[(X, 1)]), &cos(&[(X, 1)])), vec![(half, None), (half, Some(cos(&[(X, 2)])))]);
        assert_eq!(product(&sin(&[(X, 1)]), &sin(&[(X, 1)])), vec![(half, None), (-half, Some(cos(&[(X, 2)])))]);
        // sin x cos x = ½ sin 2x.
        assert_eq!(product(&sin(&[(X, 1)]), &cos(&[(X, 1)])), vec![(half, Some(sin(&[(X, 2)])))]);
    }

    #[test]
    fn differences_are_canonical() {
        // cos x · sin y = ½ sin(x + y) − ½ sin(x − y) = ½ sin(x + y) − ½ sin(x − y).
        let got = product(&cos(&[(X, 1)]), &sin(&[(Y, 1)]));
        assert_eq!(
            got,
            vec![(-Coeff::HALF, Some(sin(&[(X, 1), (Y, -1)]))), (Coeff::HALF, Some(sin(&[(X, 1), (Y, 1)])))]
        );
        // sin y · cos x: the difference y − x is stored as −(x − y) with the sign moved out of the sine.
        let got = product(&sin(&[(Y, 1)]), &cos(&[(X, 1)]));
        assert_eq!(
            got,
            vec![(-Coeff::HALF, Some(sin(&[(X, 1), (Y, -1)]))), (Coeff::HALF, Some(sin(&[(X, 1), (Y, 1)])))]
        );
    }
}
