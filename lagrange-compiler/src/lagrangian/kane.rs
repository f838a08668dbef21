//! The recursive path of `lagrangian!`'s rigid bodies: Kane's method (projected Newton-Euler) on the
//! straight-line program, for trees of bodies whose Euler-Lagrange expansion would be too large.
//!
//! Each `let` and body field is lowered with the earlier `let`s as opaque placeholders (`Var::Force(k)`, which no
//! user expression can name), so that `r2 = r1 * rot_z(b)` stays one product of matrices instead of a Fourier
//! series of all the angles; the program then reads each placeholder as the nodes of its `let`. For each body of
//! centre p(q), rotation R(q) (body to space), mass m and body-frame inertia I:
//!
//! - J_v = ∂p/∂q and J_ω with columns vee(Rᵀ ∂R/∂q_i), by forward-mode differentiation of the program;
//! - ṗ = J_v q̇, ω = vee(Rᵀ Ṙ), and the velocity products J̇_v q̇, J̇_ω q̇ as their derivatives along q̇ at fixed q̇;
//! - M = Σ m J_vᵀ J_v + J_ωᵀ I J_ω, C q̇ = Σ J_vᵀ m J̇_v q̇ + J_ωᵀ (I J̇_ω q̇ + ω × I ω), g = −Σ m J_vᵀ g_vec;
//! - the Coriolis matrix C = Σ m J_vᵀ J̇_v + J_ωᵀ (I J̇_ω − [I ω]× J_ω), with C q̇ the bias above and Ṁ − 2C
//!   skew-symmetric ([I ω]× is skew); it is not the Christoffel form the symbolic path gives, which C need not be;
//! - T = Σ ½ m ṗ·ṗ + ½ ωᵀ I ω and V = −Σ m g_vec·p.
//!
//! A `potential` and a `dissipation` written besides the bodies are lowered the same way and differentiated on
//! the program (∂V/∂q joins g, ∂R/∂q̇ the bias); the sections this path does not carry yet are compile errors at
//! their keyword that say what to write instead. The path is taken when [`prefers_recursive`] estimates, before
//! anything is expanded, that some body's kinetic energy would be too large, or when the symbolic path's
//! expansion fails with the engine's size limit.
//!
//! Invariants: nothing here multiplies a Lagrangian out; every function is one program sharing its
//! subexpressions, emitted by the shared emission as `robot!`'s are.

use proc_macro2::TokenStream;
use quote::quote;
use syn::Expr;

use super::bodies::body_fields;
use super::check::{BodyItem, Model};
use super::sections::Section;
use super::validity::RuntimeChecks;
use crate::ctxt::Ctxt;
use crate::emit::load::{Names, mechanical_load};
use crate::emit::mechanical::{Mechanical, bodies as function_bodies, silence_arguments};
use crate::emit::shell::Shell;
use crate::emit::table::{Dims, Generated, Trait, reserved};
use crate::emit::{Loads, SharedEmission};
use crate::front::lower::{lower, lower_value};
use crate::front::lowered::Value;
use crate::front::scope::Scope;
use crate::front::tensor::{Shape, Tensor};
use crate::front::variables::Variables;
use crate::program::{Builder, Node, NodeId, OpCount, Program, substitute, tangent};
use crate::symbolic::{Atom, Pool, Series, Var};

/// The sections the recursive path carries besides the bodies.
const CARRIED: [Section; 6] = [
    Section::Coordinates,
    Section::Parameters,
    Section::Potential,
    Section::Dissipation,
    Section::Bodies,
    Section::Gravity,
];

/// A body lowered over placeholders.
struct TreeBody<'a> {
    mass: Series,
    position: Vec<Series>,
    /// The rotation and the inertia, row-major, with the rotation's expression for messages.
    rotation: Option<(Vec<Series>, Vec<Series>, &'a Expr)>,
    /// The body, for messages.
    expr: &'a Expr,
}

/// What the recursive path derives from: the `let`s and bodies over placeholders, the gravity and the extras.
pub(super) struct Recursive<'a> {
    n: usize,
    /// The entries of each `let` that lowered, in order; placeholder `k` is the `k`-th entry of them all.
    lets: Vec<Vec<Series>>,
    bodies: Vec<TreeBody<'a>>,
    gravity: Option<Vec<Series>>,
    /// The `potential` written besides the bodies.
    potential: Option<Series>,
    /// The `dissipation`.
    dissipation: Option<Series>,
    /// What the bodies' validity leaves for run time.
    body_checks: Vec<(usize, RuntimeChecks)>,
}

