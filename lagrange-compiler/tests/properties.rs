//! Properties of the symbolic engine, checked on random expression trees against an independent `f64` oracle.
//!
//! Every property draws expression trees over the coordinates `x`, `y`, `z` and the parameters `a`, `b`, built from
//! every operator and function of the expression language (`+ - * /`, unary `-`, `powi`, `powf`, `sqrt`, `sin`,
//! `cos`, `tan`, `exp`, `ln`) with up to [`DEPTH`] levels of operators (a `sqrt`, `ln` or `powf` and the domain
//! shaping `t.powi(2) + c` of its argument are one level). A tree is printed as Rust expression text, parsed by syn and
//! lowered by [`lower`] as the macro lowers a declaration; the result is compared with this file's own evaluator of
//! the tree, the oracle, which shares no code with the engine:
//!
//! 1. canonicalisation preserves values: the lowered series evaluates to the tree's value;
//! 2. the straight-line programs built from the series and two of its derivatives evaluate to the series' values
//!    and to the tree's: the three built together by `Builder::outputs`, sharing nodes as emission does, and one
//!    by one by `Builder::series`;
//! 3. derivatives match central finite differences of the oracle: the partial derivative along a random variable,
//!    and the time derivative `dot(tree)` along random velocities (the derivative of the oracle along the line
//!    `q + s q̇`). `dot` appears only around a whole tree: nested inside one it would need a second, chain-rule
//!    oracle, while around it, it is checked against finite differences like any derivative;
//! 4. mixed second derivatives commute: `∂/∂v ∂/∂u` and `∂/∂u ∂/∂v` are the same series;
//! 5. lowering is deterministic and canonical under the ring laws: the same text lowers to equal series in one pool
//!    and prints identically from fresh pools, and commuted, reassociated and distributed sums and products, and
//!    `a - a`, give equal series.
//!
//! Properties 4 and 5 demand equal series within the fragment where the normal form is canonical. Beyond it (see
//! [`Fragment`]: roots, reciprocals of series that are not monomials, float coefficients) the normal form is only a
//! sound simplification, so they demand equal values at the point instead, and count and print the forms that
//! broke structural equality.
//!
//! # Which cases are skipped, and why that is principled
//!
//! The oracle evaluates the tree with a running error analysis and records every guarded quantity. A case is
//! skipped (a proptest reject, counted by reason) exactly when a comparison would test the conditioning of the
//! point rather than the engine:
//! - a divisor (including the base of a negative `powi`) is within [`MARGIN`] of zero relative to its magnitude
//!   (the value in absolute-value arithmetic, see [`Val::m`]), so a reciprocal's condition number is at most
//!   `1 / MARGIN`;
//! - the argument of `sqrt`, `ln` or `powf` is not above [`MARGIN`] times its magnitude: the real domain boundary
//!   is zero, and `powf` is `exp(b · ln a)` for every base, so its base must be positive;
//! - `|cos|` of the argument of a `tan` is below [`MARGIN`], that is, the argument is near `π/2 + kπ`;
//! - a value or a magnitude is not finite or exceeds [`MAX_MAGNITUDE`];
//! - for a finite difference: a stencil point fails one of these tests, a guarded quantity changes sign between the
//!   point and a stencil point (a singularity or a domain boundary lies within the stencil), or the function varies
//!   on the scale of the step (see [`central_difference`]);
//! - the estimate [`Tree::largest_expansion`] exceeds [`MAX_ESTIMATED_TERMS`], or the engine reports expression
//!   swell: such cases test patience, not correctness;
//! - without a point (properties 4 and 5), the engine reports the tree undefined for every value, or refuses
//!   `c.powf(y)` for a constant `c ≤ 0`.
//!
//! Points are drawn from a modest box (coordinates and velocities in `[-2, 2]`, parameters in `[1/4, 2]`, like
//! angles, lengths and masses), and arguments of `sqrt`, `ln` and `powf` are often shaped as `t.powi(2) + c`, so
//! that about five cases in six survive. Each property prints to stderr (`--nocapture`) its success and reject
//! counts by reason, the largest ratio of an error to its tolerance, and the forms equal only in value.
//!
//! # Tolerances
//!
//! A value is compared within `SAFETY · (e + N u m) + SAFETY · E`, where `e` is the oracle's first-order error
//! bound, `m` its magnitude, `N` the number of tree nodes (the engine reassociates sums and products of
//! coefficients while expanding, so each of the `N` operations may round a quantity as large as `m`), `u` the
//! machine epsilon, and `E` the running error bound of evaluating the canonical series itself, computed from the
//! series by [`Rounding`]. A program is held to twice the series' bound, as it evaluates the same terms in a
//! factored order. The finite-difference tolerance is stated at [`central_difference`].
//!
//! # Reproducing a failure
//!
//! The runs use a fixed seed so that they are deterministic; `PROPTEST_RNG_SEED=<u64>` explores another and
//! `PROPTEST_CASES=<n>` changes the number of cases. A failure prints the seed and the shrunk tree as the Rust
//! text that was lowered, with the point; add it to the regression tests at the end of this file.

use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt;
use std::sync::Mutex;

use lagrange_compiler::engine::Builder;
use lagrange_compiler::engine::Ctxt;
use lagrange_compiler::engine::{Atom, AtomId, Coeff, Func, MonoId, Pool, Series, SymError, TrigKind, Var};
use lagrange_compiler::engine::{Scope, lower};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestCaseError, TestRunner};

/// The variables of the trees: the coordinates `x`, `y`, `z`, then the parameters `a`, `b`.
const NAMES: [&str; 5] = ["x", "y", "z", "a", "b"];
/// The number of variables.
const VARS: usize = NAMES.len();
/// The number of coordinates, the first variables.
const COORDINATES: usize = 3;
/// The deepest nesting of operators the strategy builds.
const DEPTH: u32 = 6;
/// The number of cases of each property.
const CASES: u32 = 1024;
/// The seed of the runs unless `PROPTEST_RNG_SEED` is set.
const SEED: u64 = 0x6c61_6772_616e_6765;
/// The unit of rounding error: the machine epsilon, twice the unit roundoff, for a margin on every bound.
const U: f64 = f64::EPSILON;
/// The relative distance from a singularity or a domain boundary below which a point is skipped.
const MARGIN: f64 = 1e-3;
/// The largest magnitude of a value or of a magnitude at which a point is kept.
const MAX_MAGNITUDE: f64 = 1e8;
/// The largest estimated expansion a case may have.
const MAX_ESTIMATED_TERMS: f64 = 4000.0;
/// The factor between a first-order error estimate and the tolerance it justifies.
const SAFETY: f64 = 4.0;
/// The largest relative truncation error, estimated by Richardson extrapolation, at which a central difference
/// still checks a derivative: `(ωh)² ≲ RESOLUTION` for a function varying like `sin(ωx)`.
const RESOLUTION: f64 = 1e-4;
/// The step of the third-derivative stencil relative to the scale of the variable.
const STENCIL: f64 = 2e-3;
/// The small integers among the numbers of the trees.
const INTEGERS: std::ops::RangeInclusive<i32> = -3..=4;
/// The decimals among the numbers of the trees: exact rationals for the engine, rounded for the oracle.
const DECIMALS: &[f64] = &[0.5, 0.25, 1.5, 0.1, 2.5, 0.75, 0.2, 1.25];
/// The constant exponents of `powf`: roots and their powers, integers, and a denominator beyond the roots kept
/// exactly (`0.15 = 3/20`).
const EXPONENTS: &[f64] = &[0.5, 1.5, -0.5, 2.0, 0.25, 3.0, -1.0, 0.15, 2.5, 0.3];

fn var(i: usize) -> Var {
    if i < COORDINATES { Var::Coord(i as u16) } else { Var::Param((i - COORDINATES) as u16) }
}

