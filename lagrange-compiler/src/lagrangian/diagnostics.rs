//! The messages of `lagrangian!`'s derivation failures: each error of the mechanics, the forces and the
//! constraints rendered at the token that caused it, in one room.

use syn::Expr;

use super::check::Model;
use super::constraints::ConstraintError;
use super::forces::{ForceError, Source};
use super::lower::{LoweredList, LoweredSection};
use super::mechanics::PhysicsError;
use super::sections::Section;
use crate::ctxt::Ctxt;
use crate::front::depth::spanning;
use crate::front::lowered::Lowered;
use crate::front::scope::Scope;
use crate::symbolic::Pool;

pub(super) fn report_forces(
    model: &Model<'_>,
    e: &ForceError,
    forces: Option<&LoweredList<'_>>,
    power: Option<&LoweredSection<'_>>,
    cx: &Ctxt,
) {
    let power_expr = power.map(|p| spanning(p.2));
    match e {
        ForceError::PowerNotLinear => cx.error_spanned_by(
            power_expr,
            "the power must be linear in the velocities, P = Q(q, t, u)·q̇, since the generalized forces are \
             Q = ∂P/∂q̇; forces that depend on velocities belong in `forces`",
        ),
        ForceError::PowerStatic => cx.error_spanned_by(
            power_expr,
            "the power has a part without velocities, which does no virtual work: every term of P = Q·q̇ must \
             contain exactly one velocity",
        ),
        ForceError::NotAffine(source) => {
            let message = "the generalized forces must be affine in the inputs, Q = Q₀(q, q̇, t) + B(q, q̇, t) u: an \
                           input enters this expression non-linearly";
            match (source, forces, power_expr) {
                (Source::Entry(i), Some(l), _) => cx.error_spanned_by(spanning(l.entries[*i].0), message),
                (_, _, Some(p)) => cx.error_spanned_by(p, message),
                _ => cx.error(model.decl.name.span(), message),
            }
        }
        ForceError::UnusedInput(k) => {
            let u = &model.inputs[*k].name;
            cx.error(
                u.span(),
                format!(
                    "input `{u}` is never used: no generalized force depends on it; apply it in `forces` or `power`, \
                     such as `power: {u} * dot(x)`"
                ),
            );
        }
        ForceError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}

pub(super) fn report_constraints(
    model: &Model<'_>,
    e: &ConstraintError,
    holonomic: Option<&LoweredList<'_>>,
    pfaffian: Option<&LoweredList<'_>>,
    cx: &Ctxt,
) {
    let count = holonomic.map_or(0, |l| l.entries.len());
    let entry = |k: usize| -> Option<&Expr> {
        if k < count { holonomic.map(|l| l.entries[k].0) } else { pfaffian.map(|l| l.entries[k - count].0) }
    };
    let at = |k: usize, message: &str| match entry(k) {
        Some(expr) => cx.error_spanned_by(spanning(expr), message),
        None => cx.error(model.decl.name.span(), message),
    };
    match e {
        ConstraintError::NoCoordinate(k) => at(
            *k,
            "this constraint depends on no coordinate, so it does not restrict the motion: φ(q, t) = 0 must involve \
             the coordinates",
        ),
        ConstraintError::NoVelocity(k) => {
            at(*k, "this velocity constraint depends on no velocity: a condition on positions belongs in `constraints`")
        }
        ConstraintError::NotLinear(k) => {
            at(*k, "a velocity constraint must be linear in the velocities, A(q, t)·q̇ + b(q, t) = 0 (Pfaffian form)")
        }
        ConstraintError::TooMany { constraints } => {
            let n = model.coordinates.len();
            let keyword = holonomic.or(pfaffian).map_or_else(|| model.decl.name.span(), |l| l.keyword.span());
            cx.error(
                keyword,
                format!(
                    "{constraints} constraint{} on {n} coordinate{} leave{} no degree of freedom: declare fewer \
                     constraints than coordinates",
                    if *constraints == 1 { "" } else { "s" },
                    if n == 1 { "" } else { "s" },
                    if *constraints == 1 { "s" } else { "" },
                ),
            );
        }
        ConstraintError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}

pub(super) fn report_physics(
    model: &Model<'_>,
    pool: &Pool,
    scope: &Scope,
    kinetic: &(&syn::Ident, Section, &Expr, Lowered),
    e: &PhysicsError,
    cx: &Ctxt,
) {
    let (keyword, _, expr, _) = kinetic;
    match e {
        PhysicsError::KineticNotPolynomial | PhysicsError::KineticDegree(_) => {
            let what = match e {
                PhysicsError::KineticDegree(d) => format!("has a term of degree {d} in the velocities"),
                _ => "is not a polynomial in the velocities".to_owned(),
            };
            let message = format!(
                "the kinetic energy {what}: T must be a polynomial of degree at most 2 in the velocities, \
                 T = ½ q̇ᵀM(q)q̇ + a(q)·q̇ + T₀(q)"
            );
            match super::locate::locate_degree(pool, scope, expr) {
                Some(cause) => cx.error_spanned_by(spanning(cause), message),
                None => cx.error_spanned_by(spanning(expr), message),
            }
        }
        PhysicsError::NoQuadraticPart => cx.error(
            keyword.span(),
            "the kinetic energy has no part quadratic in the velocities, so the mass matrix is zero: \
             T must contain terms like `m / 2.0 * dot(x).powi(2)`",
        ),
        PhysicsError::NoKineticEnergy(i) => {
            let c = &model.coordinates[*i].name;
            // Most often a forgotten `dot`: point at the term that uses the position where a velocity was meant.
            match undotted_use(expr, *i, &c.to_string(), pool, scope) {
                Some(term) => cx.error(
                    term.span(),
                    format!(
                        "coordinate `{c}` has no kinetic energy: `kinetic` uses `{term}` here, a position, but no \
                         velocity `dot({c})`; did you mean `dot({term})`?"
                    ),
                ),
                None => cx.error(
                    c.span(),
                    format!(
                        "coordinate `{c}` has no kinetic energy: `dot({c})` does not appear in the quadratic part of \
                     `kinetic`, so the mass matrix is singular for every q"
                    ),
                ),
            }
        }
        PhysicsError::NonFinite(what) => {
            cx.error(model.decl.name.span(), format!("the derived {what} has a coefficient that is not finite"))
        }
        PhysicsError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}

/// The first name in `expr`, outside every `dot(..)`, that is the coordinate `coordinate` or a `let` depending on
/// it: where a velocity was most likely meant. The syntax is walked with an explicit stack.
fn undotted_use<'e>(
    expr: &'e Expr,
    index: usize,
    coordinate: &str,
    pool: &Pool,
    scope: &Scope,
) -> Option<&'e syn::Ident> {
    let var = crate::symbolic::Var::coord(index);
    let mut stack = vec![expr];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Path(p) => {
                let Some(ident) = p.path.get_ident() else { continue };
                let name = ident.to_string();
                let through_let = scope.lookup_let(&name).is_some_and(|l| {
                    l.velocity().is_none() && l.entries().iter().any(|s| pool.depends_on_any(s, |v| v == var))
                });
                if name == coordinate || through_let {
                    return Some(ident);
                }
            }
            Expr::Call(c) if matches!(&*c.func, Expr::Path(p) if p.path.is_ident("dot")) => {}
            Expr::Call(c) => stack.extend(c.args.iter().rev()),
            Expr::MethodCall(m) => {
                stack.extend(m.args.iter().rev());
                stack.push(&m.receiver);
            }
            Expr::Binary(b) => {
                stack.push(&b.right);
                stack.push(&b.left);
            }
            Expr::Unary(u) => stack.push(&u.expr),
            Expr::Paren(p) => stack.push(&p.expr),
            Expr::Group(g) => stack.push(&g.expr),
            _ => {}
        }
    }
    None
}

/// Reports a physics error of a declaration whose kinetic energy comes from its `bodies` only.
pub(super) fn report_body_physics(model: &Model<'_>, e: &PhysicsError, cx: &Ctxt) {
    match e {
        PhysicsError::NoKineticEnergy(i) => {
            let c = &model.coordinates[*i].name;
            cx.error(
                c.span(),
                format!(
                    "coordinate `{c}` has no kinetic energy: no body's position or rotation depends on it, so the \
                     mass matrix is singular for every q"
                ),
            );
        }
        PhysicsError::NoQuadraticPart => cx.error(
            model.decl.name.span(),
            "the bodies have no kinetic energy: their positions and rotations depend on no coordinate",
        ),
        other => cx.error(model.decl.name.span(), format!("the derivation of the bodies' energies failed: {other:?}")),
    }
}
