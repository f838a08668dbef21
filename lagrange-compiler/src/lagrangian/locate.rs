//! Locating the cause of a physics error in the syntax: which subexpression makes T cubic in a velocity.
//!
//! The derivation finds the problem in the normal form, which has no spans; this pass walks the syntax computing
//! an upper bound of each subexpression's degree in the velocities and returns the innermost subexpression whose
//! degree exceeds 2 (or that is not polynomial) while its operands are fine. The bound is exact except when terms
//! cancel, which cannot hide a real excess, so a located node is always a real cause.

use syn::{BinOp, Expr, ExprLit, ExprUnary, Lit, UnOp};

use crate::front::scope::Scope;
use crate::symbolic::{Pool, Series, Var};

/// The degree of an expression in the velocities.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Degree {
    /// A polynomial of this degree.
    Poly(i64),
    /// Not a polynomial in the velocities.
    Other,
}

impl Degree {
    fn bad(self) -> bool {
        !matches!(self, Degree::Poly(d) if d <= 2)
    }

    /// The worse of two degrees, for the entries of a vector.
    fn worst(self, other: Degree) -> Degree {
        match (self, other) {
            (Degree::Poly(a), Degree::Poly(b)) => Degree::Poly(a.max(b)),
            _ => Degree::Other,
        }
    }
}

/// The innermost subexpression of `expr` whose degree in the velocities exceeds 2 or is not polynomial.
#[must_use]
pub(super) fn locate_degree<'e>(pool: &Pool, scope: &Scope, expr: &'e Expr) -> Option<&'e Expr> {
    let mut found = None;
    walk(pool, scope, expr, &mut found);
    found
}

fn series_degree(pool: &Pool, s: &Series) -> Degree {
    let mut worst = 0i64;
    for &(m, _) in s.terms() {
        let mono = pool.mono(m);
        let mut d = 0i64;
        for &(atom, e) in &*mono.factors {
            let vars = pool.atom_vars(atom);
            let is_velocity = matches!(pool.atom(atom), crate::symbolic::Atom::Var(Var::Vel(_)));
            if is_velocity && e > 0 {
                d += i64::from(e);
            } else if vars.iter().any(|v| matches!(v, Var::Vel(_))) {
                return Degree::Other;
            }
        }
        if mono.trig.as_ref().is_some_and(|t| t.freq.iter().any(|(v, _)| matches!(v, Var::Vel(_)))) {
            return Degree::Other;
        }
        worst = worst.max(d);
    }
    Degree::Poly(worst)
}

fn walk<'e>(pool: &Pool, scope: &Scope, expr: &'e Expr, found: &mut Option<&'e Expr>) -> Degree {
    let degree = match expr {
        Expr::Lit(_) => Degree::Poly(0),
        Expr::Path(p) => match p.path.get_ident().and_then(|i| scope.lookup_let(&i.to_string())) {
            Some(value) => value.entries().iter().map(|s| series_degree(pool, s)).fold(Degree::Poly(0), Degree::worst),
            None => Degree::Poly(0),
        },
        Expr::Paren(p) => return walk(pool, scope, &p.expr, found),
        Expr::Group(g) => return walk(pool, scope, &g.expr, found),
        Expr::Unary(ExprUnary { op: UnOp::Neg(_), expr, .. }) => return walk(pool, scope, expr, found),
        Expr::Binary(b) => {
            let (l, r) = (walk(pool, scope, &b.left, found), walk(pool, scope, &b.right, found));
            if l.bad() || r.bad() {
                return Degree::Other;
            }
            match (b.op, l, r) {
                (BinOp::Add(_) | BinOp::Sub(_), Degree::Poly(x), Degree::Poly(y)) => Degree::Poly(x.max(y)),
                (BinOp::Mul(_), Degree::Poly(x), Degree::Poly(y)) => Degree::Poly(x + y),
                (BinOp::Div(_), Degree::Poly(x), Degree::Poly(0)) => Degree::Poly(x),
                _ => Degree::Other,
            }
        }
        Expr::Call(call) => {
            let name = match &*call.func {
                Expr::Path(p) => p.path.get_ident().map(ToString::to_string).unwrap_or_default(),
                _ => String::new(),
            };
            let args: Vec<&Expr> = call.args.iter().collect();
            apply(pool, scope, &name, args.first().copied(), args.get(1).copied(), found)
        }
        Expr::MethodCall(call) => {
            let args: Vec<&Expr> = call.args.iter().collect();
            apply(pool, scope, &call.method.to_string(), Some(&call.receiver), args.first().copied(), found)
        }
        _ => Degree::Poly(0),
    };
    if degree.bad() && found.is_none() {
        *found = Some(expr);
    }
    degree
}

fn apply<'e>(
    pool: &Pool,
    scope: &Scope,
    name: &str,
    x: Option<&'e Expr>,
    y: Option<&'e Expr>,
    found: &mut Option<&'e Expr>,
) -> Degree {
    let Some(x) = x else { return Degree::Poly(0) };
    let dx = walk(pool, scope, x, found);
    let dy = y.map(|y| walk(pool, scope, y, found));
    if dx.bad() || dy.is_some_and(Degree::bad) {
        return Degree::Other;
    }
    match (name, dx) {
        ("dot", _) => Degree::Poly(1),
        ("powi", Degree::Poly(d)) => match y.and_then(integer) {
            Some(n) if n >= 0 => Degree::Poly(d * n),
            _ if d == 0 => Degree::Poly(0),
            _ => Degree::Other,
        },
        (_, Degree::Poly(0)) if dy.is_none_or(|d| d == Degree::Poly(0)) => Degree::Poly(0),
        _ => Degree::Other,
    }
}

fn integer(expr: &Expr) -> Option<i64> {
    match expr {
        Expr::Lit(ExprLit { lit: Lit::Int(i), .. }) => i.base10_parse().ok(),
        Expr::Unary(ExprUnary { op: UnOp::Neg(_), expr, .. }) => integer(expr).map(|n| -n),
        Expr::Paren(p) => integer(&p.expr),
        _ => None,
    }
}
