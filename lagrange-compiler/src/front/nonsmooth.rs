//! Lowering the non-smooth functions (`abs`, `signum`, `min`, `max`, `clamp`), the inverse trigonometric ones
//! (`atan2`, `asin`, `acos`) and the piecewise expression `if a > b { x } else { y }` written as Rust writes it.
//!
//! Invariants: a piecewise expression compares two scalar expressions with `<`, `<=`, `>` or `>=`, has an `else`
//! (an `else if` chain nests), and each branch is one expression; it lowers to the engine's `Select` on the
//! difference of the two sides. Every use of a function with a kink or a jump leaves a [`Kink`] witness at its
//! token, which the sections that must be twice differentiable (the energies) report.
//!
//! `atan2`, `asin` and `acos` leave no witness: they are analytic wherever they are defined (asin and acos on
//! (−1, 1), atan2 away from the origin), so T and V built from them have the second derivatives the Euler-Lagrange
//! equations need, just as with `sqrt` and `ln`, which are allowed too. `atan2`'s jump of 2π across the negative
//! x-axis is the branch cut of an angle: a potential periodic in that angle, such as `cos(atan2(y, x))`, does not
//! see it, and otherwise the motion must stay away from it, as it must stay away from `ln`'s zero.

use proc_macro2::Span;
use syn::{BinOp, Block, Expr, ExprIf, Stmt};

use super::lower::{Lowerer, Node};
use super::lowered::{Deps, Kink, Value};
use super::symbol::Function;
use crate::symbolic::{Series, SymError};

