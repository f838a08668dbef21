//! The symbolic engine: a canonical normal form for the expressions of mechanics, hash-consed in a [`Pool`].
//!
//! An expression is a [`Series`]: a sum of terms `c · m` where `c` is a [`Coeff`] and `m` a monomial. A monomial
//! ([`Mono`]) is a product of atoms raised to integer powers times at most one Fourier factor `cos(k·v)` or
//! `sin(k·v)`, where `k` is an integer vector over the variables. Atoms are variables, roots and reciprocals of
//! series, and functions of series that are not Fourier factors (for example `exp(x)` or `sin(x·y)`).
//!
//! Invariants, upheld by every operation of the pool:
//! - atoms, monomials and series used as arguments are hash-consed: equal structure means equal id, so a common
//!   subexpression exists once;
//! - children are interned before their parents (the arena is in topological order);
//! - a series has its terms sorted by monomial id, no two terms with the same monomial and no zero coefficient;
//! - a monomial has its factors sorted by atom id, no zero exponent, and a Fourier factor whose frequency vector is
//!   sorted by variable and starts with a positive entry (`cos(−a) = cos a`, `sin(−a) = −sin a`);
//! - products of Fourier factors are reduced to sums by the product-to-sum formulas, so `sin²x + cos²x` is `1`
//!   and `cos a cos b + sin a sin b` is `cos(a − b)`: trigonometric polynomials have a unique form;
//! - a root `E^(1/n)` raised to a power of magnitude at least `n` is reduced, so `sqrt(E)²` is `E`;
//! - a cosine atom (of an argument that is not an integer combination of variables, such as `a·θ`) appears to at
//!   most the first power: `cos²u` is `1 − sin²u`, so `sin²u + cos²u` is `1` for every argument.
//!
//! Within the polynomial-trigonometric fragment the form is canonical: two expressions are equal as functions if
//! and only if their series are equal. Beyond it (roots, reciprocals of sums, other functions) it is a sound
//! simplification, never a wrong one.

mod arith;
mod coeff;
mod diff;
mod eval;
pub(crate) mod latex;
mod nonsmooth;
mod print;
mod textbook;
mod trig;

use crate::hash::FxHashMap;
use std::fmt;

pub use coeff::Coeff;
pub(crate) use latex::LatexNames;
pub(crate) use print::Names;
pub(crate) use trig::Trig;
pub use trig::TrigKind;

/// A variable of the symbolic engine.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    /// The generalized coordinate of this index.
    Coord(u16),
    /// The generalized velocity of this index, the time derivative of the coordinate.
    Vel(u16),
    /// The parameter of this index.
    Param(u16),
    /// Time.
    Time,
    /// The input of this index.
    Input(u16),
    /// The generalized acceleration of this index, an argument of emitted inverse dynamics.
    Acc(u16),
    /// The generalized force of this index, an argument of emitted forward dynamics.
    Force(u16),
}

impl Var {
    /// The coordinate of index `k`. Indices saturate at `u16::MAX`, which no declaration reaches: the front end
    /// refuses systems of that size before any variable is made.
    #[must_use]
    pub fn coord(k: usize) -> Var {
        Var::Coord(saturating_index(k))
    }

    /// The velocity of index `k`.
    #[must_use]
    pub fn vel(k: usize) -> Var {
        Var::Vel(saturating_index(k))
    }

    /// The input of index `k`.
    #[must_use]
    pub fn input(k: usize) -> Var {
        Var::Input(saturating_index(k))
    }

    /// The acceleration of index `k`.
    #[must_use]
    pub fn acc(k: usize) -> Var {
        Var::Acc(saturating_index(k))
    }

    /// The generalized force of index `k`.
    #[must_use]
    pub fn force(k: usize) -> Var {
        Var::Force(saturating_index(k))
    }

    /// The index of an indexed variable, `None` for time.
    #[must_use]
    pub fn index(self) -> Option<usize> {
        match self {
            Var::Coord(k) | Var::Vel(k) | Var::Param(k) | Var::Input(k) | Var::Acc(k) | Var::Force(k) => {
                Some(usize::from(k))
            }
            Var::Time => None,
        }
    }
}

/// `k` as a variable's index, saturating (see [`Var::coord`]).
pub(crate) fn saturating_index(k: usize) -> u16 {
    u16::try_from(k).unwrap_or(u16::MAX)
}

/// The id of an interned [`Atom`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct AtomId(u32);

/// The id of an interned `Mono`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct MonoId(u32);

/// The id of an interned [`Series`] (only series used inside atoms are interned).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct SeriesId(u32);

