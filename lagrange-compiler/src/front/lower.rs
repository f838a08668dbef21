//! Lowering expressions from syn syntax to the symbolic normal form, resolving names on the way.
//!
//! Invariants: every name is resolved against the coordinates, the parameters and the `let` bindings bound before
//! the expression; every error is recorded with the span of the offending token and lowering goes on with the
//! sibling subexpressions, so independent errors in one expression are all reported. A lowered expression carries
//! witnesses of where it first depends on a velocity, on time, on an input and on a coordinate, so that sections
//! which must not depend on one of them can point at the `dot`, the `t`, the input (or at the `let` that hides it).
//!
//! Values have shapes ([`Tensor`]): scalars, vectors `[x, y, z]` and matrices `[[a, b], [c, d]]`, with the linear
//! algebra of [`super::tensor`] and the rotations of [`super::geometry`]; a shape mismatch is an error at the
//! operator or argument, naming both shapes. Sections take scalars ([`lower`]), `let`s any shape ([`lower_value`]).
//!
//! Time `t` and inputs resolve only in a scope that declares them ([`Scope::with_time`], [`Scope::with_inputs`]):
//! `lagrangian!` has both, other users of the lowering decide for themselves.

use proc_macro2::Span;
use quote::ToTokens;
use syn::spanned::Spanned;
use syn::{
    BinOp, Expr, ExprArray, ExprBinary, ExprCall, ExprField, ExprIndex, ExprLit, ExprMethodCall, ExprPath, ExprUnary,
    Lit, Member, UnOp,
};

use super::depth;
use super::geometry::{self, Arity, Geometry, geometry_list};
use super::lowered::Deps;
use super::lowered::{Kink, Witness};
pub(crate) use super::lowered::{Lowered, Value};
use super::namespace::number_literal;
use super::scope::Scope;
use super::symbol::{CONSTANTS, Function, function_list};
use super::tensor::{ShapeError, Tensor};
use crate::ctxt::{Ctxt, closest};
use crate::symbolic::{Coeff, Pool, Series, SymError, Var};

/// Lowers one expression that must be a scalar; `None` when it had errors (already recorded in `cx`).
pub fn lower(pool: &mut Pool, scope: &Scope, expr: &Expr, cx: &Ctxt) -> Option<Lowered> {
    let value = lower_value(pool, scope, expr, cx)?;
    match value.to_scalar() {
        Some(scalar) => Some(scalar),
        None => {
            cx.error_spanned_by(
                depth::spanning(expr),
                format!(
                    "this expression is {}, but a scalar is expected here: take a component (`v.x`, `v[0]`), a dot \
                     product `a.dot(b)` or a squared norm `v.norm_squared()`",
                    value.tensor.shape
                ),
            );
            None
        }
    }
}

/// Lowers one expression of any shape, for a `let`; `None` when it had errors (already recorded in `cx`).
pub(crate) fn lower_value(pool: &mut Pool, scope: &Scope, expr: &Expr, cx: &Ctxt) -> Option<Value> {
    Lowerer { pool, scope, cx }.expr(expr)
}

pub(super) struct Lowerer<'p, 's, 'c> {
    pub(super) pool: &'p mut Pool,
    pub(super) scope: &'s Scope,
    pub(super) cx: &'c Ctxt,
}

fn plain(series: Series) -> Value {
    Deps::default().holding(Tensor::scalar(series))
}

