//! The non-smooth functions of the engine (abs, signum, min, max, clamp, the piecewise expression) and the inverse
//! trigonometric ones (atan2, asin, acos): their constructors, folded for constants, and their derivatives.
//!
//! Invariants: a function of constants is its value (the value `f64` computes, so that generated code and the
//! folded constant agree); `abs` and `asin` take an argument whose first coefficient is positive (`|−a| = |a|`,
//! `asin(−a) = −asin(a)`); `min` and `max` order their two operands by interning, so `min(a, b)` and `min(b, a)`
//! are one atom; a piecewise expression with equal branches is that branch. The derivative of a non-smooth
//! function is the derivative of the branch in force, the classical derivative wherever it exists.

use super::{Atom, Coeff, Func, Pool, Series, SymError};

impl Pool {
    /// The atom `func(a)` as a series.
    fn nonsmooth_atom(&mut self, func: Func, a: &Series) -> Series {
        let arg = self.intern_series(a);
        let atom = self.intern_atom(Atom::Func { func, arg });
        Self::mono_series(self.atom_mono(atom, 1))
    }

    /// The absolute value; `|−a|` is `|a|`.
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn abs(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            return Ok(Self::constant(c.abs()));
        }
        let a = if a.terms[0].1.is_negative() { self.neg(a) } else { a.clone() };
        Ok(self.nonsmooth_atom(Func::Abs, &a))
    }

    /// The sign as `f64::signum` gives it (1 at `+0.0`).
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn signum(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            return Ok(Self::constant(Coeff::int(if c.is_negative() { -1 } else { 1 })));
        }
        Ok(self.nonsmooth_atom(Func::Signum, a))
    }

    /// The arcsine; `asin(−a)` is `−asin(a)`.
    ///
    /// # Errors
    /// [`SymError::Domain`] for a constant outside [−1, 1].
    pub fn asin(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            let x = c.to_f64();
            if x.abs() > 1.0 {
                return Err(SymError::Domain("`asin` needs an argument in [-1, 1]"));
            }
            return Ok(Self::constant(Coeff::float(x.asin())));
        }
        if a.terms[0].1.is_negative() {
            let flipped = self.neg(a);
            let s = self.nonsmooth_atom(Func::Asin, &flipped);
            return Ok(self.neg(&s));
        }
        Ok(self.nonsmooth_atom(Func::Asin, a))
    }

    /// The arccosine.
    ///
    /// # Errors
    /// [`SymError::Domain`] for a constant outside [−1, 1].
    pub fn acos(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            let x = c.to_f64();
            if x.abs() > 1.0 {
                return Err(SymError::Domain("`acos` needs an argument in [-1, 1]"));
            }
            return Ok(Self::constant(Coeff::float(x.acos())));
        }
        Ok(self.nonsmooth_atom(Func::Acos, a))
    }

    /// `atan2(y, x)`, the angle of the point (x, y).
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn atan2(&mut self, y: &Series, x: &Series) -> Result<Series, SymError> {
        if let (Some(cy), Some(cx)) = (y.as_constant(), x.as_constant()) {
            return Ok(Self::constant(Coeff::float(cy.to_f64().atan2(cx.to_f64()))));
        }
        let x = self.intern_series(x);
        Ok(self.nonsmooth_atom(Func::Atan2 { x }, y))
    }

    /// The smaller of `a` and `b`.
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn min(&mut self, a: &Series, b: &Series) -> Result<Series, SymError> {
        Ok(self.extremum(a, b, false))
    }

    /// The larger of `a` and `b`.
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn max(&mut self, a: &Series, b: &Series) -> Result<Series, SymError> {
        Ok(self.extremum(a, b, true))
    }

    fn extremum(&mut self, a: &Series, b: &Series, larger: bool) -> Series {
        if a == b {
            return a.clone();
        }
        if let (Some(ca), Some(cb)) = (a.as_constant(), b.as_constant()) {
            let (x, y) = (ca.to_f64(), cb.to_f64());
            let first = if larger { x >= y } else { x <= y };
            return if first { a.clone() } else { b.clone() };
        }
        let (ia, ib) = (self.intern_series(a), self.intern_series(b));
        let (arg, other) = if ia <= ib { (a, ib) } else { (b, ia) };
        let func = if larger { Func::Max { other } } else { Func::Min { other } };
        self.nonsmooth_atom(func, arg)
    }

    /// `x` clamped to `[lo, hi]`: `lo` where `x < lo`, `hi` where `x > hi`, else `x`.
    ///
    /// # Errors
    /// [`SymError::Domain`] when both bounds are constants and `lo > hi`.
    pub fn clamp(&mut self, x: &Series, lo: &Series, hi: &Series) -> Result<Series, SymError> {
        if let (Some(l), Some(h)) = (lo.as_constant(), hi.as_constant()) {
            if l.to_f64() > h.to_f64() {
                return Err(SymError::Domain("`clamp` needs its lower bound at most its upper bound"));
            }
            if let Some(c) = x.as_constant() {
                let v = c.to_f64();
                return Ok(if v < l.to_f64() {
                    lo.clone()
                } else if v > h.to_f64() {
                    hi.clone()
                } else {
                    x.clone()
                });
            }
        }
        if lo == hi {
            return Ok(lo.clone());
        }
        let (lo, hi) = (self.intern_series(lo), self.intern_series(hi));
        Ok(self.nonsmooth_atom(Func::Clamp { lo, hi }, x))
    }

    /// `if d > 0 { then } else { otherwise }` (`d ≥ 0` when not `strict`).
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn select(&mut self, strict: bool, d: &Series, then: &Series, otherwise: &Series) -> Result<Series, SymError> {
        if then == otherwise {
            return Ok(then.clone());
        }
        if let Some(c) = d.as_constant() {
            let holds = if strict { !c.is_negative() && !c.is_zero() } else { !c.is_negative() };
            return Ok(if holds { then.clone() } else { otherwise.clone() });
        }
        let (then, otherwise) = (self.intern_series(then), self.intern_series(otherwise));
        Ok(self.nonsmooth_atom(Func::Select { strict, then, otherwise }, d))
    }

    /// The derivative `∂f(e, …)/∂v` of a function of several series, by branch where it has branches.
    pub(super) fn diff_operands(&mut self, func: Func, e: &Series, v: super::Var) -> Result<Series, SymError> {
        let de = self.diff(e, v)?;
        match func {
            Func::Atan2 { x } => {
                // d atan2(y, x) = (x dy − y dx) / (x² + y²), the smooth gradient of the angle.
                let x = self.series(x).clone();
                let dx = self.diff(&x, v)?;
                let (a, b) = (self.mul(&x, &de)?, self.mul(e, &dx)?);
                let numerator = self.sub(&a, &b);
                if numerator.is_zero() {
                    return Ok(numerator);
                }
                let (xx, yy) = (self.mul(&x, &x)?, self.mul(e, e)?);
                let denominator = self.add(&xx, &yy);
                self.div(&numerator, &denominator)
            }
            Func::Min { other } | Func::Max { other } => {
                // min(a, b) is a where a < b, that is b − a > 0; max(a, b) is a where a − b > 0.
                let b = self.series(other).clone();
                let db = self.diff(&b, v)?;
                let d = if matches!(func, Func::Min { .. }) { self.sub(&b, e) } else { self.sub(e, &b) };
                self.select(true, &d, &de, &db)
            }
            Func::Clamp { lo, hi } => {
                let (lo, hi) = (self.series(lo).clone(), self.series(hi).clone());
                let (dlo, dhi) = (self.diff(&lo, v)?, self.diff(&hi, v)?);
                let (below, above) = (self.sub(&lo, e), self.sub(e, &hi));
                let inner = self.select(true, &above, &dhi, &de)?;
                self.select(true, &below, &dlo, &inner)
            }
            Func::Select { strict, then, otherwise } => {
                let (a, b) = (self.series(then).clone(), self.series(otherwise).clone());
                let (da, db) = (self.diff(&a, v)?, self.diff(&b, v)?);
                self.select(strict, e, &da, &db)
            }
            Func::Sin
            | Func::Cos
            | Func::Tan
            | Func::Exp
            | Func::Ln
            | Func::Abs
            | Func::Signum
            | Func::Asin
            | Func::Acos => {
                Err(SymError::Domain("internal error: a function of one argument differentiated as one of several"))
            }
        }
    }

    /// `1 / √(1 − e²)`, the derivative of the arcsine.
    pub(super) fn arcsine_derivative(&mut self, e: &Series) -> Result<Series, SymError> {
        let square = self.mul(e, e)?;
        let one_minus = self.sub(&Self::constant(Coeff::ONE), &square);
        let root = self.sqrt(&one_minus)?;
        self.recip(&root)
    }
}
