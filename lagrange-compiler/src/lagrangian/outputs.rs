//! Named outputs of `lagrangian!` (`outputs: [tip = p, hand = R, spin = ω]`): each lowered and derived into its
//! value, its Jacobian and its bias J̇ q̇, the quantities an operational-space or computed-torque controller needs.
//!
//! Invariants: an output depends on neither inputs nor accelerations; a scalar or vector output y(q, t) has
//! J = ∂y/∂q and bias ∂(J q̇ + ∂y/∂t)/∂q · q̇ + ∂(J q̇ + ∂y/∂t)/∂t, so that ÿ = J q̈ + bias; an output linear in
//! the velocities, v = J(q, t) q̇ + b(q, t), has J = ∂v/∂q̇ and v̇ = J q̈ + bias; a 3×3 output is an orientation R,
//! whose Jacobian is the space-frame angular-velocity Jacobian (ω = J q̇ with ω̂ = Ṙ Rᵀ) and whose bias is that
//! of ω. Names are distinct and do not collide with the generated struct's own items.

use std::collections::HashSet;

use syn::{Expr, Ident};

use crate::ctxt::Ctxt;
use crate::emit::table::{INHERENT, taken_names};
use crate::front::depth::spanning;
use crate::front::geometry::{self, Geometry};
use crate::front::lower::{Value, lower_value};
use crate::front::scope::Scope;
use crate::front::tensor::{Shape, Tensor};
use crate::symbolic::{Pool, Series, SymError, Var};

/// The names of an output's three methods: `y`, `y_jacobian` and `y_bias`.
pub(super) fn methods(name: &str) -> [String; 3] {
    [name.to_owned(), format!("{name}_jacobian"), format!("{name}_bias")]
}

/// The first of an output's methods that takes a name the generated struct has already (see
/// [`taken_names`]): such a method would shadow a trait's function, so that `s.mass_matrix(&q)` called the output.
pub(super) fn shadowed(name: &str) -> Option<String> {
    methods(name).into_iter().find(|m| taken_names().chain(OWN_INHERENT).any(|t| t == m))
}

/// The inherent methods only `lagrangian!` generates, which the shared table does not list: `validate()` of bodies
/// that depend on parameters.
const OWN_INHERENT: [&str; 1] = [super::emit_validate::VALIDATE];

/// A lowered entry of `outputs: [...]`.
pub(super) struct LoweredOutput<'a> {
    /// The output's name.
    pub(super) name: &'a Ident,
    /// Its value.
    pub(super) value: Value,
    /// Its expression, for messages.
    pub(super) expr: &'a Expr,
}

/// What an output is a function of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Level {
    /// A function of the coordinates (and time): a position, a distance, an angle.
    Position,
    /// An orientation R(q, t), whose Jacobian is the angular velocity's.
    Orientation,
    /// A function linear in the velocities: a velocity, an angular velocity, a momentum.
    Velocity,
}

/// A derived output.
#[derive(Clone, Debug)]
pub(crate) struct Output {
    /// Its name, the name of its value's method.
    pub(crate) name: Ident,
    /// Its kind.
    pub(crate) level: Level,
    /// Its value.
    pub(crate) value: Tensor,
    /// Its Jacobian, m × n row-major, m the value's length (3 for an orientation).
    pub(crate) jacobian: Vec<Series>,
    /// Its bias J̇ q̇ (plus the explicit time terms), of length m.
    pub(crate) bias: Vec<Series>,
    /// Whether it depends on time, so that its methods take `t`.
    pub(crate) time_varying: bool,
}

impl Output {
    /// The number of rows of its Jacobian.
    pub(crate) fn rows(&self) -> usize {
        self.bias.len()
    }
}

/// Lowers one entry `name = expression` of `outputs: [...]`; `None` after an error, recorded in `cx`. `claimed`
/// holds the methods of the earlier outputs, and gets this one's.
pub(super) fn lower_output<'a>(
    pool: &mut Pool,
    scope: &Scope,
    expr: &'a Expr,
    claimed: &mut HashSet<String>,
    cx: &Ctxt,
) -> Option<LoweredOutput<'a>> {
    let Expr::Assign(assign) = expr else {
        cx.error_spanned_by(spanning(expr), "an output is written `name = expression`, as in `tip = [x, y, 0.0]`");
        return None;
    };
    let name = match &*assign.left {
        Expr::Path(p) if p.qself.is_none() => p.path.get_ident(),
        _ => None,
    };
    let Some(name) = name else {
        cx.error_spanned_by(spanning(&assign.left), "an output's name is one identifier, as in `tip = ...`");
        return None;
    };
    let named = check_name(name, scope, claimed, cx);
    let value = lower_value(pool, scope, &assign.right, cx)?;
    if let Some(w) = &value.deps.input {
        let via = w.via.as_ref().map(|l| format!(", but `{l}` does")).unwrap_or_default();
        cx.error(w.span, format!("an output must not depend on an input{via}: it is a function of the state"));
        return None;
    }
    named.then_some(LoweredOutput { name, value, expr: &assign.right })
}