impl Lowerer<'_, '_, '_> {
    pub(super) fn expr(&mut self, expr: &Expr) -> Option<Value> {
        match expr {
            Expr::Lit(ExprLit { lit, .. }) => self.literal(lit),
            Expr::Path(path) => self.path(path),
            Expr::Paren(p) => self.expr(&p.expr),
            Expr::Group(g) => self.expr(&g.expr),
            Expr::Unary(ExprUnary { op: UnOp::Neg(_), expr, .. }) => {
                let inner = self.expr(expr)?;
                let tensor = inner.tensor.neg(self.pool);
                Some(Value { tensor, ..inner })
            }
            Expr::Unary(u) => {
                self.cx.error(u.op.span(), "unsupported operator: expressions use `+`, `-`, `*`, `/` and unary `-`");
                None
            }
            Expr::Binary(b) => self.binary(b),
            Expr::Call(call) => self.call(call),
            Expr::MethodCall(call) => self.method_call(call),
            Expr::Array(array) => self.array(array),
            Expr::Field(field) => self.field(field),
            Expr::Index(index) => self.index(index),
            // `if a > b { x } else { y }`: the piecewise expression of `super::nonsmooth`.
            Expr::If(e) => self.piecewise(e),
            other => {
                self.cx.error_spanned_by(
                    other,
                    "unsupported expression: expected arithmetic on numbers, coordinates, parameters, `let` bindings, \
                     vectors `[x, y, z]` and the functions of the expression language",
                );
                None
            }
        }
    }

    /// The scalar of a value, or an error at `at` saying what `what` needs.
    pub(super) fn scalar(&self, value: Value, at: &dyn ToTokens, what: &str) -> Option<(Series, Deps)> {
        match value.tensor.as_scalar() {
            Some(s) => Some((s.clone(), value.deps)),
            None => {
                self.cx.error_spanned_by(at, format!("{what} takes a scalar, found {}", value.tensor.shape));
                None
            }
        }
    }

    fn literal(&mut self, lit: &Lit) -> Option<Value> {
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

    fn path(&mut self, path: &ExprPath) -> Option<Value> {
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
            let series = self.pool.var(var);
            return Some(deps.holding(Tensor::scalar(series)));
        }
        if let Some(value) = self.scope.lets.get(&name) {
            self.scope.mark_used(&name);
            let via = |w: &Option<Witness>| w.as_ref().map(|_| Witness { span: ident.span(), via: Some(name.clone()) });
            let deps = Deps {
                velocity: via(&value.deps.velocity),
                time: via(&value.deps.time),
                input: via(&value.deps.input),
                coordinate: via(&value.deps.coordinate),
                nonsmooth: value.deps.nonsmooth.as_ref().map(|k| Kink {
                    span: ident.span(),
                    via: Some(name.clone()),
                    function: k.function,
                }),
            };
            return Some(deps.holding(value.tensor.clone()));
        }
        if let Some((_, value)) = CONSTANTS.iter().find(|(c, _)| *c == name) {
            return Some(plain(Pool::constant(Coeff::float(*value))));
        }
        let message = if self.scope.all_lets.contains(&name) {
            format!("`{name}` is used before its `let` binding; move `let {name} = ...;` above this use")
        } else if name == "t" {
            self.scope.time_rejection().to_owned()
        } else if Function::from_name(&name).is_some() || Geometry::from_name(&name).is_some() {
            format!("`{name}` is a function: call it, as in `{name}(x)`")
        } else {
            self.scope.unknown_message(&name)
        };
        self.cx.error(ident.span(), message);
        None
    }

    /// `[x, y, z]`, a column vector of scalars, or `[[a, b], [c, d]]`, a matrix by rows.
    fn array(&mut self, array: &ExprArray) -> Option<Value> {
        let items: Vec<Option<Value>> = array.elems.iter().map(|e| self.expr(e)).collect();
        let items: Vec<Value> = items.into_iter().collect::<Option<_>>()?;
        let Some(first) = items.first() else {
            self.cx.error(array.bracket_token.span.join(), "an empty vector: write its entries, as in `[x, y, z]`");
            return None;
        };
        let shape = first.tensor.shape;
        let row = shape.is_scalar() || shape.vector_len().is_some();
        if let Some((bad, e)) = items.iter().zip(&array.elems).find(|(v, _)| v.tensor.shape != shape || !row) {
            let message = if row {
                format!(
                    "the entries of a vector or the rows of a matrix must have one shape: the first is {shape}, this one is {}",
                    bad.tensor.shape
                )
            } else {
                format!("the rows of a matrix must be vectors `[a, b, c]`, found {}", bad.tensor.shape)
            };
            self.cx.error_spanned_by(depth::spanning(e), message);
            return None;
        }
        let deps = items.iter().fold(Deps::default(), |d, v| d.or(v.deps.clone()));
        let tensor = if shape.is_scalar() {
            Tensor::vector(items.into_iter().map(|v| v.tensor.entries[0].clone()).collect())
        } else {
            Tensor::from_rows(items.into_iter().map(|v| v.tensor.entries).collect())
        };
        Some(deps.holding(tensor))
    }

    /// `v.x`, `v.y`, `v.z`: the components of a vector.
    fn field(&mut self, field: &ExprField) -> Option<Value> {
        let base = self.expr(&field.base);
        let index = match &field.member {
            Member::Named(name) => match name.to_string().as_str() {
                "x" => Some(0),
                "y" => Some(1),
                "z" => Some(2),
                _ => None,
            },
            Member::Unnamed(_) => None,
        };
        let Some(index) = index else {
            self.cx.error_spanned_by(
                &field.member,
                "unsupported field: the components of a vector are `.x`, `.y` and `.z`, or `v[i]`",
            );
            return None;
        };
        let base = base?;
        self.component(base, index, 0, &field.member)
    }

    /// `v[i]` of a vector, `m[(i, j)]` of a matrix, with integer literals.
    fn index(&mut self, index: &ExprIndex) -> Option<Value> {
        let base = self.expr(&index.expr);
        let literal = |e: &Expr| integer_literal(e).and_then(|i| usize::try_from(i).ok());
        let (i, j) = match &*index.index {
            Expr::Tuple(t) if t.elems.len() == 2 => (literal(&t.elems[0]), literal(&t.elems[1])),
            e => (literal(e), Some(0)),
        };
        let (Some(i), Some(j)) = (i, j) else {
            self.cx.error_spanned_by(
                &index.index,
                "an index must be an integer literal: `v[0]` for a vector, `m[(0, 1)]` for a matrix",
            );
            return None;
        };
        let base = base?;
        if matches!(&*index.index, Expr::Tuple(_)) == (base.tensor.shape.cols == 1) && !base.tensor.shape.is_scalar() {
            let hint = if base.tensor.shape.cols == 1 { "`v[i]`" } else { "`m[(i, j)]`" };
            self.cx.error_spanned_by(&index.index, format!("index {} with {hint}", base.tensor.shape));
            return None;
        }
        self.component(base, i, j, &index.index)
    }

    fn component(&mut self, base: Value, i: usize, j: usize, at: &dyn ToTokens) -> Option<Value> {
        let shape = base.tensor.shape;
        if shape.is_scalar() || i >= shape.rows || j >= shape.cols {
            self.cx.error_spanned_by(at, format!("this component is outside {shape}"));
            return None;
        }
        let entry = base.tensor.at(i, j).clone();
        Some(base.deps.holding(Tensor::scalar(entry)))
    }

    /// A chain of `+` and `-`, which pasted computer-algebra output makes thousands of terms long and which syn
    /// nests to the left: lowered by walking its left spine in a loop and summing once, so the stack does not
    /// grow with the number of terms and the sum costs one merge.
    fn sum_chain(&mut self, b: &ExprBinary) -> Option<Value> {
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
        let mut shape = first.as_ref().map(|v| v.tensor.shape);
        let mut deps = first.as_ref().map(|v| v.deps.clone()).unwrap_or_default();
        let mut terms: Vec<Tensor> = first.into_iter().map(|v| v.tensor).collect();
        for link in links.iter().rev() {
            match self.expr(&link.right) {
                Some(right) => {
                    match shape {
                        Some(s) if s != right.tensor.shape => {
                            self.cx.error_spanned_by(
                                link.op,
                                format!(
                                    "{}: both sides of `{}` must have one shape",
                                    if matches!(link.op, BinOp::Sub(_)) {
                                        format!("cannot subtract {} from {s}", right.tensor.shape)
                                    } else {
                                        format!("cannot add {s} and {}", right.tensor.shape)
                                    },
                                    link.op.to_token_stream()
                                ),
                            );
                            failed = true;
                        }
                        None => shape = Some(right.tensor.shape),
                        Some(_) => {}
                    }
                    deps = deps.or(right.deps);
                    terms.push(if matches!(link.op, BinOp::Sub(_)) {
                        right.tensor.neg(self.pool)
                    } else {
                        right.tensor
                    });
                }
                None => failed = true,
            }
        }
        if failed {
            return None;
        }
        let sum = Tensor::sum(self.pool, &terms);
        self.finish_tensor(sum, deps, Node::Binary(b))
    }

    fn binary(&mut self, b: &ExprBinary) -> Option<Value> {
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
        match b.op {
            BinOp::Mul(_) | BinOp::Div(_) => {}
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
        }
        let (left, right) = (self.expr(&b.left), self.expr(&b.right));
        let (left, right) = (left?, right?);
        let deps = left.deps.clone().or(right.deps.clone());
        if matches!(b.op, BinOp::Mul(_)) {
            return match left.tensor.mul(self.pool, &right.tensor) {
                Ok(t) => Some(deps.holding(t)),
                Err(ShapeError::Mismatch(m)) => {
                    self.cx.error_spanned_by(b.op, m);
                    None
                }
                Err(ShapeError::Symbolic(e)) => self.finish_tensor(Err(e.into()), deps, Node::Binary(b)),
            };
        }
        let Some(divisor) = right.tensor.as_scalar() else {
            self.cx.error_spanned_by(
                b.op,
                format!("cannot divide by {}: the divisor of `/` must be a scalar", right.tensor.shape),
            );
            return None;
        };
        if divisor.is_zero() {
            let message = if let Some((_, text)) = number_literal(&b.right) {
                format!("division by the literal `{text}`")
            } else {
                "division by an expression that is identically zero".to_owned()
            };
            self.cx.error_spanned_by(&b.right, message);
            return None;
        }
        let quotient = self.pool.recip(divisor).and_then(|r| left.tensor.scale(self.pool, &r));
        self.finish_tensor(quotient.map_err(ShapeError::from), deps, Node::Binary(b))
    }

    pub(super) fn finish(&mut self, series: Result<Series, SymError>, deps: Deps, node: Node<'_>) -> Option<Value> {
        self.finish_tensor(series.map(Tensor::scalar).map_err(ShapeError::from), deps, node)
    }

    fn finish_tensor(&mut self, tensor: Result<Tensor, ShapeError>, deps: Deps, node: Node<'_>) -> Option<Value> {
        match tensor {
            Ok(tensor) => Some(deps.holding(tensor)),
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

    fn call(&mut self, call: &ExprCall) -> Option<Value> {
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
        if let Some(geometry) = Geometry::from_name(&name) {
            return self.geometry(geometry, ident, call);
        }
        let Some(function) = Function::from_name(&name) else {
            let names = Function::ALL.map(Function::name).into_iter().chain(Geometry::ALL.map(Geometry::name));
            let hint = match closest(&name, names) {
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
                    "unsupported function `{name}`{hint} (the supported functions are {}; of vectors and matrices {}){outside}",
                    function_list(),
                    geometry_list()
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

    /// A function of [`Geometry`]: its arguments' shapes checked, then applied.
    fn geometry(&mut self, function: Geometry, ident: &syn::Ident, call: &ExprCall) -> Option<Value> {
        let name = function.name();
        let count = call.args.len();
        match function.arity() {
            Arity::Exactly(n) if n != count => {
                let takes = match n {
                    0 => "no arguments".to_owned(),
                    1 => "1 argument".to_owned(),
                    n => format!("{n} arguments"),
                };
                self.cx.error(ident.span(), format!("`{name}` takes {takes}, found {count}"));
                return None;
            }
            Arity::AtLeastOne if count == 0 => {
                self.cx.error(ident.span(), format!("`{name}` takes its diagonal entries, as in `{name}(a, b, c)`"));
                return None;
            }
            _ => {}
        }
        if function.differentiates()
            && let Some(message) = self.scope.dot_rejection()
        {
            self.cx.error(ident.span(), message);
            return None;
        }
        let values: Vec<Option<Value>> = call.args.iter().map(|a| self.expr(a)).collect();
        let values: Vec<Value> = values.into_iter().collect::<Option<_>>()?;
        let mut ok = true;
        for (k, (value, arg)) in values.iter().zip(&call.args).enumerate() {
            let expected = function.expects(k);
            if value.tensor.shape != expected {
                let what = match (function, k) {
                    (Geometry::AxisAngle, 1) | (Geometry::RotX | Geometry::RotY | Geometry::RotZ, _) => " angle",
                    (Geometry::AxisAngle, 0) => " axis",
                    (Geometry::BodyAngularVelocity | Geometry::SpatialAngularVelocity, _) => " rotation",
                    _ => "",
                };
                self.cx.error_spanned_by(
                    depth::spanning(arg),
                    format!("`{name}` takes {expected}{what} here, found {}", value.tensor.shape),
                );
                ok = false;
            }
        }
        if !ok {
            return None;
        }
        let deps = values.iter().fold(Deps::default(), |d, v| d.or(v.deps.clone()));
        let tensors: Vec<Tensor> = values.iter().map(|v| v.tensor.clone()).collect();
        let mut deps = deps;
        let rate = if function.differentiates() {
            if let Some(message) = self.differentiable(&values[0].deps, ident.span()) {
                self.cx.error(ident.span(), message);
                return None;
            }
            let n = self.scope.coordinate_count();
            match tensors[0].try_map(|e| self.pool.time_derivative(e, n)) {
                Ok(rate) => {
                    deps.velocity = Some(Witness { span: ident.span(), via: None });
                    Some(rate)
                }
                Err(e) => return self.finish(Err(e), deps, Node::Call(call)),
            }
        } else {
            None
        };
        let result = geometry::apply(self.pool, function, &tensors, rate.as_ref());
        self.finish_tensor(result, deps, Node::Call(call))
    }

    /// Why a value with these witnesses has no time derivative, if it has none.
    fn differentiable(&self, deps: &Deps, _span: Span) -> Option<String> {
        if let Some(w) = &deps.input {
            let via = w.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
            return Some(format!(
                "`dot` of an expression that depends on an input{via}: inputs have no time derivative in the \
                 equations of motion; they act through `forces` and `power`"
            ));
        }
        if let Some(w) = &deps.velocity {
            let via = w.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
            return Some(format!(
                "`dot` of an expression that already depends on a velocity{via} would need accelerations; energies \
                 use first time derivatives only"
            ));
        }
        None
    }

    fn method_call(&mut self, call: &ExprMethodCall) -> Option<Value> {
        let name = call.method.to_string();
        if call.turbofish.is_some() {
            self.cx.error_spanned_by(
                &call.turbofish,
                "unsupported turbofish: methods of the expression language take no type arguments",
            );
            return None;
        }
        if let Some(value) = self.linear_method(call, &name) {
            return value;
        }
        if matches!(name.as_str(), "x" | "y" | "z") && call.args.is_empty() {
            self.cx.error_spanned_by(
                depth::span_tokens(call.method.span(), call.paren_token.span.join()),
                format!("the components of a vector are fields, not methods: write `.{name}` without `()`"),
            );
            let _ = self.expr(&call.receiver);
            return None;
        }
        let function = match Function::from_name(&name) {
            Some(Function::Dot) => {
                if let Some(message) = self.scope.dot_rejection() {
                    self.cx.error(call.method.span(), message);
                    return None;
                }
                self.cx.error(
                    call.method.span(),
                    "`dot` is not a method for the time derivative: write `dot(x)` instead of `x.dot()`; `a.dot(b)` \
                     is the dot product of two vectors",
                );
                let _ = self.expr(&call.receiver);
                return None;
            }
            None => {
                let names = Function::ALL.map(Function::name).into_iter().chain(LINEAR_METHODS);
                let hint = match closest(&name, names) {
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

    /// The methods of vectors and matrices: `transpose`, `dot(b)`, `cross(b)`, `norm_squared`, `norm`; `None`
    /// when the method is not one of them.
    fn linear_method(&mut self, call: &ExprMethodCall, name: &str) -> Option<Option<Value>> {
        let arity = match name {
            "transpose" | "norm_squared" | "norm" => 0,
            "cross" => 1,
            "dot" if call.args.len() == 1 => 1,
            _ => return None,
        };
        if call.args.len() != arity {
            let expected = if arity == 0 { "no arguments" } else { "1 argument" };
            self.cx.error(call.method.span(), format!("`{name}` takes {expected}, found {}", call.args.len()));
            return Some(None);
        }
        let receiver = self.expr(&call.receiver);
        let other = call.args.first().map(|a| self.expr(a));
        // An operand that failed has its error already: the method is known, so this is the end of it (a `?` here
        // would return "not a linear method" and report the method unsupported and the operand again).
        let Some(receiver) = receiver else { return Some(None) };
        let other = match other {
            Some(Some(o)) => Some(o),
            Some(None) => return Some(None),
            None => None,
        };
        let mut deps = receiver.deps.clone();
        if let Some(o) = &other {
            deps = deps.or(o.deps.clone());
        }
        let node = Node::Method(call);
        let result = match (name, &other) {
            ("transpose", _) => Ok(receiver.tensor.transpose()),
            ("norm_squared", _) => {
                receiver.tensor.norm_squared(self.pool).map(Tensor::scalar).map_err(ShapeError::from)
            }
            ("norm", _) => receiver
                .tensor
                .norm_squared(self.pool)
                .and_then(|s| self.pool.sqrt(&s))
                .map(Tensor::scalar)
                .map_err(ShapeError::from),
            ("cross", Some(o)) => receiver.tensor.cross(self.pool, &o.tensor),
            (_, Some(o)) => receiver.tensor.dot(self.pool, &o.tensor).map(Tensor::scalar),
            _ => return Some(None),
        };
        if let Err(ShapeError::Mismatch(m)) = &result {
            self.cx.error(call.method.span(), m);
            return Some(None);
        }
        Some(self.finish_tensor(result, deps, node))
    }

    fn apply(
        &mut self,
        function: Function,
        span: Span,
        arg: &Expr,
        second: Option<&Expr>,
        node: Node<'_>,
    ) -> Option<Value> {
        let what = format!("`{}`", function.name());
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
            if !base.tensor.shape.is_scalar() {
                self.cx.error(
                    span,
                    format!(
                        "`powi` takes a scalar, found {}: for the squared norm write `v.norm_squared()`",
                        base.tensor.shape
                    ),
                );
                return None;
            }
            let (base, deps) = self.scalar(base, &depth::spanning(arg), &what)?;
            let result = self.pool.powi(&base, n);
            if matches!(result, Err(SymError::DivisionByZero)) {
                self.cx.error(span, "negative power of zero");
                return None;
            }
            return self.finish(result, deps, node);
        }
        let x = self.expr(arg);
        let y = second.map(|e| self.expr(e));
        let x = x?;
        if function == Function::Dot {
            if let Some(message) = self.differentiable(&x.deps, span) {
                self.cx.error(span, message);
                return None;
            }
            let n = self.scope.coordinate_count();
            let result = x.tensor.try_map(|e| self.pool.time_derivative(e, n));
            let depends = result
                .as_ref()
                .is_ok_and(|t| t.entries.iter().any(|s| self.pool.depends_on_any(s, |v| matches!(v, Var::Vel(_)))));
            let velocity = depends.then_some(Witness { span, via: None });
            return self.finish_tensor(result.map_err(ShapeError::from), Deps { velocity, ..x.deps }, node);
        }
        let (xs, deps) = self.scalar(x, &depth::spanning(arg), &what)?;
        let result = match function {
            Function::Sin => self.pool.sin(&xs),
            Function::Cos => self.pool.cos(&xs),
            Function::Tan => self.pool.tan(&xs),
            Function::Exp => self.pool.exp(&xs),
            Function::Ln => self.pool.ln(&xs),
            Function::Sqrt => self.pool.sqrt(&xs),
            // The hyperbolic functions through the exponential, whose derivatives and simplification the engine has.
            Function::Sinh | Function::Cosh | Function::Tanh => self.hyperbolic(function, &xs),
            Function::Powf => {
                let y = y??;
                let (ys, ydeps) = self.scalar(y, &depth::spanning(second?), &what)?;
                let result = self.pool.powf(&xs, &ys);
                return self.finish(result, deps.or(ydeps), node);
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
                .or_else(|| xs.as_constant().map(|c| c.to_f64().to_string()))
                .map(|text| format!(" `{text}`"))
                .unwrap_or_default();
            self.cx.error_spanned_by(
                arg,
                format!("the argument{value} of `{}` is outside its domain: {what}", function.name()),
            );
            return None;
        }
        self.finish(result, deps, node)
    }
}

/// The methods of vectors and matrices, for the hint of an unknown method.
const LINEAR_METHODS: [&str; 5] = ["transpose", "dot", "cross", "norm_squared", "norm"];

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
