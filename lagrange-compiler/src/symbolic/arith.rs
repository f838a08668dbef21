//! Arithmetic on series: sums, products, powers, roots, reciprocals and the elementary functions.
//!
//! Every function returns a canonical series (see the module invariants in `symbolic`). Constants are folded,
//! integer combinations under `sin` and `cos` become Fourier factors, and everything else becomes an atom.

use std::ops::{Add as _, Mul as _};

use super::trig::{self, TrigValue};
use super::{Atom, Coeff, Func, MAX_ROOT_DEGREE, MAX_TERMS, Mono, MonoId, Pool, Series, SymError, Trig, TrigKind, Var};

/// The largest magnitude of the power of one factor that derivation handles, 2²⁹: the sum of two such powers (a
/// product), a negation (a reciprocal) and a power one lower (a derivative) all stay within `i32`.
pub(crate) const MAX_EXPONENT: i32 = 1 << 29;

/// The error of a power of one factor beyond [`MAX_EXPONENT`].
const EXPONENT_TOO_LARGE: SymError =
    SymError::Domain("the exponent is too large to derive: the power of one factor must stay within ±2²⁹ = ±536870912");

/// The error of a constant that folds out of the normal range of `f64`.
const OUT_OF_RANGE: SymError = SymError::Domain(
    "a constant folds to a value outside the range of `f64` (an overflow to infinity, or an underflow below \
     2.2e-308 that loses its digits): rescale the quantities, for example to other units",
);

/// `c`, computed from the finite `inputs`, or [`OUT_OF_RANGE`] when it is infinite, NaN or subnormal, or zero
/// while `product` says it is a product of non-zero inputs.
fn in_range(c: Coeff, inputs: &[Coeff], product: bool) -> Result<Coeff, SymError> {
    let escaped = match c {
        Coeff::Rational { num: 0, .. } => product && inputs.iter().all(|i| !i.is_zero()),
        Coeff::Rational { .. } => false,
        Coeff::Float(x) => !x.is_normal(),
    };
    if escaped && inputs.iter().all(|i| i.is_finite()) { Err(OUT_OF_RANGE) } else { Ok(c) }
}

/// The product `a · b` of two coefficients, checked by [`in_range`].
fn product(a: Coeff, b: Coeff) -> Result<Coeff, SymError> {
    in_range(a.mul(b), &[a, b], true)
}

/// Checks that every power of `factors` is within [`MAX_EXPONENT`].
fn check_exponents(factors: &[(super::AtomId, i32)]) -> Result<(), SymError> {
    if factors.iter().all(|&(_, e)| e.checked_abs().is_some_and(|e| e <= MAX_EXPONENT)) {
        Ok(())
    } else {
        Err(EXPONENT_TOO_LARGE)
    }
}

/// Accumulates terms into a canonical series: pushes are appended, and `finish` sorts once and merges equal
/// monomials, which is cheaper than hashing for the short sums of mechanics.
#[derive(Default)]
pub(super) struct Acc {
    terms: Vec<(MonoId, Coeff)>,
}

impl Acc {
    fn with_capacity(n: usize) -> Acc {
        Acc { terms: Vec::with_capacity(n) }
    }

    pub(super) fn push(&mut self, m: MonoId, c: Coeff) {
        self.terms.push((m, c));
    }

    pub(super) fn finish(mut self) -> Series {
        self.terms.sort_unstable_by_key(|(m, _)| *m);
        let mut out: Vec<(MonoId, Coeff)> = Vec::with_capacity(self.terms.len());
        for (m, c) in self.terms {
            match out.last_mut() {
                Some((last, sum)) if *last == m => *sum = sum.add(c),
                _ => out.push((m, c)),
            }
        }
        out.retain(|(_, c)| !c.is_zero());
        Series::from_sorted(out)
    }
}

impl Pool {
    /// The constant series `c`.
    #[must_use]
    pub fn constant(c: Coeff) -> Series {
        if c.is_zero() { Series::zero() } else { Series::from_sorted(vec![(MonoId::ONE, c)]) }
    }

    /// The series of a variable.
    pub fn var(&mut self, v: Var) -> Series {
        let atom = self.intern_atom(Atom::Var(v));
        Self::mono_series(self.atom_mono(atom, 1))
    }

    /// The sum `a + b`.
    #[must_use]
    pub fn add(&self, a: &Series, b: &Series) -> Series {
        self.add_scaled(a, b, Coeff::ONE)
    }

