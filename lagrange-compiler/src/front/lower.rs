//! Lowering expressions from syn syntax to the symbolic normal form, resolving names on the way.
//!
//! Invariants: every name is resolved against the coordinates, the parameters and the `let` bindings bound before
//! the expression; every error is recorded with the span of the offending token and lowering goes on with the
//! sibling subexpressions, so independent errors in one expression are all reported. A lowered expression carries
//! witnesses of where it first depends on a velocity, on time, on an input and on a coordinate, so that sections
//! which must not depend on one of them can point at the `dot`, the `t`, the input (or at the `let` that hides it).
//!
//! Time `t` and inputs resolve only in a scope that declares them ([`Scope::with_time`], [`Scope::with_inputs`]):
//! `lagrangian!` has both, other users of the lowering decide for themselves.

use proc_macro2::Span;
use quote::ToTokens;
use syn::spanned::Spanned;
use syn::{BinOp, Expr, ExprBinary, ExprCall, ExprLit, ExprMethodCall, ExprPath, ExprUnary, Lit, UnOp};

use super::depth;
use super::lowered::Deps;
pub(crate) use super::lowered::Lowered;
use super::lowered::{Kink, Witness};
use super::namespace::number_literal;
use super::scope::Scope;
use super::symbol::{CONSTANTS, Function, function_list};
use crate::ctxt::{Ctxt, closest};
use crate::symbolic::{Coeff, Pool, Series, SymError, Var};

/// Lowers one expression; `None` when it had errors (already recorded in `cx`).
pub fn lower(pool: &mut Pool, scope: &Scope, expr: &Expr, cx: &Ctxt) -> Option<Lowered> {
    Lowerer { pool, scope, cx }.expr(expr)
}

pub(super) struct Lowerer<'p, 's, 'c> {
    pub(super) pool: &'p mut Pool,
    pub(super) scope: &'s Scope,
    pub(super) cx: &'c Ctxt,
}

fn plain(series: Series) -> Lowered {
    Deps::default().with(series)
}