/// Whether an output's name is free: not a symbol of the declaration, none of its methods a name the generated
/// struct has already or an earlier output's method. Errors are recorded in `cx`, at the name.
fn check_name(name: &Ident, scope: &Scope, claimed: &mut HashSet<String>, cx: &Ctxt) -> bool {
    let text = name.to_string();
    if let Some(var) = scope.resolve(&text) {
        let what = match var {
            Var::Coord(_) => "a coordinate",
            Var::Param(_) => "a parameter",
            Var::Input(_) => "an input",
            _ => "the time",
        };
        cx.error(
            name.span(),
            format!(
                "`{name}` is {what} of the declaration: an output named like it would read as {what}; name what \
                 the output measures"
            ),
        );
        return false;
    }
    if let Some(method) = shadowed(&text) {
        let which = if method == text { format!("a method `{text}`") } else { format!("its method `{method}`") };
        let why = if INHERENT.contains(&method.as_str()) || OWN_INHERENT.contains(&method.as_str()) {
            format!("would clash with the system's own `{method}`")
        } else {
            format!(
                "would shadow the system's own `{method}` (an inherent method wins over a trait's, so `{method}(…)` \
                 would call the output)"
            )
        };
        cx.error(name.span(), format!("the output name `{name}` is taken: {which} {why}; choose another name"));
        return false;
    }
    let own = methods(&text);
    if let Some(m) = own.iter().find(|m| claimed.contains(*m)) {
        cx.error(
            name.span(),
            format!(
                "the output name `{name}` is taken: an earlier output already has a method `{m}`, and each output \
                 needs its own name (`{name}_jacobian` and `{name}_bias` are generated with it)"
            ),
        );
        return false;
    }
    claimed.extend(own);
    true
}

/// Derives every output; errors are recorded in `cx` at the output they concern.
pub(super) fn derive_outputs(
    pool: &mut Pool,
    n: usize,
    lowered: &[LoweredOutput<'_>],
    cx: &Ctxt,
) -> Option<Vec<Output>> {
    let mut outputs = Vec::with_capacity(lowered.len());
    let mut ok = true;
    for output in lowered {
        match derive_output(pool, n, output) {
            Ok(o) => outputs.push(o),
            Err(message) => {
                cx.error_spanned_by(spanning(output.expr), message);
                ok = false;
            }
        }
    }
    ok.then_some(outputs)
}

fn derive_output(pool: &mut Pool, n: usize, output: &LoweredOutput<'_>) -> Result<Output, String> {
    let value = &output.value.tensor;
    let shape = value.shape;
    let count = u16::try_from(n).unwrap_or(u16::MAX);
    let symbolic = |e: SymError| e.to_string();
    let velocity = output.value.deps.velocity.is_some()
        && value.entries.iter().any(|s| pool.depends_on_any(s, |v| matches!(v, Var::Vel(_))));
    let level = if velocity {
        Level::Velocity
    } else if shape == (Shape { rows: 3, cols: 3 }) {
        Level::Orientation
    } else {
        Level::Position
    };
    if level != Level::Orientation && shape.cols != 1 {
        return Err(format!(
            "an output is a scalar, a vector or a 3×3 orientation, and this one is {shape}: output its columns as \
             vectors"
        ));
    }
    let rate = |pool: &mut Pool, t: &Tensor| t.try_map(|e| pool.time_derivative(e, count)).map_err(symbolic);
    // The quantity whose Jacobian is taken with respect to the velocities: ẏ, ω or the output itself.
    let linear = match level {
        Level::Position => rate(pool, value)?,
        Level::Orientation => {
            let r_dot = rate(pool, value)?;
            geometry::apply(pool, Geometry::SpatialAngularVelocity, std::slice::from_ref(value), Some(&r_dot))
                .map_err(|e| e.to_string())?
        }
        Level::Velocity => value.clone(),
    };
    let mut jacobian = Vec::with_capacity(linear.entries.len() * n);
    for entry in &linear.entries {
        for k in 0..count {
            let d = pool.diff(entry, Var::Vel(k)).map_err(symbolic)?;
            if pool.depends_on_any(&d, |v| matches!(v, Var::Vel(_))) {
                return Err(format!(
                    "this output is not linear in the velocities (its derivative in `dot` of coordinate {k} still \
                     has velocities): an output is a function of the coordinates, or linear in their velocities"
                ));
            }
            jacobian.push(d);
        }
    }
    // The velocities are constants of `time_derivative`, so this is v̇ at q̈ = 0.
    let bias = rate(pool, &linear)?.entries;
    let time_varying = value.entries.iter().chain(&bias).any(|s| pool.depends_on(s, Var::Time));
    Ok(Output { name: output.name.clone(), level, value: value.clone(), jacobian, bias, time_varying })
}