    /// The difference `a − b`.
    #[must_use]
    pub fn sub(&self, a: &Series, b: &Series) -> Series {
        self.add_scaled(a, b, Coeff::MINUS_ONE)
    }

    /// `a + k · b`, merging the sorted term lists.
    #[must_use]
    pub fn add_scaled(&self, a: &Series, b: &Series, k: Coeff) -> Series {
        let (x, y) = (&a.terms, &b.terms);
        let mut out = Vec::with_capacity(x.len() + y.len());
        let (mut i, mut j) = (0, 0);
        while i < x.len() || j < y.len() {
            if j == y.len() || (i < x.len() && x[i].0 < y[j].0) {
                out.push(x[i]);
                i += 1;
            } else if i == x.len() || y[j].0 < x[i].0 {
                let c = y[j].1.mul(k);
                if !c.is_zero() {
                    out.push((y[j].0, c));
                }
                j += 1;
            } else {
                let c = x[i].1.add(y[j].1.mul(k));
                if !c.is_zero() {
                    out.push((x[i].0, c));
                }
                i += 1;
                j += 1;
            }
        }
        Series::from_sorted(out)
    }

    /// The product `k · a` with a constant.
    #[must_use]
    pub fn scale(&self, a: &Series, k: Coeff) -> Series {
        if k.is_zero() {
            return Series::zero();
        }
        Series::from_sorted(a.terms.iter().map(|&(m, c)| (m, c.mul(k))).filter(|(_, c)| !c.is_zero()).collect())
    }

    /// `k · a`, every product checked by [`in_range`].
    fn checked_scale(&self, a: &Series, k: Coeff) -> Result<Series, SymError> {
        if k.is_zero() {
            return Ok(Series::zero());
        }
        let terms: Result<Vec<(MonoId, Coeff)>, SymError> =
            a.terms.iter().map(|&(m, c)| product(c, k).map(|c| (m, c))).collect();
        Ok(Series::from_sorted(terms?))
    }

    /// The negation `−a`.
    #[must_use]
    pub fn neg(&self, a: &Series) -> Series {
        self.scale(a, Coeff::MINUS_ONE)
    }