impl Lowerer<'_, '_, '_> {
    pub(super) fn expr(&mut self, expr: &Expr) -> Option<Lowered> {
        match expr {
            Expr::Lit(ExprLit { lit, .. }) => self.literal(lit),
            Expr::Path(path) => self.path(path),
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Unary(ExprUnary { op: UnOp::Neg(_), expr, .. }) => {
                let inner = self.expr(expr)?;
                let series = self.pool.neg(&inner.series);
                Some(Lowered { series, ..inner })
            }
            Expr::Unary(u) => {
                self.cx.error(u.op.span(), "unsupported operator: expressions use `+`, `-`, `*`, `/` and unary `-`");
                None
            }
            Expr::Binary(b) => self.binary(b),
            Expr::Call(call) => self.call(call),
            Expr::MethodCall(call) => self.method_call(call),
            // `if a > b { x } else { y }`: the piecewise expression of `super::nonsmooth`.
            Expr::If(e) => self.piecewise(e),
            other => {
                self.cx.error_spanned_by(
                    other,
                    "unsupported expression: expected arithmetic on numbers, coordinates, parameters, `let` bindings \
                     and the functions of the expression language",
                );
                None
            }
        }
    }

    fn literal(&mut self, lit: &Lit) -> Option<Lowered> {
        let digits = match lit {
            Lit::Float(f) if matches!(f.suffix(), "" | "f64" | "f32") => f.base10_digits(),
            Lit::Int(i) if matches!(i.suffix(), "" | "f64" | "f32") => i.base10_digits(),
            _ => {
                self.cx.error(lit.span(), "unsupported literal: expected a number such as `2`, `0.5` or `9.81`");
                return None;
            }
        };
        match Coeff::parse_decimal(digits) {
            Some(c) if c.is_finite() => Some(plain(Pool::constant(c))),
            _ => {
                self.cx.error(lit.span(), format!("the literal `{digits}` is not a finite number"));
                None
            }
        }
    }

    fn path(&mut self, path: &ExprPath) -> Option<Lowered> {
        let segments: Vec<String> = path.path.segments.iter().map(|s| s.ident.to_string()).collect();
        if path.qself.is_none() && segments.len() > 1 {
            // `std::f64::consts::PI` and its shorter forms name the same constant.
            let last = segments.last().map(String::as_str).unwrap_or_default();
            let prefix_ok = segments.len() >= 2 && segments[segments.len() - 2] == "consts";
            if let (true, Some((_, value))) = (prefix_ok, CONSTANTS.iter().find(|(c, _)| *c == last)) {
                return Some(plain(Pool::constant(Coeff::float(*value))));
            }
            self.cx.error_spanned_by(path, "unsupported path: expected a coordinate, a parameter or a `let` binding");
            return None;
        }
        let Some(ident) = path.path.get_ident() else {
            self.cx.error_spanned_by(path, "unsupported path: expected a coordinate, a parameter or a `let` binding");
            return None;
        };
        let name = ident.to_string();
        if self.scope.poisoned.contains(&name) {
            return None;
        }
        if let Some(var) = self.scope.resolve(&name) {
            self.scope.mark_used(&name);
            let here = Some(Witness { span: ident.span(), via: None });
            let deps = match var {
                Var::Coord(_) => Deps { coordinate: here, ..Deps::default() },
                Var::Input(_) => Deps { input: here, ..Deps::default() },
                Var::Time => Deps { time: here, ..Deps::default() },
                _ => Deps::default(),
            };
            return Some(deps.with(self.pool.var(var)));
        }
        if let Some(value) = self.scope.lets.get(&name) {
            self.scope.mark_used(&name);
            let via = |w: &Option<Witness>| w.as_ref().map(|_| Witness { span: ident.span(), via: Some(name.clone()) });
            let deps = Deps {
                velocity: via(&value.velocity),
                time: via(&value.time),
                input: via(&value.input),
                coordinate: via(&value.coordinate),
                nonsmooth: value.nonsmooth.as_ref().map(|k| Kink {
                    span: ident.span(),
                    via: Some(name.clone()),
                    function: k.function,
                }),
            };
            return Some(deps.with(value.series.clone()));
        }
        if let Some((_, value)) = CONSTANTS.iter().find(|(c, _)| *c == name) {
            return Some(plain(Pool::constant(Coeff::float(*value))));
        }
        let message = if self.scope.all_lets.contains(&name) {
            format!("`{name}` is used before its `let` binding; move `let {name} = ...;` above this use")
        } else if name == "t" {
            self.scope.time_rejection().to_owned()
        } else if Function::from_name(&name).is_some() {
            format!("`{name}` is a function: call it, as in `{name}(x)`")
        } else {
            self.scope.unknown_message(&name)
        };
        self.cx.error(ident.span(), message);
        None
    }

    /// A chain of `+` and `-`, which pasted computer-algebra output makes thousands of terms long and which syn
    /// nests to the left: lowered by walking its left spine in a loop and summing once, so the stack does not
    /// grow with the number of terms and the sum costs one merge.
    fn sum_chain(&mut self, b: &ExprBinary) -> Option<Lowered> {
        let mut links = vec![b];
        let mut leftmost = &*b.left;
        while let Expr::Binary(inner) = leftmost
            && matches!(inner.op, BinOp::Add(_) | BinOp::Sub(_))
        {
            links.push(inner);
            leftmost = &inner.left;
        }
        let first = self.expr(leftmost);
        let mut failed = first.is_none();
        let mut deps = first.as_ref().map(Deps::of).unwrap_or_default();
        let mut terms: Vec<Series> = first.into_iter().map(|l| l.series).collect();
        for link in links.iter().rev() {
            match self.expr(&link.right) {
                Some(right) => {
                    deps = deps.or(Deps::of(&right));
                    terms.push(if matches!(link.op, BinOp::Sub(_)) {
                        self.pool.neg(&right.series)
                    } else {
                        right.series
                    });
                }
                None => failed = true,
            }
        }
        if failed {
            return None;
        }
        let series = self.pool.sum(&terms);
        self.finish(Ok(series), deps, Node::Binary(b))
    }

    fn binary(&mut self, b: &ExprBinary) -> Option<Lowered> {
        if matches!(b.op, BinOp::Add(_) | BinOp::Sub(_)) {
            return self.sum_chain(b);
        }
        // `x**2` from Python or Fortran reads as `x * (*2)` in Rust.
        if let (BinOp::Mul(star), Expr::Unary(ExprUnary { op: UnOp::Deref(second), expr: exponent, .. })) =
            (b.op, &*b.right)
        {
            let exponent = match number_literal(exponent) {
                Some((_, text)) if !text.contains('.') => format!("`x.powi({text})`"),
                _ => "`x.powi(n)` for an integer literal `n`, `x.powf(y)` otherwise".to_owned(),
            };
            self.cx.error_spanned_by(
                depth::span_tokens(star.span, second.span),
                format!("`**` is not a power in Rust: write {exponent}"),
            );
            let _ = (self.expr(&b.left), self.expr(exponent_expr(&b.right)));
            return None;
        }
        let op = match b.op {
            BinOp::Add(_) | BinOp::Sub(_) | BinOp::Mul(_) | BinOp::Div(_) => b.op,
            BinOp::BitXor(_) => {
                self.cx.error(b.op.span(), "`^` is bitwise xor in Rust, not a power: write `x.powi(2)` or `x.powf(y)`");
                // Lower the operands anyway so their own errors are reported too.
                let _ = (self.expr(&b.left), self.expr(&b.right));
                return None;
            }
            _ => {
                let op = b.op.to_token_stream().to_string();
                self.cx.error_spanned_by(
                    b.op,
                    format!("unsupported operator `{op}`: expressions use `+`, `-`, `*` and `/`"),
                );
                let _ = (self.expr(&b.left), self.expr(&b.right));
                return None;
            }
        };
        let (left, right) = (self.expr(&b.left), self.expr(&b.right));
        let (left, right) = (left?, right?);
        let deps = Deps::of(&left).or(Deps::of(&right));
        let series = match op {
            BinOp::Add(_) => Ok(self.pool.add(&left.series, &right.series)),
            BinOp::Sub(_) => Ok(self.pool.sub(&left.series, &right.series)),
            BinOp::Mul(_) => self.pool.mul(&left.series, &right.series),
            _ => {
                if right.series.is_zero() {
                    let message = if let Some((_, text)) = number_literal(&b.right) {
                        format!("division by the literal `{text}`")
                    } else {
                        "division by an expression that is identically zero".to_owned()
                    };
                    self.cx.error_spanned_by(&b.right, message);
                    return None;
                }
                self.pool.div(&left.series, &right.series)
            }
        };
        self.finish(series, deps, Node::Binary(b))
    }

    pub(super) fn finish(&mut self, series: Result<Series, SymError>, deps: Deps, node: Node<'_>) -> Option<Lowered> {
        match series {
            Ok(series) => Some(deps.with(series)),
            Err(e) => {
                self.cx.error_spanned_by(node.spanning(), e.to_string());
                None
            }
        }
    }

    /// sinh, cosh or tanh of `x`: (eˣ ∓ e⁻ˣ)/2, and their ratio.
    fn hyperbolic(&mut self, function: Function, x: &Series) -> Result<Series, SymError> {
        let plus = self.pool.exp(x)?;
        let minus = self.pool.exp(&self.pool.neg(x))?;
        let half = Coeff::ratio(1, 2).unwrap_or_else(|| Coeff::float(0.5));
        let sinh = self.pool.scale(&self.pool.sub(&plus, &minus), half);
        let cosh = self.pool.scale(&self.pool.add(&plus, &minus), half);
        match function {
            Function::Sinh => Ok(sinh),
            Function::Cosh => Ok(cosh),
            _ => self.pool.div(&sinh, &cosh),
        }
    }

    fn call(&mut self, call: &ExprCall) -> Option<Lowered> {
        let Expr::Path(ExprPath { path, qself: None, .. }) = &*call.func else {
            self.cx.error_spanned_by(&call.func, "unsupported call: expected a function name such as `sin`");
            return None;
        };
        let Some(ident) = path.get_ident() else {
            // `f64::cos(x)` or `std::f64::consts::PI.sin()` style: Rust's own functions, by path.
            let last = path.segments.last().map(|s| s.ident.to_string()).unwrap_or_default();
            let message = match Function::from_name(&last) {
                Some(f) if f != Function::Dot => format!(
                    "write `{last}(x)` or `x.{last}()`: `{}` names Rust's function, and the declaration has its own",
                    quote::ToTokens::to_token_stream(path).to_string().replace(' ', "")
                ),
                _ => format!("unsupported function path; the supported functions are {}", function_list()),
            };
            self.cx.error_spanned_by(path, message);
            return None;
        };
        let name = ident.to_string();
        let Some(function) = Function::from_name(&name) else {
            let hint = match closest(&name, Function::ALL.map(Function::name)) {
                Some(best) => format!("; did you mean `{best}`?"),
                None => String::new(),
            };
            // Without a close match, most often a Rust `fn` from around the macro, which it cannot see.
            let outside = if hint.is_empty() {
                "; the macro cannot see Rust functions around it: write the formula in a `let`"
            } else {
                ""
            };
            self.cx.error(
                ident.span(),
                format!(
                    "unsupported function `{name}`{hint} (the supported functions are {}){outside}",
                    function_list()
                ),
            );
            for arg in &call.args {
                let _ = self.expr(arg);
            }
            return None;
        };
        if let (Function::Dot, Some(message)) = (function, self.scope.dot_rejection()) {
            self.cx.error(ident.span(), message);
            return None;
        }
        let args: Vec<&Expr> = call.args.iter().collect();
        if args.len() != function.arity() {
            let plural = if function.arity() == 1 { "argument" } else { "arguments" };
            self.cx.error(ident.span(), format!("`{name}` takes {} {plural}, found {}", function.arity(), args.len()));
            return None;
        }
        if function.is_nonsmooth_family() {
            return self.nonsmooth_call(function, ident.span(), &args, Node::Call(call));
        }
        self.apply(function, ident.span(), args[0], args.get(1).copied(), Node::Call(call))
    }

    fn method_call(&mut self, call: &ExprMethodCall) -> Option<Lowered> {
        let name = call.method.to_string();
        if call.turbofish.is_some() {
            self.cx.error_spanned_by(
                &call.turbofish,
                "unsupported turbofish: methods of the expression language take no type arguments",
            );
            return None;
        }
        let function = match Function::from_name(&name) {
            Some(Function::Dot) => {
                if let Some(message) = self.scope.dot_rejection() {
                    self.cx.error(call.method.span(), message);
                    return None;
                }
                self.cx.error(call.method.span(), "`dot` is not a method: write `dot(x)` instead of `x.dot()`");
                let _ = self.expr(&call.receiver);
                return None;
            }
            None => {
                let hint = match closest(&name, Function::ALL.map(Function::name)) {
                    Some(best) => format!("; did you mean `{best}`?"),
                    None => String::new(),
                };
                self.cx.error(
                    call.method.span(),
                    format!("unsupported method `{name}`{hint} (the supported functions are {})", function_list()),
                );
                let _ = self.expr(&call.receiver);
                return None;
            }
            Some(f) => f,
        };
        let args: Vec<&Expr> = call.args.iter().collect();
        if args.len() + 1 != function.arity() {
            let expected = match function.arity() - 1 {
                0 => "no arguments".to_owned(),
                1 => "1 argument".to_owned(),
                n => format!("{n} arguments"),
            };
            self.cx.error(call.method.span(), format!("`{name}` takes {expected} as a method, found {}", args.len()));
            return None;
        }
        if function.is_nonsmooth_family() {
            let operands: Vec<&Expr> = std::iter::once(&*call.receiver).chain(args).collect();
            return self.nonsmooth_call(function, call.method.span(), &operands, Node::Method(call));
        }
        self.apply(function, call.method.span(), &call.receiver, args.first().copied(), Node::Method(call))
    }

    fn apply(
        &mut self,
        function: Function,
        span: Span,
        arg: &Expr,
        second: Option<&Expr>,
        node: Node<'_>,
    ) -> Option<Lowered> {
        if function == Function::Powi {
            let exponent = second.and_then(integer_literal);
            let base = self.expr(arg);
            let Some(n) = exponent else {
                let e = second.map_or_else(|| node.spanning(), depth::spanning);
                self.cx.error_spanned_by(
                    e,
                    "`powi` takes an integer literal exponent such as `2`; use `powf` for a real exponent",
                );
                return None;
            };
            let base = base?;
            let result = self.pool.powi(&base.series, n);
            if matches!(result, Err(SymError::DivisionByZero)) {
                self.cx.error(span, "negative power of zero");
                return None;
            }
            return self.finish(result, Deps::of(&base), node);
        }
        let x = self.expr(arg);
        let y = second.map(|e| self.expr(e));
        let x = x?;
        if function == Function::Dot {
            if let Some(w) = &x.input {
                let via = w.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
                self.cx.error(
                    span,
                    format!(
                        "`dot` of an expression that depends on an input{via}: inputs have no time derivative in the \
                         equations of motion; they act through `forces` and `power`"
                    ),
                );
                return None;
            }
            if let Some(w) = &x.velocity {
                let via = w.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
                self.cx.error(
                    span,
                    format!(
                        "`dot` of an expression that already depends on a velocity{via} would need accelerations; \
                     energies use first time derivatives only"
                    ),
                );
                return None;
            }
            let result = self.pool.time_derivative(&x.series, self.scope.coordinate_count());
            let depends = result.as_ref().is_ok_and(|s| self.pool.depends_on_any(s, |v| matches!(v, Var::Vel(_))));
            let velocity = depends.then_some(Witness { span, via: None });
            return self.finish(result, Deps { velocity, ..Deps::of(&x) }, node);
        }
        let result = match function {
            Function::Sin => self.pool.sin(&x.series),
            Function::Cos => self.pool.cos(&x.series),
            Function::Tan => self.pool.tan(&x.series),
            Function::Exp => self.pool.exp(&x.series),
            Function::Ln => self.pool.ln(&x.series),
            Function::Sqrt => self.pool.sqrt(&x.series),
            // The hyperbolic functions through the exponential, whose derivatives and simplification the engine has.
            Function::Sinh | Function::Cosh | Function::Tanh => self.hyperbolic(function, &x.series),
            Function::Powf => {
                let y = y??;
                let deps = Deps::of(&x).or(Deps::of(&y));
                let result = self.pool.powf(&x.series, &y.series);
                return self.finish(result, deps, node);
            }
            Function::Powi
            | Function::Dot
            | Function::Abs
            | Function::Signum
            | Function::Min
            | Function::Max
            | Function::Clamp
            | Function::Atan2
            | Function::Asin
            | Function::Acos => unreachable_function(),
        };
        if let Err(SymError::Domain(what)) = &result {
            let value = number_literal(arg)
                .map(|(_, text)| text)
                .or_else(|| x.series.as_constant().map(|c| c.to_f64().to_string()))
                .map(|text| format!(" `{text}`"))
                .unwrap_or_default();
            self.cx.error_spanned_by(
                arg,
                format!("the argument{value} of `{}` is outside its domain: {what}", function.name()),
            );
            return None;
        }
        self.finish(result, Deps::of(&x), node)
    }
}