/// A function applied to a series that is not a Fourier factor.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Func {
    /// The sine of an argument that is not an integer combination of variables.
    Sin,
    /// The cosine of an argument that is not an integer combination of variables.
    Cos,
    /// The tangent.
    Tan,
    /// The exponential.
    Exp,
    /// The natural logarithm.
    Ln,
    /// The absolute value `|x|`, whose derivative is [`Func::Signum`] away from zero.
    Abs,
    /// The sign as Rust's `f64::signum` computes it: 1 for `+0.0` and positive numbers, −1 for `−0.0` and negative
    /// ones; its derivative is zero away from zero.
    Signum,
    /// The arcsine, smooth on (−1, 1).
    Asin,
    /// The arccosine, smooth on (−1, 1).
    Acos,
    /// `atan2(y, x)` of the argument `y` and this `x`, the angle of the point (x, y), smooth away from the origin
    /// except for its jump of 2π across the negative x-axis.
    Atan2 {
        /// The second argument, `x`.
        x: SeriesId,
    },
    /// The smaller of the argument and `other`, as Rust's `f64::min` picks it.
    Min {
        /// The second argument.
        other: SeriesId,
    },
    /// The larger of the argument and `other`, as Rust's `f64::max` picks it.
    Max {
        /// The second argument.
        other: SeriesId,
    },
    /// The argument clamped to `[lo, hi]`: `lo` below it, `hi` above it (simba's `RealField::clamp`, which does
    /// not panic when `lo > hi`, unlike `f64::clamp`).
    Clamp {
        /// The lower bound.
        lo: SeriesId,
        /// The upper bound.
        hi: SeriesId,
    },
    /// A piecewise expression `if d > 0 { then } else { otherwise }` of the argument `d` (`d ≥ 0` when not
    /// `strict`), from Rust's `if a > b { … } else { … }` with `d = a − b`.
    Select {
        /// Whether the comparison is `>` rather than `≥`.
        strict: bool,
        /// The value where the condition holds.
        then: SeriesId,
        /// The value where it does not.
        otherwise: SeriesId,
    },
}

impl Func {
    /// The series a function reads besides its argument, in a fixed order.
    #[must_use]
    pub fn operands(self) -> Vec<SeriesId> {
        match self {
            Func::Atan2 { x } => vec![x],
            Func::Min { other } | Func::Max { other } => vec![other],
            Func::Clamp { lo, hi } => vec![lo, hi],
            Func::Select { then, otherwise, .. } => vec![then, otherwise],
            _ => Vec::new(),
        }
    }
}

/// A factor of a monomial.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Atom {
    /// A variable.
    Var(Var),
    /// `base^(1/den)`: a square root for `den = 2`; the base itself for `den = 1`, used with negative exponents for
    /// the reciprocal of a series that is not a monomial.
    Root {
        /// The series under the root.
        base: SeriesId,
        /// The root's degree, at least 1.
        den: u32,
    },
    /// A function of a series.
    Func {
        /// The function.
        func: Func,
        /// Its argument.
        arg: SeriesId,
    },
}

/// A monomial: a product of atoms with integer exponents and at most one Fourier factor.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Mono {
    /// The factors, sorted by atom id, with nonzero exponents.
    pub factors: Box<[(AtomId, i32)]>,
    /// The Fourier factor, if any.
    pub trig: Option<Trig>,
}

/// A sum of terms `coefficient · monomial` in canonical order.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Default)]
pub struct Series {
    terms: Vec<(MonoId, Coeff)>,
}

impl Series {
    /// The zero series.
    #[must_use]
    pub fn zero() -> Series {
        Series { terms: Vec::new() }
    }

    /// The terms, sorted by monomial id.
    #[must_use]
    pub fn terms(&self) -> &[(MonoId, Coeff)] {
        &self.terms
    }

    /// Whether the series is identically zero.
    #[must_use]
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The number of terms.
    #[must_use]
    pub fn len(&self) -> usize {
        self.terms.len()
    }

    /// Whether the series has no terms (is zero).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// The value when the series is a constant (zero included).
    #[must_use]
    pub fn as_constant(&self) -> Option<Coeff> {
        match self.terms.as_slice() {
            [] => Some(Coeff::ZERO),
            [(MonoId::ONE, c)] => Some(*c),
            _ => None,
        }
    }

    /// The series of a single term.
    #[must_use]
    pub fn from_term(m: MonoId, c: Coeff) -> Series {
        if c.is_zero() { Series::zero() } else { Series::from_sorted(vec![(m, c)]) }
    }

    /// Builds a series from terms that are already canonical: sorted, merged, nonzero.
    fn from_sorted(terms: Vec<(MonoId, Coeff)>) -> Series {
        debug_assert!(terms.windows(2).all(|w| w[0].0 < w[1].0));
        debug_assert!(terms.iter().all(|(_, c)| !c.is_zero()));
        Series { terms }
    }
}