impl Lowerer<'_, '_, '_> {
    /// One of the functions of this module applied to its operands (the receiver first for a method call), whose
    /// count the caller has checked.
    pub(super) fn nonsmooth_call(
        &mut self,
        function: Function,
        span: Span,
        operands: &[&Expr],
        node: Node<'_>,
    ) -> Option<Value> {
        // Every operand is lowered, so that independent errors in them are all reported.
        let lowered: Vec<Option<Value>> = operands.iter().map(|e| self.expr(e)).collect();
        let what = format!("`{}`", function.name());
        let mut scalars = Vec::with_capacity(operands.len());
        for (value, operand) in lowered.into_iter().zip(operands) {
            scalars.push(value.and_then(|v| self.scalar(v, &super::depth::spanning(operand), &what)));
        }
        let scalars: Vec<(Series, Deps)> = scalars.into_iter().collect::<Option<_>>()?;
        let mut deps = scalars.iter().fold(Deps::default(), |d, (_, w)| d.or(w.clone()));
        if kinked(function) {
            let here = Kink { span, via: None, function: function.name() };
            deps.nonsmooth = Some(here).or(deps.nonsmooth);
        }
        let s: Vec<&Series> = scalars.iter().map(|(series, _)| series).collect();
        let result = match function {
            Function::Abs => self.pool.abs(s[0]),
            Function::Signum => self.pool.signum(s[0]),
            Function::Asin => self.pool.asin(s[0]),
            Function::Acos => self.pool.acos(s[0]),
            Function::Atan2 => self.pool.atan2(s[0], s[1]),
            Function::Min => self.pool.min(s[0], s[1]),
            Function::Max => self.pool.max(s[0], s[1]),
            Function::Clamp => self.pool.clamp(s[0], s[1], s[2]),
            _ => Err(SymError::Domain("internal error: not a non-smooth function")),
        };
        if let Err(SymError::Domain(what)) = &result {
            // The constant that is outside the domain: the argument of asin or acos, the bounds of clamp.
            let at = if function == Function::Clamp { node.spanning() } else { super::depth::spanning(operands[0]) };
            self.cx
                .error_spanned_by(at, format!("`{}` is given a constant outside its domain: {what}", function.name()));
            return None;
        }
        self.finish(result, deps, node)
    }

    /// `if a > b { x } else if … { y } else { z }`.
    pub(super) fn piecewise(&mut self, e: &ExprIf) -> Option<Value> {
        let condition = self.condition(&e.cond);
        let then = self.branch(&e.then_branch);
        let otherwise = match &e.else_branch {
            Some((_, other)) => match &**other {
                Expr::Block(b) => self.branch(&b.block),
                other => {
                    let value = self.expr(other)?;
                    self.scalar(value, &super::depth::spanning(other), "a branch of a piecewise `if`")
                }
            },
            None => {
                self.cx.error(
                    e.if_token.span,
                    "an `if` without `else` has no value where its condition fails: add `else { ... }`",
                );
                None
            }
        };
        let ((strict, d, d_deps), (then, then_deps), (otherwise, otherwise_deps)) = (condition?, then?, otherwise?);
        let here = Kink { span: e.if_token.span, via: None, function: "if" };
        let deps = Deps { nonsmooth: Some(here), ..Deps::default() }.or(d_deps).or(then_deps).or(otherwise_deps);
        let result = self.pool.select(strict, &d, &then, &otherwise);
        match result {
            Ok(series) => Some(deps.holding(crate::front::tensor::Tensor::scalar(series))),
            Err(err) => {
                self.cx.error(e.if_token.span, err.to_string());
                None
            }
        }
    }

    /// The condition of an `if` as `d > 0` (`strict`) or `d ≥ 0`, with `d` the difference of its two sides.
    fn condition(&mut self, cond: &Expr) -> Option<(bool, Series, Deps)> {
        let b = match cond {
            Expr::Paren(p) => return self.condition(&p.expr),
            Expr::Group(g) => return self.condition(&g.expr),
            Expr::Binary(b) => b,
            Expr::Let(l) => {
                self.cx.error(l.let_token.span, "`if let` matches patterns; a piecewise expression compares two numbers, such as `if x > 0.0 { ... } else { ... }`");
                return None;
            }
            other => {
                self.cx.error_spanned_by(
                    super::depth::spanning(other),
                    "the condition of an `if` compares two scalar expressions with `<`, `<=`, `>` or `>=`, such as \
                     `x > 0.0`",
                );
                return None;
            }
        };
        let (strict, flipped) = match b.op {
            BinOp::Gt(_) => (true, false),
            BinOp::Ge(_) => (false, false),
            BinOp::Lt(_) => (true, true),
            BinOp::Le(_) => (false, true),
            BinOp::Eq(_) | BinOp::Ne(_) => {
                self.cx.error_spanned_by(
                    b.op,
                    "`==` and `!=` compare real numbers exactly, which a piecewise expression of physics almost never \
                     means: compare with `<`, `<=`, `>` or `>=`",
                );
                return None;
            }
            BinOp::And(_) | BinOp::Or(_) => {
                self.cx.error_spanned_by(
                    b.op,
                    "`&&` and `||` are not supported in a piecewise condition: nest the `if`s, as in \
                     `if a > 0.0 { if b > 0.0 { x } else { y } } else { z }`",
                );
                return None;
            }
            _ => {
                self.cx.error_spanned_by(
                    super::depth::spanning(cond),
                    "the condition of an `if` compares two scalar expressions with `<`, `<=`, `>` or `>=`, such as \
                     `x > 0.0`",
                );
                return None;
            }
        };
        let (left, right) = (self.scalar_side(&b.left), self.scalar_side(&b.right));
        let (left, right) = (left?, right?);
        let ((big, big_deps), (small, small_deps)) = if flipped { (right, left) } else { (left, right) };
        let d = self.pool.sub(&big, &small);
        Some((strict, d, big_deps.or(small_deps)))
    }

    /// One side of a comparison, which must be a scalar: vectors and matrices have no order.
    fn scalar_side(&mut self, side: &Expr) -> Option<(Series, Deps)> {
        if let Expr::Tuple(_) = side {
            self.cx.error_spanned_by(
                super::depth::spanning(side),
                "an `if` compares two scalar expressions, but this is a tuple `(...)`: compare its entries one by one",
            );
            return None;
        }
        let value = self.expr(side)?;
        if let Some(s) = value.tensor.as_scalar() {
            return Some((s.clone(), value.deps));
        }
        self.cx.error_spanned_by(
            super::depth::spanning(side),
            format!(
                "an `if` compares two scalar expressions, but this is {}: vectors and matrices have no order; compare \
                 a component (`v.x`, `v[0]`) or a scalar of them, such as `v.norm_squared()`",
                value.tensor.shape
            ),
        );
        None
    }

    /// The value of a branch: one expression without a semicolon.
    fn branch(&mut self, block: &Block) -> Option<(Series, Deps)> {
        match block.stmts.as_slice() {
            [Stmt::Expr(e, None)] => {
                let value = self.expr(e)?;
                self.scalar(value, &super::depth::spanning(e), "a branch of a piecewise `if`")
            }
            [] => {
                self.cx.error(
                    block.brace_token.span.join(),
                    "an empty branch has no value: write the value of this case, as in `{ 0.0 }`",
                );
                None
            }
            [.., Stmt::Expr(_, Some(semi))] => {
                self.cx.error(semi.span, "a branch's value is its last expression, without a semicolon");
                None
            }
            _ => {
                self.cx.error(
                    block.brace_token.span.join(),
                    "a branch of a piecewise expression holds one expression, its value: bind intermediate values \
                     with `let` before the section",
                );
                None
            }
        }
    }
}

/// Whether a function has a kink or a jump where its arguments are smooth, so the energies must not use it.
fn kinked(function: Function) -> bool {
    !matches!(function, Function::Atan2 | Function::Asin | Function::Acos)
}