    /// The sum of many series.
    #[must_use]
    pub fn sum<'a>(&self, items: impl IntoIterator<Item = &'a Series>) -> Series {
        let mut acc = Acc::default();
        for s in items {
            for &(m, c) in &s.terms {
                acc.push(m, c);
            }
        }
        acc.finish()
    }

    /// The product `a · b`, expanded.
    ///
    /// # Errors
    /// [`SymError::TooLarge`] when the expansion would exceed `MAX_TERMS` terms.
    pub fn mul(&mut self, a: &Series, b: &Series) -> Result<Series, SymError> {
        if a.len().saturating_mul(b.len()) > MAX_TERMS.saturating_mul(4) {
            return Err(SymError::TooLarge);
        }
        if let Some(k) = a.as_constant() {
            return self.checked_scale(b, k);
        }
        if let Some(k) = b.as_constant() {
            return self.checked_scale(a, k);
        }
        self.work = self.work.saturating_add(a.len() * b.len());
        if self.work > super::MAX_WORK {
            return Err(SymError::TooLarge);
        }
        let mut acc = Acc::with_capacity(a.len() * b.len());
        for &(ma, ca) in &a.terms {
            for &(mb, cb) in &b.terms {
                let c = product(ca, cb)?;
                self.mul_mono_into(ma, mb, c, &mut acc)?;
            }
        }
        let out = acc.finish();
        if out.len() > MAX_TERMS {
            return Err(SymError::TooLarge);
        }
        Ok(out)
    }

    /// The quotient `a / b`.
    ///
    /// # Errors
    /// [`SymError::DivisionByZero`] when `b` is identically zero; [`SymError::TooLarge`] on expression swell.
    pub fn div(&mut self, a: &Series, b: &Series) -> Result<Series, SymError> {
        let r = self.recip(b)?;
        self.mul(a, &r)
    }

    /// The integer power `aⁿ`; a negative power is a power of the reciprocal, and `a⁰ = 1`.
    ///
    /// # Errors
    /// [`SymError::DivisionByZero`] for a negative power of zero; [`SymError::TooLarge`] on expression swell.
    pub fn powi(&mut self, a: &Series, n: i32) -> Result<Series, SymError> {
        // A power of a constant is a number, checked as it folds; any other must stay derivable.
        if a.as_constant().is_none() && n.checked_abs().is_none_or(|n| n > MAX_EXPONENT) {
            return Err(EXPONENT_TOO_LARGE);
        }
        if n < 0 {
            let r = self.recip(a)?;
            return self.powi(&r, n.checked_neg().ok_or(EXPONENT_TOO_LARGE)?);
        }
        let (mut acc, mut base, mut n) = (Self::constant(Coeff::ONE), a.clone(), n);
        while n > 0 {
            if n & 1 == 1 {
                acc = self.mul(&acc, &base)?;
            }
            n >>= 1;
            if n > 0 {
                base = self.mul(&base, &base)?;
            }
        }
        Ok(acc)
    }

    /// The reciprocal `1 / a`.
    ///
    /// A monomial without a Fourier factor is inverted exactly; any other series `c · S` (with `S` scaled so its
    /// first coefficient is one) becomes `c⁻¹ · S⁻¹` with `S⁻¹` an atom.
    ///
    /// # Errors
    /// [`SymError::DivisionByZero`] when `a` is identically zero.
    pub fn recip(&mut self, a: &Series) -> Result<Series, SymError> {
        let &[(m, c)] = a.terms.as_slice() else {
            let Some(&(_, lead)) = a.terms.first() else {
                return Err(SymError::DivisionByZero);
            };
            let inv = in_range(lead.recip().ok_or(SymError::DivisionByZero)?, &[lead], false)?;
            let normalized = self.checked_scale(a, inv)?;
            let base = self.intern_series(&normalized);
            let atom = self.intern_atom(Atom::Root { base, den: 1 });
            let mono = self.atom_mono(atom, -1);
            return Ok(self.scale(&Self::mono_series(mono), inv));
        };
        let inv = in_range(c.recip().ok_or(SymError::DivisionByZero)?, &[c], false)?;
        let mono = self.mono(m).clone();
        if mono.trig.is_some() {
            let base = self.intern_series(&Self::mono_series(m));
            let atom = self.intern_atom(Atom::Root { base, den: 1 });
            let mono = self.atom_mono(atom, -1);
            return Ok(self.scale(&Self::mono_series(mono), inv));
        }
        let factors: Vec<(super::AtomId, i32)> = mono.factors.iter().map(|&(atom, e)| (atom, -e)).collect();
        let s = self.normalize(factors, None)?;
        Ok(self.scale(&s, inv))
    }

    /// The root `a^(1/n)`; `n = 2` is the square root.
    ///
    /// # Errors
    /// [`SymError::Domain`] for an even root of a negative constant.
    pub fn root(&mut self, a: &Series, n: u32) -> Result<Series, SymError> {
        if n <= 1 {
            return Ok(a.clone());
        }
        if let Some(c) = a.as_constant() {
            return root_of_constant(c, n).map(Self::constant);
        }
        let lead = a.terms[0].1;
        let (scale, normalized) = if lead.is_negative() || lead.is_one() {
            (Coeff::ONE, a.clone())
        } else {
            let inv = in_range(lead.recip().ok_or(SymError::DivisionByZero)?, &[lead], false)?;
            (root_of_constant(lead, n)?, self.checked_scale(a, inv)?)
        };
        let base = self.intern_series(&normalized);
        let atom = self.intern_atom(Atom::Root { base, den: n });
        let mono = self.atom_mono(atom, 1);
        Ok(self.scale(&Self::mono_series(mono), scale))
    }

    /// The square root.
    ///
    /// # Errors
    /// [`SymError::Domain`] for the square root of a negative constant.
    pub fn sqrt(&mut self, a: &Series) -> Result<Series, SymError> {
        self.root(a, 2)
    }

    /// The real power `a^b`: a root for a constant rational exponent with a small denominator, otherwise
    /// `exp(b · ln a)`.
    ///
    /// # Errors
    /// [`SymError::Domain`] when the power of constants is not a real number.
    pub fn powf(&mut self, a: &Series, b: &Series) -> Result<Series, SymError> {
        if let Some(exponent) = b.as_constant() {
            if let Coeff::Rational { num, den } = exponent
                && let (Ok(num), Ok(den)) = (i32::try_from(num), u32::try_from(den))
                && den <= MAX_ROOT_DEGREE
            {
                let r = self.root(a, den)?;
                return self.powi(&r, num);
            }
            if let Some(base) = a.as_constant() {
                let value = base.to_f64().powf(exponent.to_f64());
                if value.is_nan() {
                    return Err(SymError::Domain("a negative number has no real power with a non-integer exponent"));
                }
                // A power of zero is 0, 1 or a pole, as before; any other base must stay in range.
                let value = Coeff::float(value);
                return Ok(Self::constant(if base.is_zero() {
                    value
                } else {
                    in_range(value, &[base, exponent], true)?
                }));
            }
        }
        let ln = self.ln(a)?;
        let product = self.mul(b, &ln)?;
        self.exp(&product)
    }

    /// The sine: folded for a constant, a Fourier factor for an integer combination of variables.
    ///
    /// # Errors
    /// [`SymError::TooLarge`] never in practice; the signature matches the other functions.
    pub fn sin(&mut self, a: &Series) -> Result<Series, SymError> {
        self.trig_of(TrigKind::Sin, a)
    }

    /// The cosine: folded for a constant, a Fourier factor for an integer combination of variables.
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn cos(&mut self, a: &Series) -> Result<Series, SymError> {
        self.trig_of(TrigKind::Cos, a)
    }

    fn trig_of(&mut self, kind: TrigKind, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            let x = c.to_f64();
            return Ok(Self::constant(Coeff::float(if kind == TrigKind::Sin { x.sin() } else { x.cos() })));
        }
        if let Some(freq) = self.as_integer_combination(a) {
            return Ok(match trig::canonical(kind, freq) {
                TrigValue::Zero => Series::zero(),
                TrigValue::Signed(sign, factor) => {
                    let mono = self.intern_mono(Mono { factors: Box::new([]), trig: factor });
                    self.scale(&Self::mono_series(mono), Coeff::int(i64::from(sign)))
                }
            });
        }
        let (func, odd) = match kind {
            TrigKind::Sin => (Func::Sin, true),
            TrigKind::Cos => (Func::Cos, false),
        };
        Ok(self.odd_or_even_func(func, odd, a))
    }

    /// The tangent.
    ///
    /// # Errors
    /// Never in practice; the signature matches the other functions.
    pub fn tan(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            return Ok(Self::constant(Coeff::float(c.to_f64().tan())));
        }
        Ok(self.odd_or_even_func(Func::Tan, true, a))
    }

    /// The exponential.
    ///
    /// # Errors
    /// [`SymError::Domain`] for the exponential of a constant beyond the range of `f64`.
    pub fn exp(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            // exp never is zero: an underflow to zero is out of range, as an overflow is.
            return Ok(Self::constant(in_range(Coeff::float(c.to_f64().exp()), &[Coeff::ONE], true)?));
        }
        Ok(self.func_atom(Func::Exp, a))
    }

    /// The natural logarithm; `ln(exp(x))` is `x`.
    ///
    /// # Errors
    /// [`SymError::Domain`] for the logarithm of a constant that is not positive.
    pub fn ln(&mut self, a: &Series) -> Result<Series, SymError> {
        if let Some(c) = a.as_constant() {
            if c.is_negative() || c.is_zero() {
                return Err(SymError::Domain("`ln` needs a positive argument"));
            }
            return Ok(Self::constant(Coeff::float(c.to_f64().ln())));
        }
        if let &[(m, c)] = a.terms.as_slice()
            && c.is_one()
            && let (&[(atom, 1)], None) = (&*self.mono(m).factors, &self.mono(m).trig)
            && let Atom::Func { func: Func::Exp, arg } = *self.atom(atom)
        {
            return Ok(self.series(arg).clone());
        }
        Ok(self.func_atom(Func::Ln, a))
    }

    /// `f(a)` for an odd (`f(−a) = −f(a)`) or even function, with the sign of `a` normalised so that its first
    /// coefficient is positive.
    fn odd_or_even_func(&mut self, func: Func, odd: bool, a: &Series) -> Series {
        if a.terms[0].1.is_negative() {
            let flipped = self.neg(a);
            let s = self.func_atom(func, &flipped);
            return if odd { self.neg(&s) } else { s };
        }
        self.func_atom(func, a)
    }

    fn func_atom(&mut self, func: Func, a: &Series) -> Series {
        let arg = self.intern_series(a);
        let atom = self.intern_atom(Atom::Func { func, arg });
        Self::mono_series(self.atom_mono(atom, 1))
    }

    /// The frequency vector when `a` is `Σ kᵢ vᵢ` with integer `kᵢ` and no constant term.
    fn as_integer_combination(&self, a: &Series) -> Option<Vec<(Var, i32)>> {
        let mut freq = Vec::with_capacity(a.len());
        for &(m, c) in &a.terms {
            let mono = self.mono(m);
            let (&[(atom, 1)], None) = (&*mono.factors, &mono.trig) else {
                return None;
            };
            let Atom::Var(v) = *self.atom(atom) else {
                return None;
            };
            freq.push((v, i32::try_from(c.as_integer()?).ok()?));
        }
        freq.sort_unstable_by_key(|(v, _)| *v);
        Some(freq)
    }

    /// Adds `c` times the product of two monomials to an accumulator, from the product cache when it is there.
    fn mul_mono_into(&mut self, a: MonoId, b: MonoId, c: Coeff, acc: &mut Acc) -> Result<(), SymError> {
        if a == MonoId::ONE || b == MonoId::ONE {
            acc.push(if a == MonoId::ONE { b } else { a }, c);
            return Ok(());
        }
        let key = if a <= b { (a, b) } else { (b, a) };
        if let Some(s) = self.mul_cache.get(&key) {
            for &(m, k) in &s.terms {
                acc.push(m, c.mul(k));
            }
            return Ok(());
        }
        let product = self.mul_mono(a, b)?;
        for &(m, k) in &product.terms {
            acc.push(m, c.mul(k));
        }
        Ok(())
    }

    /// The product of two monomials as a series (a Fourier product gives two terms; a reduced root may give more).
    pub(super) fn mul_mono(&mut self, a: MonoId, b: MonoId) -> Result<Series, SymError> {
        if a == MonoId::ONE {
            return Ok(Self::mono_series(b));
        }
        if b == MonoId::ONE {
            return Ok(Self::mono_series(a));
        }
        let key = if a <= b { (a, b) } else { (b, a) };
        if let Some(s) = self.mul_cache.get(&key) {
            return Ok(s.clone());
        }
        let (x, y) = (self.mono(a).clone(), self.mono(b).clone());
        let factors = merge_factors(&x.factors, &y.factors)?;
        let out = match (&x.trig, &y.trig) {
            (None, None) => self.normalize(factors, None)?,
            (Some(t), None) | (None, Some(t)) => self.normalize(factors, Some(t.clone()))?,
            (Some(s), Some(t)) => {
                let mut acc = Acc::default();
                for (c, trig) in trig::product(s, t) {
                    let part = self.normalize(factors.clone(), trig)?;
                    for &(m, k) in &part.terms {
                        acc.push(m, c.mul(k));
                    }
                }
                acc.finish()
            }
        };
        self.mul_cache.insert(key, out.clone());
        Ok(out)
    }

    /// Interns a monomial from sorted factors, first reducing roots raised to powers beyond their degree
    /// (`sqrt(E)³ = E · sqrt(E)`), positive powers of reciprocal atoms (`(E⁻¹)⁻¹ = E`) and squares of cosines that
    /// are not Fourier factors (`cos²u = 1 − sin²u`).
    pub(super) fn normalize(
        &mut self,
        factors: Vec<(super::AtomId, i32)>,
        trig: Option<Trig>,
    ) -> Result<Series, SymError> {
        check_exponents(&factors)?;
        let mut kept = Vec::with_capacity(factors.len());
        let mut extra = Vec::new();
        let mut pythagorean = Vec::new();
        for (atom, e) in factors {
            match *self.atom(atom) {
                Atom::Root { base, den } if (den == 1 && e > 0) || (den > 1 && e.unsigned_abs() >= den) => {
                    let den = i32::try_from(den).map_err(|_| SymError::TooLarge)?;
                    let (q, r) = (e / den, e % den);
                    if r != 0 {
                        kept.push((atom, r));
                    }
                    extra.push((base, q));
                }
                // cos²u = 1 − sin²u for an argument that is not a Fourier frequency (`a·θ`, `ω·t`), so that
                // polynomials in sin u and cos u have one form, with cos u to at most the first power.
                Atom::Func { func: Func::Cos, arg } if e >= 2 => {
                    if e % 2 != 0 {
                        kept.push((atom, 1));
                    }
                    pythagorean.push((arg, e / 2));
                }
                _ => kept.push((atom, e)),
            }
        }
        self.absorb_roots(&mut kept);
        let mono = self.intern_mono(Mono { factors: kept.into(), trig });
        let mut out = Self::mono_series(mono);
        for (base, q) in extra {
            let base = self.series(base).clone();
            let power = self.powi(&base, q)?;
            out = self.mul(&out, &power)?;
        }
        for (arg, q) in pythagorean {
            let sin = self.func_atom(Func::Sin, &self.series(arg).clone());
            let sin2 = self.mul(&sin, &sin)?;
            let cos2 = self.sub(&Self::constant(Coeff::ONE), &sin2);
            let power = self.powi(&cos2, q)?;
            out = self.mul(&out, &power)?;
        }
        Ok(out)
    }
}

