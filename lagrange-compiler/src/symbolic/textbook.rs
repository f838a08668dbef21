//! The textbook form of a series, for printing only: double angles of one variable written as squares, so that
//! `1/6 − 1/6 cos(2α)` prints as `1/3 sin(α)²`, and sums of angles written as products of the sines and cosines of
//! single angles, so that `½ cos(a + b) + ½ cos(a − b)` prints as `cos(a) cos(b)`, as a textbook writes them.
//!
//! Invariants: the result equals its input as a function (cos 2x = 1 − 2 sin²x = 2 cos²x − 1,
//! sin 2x = 2 sin x cos x, and the angle-sum formulas cos(a + b) = cos a cos b − sin a sin b,
//! sin(a + b) = sin a cos b + cos a sin b); it is chosen only when it has strictly fewer terms than the input, so a series never
//! prints longer than its normal form; the sine and cosine atoms it introduces are for display, and no arithmetic
//! is done on the result (it would not be canonical: the normal form keeps integer multiples of a variable in
//! Fourier factors).

use std::ops::{Add as _, Mul as _};

use super::{Atom, AtomId, Coeff, Func, Mono, Pool, Series, TrigKind, Var};

/// How a double angle is written.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Form {
    /// cos 2x = 1 − 2 sin²x.
    Sines,
    /// cos 2x = 2 cos²x − 1.
    Cosines,
}

/// A product of display atoms with their exponents, sorted by atom, and its coefficient.
type Product = (Vec<(AtomId, i32)>, Coeff);

/// The largest multiple of one angle that the product form expands (cos 3x would print as a cubic).
const MAX_MULTIPLE: i32 = 2;

impl Pool {
    /// The series with double angles written as squares where that makes it shorter (see the module
    /// documentation); the series itself otherwise.
    pub(crate) fn textbook(&mut self, s: &Series) -> Series {
        let mut best = s.clone();
        for form in [Form::Sines, Form::Cosines] {
            if let Some(candidate) = self.rewrite(s, form)
                && candidate.len() < best.len()
            {
                best = candidate;
            }
        }
        if let Some(candidate) = self.products(s)
            && candidate.len() < best.len()
        {
            best = candidate;
        }
        best
    }

    /// The series with every Fourier factor of several variables expanded by the angle-sum formulas into products
    /// of single-angle sines and cosines, like terms collected; `None` when there is no such factor or one has a
    /// multiple above [`MAX_MULTIPLE`].
    fn products(&mut self, s: &Series) -> Option<Series> {
        let mut parts = Vec::with_capacity(s.len() * 2);
        let mut changed = false;
        for &(m, c) in s.terms() {
            let mono = self.mono(m).clone();
            let Some(trig) = &mono.trig else {
                parts.push(Series::from_term(m, c));
                continue;
            };
            if trig.freq.iter().any(|&(_, k)| k.abs() > MAX_MULTIPLE) {
                return None;
            }
            changed |= trig.freq.len() > 1;
            // cos and sin of the partial sum k₁x₁ + … + kⱼxⱼ, extended one variable at a time.
            let (mut cos, mut sin) = self.single(trig.freq[0]);
            for &angle in &trig.freq[1..] {
                let (c2, s2) = self.single(angle);
                let next_cos = sum_of([times(&cos, &c2, Coeff::ONE), times(&sin, &s2, Coeff::MINUS_ONE)]);
                let next_sin = sum_of([times(&sin, &c2, Coeff::ONE), times(&cos, &s2, Coeff::ONE)]);
                (cos, sin) = (next_cos, next_sin);
            }
            let expanded = if trig.kind == TrigKind::Cos { cos } else { sin };
            for (factors, k) in expanded {
                let mut all = mono.factors.to_vec();
                all.extend(factors);
                all.sort_unstable_by_key(|(a, _)| *a);
                let m = self.intern_mono(Mono { factors: merge(all).into(), trig: None });
                parts.push(Series::from_term(m, c.mul(k)));
            }
        }
        changed.then(|| self.sum(&parts))
    }