/// `powi` and `dot` are handled before the match; this keeps the match exhaustive without a panic.
/// The syntax node an error of a lowered operation spans.
#[derive(Clone, Copy)]
pub(super) enum Node<'e> {
    Binary(&'e ExprBinary),
    Call(&'e ExprCall),
    Method(&'e ExprMethodCall),
}

impl Node<'_> {
    /// Two tokens spanning the node, found without printing it (see [`depth::spanning`]).
    pub(super) fn spanning(self) -> proc_macro2::TokenStream {
        let (start, end) = match self {
            Node::Binary(b) => (depth::first(&b.left), depth::last(&b.right)),
            Node::Call(c) => (depth::first(&c.func), c.paren_token.span.join()),
            Node::Method(m) => (depth::first(&m.receiver), m.paren_token.span.join()),
        };
        depth::span_tokens(start, end)
    }
}

/// The operand of a unary operator.
fn exponent_expr(e: &Expr) -> &Expr {
    match e {
        Expr::Unary(u) => &u.expr,
        other => other,
    }
}

fn unreachable_function() -> Result<Series, SymError> {
    Err(SymError::Domain("internal error: function dispatched twice"))
}

/// The value of an integer literal, optionally negated, that fits `i32`.
fn integer_literal(expr: &Expr) -> Option<i32> {
    match expr {
        Expr::Lit(ExprLit { lit: Lit::Int(i), .. }) if matches!(i.suffix(), "" | "i32") => i.base10_parse::<i32>().ok(),
        Expr::Unary(ExprUnary { op: UnOp::Neg(_), expr, .. }) => integer_literal(expr)?.checked_neg(),
        Expr::Paren(p) => integer_literal(&p.expr),
        Expr::Group(g) => integer_literal(&g.expr),
        _ => None,
    }
}