/// Whether the bodies of a declaration take the recursive path before anything is expanded: a cheap estimate of
/// the expanded size of some body's position or rotation (each `let` entry as long as the products of the entries
/// it reads) says its kinetic energy would be too large (see [`super::bodies::too_large_to_expand`]).
pub(super) fn prefers_recursive(model: &Model<'_>) -> bool {
    if !model.sections.contains(&Section::Bodies) || !model.coordinates_valid {
        return false;
    }
    let quiet = Ctxt::new();
    let mut pool = Pool::new();
    let tree = lower_tree(&mut pool, model, &quiet);
    let _ = quiet.check();
    let Some(tree) = tree else { return false };
    let mut sizes: Vec<f64> = Vec::new();
    for entries in &tree.lets {
        let estimated: Vec<f64> = entries.iter().map(|s| estimate(&pool, s, &sizes)).collect();
        sizes.extend(estimated);
    }
    let n = u16::try_from(model.coordinates.len()).unwrap_or(u16::MAX);
    tree.bodies.iter().any(|b| {
        let entries = b.position.iter().chain(b.rotation.iter().flat_map(|(r, _, _)| r));
        let longest = entries.map(|s| estimate(&pool, s, &sizes)).fold(0.0, f64::max);
        // Saturating: an estimate beyond `usize` is too large anyway.
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        let longest = longest.min(1e15) as usize;
        super::bodies::too_large_to_expand(longest, n)
    })
}

/// The estimated number of terms of `s` once its placeholders are expanded: each term contributes the product
/// of its placeholders' estimates (`sizes`), raised to their powers, doubled for each angle of its Fourier factor.
fn estimate(pool: &Pool, s: &Series, sizes: &[f64]) -> f64 {
    s.terms()
        .iter()
        .map(|&(m, _)| {
            let mono = pool.mono(m);
            let product = mono
                .factors
                .iter()
                .map(|&(a, e)| match pool.atom(a) {
                    Atom::Var(Var::Force(k)) => sizes.get(usize::from(*k)).copied().unwrap_or(1.0).powi(e),
                    _ => 1.0,
                })
                .product::<f64>();
            // A Fourier factor times an expanded placeholder splits each of its terms in two per angle
            // (cos a cos b = ½ cos(a − b) + ½ cos(a + b)).
            let angles = mono.trig.as_ref().map_or(0, |t| t.freq.len());
            if product > 1.0 { product * 2f64.powi(i32::try_from(angles).unwrap_or(i32::MAX)) } else { product }
        })
        .sum()
}

/// Derives the recursive path of a declaration, or `None` after an error, recorded in `cx`; `warn` adds the
/// warnings about unused names (which the symbolic path gave already when it fell back to this one).
pub(super) fn derive<'a>(model: &Model<'a>, cx: &Ctxt, warn: bool) -> Option<(Pool, Recursive<'a>)> {
    for section in &model.sections {
        if !CARRIED.contains(section)
            && let Some(keyword) = model.section_keyword(*section)
        {
            cx.error(
                keyword.span(),
                format!(
                    "`{keyword}` is not supported with bodies whose energy is too large to expand (they take the \
                     recursive path, which carries `potential`, `dissipation` and `gravity` only): declare the tree \
                     as `robot! {{ links: [...], joints: [...] }}`, or give each body an attitude of its own, a unit \
                     quaternion `quaternion_rotation(w, x, y, z)` held by a constraint"
                ),
            );
        }
    }
    let mut pool = Pool::new();
    let tree = lower_tree(&mut pool, model, cx);
    if warn && let Some(tree) = &tree {
        let lets = model.body.iter().filter_map(|item| match item {
            BodyItem::Let(l) => Some(&l.name),
            _ => None,
        });
        crate::front::scope::warn_unused(&tree.scope, model.parameters.iter().map(|p| p.decl), lets, cx);
    }
    let tree = tree?;
    let gravity = check_gravity(&tree, cx);
    if cx.has_errors() {
        return None;
    }
    let time = |s: &Series| pool.depends_on_any(s, |v| v == Var::Time);
    let timed = tree.lets.iter().flatten().chain(&tree.potential).chain(&tree.dissipation).any(time);
    if timed && let Some(keyword) = model.section_keyword(Section::Bodies) {
        cx.error(
            keyword.span(),
            "these bodies take the recursive path, which does not carry explicit time `t`: declare the tree as \
             `robot! { links: [...], joints: [...] }`",
        );
        return None;
    }
    let has_placeholder = |pool: &Pool, s: &Series| pool.depends_on_any(s, |v| matches!(v, Var::Force(_)));
    let mut body_checks = Vec::new();
    for (k, b) in tree.bodies.iter().enumerate() {
        if has_placeholder(&pool, &b.mass) {
            continue;
        }
        let inertia =
            b.rotation.as_ref().map(|(_, i, _)| Tensor { shape: Shape { rows: 3, cols: 3 }, entries: i.clone() });
        let identity = Tensor::identity(3);
        let inertia = inertia.filter(|i| !i.entries.iter().any(|s| has_placeholder(&pool, s)));
        let checks = RuntimeChecks::of(&mut pool, &b.mass, inertia.as_ref().map(|i| (&identity, i)));
        if !checks.is_empty() {
            body_checks.push((k, checks));
        }
    }
    let recursive = Recursive {
        n: model.coordinates.len(),
        lets: tree.lets,
        bodies: tree.bodies,
        gravity,
        potential: tree.potential,
        dissipation: tree.dissipation,
        body_checks,
    };
    if !rotations_orthogonal(&pool, model, &recursive, cx) {
        return None;
    }
    Some((pool, recursive))
}

