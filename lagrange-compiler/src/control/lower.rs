//! Lowering the dynamics of a control system to the symbolic normal form, with the inputs as [`Var::Input`].
//!
//! The expression language and its lowering are those of `lagrangian!` ([`crate::lower`]): the states and then
//! the inputs are lowered as the scope's coordinates, and [`to_inputs`] then renames the coordinates past the states
//! to inputs, rebuilding each series through the pool so that the result is canonical.
//!
//! Invariants: a name that is not a state, input, parameter, `let` or constant is reported once per use with the
//! names of this declaration (states and inputs, not coordinates), then poisoned so that lowering adds nothing; `t`
//! and `dot` are reported as such, and an expression using `dot` is not lowered at all (a `let` using it is
//! poisoned), so no second message follows; every other error is the lowering's own, at the offending token. The
//! returned dynamics depend only on [`Var::Coord`] for states, [`Var::Input`] and [`Var::Param`].

use std::collections::{HashMap, HashSet};

use syn::{Expr, ExprCall, ExprMethodCall, ExprPath};

use super::check::{BodyItem, Model};
use crate::ctxt::{Ctxt, closest, name_list};
use crate::lower::{Scope, lower};
use crate::symbol::{CONSTANTS, Function};
use crate::symbolic::{Atom, AtomId, Coeff, Func, Pool, Series, SymError, TrigKind, Var};

/// The declaration after lowering.
pub struct Lowering {
    /// The pool owning every series.
    pub pool: Pool,
    /// The names, with every `let` bound (or poisoned), for locating errors later.
    pub scope: Scope,
    /// The number of states the scope counts as coordinates before the inputs.
    pub nx: u16,
    /// The dynamics in normal form, one per state, when the declaration is complete and every expression lowered.
    pub dynamics: Option<Vec<Series>>,
}

/// What the name check found in one expression.
#[derive(Default)]
struct Findings {
    /// Unknown names, in order of use.
    unknown: Vec<String>,
    /// Whether the expression calls `dot`.
    dot: bool,
}

/// The names an expression may use, for the name check.
struct Names<'a> {
    states: Vec<String>,
    inputs: Vec<String>,
    parameters: Vec<String>,
    lets: Vec<String>,
    rejected: &'a HashSet<String>,
}

impl Names<'_> {
    fn known(&self, name: &str) -> bool {
        [&self.states, &self.inputs, &self.parameters, &self.lets].iter().any(|list| list.iter().any(|n| n == name))
            || CONSTANTS.iter().any(|(c, _)| *c == name)
            || self.rejected.contains(name)
    }

    fn unknown_message(&self, name: &str) -> String {
        let candidates = self.states.iter().chain(&self.inputs).chain(&self.parameters).chain(&self.lets);
        let mut message = format!("unknown symbol `{name}`");
        if let Some(best) = closest(name, candidates.map(String::as_str)) {
            message.push_str(&format!("; did you mean `{best}`?"));
        }
        message.push_str(&format!(" (states are {}", name_list(&self.states)));
        message.push_str(&format!("; inputs are {}", name_list(&self.inputs)));
        if !self.parameters.is_empty() {
            message.push_str(&format!("; parameters are {}", name_list(&self.parameters)));
        }
        if !self.lets.is_empty() {
            message.push_str(&format!("; bindings are {}", name_list(&self.lets)));
        }
        message.push(')');
        message
    }

    /// Reports `t`, `dot` and unknown names in `expr`.
    fn check(&self, expr: &Expr, cx: &Ctxt, found: &mut Findings) {
        match expr {
            Expr::Path(ExprPath { path, qself: None, .. }) => {
                let Some(ident) = path.get_ident() else { return };
                let name = ident.to_string();
                if name == "t" {
                    cx.error(
                        ident.span(),
                        "explicit time `t` is not supported: the dynamics are time-invariant, ẋ = f(x, u); make time \
                         a state whose derivative is `1.0`",
                    );
                    found.unknown.push(name);
                } else if !self.known(&name) && Function::from_name(&name).is_none() {
                    cx.error(ident.span(), self.unknown_message(&name));
                    found.unknown.push(name);
                }
            }
            Expr::Paren(p) => self.check(&p.expr, cx, found),
            Expr::Group(g) => self.check(&g.expr, cx, found),
            Expr::Unary(u) => self.check(&u.expr, cx, found),
            Expr::Binary(b) => {
                self.check(&b.left, cx, found);
                self.check(&b.right, cx, found);
            }
            Expr::Call(ExprCall { func, args, .. }) => {
                if let Expr::Path(ExprPath { path, qself: None, .. }) = &**func
                    && path.is_ident("dot")
                {
                    cx.error_spanned_by(func, DOT_MESSAGE);
                    found.dot = true;
                    return;
                }
                args.iter().for_each(|a| self.check(a, cx, found));
            }
            Expr::MethodCall(ExprMethodCall { receiver, method, args, .. }) => {
                if method == "dot" {
                    cx.error(method.span(), DOT_MESSAGE);
                    found.dot = true;
                    return;
                }
                self.check(receiver, cx, found);
                args.iter().for_each(|a| self.check(a, cx, found));
            }
            // Literals need no check; other syntax is reported by the lowering.
            _ => {}
        }
    }
}