fn names(v: Var) -> String {
    match v {
        Var::Coord(i) => NAMES[usize::from(i)].to_owned(),
        Var::Vel(i) => format!("dot({})", NAMES[usize::from(i)]),
        Var::Param(i) => NAMES[COORDINATES + usize::from(i)].to_owned(),
        other => format!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The trees.
// ---------------------------------------------------------------------------------------------------------------

/// The expansion estimate of a tree.
#[derive(Clone, Copy)]
struct Expansion {
    /// The estimated number of terms of the expanded tree.
    terms: f64,
    /// Whether the expansion may hold Fourier factors.
    trig: bool,
    /// The largest estimate over the tree and its subtrees, including the arguments of functions.
    max: f64,
}

/// An expression tree, the test's own model of the expression language.
#[derive(Clone, PartialEq)]
enum Tree {
    Num(f64),
    Var(usize),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Div(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    Powi(Box<Tree>, i32),
    Powf(Box<Tree>, Box<Tree>),
    Sqrt(Box<Tree>),
    Sin(Box<Tree>),
    Cos(Box<Tree>),
    Tan(Box<Tree>),
    Exp(Box<Tree>),
    Ln(Box<Tree>),
}

impl Tree {
    fn add(a: Tree, b: Tree) -> Tree {
        Tree::Add(Box::new(a), Box::new(b))
    }

    fn sub(a: Tree, b: Tree) -> Tree {
        Tree::Sub(Box::new(a), Box::new(b))
    }

    fn mul(a: Tree, b: Tree) -> Tree {
        Tree::Mul(Box::new(a), Box::new(b))
    }

    /// The number of nodes.
    fn nodes(&self) -> usize {
        1 + self.children().iter().map(|c| c.nodes()).sum::<usize>()
    }

    fn children(&self) -> Vec<&Tree> {
        match self {
            Tree::Num(_) | Tree::Var(_) => vec![],
            Tree::Add(a, b) | Tree::Sub(a, b) | Tree::Mul(a, b) | Tree::Div(a, b) | Tree::Powf(a, b) => vec![a, b],
            Tree::Neg(a)
            | Tree::Powi(a, _)
            | Tree::Sqrt(a)
            | Tree::Sin(a)
            | Tree::Cos(a)
            | Tree::Tan(a)
            | Tree::Exp(a)
            | Tree::Ln(a) => vec![a],
        }
    }

    /// A generous estimate of the number of terms of the expanded tree or of any subtree, the largest of them.
    fn largest_expansion(&self) -> f64 {
        self.expansion().max
    }

    /// The expansion estimate: a product multiplies term counts, doubled when both factors hold Fourier factors
    /// (whose product is two terms); `sqrt(E)` counts `√|E|` so that its square counts `|E|`; a function is one
    /// term.
    fn expansion(&self) -> Expansion {
        let leaf = Expansion { terms: 1.0, trig: false, max: 1.0 };
        let product = |a: Expansion, b: Expansion| {
            let terms = a.terms * b.terms * if a.trig && b.trig { 2.0 } else { 1.0 };
            Expansion { terms, trig: a.trig || b.trig, max: a.max.max(b.max).max(terms) }
        };
        let function = |a: Expansion, trig: bool| Expansion { terms: 1.0, trig, max: a.max };
        match self {
            Tree::Num(_) | Tree::Var(_) => leaf,
            Tree::Add(a, b) | Tree::Sub(a, b) => {
                let (a, b) = (a.expansion(), b.expansion());
                let terms = a.terms + b.terms;
                Expansion { terms, trig: a.trig || b.trig, max: a.max.max(b.max).max(terms) }
            }
            Tree::Mul(a, b) | Tree::Div(a, b) => product(a.expansion(), b.expansion()),
            Tree::Neg(a) => a.expansion(),
            Tree::Powi(a, n) => {
                let a = a.expansion();
                let k = n.abs();
                let doubling = if a.trig { 2f64.powi((k - 1).max(0)) } else { 1.0 };
                let terms = a.terms.powi(k) * doubling;
                Expansion { terms, trig: a.trig, max: a.max.max(terms) }
            }
            Tree::Powf(a, b) => {
                let (a, e) = (a.expansion(), b.expansion());
                let terms = match **b {
                    Tree::Num(c) => a.terms.powf(c.abs()) * if a.trig { 2f64.powf(c.abs()) } else { 1.0 },
                    _ => e.terms * a.terms,
                };
                Expansion { terms, trig: a.trig, max: a.max.max(e.max).max(terms) }
            }
            Tree::Sqrt(a) => {
                let a = a.expansion();
                Expansion { terms: a.terms.sqrt(), ..a }
            }
            Tree::Sin(a) | Tree::Cos(a) => function(a.expansion(), true),
            Tree::Tan(a) | Tree::Exp(a) | Tree::Ln(a) => function(a.expansion(), false),
        }
    }

    /// The binding power of the printed form: sums 1, products 2, negations 3, atoms and calls 4.
    fn precedence(&self) -> u8 {
        match self {
            Tree::Add(..) | Tree::Sub(..) => 1,
            Tree::Mul(..) | Tree::Div(..) => 2,
            Tree::Neg(_) => 3,
            Tree::Num(c) if *c < 0.0 => 3,
            _ => 4,
        }
    }

    /// Parses the Rust text of a tree, for the regression tests.
    fn parse(text: &str) -> Tree {
        let expr: syn::Expr = syn::parse_str(text).unwrap_or_else(|e| panic!("`{text}` does not parse: {e}"));
        Tree::from_expr(&expr)
    }

    fn from_expr(expr: &syn::Expr) -> Tree {
        use syn::{BinOp, Expr, Lit, UnOp};
        let boxed = |e: &Expr| Box::new(Tree::from_expr(e));
        match expr {
            Expr::Lit(lit) => match &lit.lit {
                Lit::Float(f) => Tree::Num(f.base10_parse().expect("a float literal")),
                Lit::Int(i) => Tree::Num(i.base10_parse().expect("an integer literal")),
                _ => panic!("unsupported literal"),
            },
            Expr::Path(p) => {
                let name = p.path.get_ident().expect("a variable").to_string();
                Tree::Var(NAMES.iter().position(|n| *n == name).unwrap_or_else(|| panic!("unknown variable {name}")))
            }
            Expr::Paren(p) => Tree::from_expr(&p.expr),
            Expr::Unary(u) if matches!(u.op, UnOp::Neg(_)) => Tree::Neg(boxed(&u.expr)),
            Expr::Binary(b) => {
                let (l, r) = (boxed(&b.left), boxed(&b.right));
                match b.op {
                    BinOp::Add(_) => Tree::Add(l, r),
                    BinOp::Sub(_) => Tree::Sub(l, r),
                    BinOp::Mul(_) => Tree::Mul(l, r),
                    BinOp::Div(_) => Tree::Div(l, r),
                    _ => panic!("unsupported operator"),
                }
            }
            Expr::Call(c) => {
                let Expr::Path(f) = &*c.func else { panic!("unsupported call") };
                let name = f.path.get_ident().expect("a function name").to_string();
                let arg = boxed(c.args.first().expect("one argument"));
                match name.as_str() {
                    "sqrt" => Tree::Sqrt(arg),
                    "sin" => Tree::Sin(arg),
                    "cos" => Tree::Cos(arg),
                    "tan" => Tree::Tan(arg),
                    "exp" => Tree::Exp(arg),
                    "ln" => Tree::Ln(arg),
                    other => panic!("unsupported function {other}"),
                }
            }
            Expr::MethodCall(m) => {
                let receiver = boxed(&m.receiver);
                let arg = m.args.first().expect("one argument");
                match m.method.to_string().as_str() {
                    "powi" => match Tree::from_expr(arg) {
                        Tree::Num(n) => Tree::Powi(receiver, n as i32),
                        Tree::Neg(n) => match *n {
                            Tree::Num(n) => Tree::Powi(receiver, -(n as i32)),
                            _ => panic!("`powi` takes an integer literal"),
                        },
                        _ => panic!("`powi` takes an integer literal"),
                    },
                    "powf" => Tree::Powf(receiver, boxed(arg)),
                    other => panic!("unsupported method {other}"),
                }
            }
            _ => panic!("unsupported syntax"),
        }
    }
}

/// The Rust text of the tree, with the parentheses its structure needs and no others: a sum's right operand is
/// parenthesised when it is a sum, so the text parses back to the same tree, never to a reassociated one.
impl fmt::Display for Tree {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let operand = |f: &mut fmt::Formatter<'_>, t: &Tree, min: u8| -> fmt::Result {
            if t.precedence() >= min { write!(f, "{t}") } else { write!(f, "({t})") }
        };
        let binary = |f: &mut fmt::Formatter<'_>, a: &Tree, op: &str, b: &Tree, p: u8| -> fmt::Result {
            operand(f, a, p)?;
            write!(f, " {op} ")?;
            operand(f, b, p + 1)
        };
        let receiver = |f: &mut fmt::Formatter<'_>, t: &Tree| -> fmt::Result {
            if t.precedence() == 4 && !matches!(t, Tree::Num(_)) { write!(f, "{t}") } else { write!(f, "({t})") }
        };
        match self {
            Tree::Num(c) => write!(f, "{c:?}"),
            Tree::Var(i) => f.write_str(NAMES[*i]),
            Tree::Add(a, b) => binary(f, a, "+", b, 1),
            Tree::Sub(a, b) => binary(f, a, "-", b, 1),
            Tree::Mul(a, b) => binary(f, a, "*", b, 2),
            Tree::Div(a, b) => binary(f, a, "/", b, 2),
            Tree::Neg(a) => {
                f.write_str("-")?;
                operand(f, a, 4)
            }
            Tree::Powi(a, n) => {
                receiver(f, a)?;
                write!(f, ".powi({n})")
            }
            Tree::Powf(a, b) => {
                receiver(f, a)?;
                write!(f, ".powf({b})")
            }
            Tree::Sqrt(a) => write!(f, "sqrt({a})"),
            Tree::Sin(a) => write!(f, "sin({a})"),
            Tree::Cos(a) => write!(f, "cos({a})"),
            Tree::Tan(a) => write!(f, "tan({a})"),
            Tree::Exp(a) => write!(f, "exp({a})"),
            Tree::Ln(a) => write!(f, "ln({a})"),
        }
    }
}

