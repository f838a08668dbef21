//! The builder of a program from the symbolic normal form: terms factored greedily, constants folded, and the
//! sines and cosines of multiple angles built from one `sin_cos` per angle or called directly, whichever is cheaper.
//!
//! Invariants: every node goes through [`Program::push`], so equal subexpressions are one node; a series is built
//! once and memoised; no coefficient arithmetic can recurse on the same terms (a common factor is taken out only
//! when its reciprocal is exact).

use crate::hash::FxHashMap;

use super::{Node, NodeId, Program};
use crate::symbolic::{Atom, AtomId, Coeff, Func, Pool, Series, SeriesId, Trig, TrigKind, Var};

/// A node and a sign: the value is `−node` when `neg` is set. Signs travel up so that `a − b` is one subtraction.
#[derive(Clone, Copy, Debug)]
struct Signed {
    node: NodeId,
    neg: bool,
}

/// The largest `Σ|kᵢ|` of a Fourier factor `cos(k·q)` built by angle addition from the base angles' `sin_cos`;
/// beyond it one trigonometric call of `k·q` is cheaper than the additions, and the recursion stays shallow.
pub(crate) const MAX_ANGLE_ADDITIONS: i64 = 16;

/// The id of a factor in a [`Builder`]'s key table.
type KeyId = u32;

/// A factor of a term: an atom of the pool or a Fourier factor.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
enum Key {
    Atom(AtomId),
    Trig(Trig),
}

/// The factors of a term, sorted by key id.
type Factors = Vec<(KeyId, i32)>;

/// A term `coefficient · Π key^exponent`, its factors sorted by key id.
#[derive(Clone, Debug)]
struct Term {
    coeff: Coeff,
    factors: Vec<(KeyId, i32)>,
}

/// Builds program nodes from series of one pool.
///
/// A sum is emitted in two stages. Its terms are first grouped by the polynomial in the parameters that multiplies
/// each function of the state: `Σ_k P_k(p) · R_k(q, q̇)`, and the `R_k` that share one `P` (up to a constant) are
/// summed before multiplying, so that `l1 l2 (m2 + m3) (cos(q1 − q2) q̇1 + …)` multiplies the parameters once. Each
/// polynomial is then factored greedily, the factor shared by the most terms first (a multivariate Horner scheme),
/// with ties broken towards the first-declared variable so that related outputs factor alike and share nodes.
pub struct Builder<'a> {
    pool: &'a Pool,
    /// The program being built.
    pub program: Program,
    keys: Vec<Key>,
    key_ids: FxHashMap<Key, KeyId>,
    /// Per key: whether it is a parameter (grouped apart), and its order for factoring ties.
    key_info: Vec<(bool, (u8, u32))>,
    /// The nodes built so far under the current way of building Fourier factors.
    memo: Memo,
    /// The nodes built under the other way, kept while the current one is in use.
    other: Memo,
    /// Whether Fourier factors of several angles are built by one direct call (see [`TrigChoice`]).
    direct: bool,
    counts: Vec<u32>,
    /// Per key, the number of terms of the current function's outputs that contain it.
    frequency: Vec<u32>,
    /// Whether `frequency` was set by [`Builder::prime`] for every function to come.
    primed: bool,
    /// The factors of each monomial as keys, sorted, by monomial index once found (see [`Builder::terms`]).
    mono_keys: Vec<Option<Factors>>,
}

/// The memo tables of a [`Builder`], for one way of building Fourier factors. Nodes are hash-consed in the program,
/// so what both ways build alike (everything without a Fourier factor of several angles) is one node in both.
#[derive(Default)]
struct Memo {
    key_nodes: FxHashMap<KeyId, NodeId>,
    series_nodes: FxHashMap<SeriesId, NodeId>,
    trig_nodes: FxHashMap<Trig, NodeId>,
    /// The node of every series built so far, so that functions sharing outputs build them once.
    built: FxHashMap<Series, NodeId>,
}

