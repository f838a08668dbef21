//! Locating where an input enters the dynamics non-linearly, for the error of a non-affine system with brackets.
//!
//! The derivation finds the problem in the normal form, which has no spans; this pass walks the syntax of the
//! offending expression, lowering each subexpression again, and returns the innermost subexpression that is not
//! affine in the inputs while all its operands are (`v * v`, `sin(phi)`, or a `let` name whose value is not
//! affine). Since the whole expression is not affine, such a subexpression always exists.

use syn::Expr;

use super::lie::nonlinear_inputs;
use crate::ctxt::Ctxt;
use crate::front::lower::lower;
use crate::front::scope::Scope;
use crate::symbolic::Pool;

/// The innermost subexpression of `expr` in which an input enters non-linearly, and those inputs.
pub(crate) fn locate_nonlinear<'e>(
    pool: &mut Pool,
    scope: &Scope,
    nu: usize,
    expr: &'e Expr,
) -> Option<(&'e Expr, Vec<usize>)> {
    let inputs = nonlinear(pool, scope, nu, expr)?;
    if inputs.is_empty() {
        return None;
    }
    for child in operands(expr) {
        if let Some(found) = locate_nonlinear(pool, scope, nu, child) {
            return Some(found);
        }
    }
    Some((expr, inputs))
}

/// The inputs that enter `expr` non-linearly; `None` when it does not lower (its errors are reported already).
fn nonlinear(pool: &mut Pool, scope: &Scope, nu: usize, expr: &Expr) -> Option<Vec<usize>> {
    let cx = Ctxt::new();
    let lowered = lower(pool, scope, expr, &cx);
    // Every subexpression of an expression that lowered lowers too; a failure here only means "not the culprit".
    let _ = cx.check();
    nonlinear_inputs(pool, &lowered?.series, nu).ok()
}

/// The operands of an expression of the expression language.
fn operands(expr: &Expr) -> Vec<&Expr> {
    match expr {
        Expr::Paren(p) => vec![&p.expr],
        Expr::Group(g) => vec![&g.expr],
        Expr::Unary(u) => vec![&u.expr],
        Expr::Binary(b) => vec![&b.left, &b.right],
        Expr::Call(c) => c.args.iter().collect(),
        Expr::MethodCall(m) => std::iter::once(&*m.receiver).chain(m.args.iter()).collect(),
        _ => Vec::new(),
    }
}
