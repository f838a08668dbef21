//! Differentiation of series: the product rule over monomial factors and the chain rule through atoms.
//!
//! Invariants: the derivative of a canonical series is canonical; derivatives of monomials are memoised per
//! variable, so differentiating many expressions that share monomials does the work once.

use std::ops::Mul as _;

use super::{Atom, AtomId, Coeff, Func, Mono, MonoId, Pool, Series, SymError, TrigKind, Var};

impl Pool {
    /// The partial derivative `∂a/∂v`.
    ///
    /// # Errors
    /// [`SymError::TooLarge`] on expression swell.
    ///
    /// Why it is fast: each term's derivative is read from the memo table in place and its scaled terms pushed
    /// straight into one accumulator, the same terms in the same order as summing the scaled copies, so the
    /// result is the same without a copy of the memoised series and a scaled series per term.
    pub fn diff(&mut self, a: &Series, v: Var) -> Result<Series, SymError> {
        let mut acc = super::arith::Acc::default();
        for &(m, c) in a.terms() {
            if self.mono_vars(m).binary_search(&v).is_err() {
                continue;
            }
            if !self.diff_cache.contains_key(&(m, v)) {
                self.diff_mono(m, v)?;
            }
            let d = &self.diff_cache[&(m, v)];
            // As `scale`: a zero factor gives nothing, and products that vanish are dropped.
            if c.is_zero() {
                continue;
            }
            for &(mono, k) in d.terms() {
                let product = k.mul(c);
                if !product.is_zero() {
                    acc.push(mono, product);
                }
            }
        }
        Ok(acc.finish())
    }

    /// The total time derivative `Σᵢ ∂a/∂qᵢ · q̇ᵢ + ∂a/∂t` over the given coordinates.
    ///
    /// # Errors
    /// [`SymError::TooLarge`] on expression swell.
    pub fn time_derivative(&mut self, a: &Series, coordinates: u16) -> Result<Series, SymError> {
        let mut parts = Vec::new();
        for i in 0..coordinates {
            let d = self.diff(a, Var::Coord(i))?;
            if !d.is_zero() {
                let v = self.var(Var::Vel(i));
                parts.push(self.mul(&d, &v)?);
            }
        }
        parts.push(self.diff(a, Var::Time)?);
        Ok(self.sum(&parts))
    }

    /// Memoises `∂m/∂v` of a monomial in the derivative table, which [`Pool::diff`] reads in place.
    fn diff_mono(&mut self, m: MonoId, v: Var) -> Result<(), SymError> {
        if self.diff_cache.contains_key(&(m, v)) {
            return Ok(());
        }
        let mono = self.mono(m).clone();
        let mut parts = Vec::new();
        for (i, &(atom, e)) in mono.factors.iter().enumerate() {
            if self.atom_vars(atom).binary_search(&v).is_err() {
                continue;
            }
            // e · atom^(e−1) · (the other factors) · ∂atom/∂v
            let mut factors = mono.factors.to_vec();
            if e == 1 {
                factors.remove(i);
            } else {
                factors[i].1 = e - 1;
            }
            let rest = self.normalize(factors, mono.trig.clone())?;
            // ∂v/∂v = 1, and the product of `rest` with the constant one is `rest` itself.
            if *self.atom(atom) == Atom::Var(v) {
                parts.push(self.scale(&rest, Coeff::int(i64::from(e))));
                continue;
            }
            let d_atom = self.diff_atom(atom, v)?;
            let product = self.mul(&rest, &d_atom)?;
            parts.push(self.scale(&product, Coeff::int(i64::from(e))));
        }
        if let Some(trig) = &mono.trig
            && let Some(&(_, k)) = trig.freq.iter().find(|(w, _)| *w == v)
        {
            // d cos(k·v)/dv = −k sin(k·v) and d sin(k·v)/dv = k cos(k·v), with the same canonical frequency.
            let (kind, sign) = match trig.kind {
                TrigKind::Cos => (TrigKind::Sin, -1),
                TrigKind::Sin => (TrigKind::Cos, 1),
            };
            let flipped = super::Trig { kind, freq: trig.freq.clone() };
            let s = self.normalize(mono.factors.to_vec(), Some(flipped))?;
            parts.push(self.scale(&s, Coeff::int(i64::from(sign) * i64::from(k))));
        }
        let d = self.sum(&parts);
        self.diff_cache.insert((m, v), d);
        Ok(())
    }

    fn diff_atom(&mut self, atom: AtomId, v: Var) -> Result<Series, SymError> {
        match self.atom(atom).clone() {
            Atom::Var(w) => Ok(if w == v { Self::constant(Coeff::ONE) } else { Series::zero() }),
            Atom::Root { base, den } => {
                let e = self.series(base).clone();
                let de = self.diff(&e, v)?;
                if den == 1 {
                    return Ok(de);
                }
                // d E^(1/n) = (1/n) · E^(1/n) · E⁻¹ · dE
                let this = self.intern_mono(Mono { factors: Box::new([(atom, 1)]), trig: None });
                let inv = self.recip(&e)?;
                let product = self.mul(&Self::mono_series(this), &inv)?;
                let product = self.mul(&product, &de)?;
                let n = Coeff::ratio(1, i64::from(den)).ok_or(SymError::DivisionByZero)?;
                Ok(self.scale(&product, n))
            }
            Atom::Func { func, arg } => {
                let e = self.series(arg).clone();
                if !func.operands().is_empty() {
                    return self.diff_operands(func, &e, v);
                }
                let de = self.diff(&e, v)?;
                let outer = match func {
                    Func::Sin => self.cos(&e)?,
                    Func::Cos => {
                        let s = self.sin(&e)?;
                        self.neg(&s)
                    }
                    Func::Tan => {
                        let t = self.tan(&e)?;
                        let t2 = self.mul(&t, &t)?;
                        self.add(&Self::constant(Coeff::ONE), &t2)
                    }
                    Func::Exp => self.exp(&e)?,
                    Func::Ln => self.recip(&e)?,
                    Func::Abs => self.signum(&e)?,
                    // The sign is constant on each side of zero; at zero it has no derivative.
                    Func::Signum => return Ok(Series::zero()),
                    Func::Asin => self.arcsine_derivative(&e)?,
                    Func::Acos => {
                        let d = self.arcsine_derivative(&e)?;
                        self.neg(&d)
                    }
                    Func::Atan2 { .. }
                    | Func::Min { .. }
                    | Func::Max { .. }
                    | Func::Clamp { .. }
                    | Func::Select { .. } => {
                        return self.diff_operands(func, &e, v);
                    }
                };
                self.mul(&outer, &de)
            }
        }
    }
}