impl Pool {
    /// Gives every root `B^(r/n)` the same sign of exponent as the power of `B` beside it, so that one value has
    /// one form: `sqrt(x) · x⁻¹` becomes `sqrt(x)⁻¹`, and `sqrt(x + y) · (x + y)⁻¹` becomes `sqrt(x + y)⁻¹`.
    ///
    /// `factors` is sorted, and every root exponent is already below its degree in magnitude.
    fn absorb_roots(&mut self, factors: &mut Vec<(super::AtomId, i32)>) {
        let roots: Vec<(super::AtomId, super::SeriesId, u32)> = factors
            .iter()
            .filter_map(|&(atom, _)| match *self.atom(atom) {
                Atom::Root { base, den } if den > 1 => Some((atom, base, den)),
                _ => None,
            })
            .collect();
        for (root, base, den) in roots {
            let Some(r) = factors.iter().find(|(a, _)| *a == root).map(|f| f.1) else {
                continue;
            };
            let den = i32::try_from(den).unwrap_or(i32::MAX);
            // B as a list of factors whose power ±1 may stand beside the root.
            let b_factors: Vec<(super::AtomId, i32)> = match self.series(base).terms() {
                &[(m, c)] if c.is_one() && self.mono(m).trig.is_none() => self.mono(m).factors.to_vec(),
                _ => match self.atom_ids.get(&Atom::Root { base, den: 1 }) {
                    Some(&reciprocal) => vec![(reciprocal, 1)],
                    None => continue,
                },
            };
            // The power of B to move into the root: B⁻¹ when the root's exponent is positive, B when negative.
            let step = if r > 0 { -1 } else { 1 };
            let contains = b_factors.iter().all(|&(atom, k)| {
                factors.iter().any(|&(a, e)| a == atom && e.signum() == (step * k).signum() && e.abs() >= k.abs())
            });
            if !contains {
                continue;
            }
            for &(atom, k) in &b_factors {
                if let Some(f) = factors.iter_mut().find(|(a, _)| *a == atom) {
                    f.1 -= step * k;
                }
            }
            if let Some(f) = factors.iter_mut().find(|(a, _)| *a == root) {
                f.1 = r + step * den;
            }
            factors.retain(|(_, e)| *e != 0);
        }
    }
}