/// The `let`s, bodies, gravity and extras lowered over placeholders.
struct Tree<'a> {
    scope: Scope,
    lets: Vec<Vec<Series>>,
    bodies: Vec<TreeBody<'a>>,
    gravity: Option<(&'a syn::Ident, &'a Expr, Value)>,
    potential: Option<Series>,
    dissipation: Option<Series>,
}

/// Lowers the `let`s, the bodies, the gravity and the extras, each `let` bound to placeholders of its entries;
/// `None` when any failed, every error recorded in `cx`.
fn lower_tree<'a>(pool: &mut Pool, model: &Model<'a>, cx: &Ctxt) -> Option<Tree<'a>> {
    let strings = |it: &mut dyn Iterator<Item = String>| it.collect::<Vec<String>>();
    let coordinates = strings(&mut model.coordinates.iter().map(|c| c.name.to_string()));
    let parameters = strings(&mut model.parameters.iter().map(|p| p.decl.name.to_string()));
    let inputs = strings(&mut model.inputs.iter().map(|u| u.name.to_string()));
    let all_lets = model
        .body
        .iter()
        .filter_map(|item| match item {
            BodyItem::Let(l) => Some(l.name.to_string()),
            _ => None,
        })
        .collect();
    let defaults: Vec<Option<f64>> = model.parameters.iter().map(|p| p.default.as_ref().map(|d| d.0)).collect();
    let mut scope = Scope::new(coordinates, parameters, all_lets).with_inputs(inputs).with_time();
    for name in &model.rejected {
        scope.poison(name.clone());
    }
    let (mut lets, mut bodies, mut gravity, mut potential, mut dissipation) =
        (Vec::new(), Vec::new(), None, None, None);
    let mut ok = true;
    let mut placeholders = 0usize;
    for item in &model.body {
        match item {
            BodyItem::Let(l) => {
                let Some(value) = lower_value(pool, &scope, &l.expr, cx) else {
                    scope.poison(l.name.to_string());
                    ok = false;
                    continue;
                };
                let entries: Vec<Series> = (0..value.tensor.entries.len())
                    .map(|k| pool.var(Var::Force(u16::try_from(placeholders + k).unwrap_or(u16::MAX))))
                    .collect();
                placeholders += entries.len();
                let opaque = Value { tensor: Tensor { shape: value.tensor.shape, entries }, deps: value.deps };
                lets.push(value.tensor.entries);
                scope.bind(l.name.to_string(), opaque);
            }
            BodyItem::Expr { keyword, section: Section::Gravity, expr } => match lower_value(pool, &scope, expr, cx) {
                Some(value) => gravity = Some((*keyword, *expr, value)),
                None => ok = false,
            },
            BodyItem::Expr { section: section @ (Section::Potential | Section::Dissipation), expr, .. } => {
                let Some(value) = lower(pool, &scope, expr, cx) else {
                    ok = false;
                    continue;
                };
                super::dependences::check_dependences(*section, &value, cx);
                if *section == Section::Potential {
                    potential = Some(value.series);
                } else {
                    dissipation = Some(value.series);
                }
            }
            BodyItem::List { section: Section::Bodies, exprs, .. } => {
                for e in exprs.iter() {
                    match body_fields(pool, &scope, &defaults, e, false, cx) {
                        Some(fields) => bodies.push(TreeBody {
                            mass: fields.mass.0,
                            position: fields.position.entries,
                            rotation: fields.rotation.map(|((r, r_expr), (i, _))| (r.entries, i.entries, r_expr)),
                            expr: e,
                        }),
                        None => ok = false,
                    }
                }
            }
            _ => {}
        }
    }
    // Placeholders are `u16`; a declaration with more `let` entries than that is far beyond any tree.
    (ok && placeholders < usize::from(u16::MAX)).then_some(Tree {
        scope,
        lets,
        bodies,
        gravity,
        potential,
        dissipation,
    })
}

/// The gravity's entries, checked: a constant vector of the bodies' positions' length; `None` without gravity or
/// after an error, recorded in `cx`.
fn check_gravity(tree: &Tree<'_>, cx: &Ctxt) -> Option<Vec<Series>> {
    let (_, expr, gravity) = tree.gravity.as_ref()?;
    let deps = &gravity.deps;
    if let Some(w) = deps.coordinate.as_ref().or(deps.velocity.as_ref()).or(deps.input.as_ref()).or(deps.time.as_ref())
    {
        cx.error(w.span, "`gravity` is a constant vector: it may depend on parameters only, as in `[0.0, 0.0, -g]`");
        return None;
    }
    let Some(length) = gravity.tensor.shape.vector_len() else {
        cx.error_spanned_by(
            crate::front::depth::spanning(expr),
            format!("`gravity` is a vector such as `[0.0, 0.0, -g]`, found {}", gravity.tensor.shape),
        );
        return None;
    };
    let mut ok = true;
    for b in &tree.bodies {
        if b.position.len() != length {
            cx.error_spanned_by(
                crate::front::depth::spanning(b.expr),
                format!(
                    "this body's position has {} entries, and `gravity` {length}: both must have the same length",
                    b.position.len()
                ),
            );
            ok = false;
        }
    }
    ok.then(|| gravity.tensor.entries.clone())
}