/// How a function's Fourier factors `cos(k·q)`, `sin(k·q)` of several angles are built, chosen per function by
/// [`TrigChoice::of`]: from one `sin_cos` per angle by angle addition (products), or each by one call of its
/// argument `k·q`. Products pay when many factors share few angles, as the entries of a chain's M do; one call
/// pays when a function needs one or two combinations, as the double pendulum's M needs only `cos(q1 − q2)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct TrigChoice {
    /// The estimated cost by products, in operations.
    pub products: usize,
    /// The estimated cost by direct calls, in operations.
    pub direct: usize,
}

/// What one call of `sin`, `cos` or `sin_cos` costs in the choice of [`TrigChoice`], in arithmetic operations: a
/// libm sine takes some tens of cycles where an addition or a product takes a few.
pub(crate) const CALL_COST: usize = 8;

impl TrigChoice {
    /// The costs of both ways for a function whose outputs contain the Fourier factors `factors`.
    fn of<'t>(factors: impl IntoIterator<Item = &'t Trig>) -> TrigChoice {
        let mut angles: Vec<Var> = Vec::new();
        let mut arguments: Vec<&[(Var, i32)]> = Vec::new();
        let (mut products, mut direct) = (0, 0);
        for trig in factors {
            for (v, _) in trig.freq.iter() {
                if !angles.contains(v) {
                    angles.push(*v);
                }
            }
            let order: usize = trig.freq.iter().map(|(_, k)| k.unsigned_abs() as usize).sum();
            // Angle addition: two products and a sum per step; the sine and cosine of one argument share a call.
            products += 3 * order.saturating_sub(1);
            if !arguments.contains(&&trig.freq[..]) {
                arguments.push(&trig.freq[..]);
                let multiples = trig.freq.iter().filter(|(_, k)| k.unsigned_abs() > 1).count();
                direct += CALL_COST + (trig.freq.len() - 1) + multiples;
            }
        }
        products += CALL_COST * angles.len();
        TrigChoice { products, direct }
    }

    /// Whether the direct calls are cheaper.
    pub(crate) fn direct(self) -> bool {
        self.direct < self.products
    }
}