/// Shrunk failures print as the text that was lowered.
impl fmt::Debug for Tree {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{self}`")
    }
}

/// Random trees: leaves are variables and numbers; arguments of `sqrt`, `ln` and `powf` are often shaped as
/// `t.powi(2) + c` so that they stay in the domain (the shaping belongs to the level of its function).
fn tree() -> impl Strategy<Value = Tree> {
    let leaf = prop_oneof![
        4 => (0..VARS).prop_map(Tree::Var),
        1 => INTEGERS.prop_map(|n| Tree::Num(f64::from(n))),
        1 => prop::sample::select(DECIMALS).prop_map(Tree::Num),
    ];
    leaf.prop_recursive(DEPTH, 256, 2, |inner| {
        let positive = prop_oneof![
            1 => inner.clone(),
            1 => (inner.clone(), 1..=4u8)
                .prop_map(|(t, k)| Tree::add(Tree::Powi(Box::new(t), 2), Tree::Num(f64::from(k) / 4.0))),
        ]
        .boxed();
        let exponent = prop_oneof![
            3 => prop::sample::select(EXPONENTS).prop_map(Tree::Num),
            1 => inner.clone(),
        ];
        let unary = |f: fn(Box<Tree>) -> Tree, s: BoxedStrategy<Tree>| s.prop_map(move |t| f(Box::new(t)));
        prop_oneof![
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::add(a, b)),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::sub(a, b)),
            3 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::mul(a, b)),
            2 => (inner.clone(), inner.clone()).prop_map(|(a, b)| Tree::Div(Box::new(a), Box::new(b))),
            1 => unary(Tree::Neg, inner.clone()),
            2 => (inner.clone(), -3..=4i32).prop_map(|(a, n)| Tree::Powi(Box::new(a), n)),
            1 => (positive.clone(), exponent).prop_map(|(a, b)| Tree::Powf(Box::new(a), Box::new(b))),
            1 => unary(Tree::Sqrt, positive.clone()),
            2 => unary(Tree::Sin, inner.clone()),
            2 => unary(Tree::Cos, inner.clone()),
            1 => unary(Tree::Tan, inner.clone()),
            1 => unary(Tree::Exp, inner.clone()),
            1 => unary(Tree::Ln, positive),
        ]
    })
}

/// The values of the variables and of the velocities at which a tree is evaluated.
#[derive(Clone, Copy)]
struct Point {
    values: [f64; VARS],
    velocities: [f64; COORDINATES],
}

impl Point {
    fn env(&self) -> impl Fn(Var) -> f64 + '_ {
        move |v| match v {
            Var::Coord(i) => self.values[usize::from(i)],
            Var::Param(i) => self.values[COORDINATES + usize::from(i)],
            Var::Vel(i) => self.velocities[usize::from(i)],
            _ => f64::NAN,
        }
    }
}

impl fmt::Debug for Point {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (name, v) in NAMES.iter().zip(&self.values) {
            write!(f, "{name} = {v:?}, ")?;
        }
        let [u, v, w] = self.velocities;
        write!(f, "dot(x) = {u:?}, dot(y) = {v:?}, dot(z) = {w:?}")
    }
}

fn point() -> impl Strategy<Value = Point> {
    let coordinate = -2.0..2.0f64;
    let parameter = 0.25..2.0f64;
    (
        [coordinate.clone(), coordinate.clone(), coordinate.clone(), parameter.clone(), parameter],
        [coordinate.clone(), coordinate.clone(), coordinate],
    )
        .prop_map(|(values, velocities)| Point { values, velocities })
}

// ---------------------------------------------------------------------------------------------------------------
// The oracle.
// ---------------------------------------------------------------------------------------------------------------

/// A value of the oracle with its running error analysis.
#[derive(Clone, Copy, Debug)]
struct Val {
    /// The value.
    v: f64,
    /// The magnitude: the value in absolute-value arithmetic (`|a| + |b|` for a sum or a difference, `|a| |b|` for
    /// a product, the value itself for a function), which bounds the sum of the magnitudes of the terms of any
    /// expansion of the expression, and so the rounding of a sum of them.
    m: f64,
    /// A first-order bound on the absolute rounding error accumulated in `v`.
    e: f64,
}

impl Val {
    fn exact(v: f64) -> Val {
        Val { v, m: v.abs(), e: 0.0 }
    }

    fn product(a: Val, b: Val) -> Val {
        let m = a.m * b.m;
        Val { v: a.v * b.v, m, e: a.e * b.m + b.e * a.m + U * m }
    }

    /// `aⁿ` for `n ≥ 1`, as the repeated product the expansion computes.
    fn power(a: Val, n: i32) -> Val {
        let k = f64::from(n);
        let m = a.m.powi(n);
        Val { v: a.v.powi(n), m, e: k * a.e * a.m.powi(n - 1) + k * U * m }
    }

    /// The tolerance this value justifies for a tree of `nodes` nodes (see the module documentation).
    fn tolerance(&self, nodes: usize) -> f64 {
        SAFETY * (self.e + nodes as f64 * U * self.m)
    }
}

/// Why a point is skipped.
type Skip = &'static str;

/// Evaluates trees at one point.
struct Oracle<'p> {
    point: &'p [f64; VARS],
    /// Every guarded quantity in evaluation order: divisors, arguments of `sqrt`, `ln` and `powf`, and the cosine
    /// under each `tan`. A tree records the same sequence at every point where it is defined.
    guards: Vec<f64>,
}

impl Oracle<'_> {
    /// The value of a tree at a point, or why the point is skipped, with the guarded quantities.
    fn at(tree: &Tree, point: &[f64; VARS]) -> Result<(Val, Vec<f64>), Skip> {
        let mut oracle = Oracle { point, guards: Vec::new() };
        let value = oracle.eval(tree)?;
        Ok((value, oracle.guards))
    }

    fn eval(&mut self, t: &Tree) -> Result<Val, Skip> {
        let val = match t {
            Tree::Num(c) => Val { v: *c, m: c.abs(), e: U * c.abs() },
            Tree::Var(i) => Val::exact(self.point[*i]),
            Tree::Add(a, b) | Tree::Sub(a, b) => {
                let (a, b) = (self.eval(a)?, self.eval(b)?);
                let v = if matches!(t, Tree::Add(..)) { a.v + b.v } else { a.v - b.v };
                let m = a.m + b.m;
                Val { v, m, e: a.e + b.e + U * m }
            }
            Tree::Mul(a, b) => {
                let (a, b) = (self.eval(a)?, self.eval(b)?);
                Val::product(a, b)
            }
            Tree::Div(a, b) => {
                let (a, b) = (self.eval(a)?, self.eval(b)?);
                let r = self.reciprocal(b)?;
                Val::product(a, r)
            }
            Tree::Neg(a) => {
                let a = self.eval(a)?;
                Val { v: -a.v, ..a }
            }
            Tree::Powi(a, n) => {
                let a = self.eval(a)?;
                match n.signum() {
                    0 => Val::exact(1.0),
                    1 => Val::power(a, *n),
                    _ => {
                        let r = self.reciprocal(a)?;
                        Val::power(r, -n)
                    }
                }
            }
            Tree::Powf(a, b) => {
                let (a, b) = (self.eval(a)?, self.eval(b)?);
                self.positive(a, "`powf` base near or below zero")?;
                let v = a.v.powf(b.v);
                let ln = a.v.ln().abs();
                let m = if b.v > 0.0 { v.abs().max(a.m.powf(b.v)) } else { v.abs() };
                Val { v, m, e: v.abs() * (b.m * a.e / a.v + ln * b.e + U * (2.0 + b.m * ln)) }
            }
            Tree::Sqrt(a) => {
                let a = self.eval(a)?;
                self.positive(a, "`sqrt` argument near or below zero")?;
                let v = a.v.sqrt();
                Val { v, m: a.m.sqrt(), e: a.e / (2.0 * v) + U * v }
            }
            Tree::Sin(a) | Tree::Cos(a) => {
                let a = self.eval(a)?;
                let v = if matches!(t, Tree::Sin(_)) { a.v.sin() } else { a.v.cos() };
                // The magnitude of a Fourier factor is 1: a product of factors expands into terms whose
                // coefficients have magnitudes summing to at most one.
                Val { v, m: 1.0, e: a.e + U }
            }
            Tree::Tan(a) => {
                let a = self.eval(a)?;
                let c = a.v.cos();
                self.guards.push(c);
                if c.abs() < MARGIN {
                    return Err("`tan` argument near π/2 + kπ");
                }
                let v = a.v.tan();
                Val { v, m: v.abs(), e: a.e * (1.0 + v * v) + U * v.abs() }
            }
            Tree::Exp(a) => {
                let a = self.eval(a)?;
                let v = a.v.exp();
                Val { v, m: v, e: v * (a.e + U) }
            }
            Tree::Ln(a) => {
                let a = self.eval(a)?;
                self.positive(a, "`ln` argument near or below zero")?;
                let v = a.v.ln();
                Val { v, m: v.abs(), e: a.e / a.v + U * v.abs() }
            }
        };
        if val.v.is_finite() && val.v.abs() <= MAX_MAGNITUDE && val.m <= MAX_MAGNITUDE && val.e.is_finite() {
            Ok(val)
        } else {
            Err("a value or a magnitude beyond 1e8")
        }
    }

    fn reciprocal(&mut self, b: Val) -> Result<Val, Skip> {
        self.guards.push(b.v);
        if b.v == 0.0 || b.v.abs() < MARGIN * b.m {
            return Err("divisor near zero relative to its magnitude");
        }
        let v = 1.0 / b.v;
        Ok(Val { v, m: v.abs(), e: b.e * v * v + U * v.abs() })
    }

    fn positive(&mut self, a: Val, why: Skip) -> Result<(), Skip> {
        self.guards.push(a.v);
        if a.v <= 0.0 || a.v < MARGIN * a.m { Err(why) } else { Ok(()) }
    }
}

/// The derivative of the oracle along a direction, by a central difference, with its error estimate.
struct Difference {
    value: f64,
    tolerance: f64,
}

/// The derivative of `tree` at `p` along `dir` (`d/ds f(p + s·dir)` at `s = 0`) by the central difference
/// `(f(p + h·dir) − f(p − h·dir)) / 2h` with `h = ε^(1/3) · scale`, which balances the two errors:
///
/// - truncation `h² |f'''| / 6`, bounded by the larger of two estimates: `|f'''|` taken as ten times the largest
///   third difference `(f(2H) − 2f(H) + 2f(−H) − f(−2H)) / 2H³` at `H = STENCIL · scale`, `H / 10` and `H / 100`
///   (about `3h`, so that variation at any scale between the step and the stencil is seen) plus their rounding
///   `3 · max tolerance / H³`; and ten times the Richardson estimate `|D(2h) − D(h)| / 3` of the same error;
/// - rounding `(tol(f(h)) + tol(f(−h))) / 2h`, the oracle's value tolerances at the two points, which is
///   `ε |f| / h` for a well-conditioned `f`.
///
/// A point where the Richardson estimate exceeds [`RESOLUTION`] of `|D(h)| + |f| / scale` (beyond rounding) is
/// skipped: the function varies on the scale of the step there, so no difference of this step resolves it.
///
/// Every stencil point must be defined and keep the signs of all guarded quantities of `p`: no singularity or
/// domain boundary lies within `2 · STENCIL · scale` of `p` along `dir`.
fn central_difference(tree: &Tree, p: &[f64; VARS], dir: &[f64; VARS], scale: f64) -> Result<Difference, Skip> {
    let nodes = tree.nodes();
    let along = |s: f64| -> [f64; VARS] { std::array::from_fn(|i| p[i] + s * dir[i]) };
    let (centre, guards) = Oracle::at(tree, &along(0.0))?;
    let f = |s: f64| -> Result<Val, Skip> {
        let (v, g) =
            Oracle::at(tree, &along(s)).map_err(|_| "a stencil point is near a singularity or a domain boundary")?;
        if g.iter().zip(&guards).any(|(a, b)| a.signum() != b.signum()) {
            return Err("a guarded quantity changes sign within the stencil");
        }
        Ok(v)
    };
    let h = f64::EPSILON.cbrt() * scale;
    let (plus, minus) = (f(h)?, f(-h)?);
    let value = (plus.v - minus.v) / (2.0 * h);
    let rounding = (plus.tolerance(nodes) + minus.tolerance(nodes)) / (2.0 * h);
    let (mut third, mut noise) = (0.0f64, 0.0f64);
    for k in [STENCIL * scale, STENCIL * scale / 10.0, STENCIL * scale / 100.0] {
        let samples = [f(2.0 * k)?, f(k)?, f(-k)?, f(-2.0 * k)?];
        let [a, b, c, d] = samples.map(|s| s.v);
        third = third.max(((a - 2.0 * b + 2.0 * c - d) / (2.0 * k.powi(3))).abs());
        let worst = samples.iter().map(|s| s.tolerance(nodes)).fold(0.0, f64::max);
        noise = noise.max(3.0 * worst / k.powi(3));
    }
    // Richardson: D(2h) − D(h) is three times the h² error of D(h). When it is large against the derivative, the
    // function varies on the scale of the step and no difference of this step can check the derivative.
    let (plus2, minus2) = (f(2.0 * h)?, f(-2.0 * h)?);
    let coarse = (plus2.v - minus2.v) / (4.0 * h);
    let coarse_rounding = (plus2.tolerance(nodes) + minus2.tolerance(nodes)) / (4.0 * h);
    let richardson = (coarse - value).abs() / 3.0;
    if richardson > RESOLUTION * (value.abs() + centre.v.abs() / scale) + 2.0 * (rounding + coarse_rounding) {
        return Err("the function varies on the scale of the step");
    }
    let truncation = (h * h * 10.0 * (third + noise) / 6.0).max(10.0 * richardson);
    Ok(Difference { value, tolerance: truncation + rounding })
}

// ---------------------------------------------------------------------------------------------------------------
// The engine's side: lowering and the rounding of a canonical series.
// ---------------------------------------------------------------------------------------------------------------

/// Lowers `text` with coordinates `x`, `y`, `z` and parameters `a`, `b`, as the macro does.
fn lower_text(pool: &mut Pool, text: &str) -> Result<Series, String> {
    let scope = Scope::new(
        NAMES[..COORDINATES].iter().map(|s| (*s).to_owned()).collect(),
        NAMES[COORDINATES..].iter().map(|s| (*s).to_owned()).collect(),
        HashSet::new(),
    );
    let expr: syn::Expr = syn::parse_str(text).map_err(|e| format!("`{text}` does not parse: {e}"))?;
    let cx = Ctxt::new();
    let lowered = lower(pool, &scope, &expr, &cx);
    cx.check().map_err(|e| e.to_string())?;
    Ok(lowered.expect("no errors means a value").series)
}

/// Whether a lowering error is the engine's expression-swell limit.
fn is_swell(message: &str) -> bool {
    message.contains("expanded expression would have more than")
}

/// Whether a lowering error says the expression is undefined for every value of its variables.
fn is_undefined_everywhere(message: &str) -> bool {
    [
        "outside its domain",
        "non-negative argument",
        "no real power",
        "identically zero",
        "negative power of zero",
        "division by the literal",
        // A constant that folds to infinity (0 to a negative power through `powf`) or below the normal range.
        "outside the range of `f64`",
    ]
    .iter()
    .any(|m| message.contains(m))
}

/// Skips trees whose estimated expansion is too large to be worth the time.
fn tame(tree: &Tree) -> Result<(), TestCaseError> {
    if tree.largest_expansion() > MAX_ESTIMATED_TERMS {
        return Err(TestCaseError::reject("estimated expansion beyond MAX_ESTIMATED_TERMS"));
    }
    Ok(())
}

/// Lowers a tree the oracle found defined at a point: the only acceptable failure is expression swell.
fn lower_defined(pool: &mut Pool, tree: &Tree) -> Result<Series, TestCaseError> {
    match lower_text(pool, &tree.to_string()) {
        Ok(s) => Ok(s),
        Err(e) if is_swell(&e) => Err(TestCaseError::reject("expression swell (MAX_TERMS)")),
        Err(e) => Err(TestCaseError::fail(format!("`{tree}` failed to lower where the oracle is defined: {e}"))),
    }
}

/// Whether a lowering error is the engine refusing `c.powf(y)` for a constant `c ≤ 0` and a variable `y`: it
/// lowers the power as `exp(y · ln c)` and reports the `ln`, although `0.0.powf(y)` is defined for `y > 0`.
fn is_powf_of_nonpositive_constant(message: &str) -> bool {
    message.starts_with("`ln` needs a positive argument")
}

/// Lowers a tree without a point: failures that say the tree is undefined everywhere skip the case.
fn lower_anywhere(pool: &mut Pool, tree: &Tree) -> Result<Series, TestCaseError> {
    match lower_text(pool, &tree.to_string()) {
        Ok(s) => Ok(s),
        Err(e) if is_swell(&e) => Err(TestCaseError::reject("expression swell (MAX_TERMS)")),
        Err(e) if is_undefined_everywhere(&e) => Err(TestCaseError::reject("undefined for every value")),
        Err(e) if is_powf_of_nonpositive_constant(&e) => {
            Err(TestCaseError::reject("`powf` of a constant base ≤ 0, refused by the engine"))
        }
        Err(e) => Err(TestCaseError::fail(format!("`{tree}` failed to lower: {e}"))),
    }
}

/// Differentiates, skipping expression swell; any other error is a failure.
fn diff(pool: &mut Pool, s: &Series, v: Var) -> Result<Series, TestCaseError> {
    pool.diff(s, v).map_err(|e| match e {
        SymError::TooLarge => TestCaseError::reject("expression swell (MAX_TERMS)"),
        other => TestCaseError::fail(format!("differentiation failed: {other}")),
    })
}

/// Evaluates a canonical series as `Pool::eval` does, with a first-order bound on the rounding error of that
/// evaluation computed from the series itself: the engine's side of every tolerance.
struct Rounding<'p> {
    pool: &'p Pool,
    env: &'p dyn Fn(Var) -> f64,
    /// The value and the absolute error of every atom evaluated so far.
    atoms: HashMap<AtomId, (f64, f64)>,
}

impl<'p> Rounding<'p> {
    fn new(pool: &'p Pool, env: &'p dyn Fn(Var) -> f64) -> Rounding<'p> {
        Rounding { pool, env, atoms: HashMap::new() }
    }

    /// The error bound of a series: the terms' own errors plus a recursive summation of `n` terms, `(n + 2) u`
    /// times the sum of their magnitudes (one more `u` for each term's coefficient and product).
    fn error(&mut self, s: &Series) -> f64 {
        self.series(s).1
    }

    fn series(&mut self, s: &Series) -> (f64, f64) {
        let (mut value, mut size, mut err) = (0.0, 0.0, 0.0);
        for &(m, c) in s.terms() {
            let (x, ex) = self.mono(m);
            let c = c.to_f64();
            value += c * x;
            size += (c * x).abs();
            err += c.abs() * ex;
        }
        (value, err + (s.len() as f64 + 2.0) * U * size)
    }

    fn mono(&mut self, m: MonoId) -> (f64, f64) {
        let pool = self.pool;
        let mono = pool.mono(m);
        let mut parts: Vec<(f64, f64)> = Vec::with_capacity(mono.factors.len() + 1);
        for &(atom, e) in &mono.factors[..] {
            let (x, ex) = self.atom(atom);
            let n = f64::from(e.unsigned_abs());
            let value = x.powi(e);
            let propagated = if ex == 0.0 { 0.0 } else { n * x.abs().powi(e - 1) * ex };
            parts.push((value, propagated + n * U * value.abs()));
        }
        if let Some(trig) = &mono.trig {
            let (mut arg, mut size, mut steps) = (0.0, 0.0, 0.0);
            for &(v, k) in &trig.freq[..] {
                let t = f64::from(k) * (self.env)(v);
                arg += t;
                size += t.abs();
                steps += f64::from(k.unsigned_abs());
            }
            let value = match trig.kind {
                TrigKind::Cos => arg.cos(),
                TrigKind::Sin => arg.sin(),
            };
            // The argument's rounding, the function's, and the program's angle-addition chain, one step of a few
            // roundings per unit of frequency.
            parts.push((value, U * (size * trig.freq.len() as f64 + 1.0 + 4.0 * steps)));
        }
        let value: f64 = parts.iter().map(|p| p.0).product();
        let mut err = parts.len() as f64 * U * value.abs();
        for (i, &(_, e)) in parts.iter().enumerate() {
            let others: f64 = parts.iter().enumerate().filter(|&(j, _)| j != i).map(|(_, p)| p.0.abs()).product();
            err += e * others;
        }
        (value, err)
    }

    fn atom(&mut self, id: AtomId) -> (f64, f64) {
        if let Some(&x) = self.atoms.get(&id) {
            return x;
        }
        let pool = self.pool;
        let x = match *pool.atom(id) {
            Atom::Var(v) => ((self.env)(v), 0.0),
            Atom::Root { base, den } => {
                let (b, eb) = self.series(pool.series(base));
                if den == 1 {
                    (b, eb)
                } else {
                    let r = if den == 2 { b.sqrt() } else { b.powf(1.0 / f64::from(den)) };
                    (r, r.abs() * (eb / (f64::from(den) * b.abs()) + 2.0 * U))
                }
            }
            Atom::Func { func, arg } => {
                let (y, ey) = self.series(pool.series(arg));
                match func {
                    Func::Sin => (y.sin(), ey + U),
                    Func::Cos => (y.cos(), ey + U),
                    Func::Tan => {
                        let t = y.tan();
                        (t, ey * (1.0 + t * t) + U * t.abs())
                    }
                    Func::Exp => {
                        let x = y.exp();
                        (x, x * (ey + U))
                    }
                    Func::Ln => {
                        let x = y.ln();
                        (x, ey / y.abs() + U * x.abs())
                    }
                    Func::Abs => (y.abs(), ey),
                    // Exact away from zero; the generated trees never hold the non-smooth functions.
                    Func::Signum => (y.signum(), 0.0),
                    Func::Asin | Func::Acos => {
                        let x = if func == Func::Asin { y.asin() } else { y.acos() };
                        (x, ey / (1.0 - y * y).sqrt() + U * x.abs())
                    }
                    Func::Atan2 { x } => {
                        let (x, ex) = self.series(pool.series(x));
                        let r2 = x * x + y * y;
                        (y.atan2(x), (x.abs() * ey + y.abs() * ex) / r2 + 2.0 * U)
                    }
                    Func::Min { other } | Func::Max { other } => {
                        let (b, eb) = self.series(pool.series(other));
                        let v = if matches!(func, Func::Min { .. }) { y.min(b) } else { y.max(b) };
                        (v, ey.max(eb))
                    }
                    Func::Clamp { lo, hi } => {
                        let ((l, el), (h, eh)) = (self.series(pool.series(lo)), self.series(pool.series(hi)));
                        if y < l {
                            (l, el)
                        } else if y > h {
                            (h, eh)
                        } else {
                            (y, ey)
                        }
                    }
                    Func::Select { strict, then, otherwise } => {
                        let holds = if strict { y > 0.0 } else { y >= 0.0 };
                        self.series(pool.series(if holds { then } else { otherwise }))
                    }
                }
            }
        };
        self.atoms.insert(id, x);
        x
    }
}

// ---------------------------------------------------------------------------------------------------------------
// The properties.
// ---------------------------------------------------------------------------------------------------------------

/// The largest ratio of an error to its tolerance seen by each property, printed with its statistics: a ratio far
/// below one everywhere would mean the tolerances are too loose to catch anything.
static WORST: Mutex<BTreeMap<&str, f64>> = Mutex::new(BTreeMap::new());

/// Whether `error` is within `tolerance`, recording the ratio.
fn within(property: &'static str, error: f64, tolerance: f64) -> bool {
    if tolerance > 0.0 && error.is_finite() {
        let mut worst = WORST.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let entry = worst.entry(property).or_insert(0.0);
        *entry = entry.max(error / tolerance);
    }
    error <= tolerance
}

/// Runs a property from a fixed seed (or `PROPTEST_RNG_SEED`) and prints its success and reject counts.
fn run<S: Strategy>(name: &str, strategy: S, test: impl Fn(S::Value) -> Result<(), TestCaseError>)
where
    S::Value: fmt::Debug,
{
    // The default configuration reads the `PROPTEST_*` environment variables.
    let defaults = Config::default();
    let set = |var: &str| std::env::var_os(var).is_some();
    let cases = if set("PROPTEST_CASES") { defaults.cases } else { CASES };
    let seed = if set("PROPTEST_RNG_SEED") { defaults.rng_seed } else { RngSeed::Fixed(SEED) };
    // At most four rejects per case: the property fails rather than silently test a handful of cases.
    let config = Config { cases, rng_seed: seed, max_global_rejects: 4 * cases, failure_persistence: None, ..defaults };
    let mut runner = TestRunner::new(config);
    let result = runner.run(&strategy, test);
    eprintln!("{name} (seed {seed}):\n{runner}");
    if let Some(ratio) = WORST.lock().unwrap_or_else(std::sync::PoisonError::into_inner).get(name) {
        eprintln!("\tlargest error / tolerance: {ratio:.3e}");
    }
    let inexact = INEXACT.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    for ((property, fragment), (count, example)) in inexact.iter() {
        if *property == name {
            eprintln!("\tequal only in value, {count} times, with {fragment}; the smallest: {example}");
        }
    }
    drop(inexact);
    if let Err(e) = result {
        panic!("{name} (seed {seed}): {e}");
    }
}

/// Property 1: the lowered series has the tree's value.
fn values_are_preserved(tree: &Tree, point: &Point) -> Result<(), TestCaseError> {
    let (exact, _) = Oracle::at(tree, &point.values).map_err(TestCaseError::reject)?;
    tame(tree)?;
    let mut pool = Pool::new();
    let s = lower_defined(&mut pool, tree)?;
    let env = point.env();
    let got = pool.eval(&s, &env);
    let tolerance = exact.tolerance(tree.nodes()) + SAFETY * Rounding::new(&pool, &env).error(&s);
    prop_assert!(
        within("values", (got - exact.v).abs(), tolerance),
        "`{tree}` at {point:?}: the series `{}` evaluates to {got:?}, the tree to {:?} (tolerance {tolerance:e})",
        pool.to_text(&s, &names),
        exact.v
    );
    Ok(())
}

/// Property 2: the program of the series and two derivatives evaluates to their values.
fn programs_are_faithful(tree: &Tree, point: &Point) -> Result<(), TestCaseError> {
    let (exact, _) = Oracle::at(tree, &point.values).map_err(TestCaseError::reject)?;
    tame(tree)?;
    let mut pool = Pool::new();
    let s = lower_defined(&mut pool, tree)?;
    let dx = diff(&mut pool, &s, var(0))?;
    let da = diff(&mut pool, &s, var(COORDINATES))?;
    let outputs = [s, dx, da];
    let env = point.env();
    let mut rounding = Rounding::new(&pool, &env);
    let bounds: Vec<f64> = outputs.iter().map(|o| rounding.error(o)).collect();
    // Emission builds the outputs of one function together; single series are built one at a time.
    let mut joint = Builder::new(&pool);
    let joint_nodes = joint.outputs(&[&outputs[0], &outputs[1], &outputs[2]]);
    let mut single = Builder::new(&pool);
    let single_nodes: Vec<_> = outputs.iter().map(|o| single.series(o)).collect();
    for (how, program, nodes) in [("joint", &joint.program, &joint_nodes), ("single", &single.program, &single_nodes)] {
        let values = program.eval(nodes, &env);
        for ((output, got), bound) in outputs.iter().zip(&values).zip(&bounds) {
            let want = pool.eval(output, &env);
            let tolerance = 2.0 * SAFETY * bound;
            prop_assert!(
                within("programs", (got - want).abs(), tolerance),
                "`{tree}` at {point:?}: the {how} program of `{}` evaluates to {got:?}, the series to {want:?} \
                 (tolerance {tolerance:e})",
                pool.to_text(output, &names)
            );
        }
        let tolerance = exact.tolerance(tree.nodes()) + 2.0 * SAFETY * bounds[0];
        prop_assert!(
            within("programs", (values[0] - exact.v).abs(), tolerance),
            "`{tree}` at {point:?}: the {how} program evaluates to {:?}, the tree to {:?} (tolerance {tolerance:e})",
            values[0],
            exact.v
        );
    }
    Ok(())
}

/// Property 3a: the partial derivative along variable `k` matches the central difference.
fn partials_match_differences(tree: &Tree, point: &Point, k: usize) -> Result<(), TestCaseError> {
    Oracle::at(tree, &point.values).map_err(TestCaseError::reject)?;
    tame(tree)?;
    let mut dir = [0.0; VARS];
    dir[k] = 1.0;
    let fd =
        central_difference(tree, &point.values, &dir, point.values[k].abs().max(1.0)).map_err(TestCaseError::reject)?;
    let mut pool = Pool::new();
    let s = lower_defined(&mut pool, tree)?;
    let d = diff(&mut pool, &s, var(k))?;
    let env = point.env();
    let got = pool.eval(&d, &env);
    let tolerance = fd.tolerance + SAFETY * Rounding::new(&pool, &env).error(&d);
    prop_assert!(
        within("partials", (got - fd.value).abs(), tolerance),
        "`{tree}` at {point:?}: ∂/∂{} is `{}` = {got:?}, the central difference {:?} (tolerance {tolerance:e})",
        NAMES[k],
        pool.to_text(&d, &names),
        fd.value
    );
    Ok(())
}

/// Property 3b: `dot(tree)` matches the central difference along the velocities.
fn time_derivatives_match_differences(tree: &Tree, point: &Point) -> Result<(), TestCaseError> {
    Oracle::at(tree, &point.values).map_err(TestCaseError::reject)?;
    tame(tree)?;
    // The direction is the velocity scaled to unit maximum norm, so that the step is relative to the coordinates.
    let speed = point.velocities.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
    prop_assume!(speed > 0.0, "zero velocity");
    let mut dir = [0.0; VARS];
    for i in 0..COORDINATES {
        dir[i] = point.velocities[i] / speed;
    }
    let scale = point.values[..COORDINATES].iter().fold(1.0, |m: f64, v| m.max(v.abs()));
    let fd = central_difference(tree, &point.values, &dir, scale).map_err(TestCaseError::reject)?;
    let mut pool = Pool::new();
    let text = format!("dot({tree})");
    let d = match lower_text(&mut pool, &text) {
        Ok(d) => d,
        Err(e) if is_swell(&e) => return Err(TestCaseError::reject("expression swell (MAX_TERMS)")),
        Err(e) => return Err(TestCaseError::fail(format!("`{text}` failed to lower where it is defined: {e}"))),
    };
    let env = point.env();
    let got = pool.eval(&d, &env);
    let want = speed * fd.value;
    let tolerance = speed * fd.tolerance + SAFETY * Rounding::new(&pool, &env).error(&d);
    prop_assert!(
        within("time derivatives", (got - want).abs(), tolerance),
        "`{text}` at {point:?} is `{}` = {got:?}, the central difference {want:?} (tolerance {tolerance:e})",
        pool.to_text(&d, &names)
    );
    Ok(())
}

/// Which parts of the normal form a series uses beyond the fragment where the form is canonical: roots,
/// reciprocals of series that are not monomials (atoms `E⁻¹`), and float coefficients, whose arithmetic is not
/// associative. Functions such as `exp(x)` are atoms of a polynomial ring, and so within the fragment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
struct Fragment {
    roots: bool,
    reciprocals: bool,
    floats: bool,
}

impl Fragment {
    fn of(pool: &Pool, series: &[&Series]) -> Fragment {
        let mut fragment = Fragment::default();
        let mut seen = HashSet::new();
        for s in series {
            fragment.visit(pool, s, &mut seen);
        }
        fragment
    }

    fn visit(&mut self, pool: &Pool, s: &Series, seen: &mut HashSet<AtomId>) {
        for &(m, c) in s.terms() {
            self.floats |= matches!(c, Coeff::Float(_));
            for &(atom, _) in &pool.mono(m).factors[..] {
                if !seen.insert(atom) {
                    continue;
                }
                match *pool.atom(atom) {
                    Atom::Var(_) => {}
                    Atom::Root { base, den } => {
                        if den == 1 {
                            self.reciprocals = true;
                        } else {
                            self.roots = true;
                        }
                        self.visit(pool, pool.series(base), seen);
                    }
                    Atom::Func { func, arg } => {
                        for id in std::iter::once(arg).chain(func.operands()) {
                            self.visit(pool, pool.series(id), seen);
                        }
                    }
                }
            }
        }
    }

    fn is_canonical(self) -> bool {
        self == Fragment::default()
    }
}

impl fmt::Display for Fragment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let parts: Vec<&str> = [(self.roots, "roots"), (self.reciprocals, "reciprocals"), (self.floats, "floats")]
            .into_iter()
            .filter_map(|(on, name)| on.then_some(name))
            .collect();
        f.write_str(&parts.join(" + "))
    }
}

/// The cases where two series that must be one function differed, outside the canonical fragment, while their
/// values agreed: the count and the smallest case, by property and fragment. Each property prints its own.
static INEXACT: Mutex<Inexact> = Mutex::new(BTreeMap::new());

/// Per property and fragment, the number of cases equal only in value and the smallest of them.
type Inexact = BTreeMap<(&'static str, Fragment), (usize, String)>;

/// Checks that two series are one function: equal series within the canonical fragment; outside it, equal values
/// at the point (within both series' rounding bounds and `extra`), recording the form that broke exact equality.
fn same_function(
    pool: &Pool,
    (l, r): (&Series, &Series),
    point: &Point,
    extra: f64,
    property: &'static str,
    case: &dyn Fn() -> String,
) -> Result<(), TestCaseError> {
    if l == r {
        return Ok(());
    }
    let fragment = Fragment::of(pool, &[l, r]);
    let texts = || {
        let text = |s: &Series| {
            let t = pool.to_text(s, &names);
            if t.chars().count() > 400 { format!("{}…", t.chars().take(400).collect::<String>()) } else { t }
        };
        format!("{}:\n  left  `{}`\n  right `{}`\n  difference `{}`", case(), text(l), text(r), text(&pool.sub(l, r)))
    };
    prop_assert!(!fragment.is_canonical(), "different series in the canonical fragment: {}", texts());
    let env = point.env();
    let mut rounding = Rounding::new(pool, &env);
    let (lv, rv) = (pool.eval(l, &env), pool.eval(r, &env));
    let tolerance = SAFETY * (rounding.error(l) + rounding.error(r)) + extra;
    prop_assert!(
        within(property, (lv - rv).abs(), tolerance),
        "different values ({lv:?} and {rv:?}, tolerance {tolerance:e}) at {point:?}: {}",
        texts()
    );
    let example = texts();
    let mut inexact = INEXACT.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    let entry = inexact.entry((property, fragment)).or_insert((0, example.clone()));
    entry.0 += 1;
    if example.len() < entry.1.len() {
        entry.1 = example;
    }
    Ok(())
}

/// Property 4: `∂²/∂u∂v = ∂²/∂v∂u`, as series in the canonical fragment and in value beyond it.
fn mixed_partials_commute(tree: &Tree, u: usize, v: usize, point: &Point) -> Result<(), TestCaseError> {
    tame(tree)?;
    let mut pool = Pool::new();
    let s = lower_anywhere(&mut pool, tree)?;
    let du = diff(&mut pool, &s, var(u))?;
    let duv = diff(&mut pool, &du, var(v))?;
    let dv = diff(&mut pool, &s, var(v))?;
    let dvu = diff(&mut pool, &dv, var(u))?;
    if duv != dvu {
        Oracle::at(tree, &point.values).map_err(TestCaseError::reject)?;
    }
    let case = || format!("`{tree}`, ∂/∂{v} ∂/∂{u} against ∂/∂{u} ∂/∂{v}", u = NAMES[u], v = NAMES[v]);
    same_function(&pool, (&duv, &dvu), point, 0.0, "mixed partials", &case)
}

/// Property 5: lowering is deterministic, and the ring laws hold, as series in the canonical fragment and in value
/// beyond it.
fn lowering_is_canonical(a: &Tree, b: &Tree, c: &Tree, point: &Point) -> Result<(), TestCaseError> {
    let product = Tree::mul(Tree::mul(a.clone(), b.clone()), c.clone());
    tame(&product)?;
    tame(&Tree::mul(a.clone(), Tree::add(b.clone(), c.clone())))?;
    let mut pool = Pool::new();
    let sa = lower_anywhere(&mut pool, a)?;
    lower_anywhere(&mut pool, b)?;
    lower_anywhere(&mut pool, c)?;
    let again = lower_anywhere(&mut pool, a)?;
    prop_assert!(sa == again, "`{a}` lowers to different series in one pool");
    let text = pool.to_text(&sa, &names);
    let mut fresh = Pool::new();
    let sf = lower_anywhere(&mut fresh, a)?;
    prop_assert_eq!(&text, &fresh.to_text(&sf, &names), "`{}` prints differently from a fresh pool", a);
    let (a, b, c) = (a.clone(), b.clone(), c.clone());
    let laws = [
        ("a + b = b + a", Tree::add(a.clone(), b.clone()), Tree::add(b.clone(), a.clone())),
        ("a b = b a", Tree::mul(a.clone(), b.clone()), Tree::mul(b.clone(), a.clone())),
        (
            "(a + b) + c = a + (b + c)",
            Tree::add(Tree::add(a.clone(), b.clone()), c.clone()),
            Tree::add(a.clone(), Tree::add(b.clone(), c.clone())),
        ),
        ("(a b) c = a (b c)", product, Tree::mul(a.clone(), Tree::mul(b.clone(), c.clone()))),
        (
            "a (b + c) = a b + a c",
            Tree::mul(a.clone(), Tree::add(b.clone(), c.clone())),
            Tree::add(Tree::mul(a.clone(), b.clone()), Tree::mul(a.clone(), c)),
        ),
        ("a - a = 0", Tree::sub(a.clone(), a), Tree::Num(0.0)),
    ];
    for (law, left, right) in laws {
        let l = lower_anywhere(&mut pool, &left)?;
        let r = lower_anywhere(&mut pool, &right)?;
        prop_assert!(!pool.to_text(&l, &names).is_empty() && !pool.to_text(&r, &names).is_empty());
        if l == r {
            continue;
        }
        // Outside the canonical fragment the two sides are compared in value, where both are defined; the
        // oracle's tolerances cover the engine's reassociated coefficient arithmetic.
        let (el, _) = Oracle::at(&left, &point.values).map_err(TestCaseError::reject)?;
        let (er, _) = Oracle::at(&right, &point.values).map_err(TestCaseError::reject)?;
        let extra = el.tolerance(left.nodes()) + er.tolerance(right.nodes());
        let case = || format!("{law} with `{left}` and `{right}`");
        same_function(&pool, (&l, &r), point, extra, "canonical forms", &case)?;
    }
    Ok(())
}

#[test]
fn canonicalisation_preserves_values() {
    run("values", (tree(), point()), |(t, p)| values_are_preserved(&t, &p));
}

#[test]
fn programs_evaluate_like_series() {
    run("programs", (tree(), point()), |(t, p)| programs_are_faithful(&t, &p));
}

#[test]
fn partial_derivatives_match_central_differences() {
    run("partials", (tree(), point(), 0..VARS), |(t, p, k)| partials_match_differences(&t, &p, k));
}

#[test]
fn time_derivatives_match_central_differences() {
    run("time derivatives", (tree(), point()), |(t, p)| time_derivatives_match_differences(&t, &p));
}

#[test]
fn mixed_second_derivatives_commute() {
    let pair = (0..VARS, 1..VARS).prop_map(|(u, k)| (u, (u + k) % VARS));
    run("mixed partials", (tree(), pair, point()), |(t, (u, v), p)| mixed_partials_commute(&t, u, v, &p));
}

#[test]
fn lowering_is_deterministic_and_canonical() {
    run("canonical forms", (tree(), tree(), tree(), point()), |(a, b, c, p)| lowering_is_canonical(&a, &b, &c, &p));
}

// ---------------------------------------------------------------------------------------------------------------
// Regressions: fixed cases for every property, including the shrunk failures the properties found.
// ---------------------------------------------------------------------------------------------------------------

/// A point with these coordinates, parameters and velocities.
fn at(values: [f64; VARS], velocities: [f64; COORDINATES]) -> Point {
    Point { values, velocities }
}

const P: Point = Point { values: [0.3, -1.1, 0.7, 1.2, 0.6], velocities: [0.5, -1.5, 2.0] };

/// Runs a property on one case, failing on a failure and on a skipped case alike.
#[track_caller]
fn check(case: &str, result: Result<(), TestCaseError>) {
    if let Err(e) = result {
        panic!("{case}: {e}");
    }
}

const REGRESSIONS: &[&str] = &[
    "sin(x).powi(2) + cos(x).powi(2)",
    "sqrt(x.powi(2) + y.powi(2)) / (x - 2.0)",
    "ln(exp(x + y)) * (x - y)",
    "(a * x.powi(2) + 0.25).powf(0.15) + tan(b * y)",
    "(x.powi(2) + 1.0).powf(y)",
    "1.0 / (x + y) * (x + y)",
    "(x + y + z + a + b).powi(4)",
    "sqrt(x + 2.0).powi(3) - (x + 2.0) * sqrt(x + 2.0)",
    "exp(sin(x * y)) / (1.5 + cos(z))",
    "(x - a).powi(-2) * sin(2.0 * x - y)",
    "cos(x + y) * cos(x - y) + sin(x + y) * sin(x - y)",
    "ln(a) * b - tan(0.5 * x) / (z.powi(2) + 0.75)",
    // Forms whose mixed partials differ as series though they are one function (see `Fragment`).
    "sqrt(z / b)",
    "ln(-y / cos(z))",
    "-sqrt(a / (0.25 + b))",
    "ln(x / (b * z + b))",
    // A function varying on the scale of the difference step.
    "cos(sin((2.0 + x).powi(-2)))",
    "sin(((exp(b) * b).powi(2) + 0.25).powf(3.0))",
];

#[test]
fn regressions_values() {
    for text in REGRESSIONS {
        check(text, values_are_preserved(&Tree::parse(text), &P));
    }
    check("near a pole", values_are_preserved(&Tree::parse("1.0 / (x - 0.29)"), &P));
}

#[test]
fn regressions_programs() {
    for text in REGRESSIONS {
        check(text, programs_are_faithful(&Tree::parse(text), &P));
    }
}

#[test]
fn regressions_derivatives() {
    for text in REGRESSIONS {
        for k in 0..VARS {
            check(&format!("∂/∂{} {text}", NAMES[k]), partials_match_differences(&Tree::parse(text), &P, k));
        }
        check(&format!("dot({text})"), time_derivatives_match_differences(&Tree::parse(text), &P));
    }
    let steep = at([1.7, -0.2, 0.1, 0.4, 1.9], [1.0, 0.0, -1.0]);
    check("steep", partials_match_differences(&Tree::parse("exp(3.0 * x) * sin(4.0 * x)"), &steep, 0));
}

#[test]
fn regressions_mixed_partials() {
    for text in REGRESSIONS {
        for u in 0..VARS {
            for v in 0..VARS {
                if u != v {
                    check(&format!("{text} ({u}, {v})"), mixed_partials_commute(&Tree::parse(text), u, v, &P));
                }
            }
        }
    }
}

#[test]
fn regressions_canonical_forms() {
    let triples = [
        ("sqrt(x + 1.0)", "1.0 / (x + y)", "sin(x) * cos(y)"),
        ("exp(a * x)", "ln(b) + x", "tan(z)"),
        ("(x + y).powi(2)", "x - y", "0.5 * a"),
        ("sqrt(z / b)", "b.powf(0.15)", "cos(x - y)"),
        ("sin(0.2) * x", "sqrt(2.0) + y", "exp(1.5) * z"),
    ];
    for (a, b, c) in triples {
        let [a, b, c] = [a, b, c].map(Tree::parse);
        check(&format!("{a:?} {b:?} {c:?}"), lowering_is_canonical(&a, &b, &c, &P));
    }
}

#[test]
fn printed_trees_parse_back_to_themselves() {
    for text in REGRESSIONS {
        let tree = Tree::parse(text);
        assert_eq!(Tree::parse(&tree.to_string()), tree, "{text}");
    }
    let nested = Tree::add(Tree::Var(0), Tree::add(Tree::Var(1), Tree::Var(2)));
    assert_eq!(nested.to_string(), "x + (y + z)");
    assert_eq!(Tree::Neg(Box::new(Tree::Num(-2.0))).to_string(), "-(-2.0)");
    assert_eq!(Tree::Powi(Box::new(Tree::Num(2.0)), -2).to_string(), "(2.0).powi(-2)");
}