/// Whether every body's rotation is a rotation, RᵀR = I and det R = 1 to 1e-9, judged numerically at three
/// configurations with the parameters' defaults (a rotation over placeholders has no symbolic test); each failure is
/// reported at its `rotation`. A parameter without a default leaves the test to the user.
fn rotations_orthogonal(pool: &Pool, model: &Model<'_>, r: &Recursive<'_>, cx: &Ctxt) -> bool {
    let defaults: Option<Vec<f64>> = model.parameters.iter().map(|p| p.default.as_ref().map(|d| d.0)).collect();
    let Some(defaults) = defaults else { return true };
    let mut builder = Builder::new(pool);
    let table = lower_lets(&mut builder, &r.lets);
    let mut ok = true;
    for b in &r.bodies {
        let Some((rotation, _, expr)) = &b.rotation else { continue };
        let nodes = nodes_of(&mut builder, &table, rotation);
        for trial in 1..=3 {
            #[allow(clippy::cast_precision_loss)]
            let env = |v: Var| match v {
                Var::Coord(k) => (1.7 * f64::from(k + 1) * f64::from(trial)).sin() * 2.0,
                Var::Param(k) => defaults.get(usize::from(k)).copied().unwrap_or(f64::NAN),
                _ => 0.0,
            };
            let m = builder.program.eval(&nodes, &env);
            let gram_error = (0..3)
                .flat_map(|i| (0..3).map(move |j| (i, j)))
                .map(|(i, j)| {
                    let dot: f64 = (0..3).map(|k| m[3 * k + i] * m[3 * k + j]).sum();
                    (dot - if i == j { 1.0 } else { 0.0 }).abs()
                })
                .fold(0.0, f64::max);
            let det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6])
                + m[2] * (m[3] * m[7] - m[4] * m[6]);
            if !(gram_error <= 1e-9 && det > 0.0) {
                let what = if gram_error <= 1e-9 { "a reflection (det R = −1)" } else { "not orthogonal" };
                cx.error_spanned_by(
                    crate::front::depth::spanning(expr),
                    format!(
                        "a body's `rotation` is {what} at some configurations (|RᵀR − I| = {gram_error:.1e}): a rotation \
                         has RᵀR = I and det R = 1, as products of `rot_x`, `rot_y`, `rot_z` and \
                         `quaternion_rotation` do"
                    ),
                );
                ok = false;
                break;
            }
        }
    }
    ok
}

/// The nodes of every `let`'s entries, placeholder by placeholder, each read through the earlier ones.
fn lower_lets(builder: &mut Builder<'_>, lets: &[Vec<Series>]) -> Vec<NodeId> {
    let mut table = Vec::new();
    for entries in lets {
        let nodes = nodes_of(builder, &table, entries);
        table.extend(nodes);
    }
    table
}

/// The nodes of `series`, with placeholder `k` read as `table[k]`.
fn nodes_of(builder: &mut Builder<'_>, table: &[NodeId], series: &[Series]) -> Vec<NodeId> {
    let refs: Vec<&Series> = series.iter().collect();
    let raw = builder.outputs(&refs);
    substitute(&mut builder.program, &raw, &|v| match v {
        Var::Force(k) => table.get(usize::from(k)).copied(),
        _ => None,
    })
}

/// The program of the recursive path and the outputs of each generated function.
struct Built {
    program: Program,
    uses: Vec<(Generated, Vec<NodeId>)>,
    actuated: Vec<(Generated, Vec<NodeId>)>,
}

/// Vector arithmetic on program nodes, with constants folded by [`Program::push`].
struct Ops<'p> {
    p: &'p mut Program,
}

impl Ops<'_> {
    fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.p.push(Node::Add(a, b))
    }
    fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.p.push(Node::Mul(a, b))
    }
    fn sum(&mut self, items: impl IntoIterator<Item = NodeId>) -> NodeId {
        let mut items = items.into_iter();
        let first = items.next().unwrap_or_else(|| self.p.constant(0.0));
        items.fold(first, |acc, x| self.add(acc, x))
    }
    fn dot(&mut self, a: &[NodeId], b: &[NodeId]) -> NodeId {
        let products: Vec<NodeId> = a.iter().zip(b).map(|(x, y)| self.mul(*x, *y)).collect();
        self.sum(products)
    }
    /// The 3×3 row-major matrix `m` times `v`.
    fn apply(&mut self, m: &[NodeId], v: &[NodeId]) -> Vec<NodeId> {
        (0..3).map(|i| self.dot(&m[3 * i..3 * i + 3], v)).collect()
    }
    fn cross(&mut self, a: &[NodeId], b: &[NodeId]) -> Vec<NodeId> {
        let c = |o: &mut Self, i: usize, j: usize| {
            let (x, y) = (o.mul(a[i], b[j]), o.mul(a[j], b[i]));
            o.p.push(Node::Sub(x, y))
        };
        vec![c(self, 1, 2), c(self, 2, 0), c(self, 0, 1)]
    }
    /// vee(Rᵀ S) for the 3×3 row-major R and S: (Σ_k R_k2 S_k1, Σ_k R_k0 S_k2, Σ_k R_k1 S_k0).
    fn vee_transpose_product(&mut self, r: &[NodeId], s: &[NodeId]) -> Vec<NodeId> {
        let column = |m: &[NodeId], j: usize| [m[j], m[3 + j], m[6 + j]];
        vec![
            self.dot(&column(r, 2), &column(s, 1)),
            self.dot(&column(r, 0), &column(s, 2)),
            self.dot(&column(r, 1), &column(s, 0)),
        ]
    }
}