/// Merges two sorted factor lists, adding exponents and dropping those that cancel.
///
/// # Errors
/// [`SymError::Domain`] for a sum of exponents beyond [`MAX_EXPONENT`].
fn merge_factors(
    a: &[(super::AtomId, i32)],
    b: &[(super::AtomId, i32)],
) -> Result<Vec<(super::AtomId, i32)>, SymError> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            let e = a[i].1.checked_add(b[j].1).filter(|e| e.unsigned_abs() <= MAX_EXPONENT.unsigned_abs());
            let e = e.ok_or(EXPONENT_TOO_LARGE)?;
            if e != 0 {
                out.push((a[i].0, e));
            }
            i += 1;
            j += 1;
        }
    }
    Ok(out)
}

/// `c^(1/n)` for a constant, exact when numerator and denominator are perfect powers.
fn root_of_constant(c: Coeff, n: u32) -> Result<Coeff, SymError> {
    if c.is_negative() {
        return Err(SymError::Domain("a root needs a non-negative argument"));
    }
    if let Coeff::Rational { num, den } = c
        && let (Some(p), Some(q)) = (exact_root(num, n), exact_root(den, n))
    {
        return Ok(Coeff::ratio(p, q).expect("the root of a positive denominator is positive"));
    }
    Ok(Coeff::float(c.to_f64().powf(1.0 / f64::from(n))))
}

/// The integer `r ≥ 0` with `rⁿ = x`, if there is one.
fn exact_root(x: i64, n: u32) -> Option<i64> {
    let guess = (x as f64).powf(1.0 / f64::from(n)).round() as i64;
    (guess.saturating_sub(1)..=guess.saturating_add(1)).find(|r| *r >= 0 && r.checked_pow(n) == Some(x))
}