const DOT_MESSAGE: &str = "`dot` is not part of a control system's expressions: `dynamics` lists the state derivatives \
                           themselves, ẋ = f(x, u), as expressions of the states and inputs";

/// Lowers the `let` bindings and the dynamics of a checked model.
pub fn lower_model(model: &Model<'_>, cx: &Ctxt) -> Lowering {
    let names = Names {
        states: model.states.iter().map(|n| n.name.to_string()).collect(),
        inputs: model.inputs.iter().map(|n| n.name.to_string()).collect(),
        parameters: model.parameters.iter().map(|p| p.decl.name.to_string()).collect(),
        lets: model
            .body
            .iter()
            .filter_map(|item| match item {
                BodyItem::Let(l) => Some(l.name.to_string()),
                BodyItem::Dynamics { .. } => None,
            })
            .collect(),
        rejected: &model.rejected,
    };
    let nx = u16::try_from(names.states.len()).unwrap_or(u16::MAX);
    let coordinates: Vec<String> = names.states.iter().chain(&names.inputs).cloned().collect();
    let mut pool = Pool::new();
    let mut scope = Scope::new(coordinates, names.parameters.clone(), names.lets.iter().cloned().collect());
    for name in &model.rejected {
        scope.poison(name.clone());
    }
    if !model.names_valid {
        // Every use of a state or an input would be an unknown symbol: the one error about them is enough.
        return Lowering { pool, scope, nx, dynamics: None };
    }
    // The name check runs over every expression first, so each unknown name is reported at every use.
    let mut findings: Vec<Findings> = Vec::new();
    for item in &model.body {
        let exprs: Vec<&Expr> = match item {
            BodyItem::Let(l) => vec![&l.expr],
            BodyItem::Dynamics { exprs, .. } => exprs.iter().collect(),
        };
        for e in exprs {
            let mut found = Findings::default();
            names.check(e, cx, &mut found);
            findings.push(found);
        }
    }
    for f in &findings {
        for name in &f.unknown {
            scope.poison(name.clone());
        }
    }
    let mut findings = findings.into_iter();
    let mut dynamics = None;
    for item in &model.body {
        match item {
            BodyItem::Let(l) => {
                let dot = findings.next().is_some_and(|f| f.dot);
                match (!dot).then(|| lower(&mut pool, &scope, &l.expr, cx)).flatten() {
                    Some(value) => scope.bind(l.name.to_string(), value),
                    None => scope.poison(l.name.to_string()),
                }
            }
            BodyItem::Dynamics { exprs, .. } => {
                let mut lowered = Vec::with_capacity(exprs.len());
                for e in *exprs {
                    let dot = findings.next().is_some_and(|f| f.dot);
                    let value = (!dot).then(|| lower(&mut pool, &scope, e, cx)).flatten();
                    let renamed = value.map(|v| to_inputs(&mut pool, &v.series, nx));
                    match renamed {
                        Some(Ok(s)) => lowered.push(Some(s)),
                        Some(Err(err)) => {
                            cx.error_spanned_by(e, err.to_string());
                            lowered.push(None);
                        }
                        None => lowered.push(None),
                    }
                }
                dynamics = lowered.into_iter().collect::<Option<Vec<Series>>>();
            }
        }
    }
    let dynamics = dynamics.filter(|_| model.complete);
    Lowering { pool, scope, nx, dynamics }
}

/// Renames the coordinates `Var::Coord(nx + k)` of `s` to the inputs `Var::Input(k)`.
///
/// Terms that do not involve an input are kept as they are; the others are rebuilt factor by factor with the pool's
/// arithmetic, so the result is in normal form.
///
/// # Errors
/// [`SymError::TooLarge`] on expression swell, which the rebuilt series cannot exceed in practice since it has the
/// same structure.
pub fn to_inputs(pool: &mut Pool, s: &Series, nx: u16) -> Result<Series, SymError> {
    Renamer { nx, atoms: HashMap::new() }.series(pool, s)
}

struct Renamer {
    nx: u16,
    atoms: HashMap<AtomId, Series>,
}

impl Renamer {
    fn var(&self, v: Var) -> Var {
        match v {
            Var::Coord(i) if i >= self.nx => Var::Input(i - self.nx),
            other => other,
        }
    }