/// One body's kinematics as nodes.
struct Kinematics {
    mass: NodeId,
    position: Vec<NodeId>,
    /// ∂p/∂q_i, by coordinate.
    jv: Vec<Vec<NodeId>>,
    velocity: Vec<NodeId>,
    /// J̇_v q̇.
    jv_rate: Vec<NodeId>,
    /// The rotational part, for a body with a rotation.
    spin: Option<Spin>,
    /// J̇_v and J̇_ω by coordinate (the latter empty without a rotation).
    jv_dot: Vec<Vec<NodeId>>,
    jw_dot: Vec<Vec<NodeId>>,
}

/// The rotational kinematics of a body as nodes.
struct Spin {
    /// The body-frame inertia, row-major.
    inertia: Vec<NodeId>,
    /// J_ω, by coordinate.
    jw: Vec<Vec<NodeId>>,
    /// ω.
    omega: Vec<NodeId>,
    /// J̇_ω q̇.
    omega_rate: Vec<NodeId>,
}

/// Builds every function's outputs of the recursive path in one program.
fn build(pool: &Pool, r: &Recursive<'_>) -> Built {
    let n = r.n;
    let mut builder = Builder::new(pool);
    let table = lower_lets(&mut builder, &r.lets);
    let lowered: Vec<_> = r
        .bodies
        .iter()
        .map(|b| {
            let mass = nodes_of(&mut builder, &table, std::slice::from_ref(&b.mass))[0];
            let position = nodes_of(&mut builder, &table, &b.position);
            let rotation = b
                .rotation
                .as_ref()
                .map(|(rot, i, _)| (nodes_of(&mut builder, &table, rot), nodes_of(&mut builder, &table, i)));
            (mass, position, rotation)
        })
        .collect();
    let gravity = r.gravity.as_ref().map(|g| nodes_of(&mut builder, &table, g));
    let extra_v = r.potential.as_ref().map(|v| nodes_of(&mut builder, &table, std::slice::from_ref(v))[0]);
    let extra_r = r.dissipation.as_ref().map(|d| nodes_of(&mut builder, &table, std::slice::from_ref(d))[0]);
    let mut program = builder.program;
    let one = program.constant(1.0);
    let zero = program.constant(0.0);
    let half = program.constant(0.5);
    let qd: Vec<NodeId> = (0..n).map(|i| program.push(Node::Var(Var::vel(i)))).collect();
    let along = |v: Var| match v {
        Var::Coord(j) => qd.get(usize::from(j)).copied(),
        _ => None,
    };
    let unit = |i: usize| move |v: Var| (v == Var::coord(i)).then_some(one);
    let kinematics: Vec<Kinematics> = lowered
        .into_iter()
        .map(|(mass, position, rotation)| {
            let jv: Vec<Vec<NodeId>> = (0..n).map(|i| tangent(&mut program, &position, &unit(i))).collect();
            let jv_dot = jv.iter().map(|c| tangent(&mut program, c, &along)).collect();
            let velocity = tangent(&mut program, &position, &along);
            let jv_rate = tangent(&mut program, &velocity, &along);
            let mut jw_dot = Vec::new();
            let spin = rotation.map(|(rot, inertia)| {
                let jw: Vec<Vec<NodeId>> = (0..n)
                    .map(|i| {
                        let d = tangent(&mut program, &rot, &unit(i));
                        Ops { p: &mut program }.vee_transpose_product(&rot, &d)
                    })
                    .collect();
                let rate = tangent(&mut program, &rot, &along);
                let omega = Ops { p: &mut program }.vee_transpose_product(&rot, &rate);
                let omega_rate = tangent(&mut program, &omega, &along);
                jw_dot = jw.iter().map(|c| tangent(&mut program, c, &along)).collect();
                Spin { inertia, jw, omega, omega_rate }
            });
            Kinematics { mass, position, jv, velocity, jv_rate, spin, jv_dot, jw_dot }
        })
        .collect();
    let mut o = Ops { p: &mut program };
    // M, C q̇ and g, body by body.
    let mut mass = vec![vec![zero; n]; n];
    let mut coriolis_vector = vec![zero; n];
    let mut gravity_force = vec![zero; n];
    let mut coriolis = vec![zero; n * n];
    let (mut kinetic, mut potential) = (zero, zero);
    for b in &kinematics {
        let mjv: Vec<Vec<NodeId>> = b.jv.iter().map(|c| c.iter().map(|x| o.mul(b.mass, *x)).collect()).collect();
        let ma: Vec<NodeId> = b.jv_rate.iter().map(|x| o.mul(b.mass, *x)).collect();
        let speed = o.dot(&b.velocity, &b.velocity);
        let mut energy = o.mul(b.mass, speed);
        let spin = b.spin.as_ref().map(|Spin { inertia, jw, omega, omega_rate }| {
            let ijw: Vec<Vec<NodeId>> = jw.iter().map(|c| o.apply(inertia, c)).collect();
            let iw = o.apply(inertia, omega);
            let gyro = o.cross(omega, &iw);
            let ia = o.apply(inertia, omega_rate);
            let torque: Vec<NodeId> = ia.iter().zip(&gyro).map(|(x, y)| o.add(*x, *y)).collect();
            let w2 = o.dot(omega, &iw);
            (jw, ijw, torque, w2)
        });
        if let Some((_, _, _, w2)) = &spin {
            energy = o.add(energy, *w2);
        }
        // C_ij = m J_v,i · J̇_v,j + J_ω,i · (I J̇_ω,j − (I ω) × J_ω,j).
        let translation: Vec<Vec<NodeId>> =
            b.jv_dot.iter().map(|c| c.iter().map(|x| o.mul(b.mass, *x)).collect()).collect();
        let rotation: Option<Vec<Vec<NodeId>>> = b.spin.as_ref().map(|Spin { inertia, jw, omega, .. }| {
            let iw = o.apply(inertia, omega);
            b.jw_dot
                .iter()
                .zip(jw)
                .map(|(dot, column)| {
                    let a = o.apply(inertia, dot);
                    let c = o.cross(&iw, column);
                    a.iter().zip(&c).map(|(x, y)| o.p.push(Node::Sub(*x, *y))).collect()
                })
                .collect()
        });
        for i in 0..n {
            for j in 0..n {
                let mut entry = o.dot(&b.jv[i], &translation[j]);
                if let (Some(rotation), Some(spin)) = (&rotation, &b.spin) {
                    let r = o.dot(&spin.jw[i], &rotation[j]);
                    entry = o.add(entry, r);
                }
                coriolis[i * n + j] = o.add(coriolis[i * n + j], entry);
            }
        }
        let energy = o.mul(half, energy);
        kinetic = o.add(kinetic, energy);
        for i in 0..n {
            for j in i..n {
                let mut entry = o.dot(&mjv[i], &b.jv[j]);
                if let Some((jw, ijw, _, _)) = &spin {
                    let rot = o.dot(&jw[i], &ijw[j]);
                    entry = o.add(entry, rot);
                }
                mass[i][j] = o.add(mass[i][j], entry);
            }
            let mut bias = o.dot(&b.jv[i], &ma);
            if let Some((jw, _, torque, _)) = &spin {
                let rot = o.dot(&jw[i], torque);
                bias = o.add(bias, rot);
            }
            coriolis_vector[i] = o.add(coriolis_vector[i], bias);
            if let Some(g) = &gravity {
                let weight = o.dot(&mjv[i], g);
                gravity_force[i] = o.p.push(Node::Sub(gravity_force[i], weight));
            }
        }
        if let Some(g) = &gravity {
            let height = o.dot(&b.position, g);
            let work = o.mul(b.mass, height);
            potential = o.p.push(Node::Sub(potential, work));
        }
    }
    for i in 0..n {
        for j in 0..i {
            mass[i][j] = mass[j][i];
        }
    }
    // The written potential and dissipation, differentiated on the program: ∂V/∂q joins g, ∂R/∂q̇ the bias.
    if let Some(extra) = extra_v {
        potential = o.add(potential, extra);
        for i in 0..n {
            let d = tangent(o.p, &[extra], &unit(i))[0];
            gravity_force[i] = o.add(gravity_force[i], d);
        }
    }
    let flat: Vec<NodeId> = mass.iter().flatten().copied().collect();
    let (dissipation, dissipation_gradient) = match extra_r {
        Some(extra) => {
            let gradient = (0..n).map(|i| tangent(o.p, &[extra], &|v| (v == Var::vel(i)).then_some(one))[0]).collect();
            (extra, gradient)
        }
        None => (zero, vec![zero; n]),
    };
    let dissipation_force: Vec<NodeId> = if extra_r.is_some() {
        dissipation_gradient.iter().map(|x| o.p.push(Node::Neg(*x))).collect()
    } else {
        vec![zero; n]
    };
    let bias: Vec<NodeId> = (0..n)
        .map(|i| {
            let s = o.add(coriolis_vector[i], gravity_force[i]);
            o.add(s, dissipation_gradient[i])
        })
        .collect();
    let energy = o.add(kinetic, potential);
    let inputs: Vec<NodeId> = (0..n).map(|k| o.p.push(Node::Var(Var::input(k)))).collect();
    let identity: Vec<NodeId> = (0..n * n).map(|k| if k / n == k % n { one } else { zero }).collect();
    let mut uses = vec![
        (Generated::MassMatrix, flat.clone()),
        (Generated::CoriolisMatrix, coriolis),
        (Generated::CoriolisVector, coriolis_vector),
        (Generated::Gravity, gravity_force),
        (Generated::Dissipation, vec![dissipation]),
        (Generated::DissipationForce, dissipation_force),
        (Generated::KineticEnergy, vec![kinetic]),
        (Generated::PotentialEnergy, vec![potential]),
        (Generated::EnergyFunction, vec![energy]),
        (Generated::MassMatrixAndBias, flat.iter().copied().chain(bias.iter().copied()).collect()),
    ];
    uses.push((Generated::InverseDynamics, crate::program::inverse_dynamics(&mut program, &mass, &bias)));
    if n <= crate::emit::dynamics::MAX_UNROLLED_SOLVE {
        uses.push((Generated::ForwardDynamics, crate::program::forward_dynamics(&mut program, &mass, &bias)));
    }
    let actuated = vec![
        (Generated::GeneralizedForce, inputs),
        (Generated::InputMatrix, identity),
        (Generated::UnactuatedForce, vec![zero; n]),
    ];
    Built { program, uses, actuated }
}