impl AtomId {
    /// The atom's index in the pool, in interning order.
    #[must_use]
    pub fn index(self) -> u32 {
        self.0
    }
}

impl MonoId {
    /// The empty monomial, the constant one.
    pub const ONE: MonoId = MonoId(0);

    /// The monomial's index in the pool, in interning order, for tables indexed by monomial.
    #[must_use]
    pub fn index(self) -> u32 {
        self.0
    }
}

/// Why an operation has no value: the expression is undefined for every value of its variables.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum SymError {
    /// A division by an expression that is identically zero.
    DivisionByZero,
    /// A function applied outside its domain everywhere, for example `ln(0)` or `sqrt(-1)`.
    Domain(&'static str),
    /// An expansion would exceed `MAX_TERMS`.
    TooLarge,
}

impl fmt::Display for SymError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SymError::DivisionByZero => f.write_str("division by an expression that is identically zero"),
            SymError::Domain(what) => write!(f, "{what}"),
            SymError::TooLarge => write!(
                f,
                "the expression is too large to expand: beyond {MAX_TERMS} terms or {MAX_WORK} monomial products; \
                 keep powers of long sums small or introduce intermediate coordinates"
            ),
        }
    }
}

/// The largest number of terms an expanded series may have; beyond it derivation stops with an error rather than
/// grinding through an expression swell. Mechanical systems of practical size stay far below it (the kinetic energy
/// of a planar ten-link chain has under a thousand terms).
pub(crate) const MAX_TERMS: usize = 50_000;

/// The largest number of monomial products one derivation may compute; beyond it the derivation stops with
/// [`SymError::TooLarge`] in a fraction of a second rather than grinding through an expansion that would fail
/// [`MAX_TERMS`] anyway. A planar ten-link chain needs about 1% of it.
pub(crate) const MAX_WORK: usize = 20_000_000;

/// The largest root degree kept exactly: `x.powf(p / q)` with `q` up to this becomes a root; beyond it, a general
/// power `exp(y · ln x)`.
pub(crate) const MAX_ROOT_DEGREE: u32 = 12;

/// The hash-consing arena that owns every atom, monomial and interned series.
#[derive(Clone, Debug)]
pub struct Pool {
    atoms: Vec<Atom>,
    atom_ids: FxHashMap<Atom, AtomId>,
    /// The variables each atom depends on, sorted.
    atom_vars: Vec<Box<[Var]>>,
    monos: Vec<Mono>,
    mono_ids: FxHashMap<Mono, MonoId>,
    /// The variables each monomial depends on, sorted.
    mono_vars: Vec<Box<[Var]>>,
    series: Vec<Series>,
    series_ids: FxHashMap<Series, SeriesId>,
    mul_cache: FxHashMap<(MonoId, MonoId), Series>,
    diff_cache: FxHashMap<(MonoId, Var), Series>,
    /// The number of monomial products computed, bounded by [`MAX_WORK`].
    work: usize,
}

impl Default for Pool {
    fn default() -> Self {
        Self::new()
    }
}

impl Pool {
    /// A pool holding only the constant monomial.
    #[must_use]
    pub fn new() -> Pool {
        let mut pool = Pool {
            atoms: Vec::new(),
            atom_ids: FxHashMap::default(),
            atom_vars: Vec::new(),
            monos: Vec::new(),
            mono_ids: FxHashMap::default(),
            mono_vars: Vec::new(),
            series: Vec::new(),
            series_ids: FxHashMap::default(),
            mul_cache: FxHashMap::default(),
            diff_cache: FxHashMap::default(),
            work: 0,
        };
        let one = pool.intern_mono(Mono::default());
        debug_assert_eq!(one, MonoId::ONE);
        pool
    }

    /// The atom of an id.
    #[must_use]
    pub fn atom(&self, id: AtomId) -> &Atom {
        &self.atoms[id.0 as usize]
    }

    /// The monomial of an id.
    #[must_use]
    pub fn mono(&self, id: MonoId) -> &Mono {
        &self.monos[id.0 as usize]
    }

    /// The interned series of an id.
    #[must_use]
    pub fn series(&self, id: SeriesId) -> &Series {
        &self.series[id.0 as usize]
    }

    /// The variables an atom depends on, sorted.
    #[must_use]
    pub fn atom_vars(&self, id: AtomId) -> &[Var] {
        &self.atom_vars[id.0 as usize]
    }

    /// The variables a monomial depends on, sorted.
    #[must_use]
    pub fn mono_vars(&self, id: MonoId) -> &[Var] {
        &self.mono_vars[id.0 as usize]
    }