impl<'a> Builder<'a> {
    /// A builder with an empty program.
    #[must_use]
    pub fn new(pool: &'a Pool) -> Builder<'a> {
        Builder {
            pool,
            program: Program::default(),
            keys: Vec::new(),
            key_ids: FxHashMap::default(),
            key_info: Vec::new(),
            memo: Memo::default(),
            other: Memo::default(),
            direct: false,
            counts: Vec::new(),
            frequency: Vec::new(),
            primed: false,
            mono_keys: Vec::new(),
        }
    }

    /// Counts how often each factor occurs in `series`, the outputs of every function this builder will build,
    /// so that products are ordered alike in all of them (see [`Builder::outputs`]).
    pub fn prime(&mut self, series: &[&Series]) {
        let all: Vec<Vec<Term>> = series.iter().map(|s| self.terms(s)).collect();
        self.frequency = vec![0; self.keys.len()];
        for t in all.iter().flatten() {
            for &(k, _) in &t.factors {
                self.frequency[k as usize] += 1;
            }
        }
        self.primed = true;
    }

    /// The nodes computing several outputs of one function, sharing every common subexpression among them.
    ///
    /// How often each factor occurs across all the outputs decides the order of the products within a term: the
    /// most frequent factors are multiplied first, innermost, so that their partial products are shared.
    pub fn outputs(&mut self, outputs: &[&Series]) -> Vec<NodeId> {
        if !self.primed {
            self.prime(outputs);
            self.primed = false;
        }
        let choice = self.trig_choice(outputs);
        self.set_direct(choice.direct());
        let nodes = outputs.iter().map(|s| self.series(s)).collect();
        self.set_direct(false);
        nodes
    }

    /// The costs of the two ways of building the Fourier factors of several angles in `outputs` (see
    /// [`TrigChoice`]); factors inside function arguments are left out, as they are few.
    pub(crate) fn trig_choice(&self, outputs: &[&Series]) -> TrigChoice {
        let mut factors: Vec<&Trig> = Vec::new();
        for s in outputs {
            for &(m, _) in s.terms() {
                if let Some(trig) = &self.pool.mono(m).trig
                    && !factors.contains(&trig)
                {
                    factors.push(trig);
                }
            }
        }
        TrigChoice::of(factors)
    }

    /// Switches between the memo tables of the two ways of building Fourier factors.
    fn set_direct(&mut self, direct: bool) {
        if self.direct != direct {
            std::mem::swap(&mut self.memo, &mut self.other);
            self.direct = direct;
        }
    }

    /// The node computing a series.
    pub fn series(&mut self, s: &Series) -> NodeId {
        if let Some(&node) = self.memo.built.get(s) {
            return node;
        }
        let terms = self.terms(s);
        let signed = self.grouped_sum(terms);
        let node = self.apply_sign(signed);
        self.memo.built.insert(s.clone(), node);
        node
    }

    fn apply_sign(&mut self, s: Signed) -> NodeId {
        if !s.neg {
            return s.node;
        }
        // −(a · v) = a · (−v) for a variable v: the negated variable is shared by every output that needs it, as
        // the entries of a Coriolis column `−P·sin(q1 − q2)·q̇1` all multiply `−q̇1`.
        if let Node::Mul(a, b) = self.program.node(s.node) {
            for (x, v) in [(a, b), (b, a)] {
                if matches!(self.program.node(v), Node::Var(_)) {
                    let negated = self.program.push(Node::Neg(v));
                    return self.program.push(Node::Mul(x, negated));
                }
            }
        }
        self.program.push(Node::Neg(s.node))
    }

    fn key_id(&mut self, key: Key) -> KeyId {
        if let Some(&id) = self.key_ids.get(&key) {
            return id;
        }
        let info = match &key {
            Key::Atom(atom) => match self.pool.atom(*atom) {
                Atom::Var(Var::Param(i)) => (true, (0, u32::from(*i))),
                Atom::Var(Var::Coord(i)) => (false, (1, u32::from(*i))),
                Atom::Var(Var::Time) => (false, (1, u32::MAX)),
                Atom::Root { .. } | Atom::Func { .. } => (false, (3, atom.index())),
                Atom::Var(Var::Vel(i)) => (false, (4, u32::from(*i))),
                Atom::Var(Var::Input(i) | Var::Acc(i) | Var::Force(i)) => (false, (5, u32::from(*i))),
            },
            Key::Trig(_) => (false, (2, u32::try_from(self.keys.len()).unwrap_or(u32::MAX))),
        };
        let id = KeyId::try_from(self.keys.len()).expect("fewer than 2^32 keys");
        self.keys.push(key.clone());
        self.key_ids.insert(key, id);
        self.key_info.push(info);
        self.counts.push(0);
        id
    }

    /// The terms of a series with their factors as keys.
    ///
    /// Why it is fast: a monomial's keys are found once and kept by monomial id, since the same monomials recur in
    /// every entry of M, C and their derivatives; looking them up again hashed each atom and copied each Fourier
    /// factor to look it up. The first lookup of a monomial makes the same `key_id` calls in the same order, so
    /// the keys are numbered as before.
    fn terms(&mut self, s: &Series) -> Vec<Term> {
        s.terms()
            .iter()
            .map(|&(m, coeff)| {
                let index = m.index() as usize;
                if self.mono_keys.len() <= index {
                    self.mono_keys.resize(index + 1, None);
                }
                if self.mono_keys[index].is_none() {
                    let mono = self.pool.mono(m);
                    let mut factors: Vec<(KeyId, i32)> =
                        mono.factors.iter().map(|&(a, e)| (self.key_id(Key::Atom(a)), e)).collect();
                    if let Some(trig) = &mono.trig {
                        factors.push((self.key_id(Key::Trig(trig.clone())), 1));
                    }
                    factors.sort_unstable_by_key(|(k, _)| *k);
                    self.mono_keys[index] = Some(factors);
                }
                let factors = self.mono_keys[index].clone().expect("the monomial's keys were just found");
                Term { coeff, factors }
            })
            .collect()
    }

    /// `Σ_k P_k · R_k`, with the state-dependent parts `R` that share a parameter polynomial `P` summed first.
    fn grouped_sum(&mut self, terms: Vec<Term>) -> Signed {
        if terms.is_empty() {
            return self.sum(terms);
        }
        // First, R → P_R: the parameter polynomial multiplying each state-dependent monomial.
        let mut by_rest: Vec<(Factors, Vec<Term>)> = Vec::new();
        let mut rest_index: FxHashMap<Factors, usize> = FxHashMap::default();
        for t in terms {
            let (params, rest): (Factors, Factors) = t.factors.iter().partition(|(k, _)| self.key_info[*k as usize].0);
            // The state part is copied into the index only the first time it is seen.
            let slot = match rest_index.get(&rest) {
                Some(&slot) => slot,
                None => {
                    rest_index.insert(rest.clone(), by_rest.len());
                    by_rest.push((rest, Vec::new()));
                    by_rest.len() - 1
                }
            };
            by_rest[slot].1.push(Term { coeff: t.coeff, factors: params });
        }
        if by_rest.len() == 1 {
            let (rest, params) = by_rest.pop().expect("one group");
            return self.product_of(params, vec![Term { coeff: Coeff::ONE, factors: rest }]);
        }
        // Then, P → the R's it multiplies, with P scaled so that its first coefficient is one.
        let mut groups: Vec<(Vec<Term>, Vec<Term>)> = Vec::new();
        let mut group_index: FxHashMap<Vec<(KeyId, i32, Coeff)>, usize> = FxHashMap::default();
        for (rest, mut params) in by_rest {
            params.sort_by(|a, b| a.factors.cmp(&b.factors));
            let lead = params[0].coeff;
            let inv = lead.recip().unwrap_or(Coeff::ONE);
            for p in &mut params {
                p.coeff = p.coeff * inv;
            }
            let signature: Vec<(KeyId, i32, Coeff)> = params
                .iter()
                .flat_map(|p| p.factors.iter().map(|&(k, e)| (k, e, p.coeff)).chain([(u32::MAX, 0, p.coeff)]))
                .collect();
            let slot = *group_index.entry(signature).or_insert_with(|| {
                groups.push((params, Vec::new()));
                groups.len() - 1
            });
            groups[slot].1.push(Term { coeff: lead, factors: rest });
        }
        let parts: Vec<Signed> = groups.into_iter().map(|(params, rests)| self.product_of(params, rests)).collect();
        self.fold(parts)
    }

    /// `(Σ params) · (Σ rests)`, each factored.
    fn product_of(&mut self, params: Vec<Term>, mut rests: Vec<Term>) -> Signed {
        let p = self.sum(params);
        // A single state-dependent monomial is split into its part in the coordinates and its part in the
        // velocities, multiplied in that order: `(P·sin(q1 − q2))·q̇2` shares `P·sin(q1 − q2)` with `…·q̇1`.
        let mut velocity_part = None;
        if let [only] = rests.as_mut_slice() {
            let (state, velocities): (Factors, Factors) =
                only.factors.iter().partition(|(k, _)| self.key_info[*k as usize].1.0 < 4);
            if !state.is_empty() && !velocities.is_empty() {
                only.factors = state;
                velocity_part = Some(self.term(&Term { coeff: Coeff::ONE, factors: velocities }));
            }
        }
        let r = self.sum(rests);
        let one = self.program.constant(1.0);
        let mut product = if p.node == one {
            Signed { node: r.node, neg: p.neg != r.neg }
        } else if r.node == one {
            Signed { node: p.node, neg: p.neg != r.neg }
        } else {
            Signed { node: self.program.push(Node::Mul(p.node, r.node)), neg: p.neg != r.neg }
        };
        if let Some(w) = velocity_part {
            product = Signed { node: self.program.push(Node::Mul(product.node, w.node)), neg: product.neg != w.neg };
        }
        product
    }

    /// A factored sum of terms.
    fn sum(&mut self, mut terms: Vec<Term>) -> Signed {
        match terms.len() {
            0 => return Signed { node: self.program.constant(0.0), neg: false },
            1 => return self.term(&terms[0]),
            _ => {}
        }
        // A coefficient common to every term is multiplied once: ½(a + b) rather than ½a + ½b.
        let k = terms[0].coeff.abs();
        // Only a reciprocal that turns k into exactly one is taken, so that the inner sum has no common factor
        // left: a subnormal k, whose reciprocal overflows, or a float whose product with its reciprocal rounds off
        // one, is multiplied term by term instead of recursing on the same terms forever.
        let inv = k.recip().filter(|&inv| inv.is_finite() && (k * inv).is_one());
        if let Some(inv) = inv.filter(|_| !k.is_one() && terms.iter().all(|t| t.coeff.abs() == k)) {
            for t in &mut terms {
                t.coeff = t.coeff * inv;
            }
            let inner = self.sum(terms);
            let c = self.program.constant(k.to_f64());
            return Signed { node: self.program.push(Node::Mul(inner.node, c)), neg: inner.neg };
        }
        // The factor in the most terms is taken out: x·(terms with x) + (terms without x).
        let mut seen = Vec::new();
        for t in &terms {
            for &(key, e) in &t.factors {
                if e > 0 {
                    if self.counts[key as usize] == 0 {
                        seen.push(key);
                    }
                    self.counts[key as usize] += 1;
                }
            }
        }
        let mut best: Option<(u32, KeyId)> = None;
        for &key in &seen {
            let c = self.counts[key as usize];
            let better = match best {
                None => c >= 2,
                Some((bc, bk)) => c > bc || (c == bc && self.key_info[key as usize].1 < self.key_info[bk as usize].1),
            };
            if better {
                best = Some((c, key));
            }
        }
        for &key in &seen {
            self.counts[key as usize] = 0;
        }
        let Some((_, key)) = best else {
            return self.plain_sum(&terms);
        };
        let (mut with, without): (Vec<Term>, Vec<Term>) =
            terms.into_iter().partition(|t| t.factors.iter().any(|&(k, e)| k == key && e > 0));
        for t in &mut with {
            for f in &mut t.factors {
                if f.0 == key {
                    f.1 -= 1;
                }
            }
            t.factors.retain(|(_, e)| *e != 0);
        }
        let factor = self.key(key);
        let inner = self.sum(with);
        let product = Signed { node: self.program.push(Node::Mul(factor, inner.node)), neg: inner.neg };
        if without.is_empty() {
            return product;
        }
        let rest = self.sum(without);
        self.combine(product, rest)
    }

    /// `a + b` for signed operands, as one addition or subtraction. A subtraction is oriented by operand order, so
    /// that `y − x` is the negation of the node `x − y` and the two share it.
    fn combine(&mut self, a: Signed, b: Signed) -> Signed {
        match (a.neg, b.neg) {
            (false, false) => Signed { node: self.program.push(Node::Add(a.node, b.node)), neg: false },
            (true, true) => Signed { node: self.program.push(Node::Add(a.node, b.node)), neg: true },
            (false, true) => self.difference(a.node, b.node),
            (true, false) => self.difference(b.node, a.node),
        }
    }

    /// `x − y`, as the node `min − max` with a sign.
    fn difference(&mut self, x: NodeId, y: NodeId) -> Signed {
        if x <= y {
            Signed { node: self.program.push(Node::Sub(x, y)), neg: false }
        } else {
            Signed { node: self.program.push(Node::Sub(y, x)), neg: true }
        }
    }

    /// A sum of signed parts folded from the last, so that sums sharing a tail share nodes.
    fn fold(&mut self, mut parts: Vec<Signed>) -> Signed {
        parts.reverse();
        // Start from a positive part when there is one, so the sum needs no negation.
        if let Some(i) = parts.iter().position(|p| !p.neg) {
            let first = parts.remove(i);
            parts.insert(0, first);
        }
        let mut acc = parts[0];
        for p in &parts[1..] {
            acc = self.combine(acc, *p);
        }
        acc
    }

    /// A sum without common factors.
    fn plain_sum(&mut self, terms: &[Term]) -> Signed {
        let parts: Vec<Signed> = terms.iter().map(|t| self.term(t)).collect();
        self.fold(parts)
    }

    fn term(&mut self, t: &Term) -> Signed {
        // The most frequent factors first, innermost: `l1·(l3·m3)` shares `l3·m3` with `l2·(l3·m3)`.
        let mut factors = t.factors.clone();
        let frequency = |k: KeyId| self.frequency.get(k as usize).copied().unwrap_or(0);
        factors.sort_by(|a, b| {
            frequency(b.0)
                .cmp(&frequency(a.0))
                .then_with(|| self.key_info[b.0 as usize].1.cmp(&self.key_info[a.0 as usize].1))
        });
        let mut numerator: Option<NodeId> = None;
        let mut denominator: Option<NodeId> = None;
        for (key, e) in factors {
            let base = self.key(key);
            let power = self.power(base, e.unsigned_abs());
            let slot = if e > 0 { &mut numerator } else { &mut denominator };
            *slot = Some(match *slot {
                Some(acc) => self.program.push(Node::Mul(power, acc)),
                None => power,
            });
        }
        let magnitude = t.coeff.abs();
        if !magnitude.is_one() {
            let c = self.program.constant(magnitude.to_f64());
            numerator = Some(match numerator {
                Some(acc) => self.program.push(Node::Mul(acc, c)),
                None => c,
            });
        }
        let numerator = numerator.unwrap_or_else(|| self.program.constant(1.0));
        let node = match denominator {
            Some(d) => self.program.push(Node::Div(numerator, d)),
            None => numerator,
        };
        Signed { node, neg: t.coeff.is_negative() }
    }

    /// `xⁿ` by repeated squaring for small `n`, `powi` beyond.
    fn power(&mut self, x: NodeId, n: u32) -> NodeId {
        match n {
            0 => self.program.constant(1.0),
            1 => x,
            2..=8 => {
                let half = self.power(x, n / 2);
                let square = self.program.push(Node::Mul(half, half));
                if n % 2 == 1 { self.program.push(Node::Mul(square, x)) } else { square }
            }
            _ => self.program.push(Node::Powi(x, i32::try_from(n).unwrap_or(i32::MAX))),
        }
    }

    fn key(&mut self, key: KeyId) -> NodeId {
        if let Some(&id) = self.memo.key_nodes.get(&key) {
            return id;
        }
        let id = match self.keys[key as usize].clone() {
            Key::Atom(atom) => self.atom(atom),
            Key::Trig(trig) => self.trig(trig.kind, &trig.freq),
        };
        self.memo.key_nodes.insert(key, id);
        id
    }

    fn interned(&mut self, id: SeriesId) -> NodeId {
        if let Some(&node) = self.memo.series_nodes.get(&id) {
            return node;
        }
        let node = self.series(&self.pool.series(id).clone());
        self.memo.series_nodes.insert(id, node);
        node
    }

    fn atom(&mut self, atom: AtomId) -> NodeId {
        match *self.pool.atom(atom) {
            Atom::Var(v) => self.program.push(Node::Var(v)),
            Atom::Root { base, den } => {
                let b = self.interned(base);
                match den {
                    1 => b,
                    2 => self.program.push(Node::Sqrt(b)),
                    n => {
                        let e = self.program.constant(1.0 / f64::from(n));
                        self.program.push(Node::Powf(b, e))
                    }
                }
            }
            Atom::Func { func, arg } => {
                let a = self.interned(arg);
                let node = match func {
                    Func::Sin => Node::Sin(a),
                    Func::Cos => Node::Cos(a),
                    Func::Tan => Node::Tan(a),
                    Func::Exp => Node::Exp(a),
                    Func::Ln => Node::Ln(a),
                    Func::Abs => Node::Abs(a),
                    Func::Signum => Node::Signum(a),
                    Func::Asin => Node::Asin(a),
                    Func::Acos => Node::Acos(a),
                    Func::Atan2 { x } => Node::Atan2(a, self.interned(x)),
                    Func::Min { other } => Node::Min(a, self.interned(other)),
                    Func::Max { other } => Node::Max(a, self.interned(other)),
                    Func::Clamp { lo, hi } => {
                        let lo = self.interned(lo);
                        Node::Clamp(a, lo, self.interned(hi))
                    }
                    Func::Select { strict, then, otherwise } => {
                        let then = self.interned(then);
                        Node::Select { strict, d: a, then, otherwise: self.interned(otherwise) }
                    }
                };
                self.program.push(node)
            }
        }
    }

    /// `cos(k·v)` or `sin(k·v)` for a canonical frequency vector, by angle addition from the base angles:
    /// with `k·v = r + s·u`, `cos = cos r cos u − s sin r sin u` and `sin = sin r cos u + s cos r sin u`.
    fn trig(&mut self, kind: TrigKind, freq: &[(Var, i32)]) -> NodeId {
        let key = Trig { kind, freq: freq.into() };
        if let Some(&id) = self.memo.trig_nodes.get(&key) {
            return id;
        }
        let order: i64 = freq.iter().map(|(_, k)| i64::from(k.unsigned_abs())).sum();
        let id = if let [(v, 1)] = freq {
            let x = self.program.push(Node::Var(*v));
            self.program.push(if kind == TrigKind::Cos { Node::Cos(x) } else { Node::Sin(x) })
        } else if self.direct || order > MAX_ANGLE_ADDITIONS {
            // One call of the argument: chosen for this function (see `TrigChoice`), or forced for a high multiple,
            // which costs more by angle addition and would recurse too deep.
            let mut argument: Option<NodeId> = None;
            for &(v, k) in freq {
                let x = self.program.push(Node::Var(v));
                let c = self.program.constant(f64::from(k.unsigned_abs()));
                let term = self.program.push(Node::Mul(c, x));
                argument = Some(match argument {
                    Some(a) if k < 0 => self.program.push(Node::Sub(a, term)),
                    Some(a) => self.program.push(Node::Add(a, term)),
                    None if k < 0 => self.program.push(Node::Neg(term)),
                    None => term,
                });
            }
            let a = argument.unwrap_or_else(|| self.program.constant(0.0));
            self.program.push(if kind == TrigKind::Cos { Node::Cos(a) } else { Node::Sin(a) })
        } else {
            let (&(last, k), init) = freq.split_last().expect("a Fourier factor has a nonzero frequency");
            let s = k.signum();
            let mut rest = init.to_vec();
            if k != s {
                rest.push((last, k - s));
            }
            let (cr, sr) = (self.trig(TrigKind::Cos, &rest), self.trig(TrigKind::Sin, &rest));
            let (cu, su) = (self.trig(TrigKind::Cos, &[(last, 1)]), self.trig(TrigKind::Sin, &[(last, 1)]));
            let (a, b) = match kind {
                TrigKind::Cos => (self.program.push(Node::Mul(cr, cu)), self.program.push(Node::Mul(sr, su))),
                TrigKind::Sin => (self.program.push(Node::Mul(sr, cu)), self.program.push(Node::Mul(cr, su))),
            };
            let plus = (kind == TrigKind::Sin) == (s > 0);
            self.program.push(if plus { Node::Add(a, b) } else { Node::Sub(a, b) })
        };
        self.memo.trig_nodes.insert(key, id);
        id
    }
}