    fn involves_input(&self, vars: &[Var]) -> bool {
        vars.iter().any(|v| matches!(v, Var::Coord(i) if *i >= self.nx))
    }

    fn series(&mut self, pool: &mut Pool, s: &Series) -> Result<Series, SymError> {
        let mut parts = Vec::with_capacity(s.len());
        for &(m, c) in s.terms() {
            if !self.involves_input(pool.mono_vars(m)) {
                parts.push(Series::from_term(m, c));
                continue;
            }
            let mono = pool.mono(m).clone();
            let mut term = Pool::constant(c);
            for &(atom, e) in &*mono.factors {
                let base = self.atom(pool, atom)?;
                let power = pool.powi(&base, e)?;
                term = pool.mul(&term, &power)?;
            }
            if let Some(trig) = &mono.trig {
                let mut argument = Vec::with_capacity(trig.freq.len());
                for &(v, k) in &*trig.freq {
                    let x = pool.var(self.var(v));
                    argument.push(pool.scale(&x, Coeff::int(i64::from(k))));
                }
                let argument = pool.sum(&argument);
                let factor = match trig.kind {
                    TrigKind::Cos => pool.cos(&argument)?,
                    TrigKind::Sin => pool.sin(&argument)?,
                };
                term = pool.mul(&term, &factor)?;
            }
            parts.push(term);
        }
        Ok(pool.sum(&parts))
    }

    /// The value of an atom with the inputs renamed (for `Root { den: 1 }`, the series it is the reciprocal of).
    fn atom(&mut self, pool: &mut Pool, atom: AtomId) -> Result<Series, SymError> {
        if let Some(s) = self.atoms.get(&atom) {
            return Ok(s.clone());
        }
        let value = match pool.atom(atom).clone() {
            Atom::Var(v) => pool.var(self.var(v)),
            Atom::Root { base, den } => {
                let b = pool.series(base).clone();
                let b = self.series(pool, &b)?;
                pool.root(&b, den)?
            }
            Atom::Func { func, arg } => {
                let a = pool.series(arg).clone();
                let a = self.series(pool, &a)?;
                match func {
                    Func::Sin => pool.sin(&a)?,
                    Func::Cos => pool.cos(&a)?,
                    Func::Tan => pool.tan(&a)?,
                    Func::Exp => pool.exp(&a)?,
                    Func::Ln => pool.ln(&a)?,
                }
            }
        };
        self.atoms.insert(atom, value.clone());
        Ok(value)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Lowers `text` over the states `x`, `theta`, then the inputs `v`, `w` as coordinates 2 and 3.
    fn lowered(pool: &mut Pool, text: &str) -> Series {
        let scope = Scope::new(["x", "theta", "v", "w"].map(String::from).to_vec(), vec!["l".into()], HashSet::new());
        let cx = Ctxt::new();
        let expr: Expr = syn::parse_str(text).unwrap();
        let s = lower(pool, &scope, &expr, &cx).unwrap().series;
        cx.check().unwrap();
        s
    }

    /// The renamed `text` equals, as a function, the original with the inputs read from the input slots.
    #[track_caller]
    fn check(text: &str) {
        let mut pool = Pool::new();
        let original = lowered(&mut pool, text);
        let renamed = to_inputs(&mut pool, &original, 2).unwrap();
        assert!(!pool.depends_on_any(&renamed, |v| matches!(v, Var::Coord(i) if i >= 2)), "{text}");
        let values = [0.3, -1.1, 0.7, 1.9];
        let coords = |v: Var| match v {
            Var::Coord(i) => values[i as usize],
            _ => 0.8,
        };
        let inputs = |v: Var| match v {
            Var::Coord(i) => values[i as usize],
            Var::Input(k) => values[2 + k as usize],
            _ => 0.8,
        };
        let (a, b) = (pool.eval(&original, &coords), pool.eval(&renamed, &inputs));
        assert!((a - b).abs() < 1e-12 * a.abs().max(1.0), "{text}: {a} vs {b}");
    }

    #[test]
    fn renaming_keeps_the_value() {
        check("v * cos(theta) + x");
        check("sin(theta + 2 * w) * v.powi(3) / l");
        check("sqrt(1 + v * v) + 1 / (x + w) + exp(v * x) + tan(w) + ln(2 + cos(v))");
        check("x * theta");
    }

    #[test]
    fn renaming_is_canonical() {
        let mut pool = Pool::new();
        let a = lowered(&mut pool, "v * cos(theta - w) + 1 / (1 + v)");
        let a = to_inputs(&mut pool, &a, 2).unwrap();
        let b = lowered(&mut pool, "v * (cos(theta) * cos(w) + sin(theta) * sin(w)) + 1 / (1 + v)");
        let b = to_inputs(&mut pool, &b, 2).unwrap();
        assert_eq!(a, b);
    }
}