    /// The variables a series depends on, sorted.
    #[must_use]
    pub fn vars(&self, s: &Series) -> Vec<Var> {
        let mut vars: Vec<Var> = s.terms.iter().flat_map(|(m, _)| self.mono_vars(*m).iter().copied()).collect();
        vars.sort_unstable();
        vars.dedup();
        vars
    }

    /// Whether a series depends on a variable.
    #[must_use]
    pub fn depends_on(&self, s: &Series, var: Var) -> bool {
        s.terms.iter().any(|(m, _)| self.mono_vars(*m).binary_search(&var).is_ok())
    }

    /// Whether a series depends on any variable accepted by `pred`.
    #[must_use]
    pub fn depends_on_any(&self, s: &Series, pred: impl Fn(Var) -> bool) -> bool {
        s.terms.iter().any(|(m, _)| self.mono_vars(*m).iter().any(|v| pred(*v)))
    }

    /// The number of atoms, monomials and interned series, a measure of the work done.
    #[must_use]
    pub fn size(&self) -> (usize, usize, usize) {
        (self.atoms.len(), self.monos.len(), self.series.len())
    }

    /// A copy of the arena for printing, without the memo tables of products and derivatives: the textbook form
    /// only interns, so the copy needs the atoms, monomials and series but not the caches, which at n = 8 hold
    /// thousands of series and made the copy a tenth of the documentation's cost.
    #[must_use]
    pub(crate) fn display_copy(&self) -> Pool {
        Pool {
            atoms: self.atoms.clone(),
            atom_ids: self.atom_ids.clone(),
            atom_vars: self.atom_vars.clone(),
            monos: self.monos.clone(),
            mono_ids: self.mono_ids.clone(),
            mono_vars: self.mono_vars.clone(),
            series: self.series.clone(),
            series_ids: self.series_ids.clone(),
            mul_cache: FxHashMap::default(),
            diff_cache: FxHashMap::default(),
            work: self.work,
        }
    }

    /// The number of monomial products computed so far.
    #[must_use]
    pub fn work(&self) -> usize {
        self.work
    }

    fn intern_atom(&mut self, atom: Atom) -> AtomId {
        if let Some(&id) = self.atom_ids.get(&atom) {
            return id;
        }
        let vars: Box<[Var]> = match &atom {
            Atom::Var(v) => Box::new([*v]),
            Atom::Root { base: arg, .. } => self.vars(&self.series[arg.0 as usize].clone()).into(),
            Atom::Func { func, arg } => {
                // A function of several series (atan2, min, a piecewise expression) depends on all of them.
                let mut vars = Vec::new();
                for id in std::iter::once(*arg).chain(func.operands()) {
                    vars.extend(self.vars(&self.series[id.0 as usize].clone()));
                }
                vars.sort_unstable();
                vars.dedup();
                vars.into()
            }
        };
        let id = AtomId(u32::try_from(self.atoms.len()).expect("fewer than 2^32 atoms"));
        self.atoms.push(atom.clone());
        self.atom_vars.push(vars);
        self.atom_ids.insert(atom, id);
        id
    }

    fn intern_mono(&mut self, mono: Mono) -> MonoId {
        if let Some(&id) = self.mono_ids.get(&mono) {
            return id;
        }
        let mut vars: Vec<Var> = mono.factors.iter().flat_map(|(a, _)| self.atom_vars(*a).iter().copied()).collect();
        if let Some(trig) = &mono.trig {
            vars.extend(trig.freq.iter().map(|(v, _)| *v));
        }
        vars.sort_unstable();
        vars.dedup();
        let id = MonoId(u32::try_from(self.monos.len()).expect("fewer than 2^32 monomials"));
        self.monos.push(mono.clone());
        self.mono_vars.push(vars.into());
        self.mono_ids.insert(mono, id);
        id
    }

    /// Interns a series so that an atom can refer to it.
    pub fn intern_series(&mut self, s: &Series) -> SeriesId {
        if let Some(&id) = self.series_ids.get(s) {
            return id;
        }
        let id = SeriesId(u32::try_from(self.series.len()).expect("fewer than 2^32 series"));
        self.series.push(s.clone());
        self.series_ids.insert(s.clone(), id);
        id
    }

    /// The monomial that is a single atom to the power one.
    fn atom_mono(&mut self, atom: AtomId, exponent: i32) -> MonoId {
        self.intern_mono(Mono { factors: Box::new([(atom, exponent)]), trig: None })
    }

    /// The series `1 · m`.
    fn mono_series(m: MonoId) -> Series {
        Series::from_sorted(vec![(m, Coeff::ONE)])
    }
}