    /// cos(k x) and sin(k x) for 1 ≤ |k| ≤ 2 as sums of products of sin x and cos x.
    fn single(&mut self, (x, k): (Var, i32)) -> (Vec<Product>, Vec<Product>) {
        let (sin, cos) = (self.display_atom(Func::Sin, x), self.display_atom(Func::Cos, x));
        let sign = Coeff::int(i64::from(k.signum()));
        if k.abs() == 1 {
            return (vec![(vec![(cos, 1)], Coeff::ONE)], vec![(vec![(sin, 1)], sign)]);
        }
        let mut pair = vec![(sin, 1), (cos, 1)];
        pair.sort_unstable_by_key(|(a, _)| *a);
        (vec![(vec![], Coeff::ONE), (vec![(sin, 2)], Coeff::int(-2))], vec![(pair, sign.mul(Coeff::int(2)))])
    }

    fn rewrite(&mut self, s: &Series, form: Form) -> Option<Series> {
        let mut parts = Vec::with_capacity(s.len() + 4);
        let mut changed = false;
        for &(m, c) in s.terms() {
            let mono = self.mono(m).clone();
            let Some(trig) = &mono.trig else {
                parts.push(Series::from_term(m, c));
                continue;
            };
            let &[(x, 2)] = &*trig.freq else {
                parts.push(Series::from_term(m, c));
                continue;
            };
            changed = true;
            let rest = mono.factors.to_vec();
            let (sin, cos) = (self.display_atom(Func::Sin, x), self.display_atom(Func::Cos, x));
            let times = |pool: &mut Pool, extra: &[(super::AtomId, i32)], k: Coeff| {
                let mut factors = rest.clone();
                factors.extend_from_slice(extra);
                factors.sort_unstable_by_key(|(a, _)| *a);
                let m = pool.intern_mono(Mono { factors: factors.into(), trig: None });
                Series::from_term(m, k)
            };
            match (trig.kind, form) {
                (TrigKind::Cos, Form::Sines) => {
                    parts.push(times(self, &[], c));
                    parts.push(times(self, &[(sin, 2)], c.mul(Coeff::int(-2))));
                }
                (TrigKind::Cos, Form::Cosines) => {
                    parts.push(times(self, &[(cos, 2)], c.mul(Coeff::int(2))));
                    parts.push(times(self, &[], c.mul(Coeff::int(-1))));
                }
                (TrigKind::Sin, _) => {
                    let mut pair = [(sin, 1), (cos, 1)];
                    pair.sort_unstable_by_key(|(a, _)| *a);
                    parts.push(times(self, &pair, c.mul(Coeff::int(2))));
                }
            }
        }
        changed.then(|| self.sum(&parts))
    }

    /// The atom `sin(x)` or `cos(x)` of a variable, which arithmetic never builds (it makes a Fourier factor).
    fn display_atom(&mut self, func: Func, x: Var) -> AtomId {
        let v = self.var(x);
        let arg = self.intern_series(&v);
        self.intern_atom(Atom::Func { func, arg })
    }
}

/// Every product of one term of `a` and one of `b`, scaled by `sign`.
fn times(a: &[Product], b: &[Product], sign: Coeff) -> Vec<Product> {
    let mut out = Vec::with_capacity(a.len() * b.len());
    for (fa, ca) in a {
        for (fb, cb) in b {
            let mut factors = fa.clone();
            factors.extend_from_slice(fb);
            factors.sort_unstable_by_key(|(atom, _)| *atom);
            out.push((merge(factors), ca.mul(*cb).mul(sign)));
        }
    }
    out
}

/// The concatenation of product lists, like products collected and zero coefficients dropped.
fn sum_of<const N: usize>(lists: [Vec<Product>; N]) -> Vec<Product> {
    let mut out: Vec<Product> = Vec::new();
    for (factors, c) in lists.into_iter().flatten() {
        match out.iter_mut().find(|(f, _)| *f == factors) {
            Some((_, existing)) => *existing = existing.add(c),
            None => out.push((factors, c)),
        }
    }
    out.retain(|(_, c)| !c.is_zero());
    out
}

