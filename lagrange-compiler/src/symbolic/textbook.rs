//! The textbook form of a series, for printing only: double angles of one variable written as squares, so that
//! `1/6 − 1/6 cos(2α)` prints as `1/3 sin(α)²`, as a textbook writes it.
//!
//! Invariants: the result equals its input as a function (cos 2x = 1 − 2 sin²x = 2 cos²x − 1 and
//! sin 2x = 2 sin x cos x); it is chosen only when it has strictly fewer terms than the input, so a series never
//! prints longer than its normal form; the sine and cosine atoms it introduces are for display, and no arithmetic
//! is done on the result (it would not be canonical: the normal form keeps integer multiples of a variable in
//! Fourier factors).

use std::ops::Mul as _;

use super::{Atom, Coeff, Func, Mono, Pool, Series, TrigKind, Var};

/// How a double angle is written.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Form {
    /// cos 2x = 1 − 2 sin²x.
    Sines,
    /// cos 2x = 2 cos²x − 1.
    Cosines,
}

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
        best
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
    fn display_atom(&mut self, func: Func, x: Var) -> super::AtomId {
        let v = self.var(x);
        let arg = self.intern_series(&v);
        self.intern_atom(Atom::Func { func, arg })
    }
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
}