/// Emits the system of the recursive path and the operation counts of its functions.
pub(super) fn emit(
    pool: &Pool,
    model: &Model<'_>,
    r: &Recursive<'_>,
    krate: &TokenStream,
) -> (TokenStream, Vec<(&'static str, OpCount)>) {
    let Built { program, uses, actuated } = build(pool, r);
    let n = r.n;
    let private = quote!(#krate::__private);
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let parameters: Vec<String> = model.parameters.iter().map(|p| p.decl.name.to_string()).collect();
    let inputs: Vec<String> = coordinates.iter().map(|c| format!("tau_{c}")).collect();
    let variables = Variables::new(&coordinates, &parameters, &inputs);
    let names = Names {
        krate: krate.clone(),
        parameters: model.parameters.iter().map(|p| &p.decl.name).collect(),
        variables: &variables,
    };
    let load = mechanical_load(&names);
    let name_of = |v: Var| load(v).0;
    let all: Vec<&[NodeId]> = uses.iter().chain(&actuated).map(|(_, u)| u.as_slice()).collect();
    let arguments = reserved();
    let shared = SharedEmission::new(&program, &all, krate, &arguments, &name_of);
    let loads = Loads { krate, arguments: &[], load: &load };
    let dims = Dims::mechanical(n, n, 0, 0);
    let mut functions = function_bodies(&program, &shared, &loads, &names, dims, &uses, &TokenStream::new());
    for (f, outputs) in &actuated {
        let prefix = silence_arguments(*f);
        functions.extend(function_bodies(&program, &shared, &loads, &names, dims, &[(*f, outputs.clone())], &prefix));
    }
    let mut counts: Vec<(&'static str, OpCount)> = functions.iter().map(|f| (f.function.name(), f.count)).collect();
    let decl = model.decl;
    let name = &decl.name;
    let doc = format!(
        "\n\nDerived from its {} bodies by Kane's method on a straight-line program (the recursive path of \
         `bodies:`, taken because the Euler-Lagrange expansion would be too large), so no equations are shown.\n\n\
         # Generated code\n\n{}",
        r.bodies.len(),
        crate::emit::shell::count_table(&counts).join("\n")
    );
    let shell = Shell { attrs: &decl.attrs, vis: &decl.vis, name, parameters: &model.parameters }.emit(krate, &doc);
    let state_names = variables.states();
    let mechanical = Mechanical {
        private: &private,
        name,
        coordinates: &coordinates,
        states: &state_names,
        inputs: &inputs,
        dims,
        time_varying: false,
    };
    let constants = mechanical.constants(crate::emit::operation_counts(&private, &counts));
    let inherent = mechanical.inherent(TokenStream::new());
    let lagrangian = mechanical.lagrangian(&functions);
    let first_order = mechanical.classic_first_order();
    let actuated = mechanical.implementation(Trait::Actuated, &functions);
    let validate = super::emit_validate::emit_validate(pool, &r.body_checks, &names, name);
    let tokens = quote! {
        #shell

        #constants

        #inherent

        #lagrangian

        #first_order

        #actuated

        #validate
    };
    let joint: Vec<NodeId> = [Generated::MassMatrix, Generated::CoriolisMatrix, Generated::Gravity]
        .iter()
        .flat_map(|f| uses.iter().find(|(g, _)| g == f).map(|(_, o)| o.clone()).unwrap_or_default())
        .collect();
    counts.push((super::emit::JOINT_MASS_CORIOLIS_GRAVITY, program.count(&joint)));
    (tokens, counts)
}

#[cfg(test)]
mod tests {
    use quote::quote;

    use super::*;

    /// Two bodies on chained rotations small enough for the symbolic path, with a written potential and
    /// dissipation: the recursive path's M, bias, C q̇, g and energies equal the Euler-Lagrange derivation's (a
    /// different method on the same declaration), and its C q̇ is its C times q̇.
    #[test]
    fn the_recursive_path_agrees_with_the_euler_lagrange_derivation() {
        let input = quote! {
            pub struct Tilted {
                coordinates: [a, b],
                parameters: [m = 1.2, l = 0.7, g = 9.81, k = 3.0],
                let r1 = rot_z(a) * rot_x(0.3);
                let r2 = r1 * rot_y(b);
                bodies: [
                    Body { mass: m, position: r1 * [0.0, 0.0, -l], rotation: r1,
                           inertia: inertia(0.02, 0.001, 0.0, 0.03, 0.002, 0.025) },
                    Body { mass: 0.5, position: r1 * [0.0, 0.0, -2.0 * l] + r2 * [l, 0.0, 0.0], rotation: r2,
                           inertia: diag(0.01, 0.02, 0.015) },
                ],
                gravity: [0.0, 0.0, -g],
                potential: 0.5 * k * a.powi(2),
                dissipation: 0.05 * dot(b).powi(2) + 0.02 * dot(a) * dot(b),
            }
        };
        let cx = Ctxt::new();
        let decl = crate::front::parse::parse_declaration(input, &cx).expect("the declaration parses");
        let model = super::super::check::check(&decl, &cx);
        let derivation = super::super::derive::derive_model(&model, &cx);
        let Some((pool, derivation)) = derivation else {
            panic!("the symbolic path derives: {:?}", cx.check().err().map(|e| e.to_string()))
        };
        let super::super::derive::Derivation::Symbolic(system) = derivation else { panic!("the symbolic path") };
        let recursive = derive(&model, &cx, false);
        cx.check().expect("no errors");
        let (kane_pool, recursive) = recursive.expect("the recursive path derives");
        let Built { program, uses, .. } = build(&kane_pool, &recursive);
        let output = |f: Generated| uses.iter().find(|(g, _)| *g == f).map(|(_, o)| o.clone()).expect("emitted");
        let parameters = [1.2, 0.7, 9.81, 3.0];
        for (q, qd) in [([0.4, -1.1], [0.7, 1.3]), ([2.5, 0.2], [-1.5, 0.4]), ([-0.8, 3.0], [0.1, -2.0])] {
            let env = |v: Var| match v {
                Var::Coord(k) => q[usize::from(k)],
                Var::Vel(k) => qd[usize::from(k)],
                Var::Param(k) => parameters[usize::from(k)],
                _ => f64::NAN,
            };
            let d = &system.derived;
            let symbolic: Vec<f64> = d
                .mass
                .iter()
                .flatten()
                .chain(&d.bias)
                .chain(&d.coriolis_vector)
                .chain(&d.gravity)
                .chain([&d.kinetic, &d.potential, &d.dissipation])
                .map(|s| pool.eval(s, &env))
                .collect();
            let recursive: Vec<f64> = [
                Generated::MassMatrixAndBias,
                Generated::CoriolisVector,
                Generated::Gravity,
                Generated::KineticEnergy,
                Generated::PotentialEnergy,
                Generated::Dissipation,
            ]
            .into_iter()
            .flat_map(|f| program.eval(&output(f), &env))
            .collect();
            assert_eq!(symbolic.len(), recursive.len());
            for (k, (s, r)) in symbolic.iter().zip(&recursive).enumerate() {
                assert!((s - r).abs() <= 1e-12 * s.abs().max(1.0), "output {k}: {s} against {r}");
            }
            let c = program.eval(&output(Generated::CoriolisMatrix), &env);
            for i in 0..2 {
                let cq = c[2 * i] * qd[0] + c[2 * i + 1] * qd[1];
                let expected = pool.eval(&d.coriolis_vector[i], &env);
                assert!((cq - expected).abs() <= 1e-12 * expected.abs().max(1.0), "C q̇ row {i}");
            }
        }
    }

    /// The estimate sends the Panda-like chain of seven rotations to the recursive path and one body on three
    /// rotations to the symbolic one.
    #[test]
    fn the_estimate_tells_long_chains_from_short_ones() {
        let chain = quote! {
            pub struct Chain {
                coordinates: [q1, q2, q3, q4, q5, q6, q7],
                let r1 = rot_z(q1);
                let r2 = r1 * rot_x(q2);
                let r3 = r2 * rot_z(q3);
                let r4 = r3 * rot_x(q4);
                let r5 = r4 * rot_z(q5);
                let r6 = r5 * rot_x(q6);
                let r7 = r6 * rot_z(q7);
                bodies: [Body { mass: 1.0, position: r7 * [0.0, 0.0, 1.0], rotation: r7, inertia: diag(1.0, 1.0, 1.0) }],
            }
        };
        let top = quote! {
            pub struct Top {
                coordinates: [a, b, c],
                let r = rot_z(a) * rot_x(b) * rot_z(c);
                bodies: [Body { mass: 1.0, position: r * [0.0, 0.0, 1.0], rotation: r, inertia: diag(1.0, 1.0, 2.0) }],
            }
        };
        let cx = Ctxt::new();
        let prefers = |input: TokenStream| {
            let decl = crate::front::parse::parse_declaration(input, &cx).expect("the declaration parses");
            prefers_recursive(&super::super::check::check(&decl, &cx))
        };
        assert!(prefers(chain));
        assert!(!prefers(top));
        cx.check().expect("no errors");
    }
}