/// Sorted factors with equal atoms merged by adding their exponents.
fn merge(sorted: Vec<(AtomId, i32)>) -> Vec<(AtomId, i32)> {
    let mut out: Vec<(AtomId, i32)> = Vec::with_capacity(sorted.len());
    for (atom, e) in sorted {
        match out.last_mut() {
            Some((last, exponent)) if *last == atom => *exponent += e,
            _ => out.push((atom, e)),
        }
    }
    out.retain(|&(_, e)| e != 0);
    out
}

#[cfg(test)]
mod tests {
    use crate::symbolic::{Coeff, Pool, Var};

    #[test]
    fn double_angles_print_as_squares_only_when_shorter() {
        let mut pool = Pool::new();
        let x = pool.var(Var::Coord(0));
        let two_x = pool.scale(&x, Coeff::int(2));
        let cos2 = pool.cos(&two_x).unwrap();
        let sixth = Coeff::ratio(1, 6).unwrap();
        // 1/6 − 1/6 cos 2x = 1/3 sin²x.
        let s = pool.scale(&pool.sub(&Pool::constant(Coeff::ONE), &cos2), sixth);
        let t = pool.textbook(&s);
        assert_eq!(pool.to_text(&t, &()), "1/3*sin(q0)^2");
        // 1/6 + 1/6 cos 2x = 1/3 cos²x.
        let s = pool.scale(&pool.add(&Pool::constant(Coeff::ONE), &cos2), sixth);
        let t = pool.textbook(&s);
        assert_eq!(pool.to_text(&t, &()), "1/3*cos(q0)^2");
        // A lone cos 2x stays: rewriting it would add a term.
        assert_eq!(pool.textbook(&cos2), cos2);
        // The values agree.
        let env = |_| 0.7;
        let s = pool.scale(&pool.sub(&Pool::constant(Coeff::ONE), &cos2), sixth);
        let t = pool.textbook(&s);
        assert!((pool.eval(&s, &env) - pool.eval(&t, &env)).abs() < 1e-15);
    }

    #[test]
    fn angle_sums_print_as_products_only_when_shorter() {
        let mut pool = Pool::new();
        let (a, b, c) = (pool.var(Var::Coord(0)), pool.var(Var::Coord(1)), pool.var(Var::Coord(2)));
        let (cos_a, cos_b, sin_b, cos_c) =
            (pool.cos(&a).unwrap(), pool.cos(&b).unwrap(), pool.sin(&b).unwrap(), pool.cos(&c).unwrap());
        // cos a cos b is ½ cos(a + b) + ½ cos(a − b) in the normal form, and prints as the product again.
        let product = pool.mul(&cos_a, &cos_b).unwrap();
        assert_eq!(product.len(), 2);
        let printed = pool.textbook(&product);
        assert_eq!(pool.to_text(&printed, &()), "cos(q0)*cos(q1)");
        // A height of the 3D double pendulum's kind: cos a cos b cos c + sin b (four Fourier terms and one).
        let ab = pool.mul(&cos_a, &cos_b).unwrap();
        let triple = pool.mul(&ab, &cos_c).unwrap();
        let height = pool.add(&triple, &sin_b);
        let t = pool.textbook(&height);
        assert_eq!(t.len(), 2, "{}", pool.to_text(&t, &()));
        // A lone cos(a − b) stays: its product form has two terms.
        let difference = pool.sub(&a, &b);
        let cos_difference = pool.cos(&difference).unwrap();
        assert_eq!(pool.textbook(&cos_difference), cos_difference);
        // Double angles inside a sum: sin(2a + b) = 2 sin a cos a cos b + (1 − 2 sin²a) sin b; the values agree.
        let two_a_b = pool.add(&pool.scale(&a, Coeff::int(2)), &b);
        let (sin_2ab, ac) = (pool.sin(&two_a_b).unwrap(), pool.mul(&cos_a, &cos_c).unwrap());
        let mixed = pool.add(&sin_2ab, &ac);
        for s in [product, height, mixed] {
            let t = pool.textbook(&s);
            for (x, y, z) in [(0.3, -1.1, 2.0), (2.5, 0.4, -0.7)] {
                let env = |v| match v {
                    Var::Coord(0) => x,
                    Var::Coord(1) => y,
                    _ => z,
                };
                assert!((pool.eval(&s, &env) - pool.eval(&t, &env)).abs() < 1e-14);
            }
        }
    }
}
