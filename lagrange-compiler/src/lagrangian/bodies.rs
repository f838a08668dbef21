//! Rigid bodies of `lagrangian!`: each `Body { mass, position, rotation, inertia }` lowered to its kinetic energy
//! ½ m |ṗ|² + ½ ωᵀ I ω and, with `gravity`, its potential energy −m g · p.
//!
//! Invariants: `position` is the centre of mass in the space frame; `rotation` maps body to space coordinates and
//! `inertia` is the tensor about the centre of mass in body axes, so ω is the body-frame angular velocity
//! (ω̂ = Rᵀ Ṙ); a body's fields depend on neither velocities nor inputs, and every error points at the field or the
//! body that causes it.

use syn::{Expr, ExprStruct, Member};

use crate::ctxt::Ctxt;
use crate::front::depth::spanning;
use crate::front::geometry::{self, Geometry};
use crate::front::lower::{Value, lower_value};
use crate::front::scope::Scope;
use crate::front::tensor::{Shape, ShapeError, Tensor};
use crate::symbolic::{Coeff, Pool, Series, SymError};

use super::validity::{self, Defaults, RuntimeChecks};

/// The fields of a body, for messages.
const FIELDS: &str = "`mass`, `position`, `rotation` and `inertia`";

/// A lowered rigid body.
pub(super) struct LoweredBody<'a> {
    /// The body's syntax, for messages.
    pub(super) expr: &'a Expr,
    /// Its mass.
    pub(super) mass: Series,
    /// The position of its centre of mass.
    pub(super) position: Tensor,
    /// Its kinetic energy, `None` when its expansion would be too large and the body takes the recursive path
    /// ([`super::kane`]).
    pub(super) kinetic: Option<Series>,
    /// What its validity leaves for run time.
    pub(super) checks: RuntimeChecks,
}

/// Lowers one entry of `bodies: [...]`; `None` after an error, recorded in `cx`.
pub(super) fn lower_body<'a>(
    pool: &mut Pool,
    scope: &Scope,
    defaults: Defaults<'_>,
    expr: &'a Expr,
    cx: &Ctxt,
) -> Option<LoweredBody<'a>> {
    let fields = body_fields(pool, scope, defaults, expr, true, cx)?;
    let n = scope.coordinate_count();
    let kinetic = if expansion_too_large(&fields, n) {
        None
    } else {
        match body_kinetic(pool, n, &fields) {
            Ok(kinetic) => Some(kinetic),
            Err(BodyError::TooLarge) => None,
            Err(BodyError::Other(e)) => {
                cx.error_spanned_by(spanning(expr), e);
                return None;
            }
        }
    };
    let rotation = fields.rotation.as_ref().map(|((r, _), (i, _))| (r, i));
    let checks = RuntimeChecks::of(pool, &fields.mass.0, rotation);
    Some(LoweredBody { expr, mass: fields.mass.0, position: fields.position, kinetic, checks })
}

/// The fields of one entry of `bodies: [...]` lowered and judged physically valid, the rotation only when
/// `rotation_checked` (the recursive path judges it numerically, as its entries are placeholders); `None` after an
/// error, recorded in `cx`.
pub(super) fn body_fields<'a>(
    pool: &mut Pool,
    scope: &Scope,
    defaults: Defaults<'_>,
    expr: &'a Expr,
    rotation_checked: bool,
    cx: &Ctxt,
) -> Option<Fields<'a>> {
    let Expr::Struct(body) = expr else {
        cx.error_spanned_by(
            spanning(expr),
            "a body is written `Body { mass: m, position: p, rotation: R, inertia: I }`, with `rotation` and \
             `inertia` optional for a point mass",
        );
        return None;
    };
    if !body.path.is_ident("Body") {
        cx.error_spanned_by(&body.path, "a body is written `Body { mass: ..., position: ... }`");
        return None;
    }
    if let Some(rest) = &body.rest {
        cx.error_spanned_by(rest, "a body has no `..` rest: write each of its fields");
        return None;
    }
    let fields = Fields::lower(pool, scope, body, cx)?;
    fields.valid(pool, defaults, rotation_checked, cx).then_some(fields)
}

/// A lowered field with its expression, for messages.
type Field<'a> = (Tensor, &'a Expr);

/// The lowered fields of a body, each with its expression for messages.
pub(super) struct Fields<'a> {
    /// The mass.
    pub(super) mass: (Series, &'a Expr),
    /// The position of the centre of mass.
    pub(super) position: Tensor,
    /// The rotation and the inertia.
    pub(super) rotation: Option<(Field<'a>, Field<'a>)>,
}

impl<'a> Fields<'a> {
    /// Lowers the fields of `body`, every error recorded at its field; `None` after an error.
    fn lower(pool: &mut Pool, scope: &Scope, body: &'a ExprStruct, cx: &Ctxt) -> Option<Fields<'a>> {
        let (mut mass, mut position, mut rotation, mut inertia) = (None, None, None, None);
        // The fields written, lowered or not, so that a field that failed is not reported missing too.
        let mut written = Vec::new();
        let mut ok = true;
        for field in &body.fields {
            let Member::Named(name) = &field.member else {
                cx.error_spanned_by(&field.member, format!("a body's fields are {FIELDS}"));
                ok = false;
                continue;
            };
            let (slot, shape) = match name.to_string().as_str() {
                "mass" => (&mut mass, None),
                "position" => (&mut position, None),
                "rotation" => (&mut rotation, Some(Shape { rows: 3, cols: 3 })),
                "inertia" => (&mut inertia, Some(Shape { rows: 3, cols: 3 })),
                other => {
                    let hint = crate::ctxt::closest(other, ["mass", "position", "rotation", "inertia"])
                        .map(|b| format!("; did you mean `{b}`?"))
                        .unwrap_or_default();
                    cx.error(name.span(), format!("unknown field `{other}` of a body{hint} (its fields are {FIELDS})"));
                    ok = false;
                    continue;
                }
            };
            written.push(name.to_string());
            let Some(value) = lower_value(pool, scope, &field.expr, cx) else {
                ok = false;
                continue;
            };
            ok &= depends_on_positions_only(name, &value, cx);
            let shape_ok = match (name.to_string().as_str(), shape) {
                ("mass", _) => value.tensor.shape.is_scalar(),
                ("position", _) => value.tensor.shape.vector_len().is_some(),
                (_, Some(s)) => value.tensor.shape == s,
                _ => true,
            };
            if !shape_ok {
                let expected = match name.to_string().as_str() {
                    "mass" => "a scalar",
                    "position" => "a vector such as `[x, y, z]`",
                    _ => "a 3×3 matrix",
                };
                cx.error_spanned_by(
                    spanning(&field.expr),
                    format!("a body's `{name}` is {expected}, found {}", value.tensor.shape),
                );
                ok = false;
                continue;
            }
            *slot = Some((value.tensor, &field.expr));
        }
        let missing: Vec<&str> = [("mass", mass.is_none()), ("position", position.is_none())]
            .into_iter()
            .filter_map(|(f, m)| m.then_some(f))
            .collect();
        if ok && !missing.is_empty() {
            cx.error_spanned_by(
                &body.path,
                format!("this body has no `{}`: add `{}: ...`", missing.join("` and no `"), missing[0]),
            );
            return None;
        }
        let has = |f: &str| written.iter().any(|w| w == f);
        let rotation = match (rotation, inertia) {
            (Some(r), Some(i)) => Some((r, i)),
            (None, None) => None,
            // The other field was written and failed, with its own error.
            _ if has("rotation") && has("inertia") => return None,
            (r, _) => {
                let (has, lacks) = if r.is_some() { ("a rotation", "inertia") } else { ("an inertia", "rotation") };
                cx.error_spanned_by(
                    &body.path,
                    format!("this body has {has} but no `{lacks}`: a rotating body needs both, a point mass neither"),
                );
                return None;
            }
        };
        if !ok {
            return None;
        }
        let (mut mass, mass_expr) = mass?;
        let mass = (mass.entries.pop()?, mass_expr);
        Some(Fields { mass, position: position?.0, rotation })
    }

    /// Whether the constant mass, inertia and (when `rotation_checked`) rotation are physically valid
    /// ([`super::validity`]); every field is judged, and each error is recorded at its field.
    fn valid(&self, pool: &mut Pool, defaults: Defaults<'_>, rotation_checked: bool, cx: &Ctxt) -> bool {
        let mut ok = validity::check_mass(pool, &self.mass.0, self.mass.1, defaults, cx);
        if let Some(((rotation, r_expr), (inertia, i_expr))) = &self.rotation {
            if rotation_checked {
                ok &= validity::check_rotation(pool, rotation, r_expr, defaults, cx);
            }
            ok &= validity::check_inertia(pool, inertia, i_expr, defaults, cx);
        }
        ok
    }
}

/// Reports a field that depends on a velocity or an input, which a body's pose and inertia cannot.
fn depends_on_positions_only(name: &syn::Ident, value: &Value, cx: &Ctxt) -> bool {
    let through =
        |w: &crate::front::lowered::Witness| w.via.as_ref().map(|l| format!(", but `{l}` does")).unwrap_or_default();
    if let Some(w) = &value.deps.velocity {
        cx.error(
            w.span,
            format!(
                "a body's `{name}` must not depend on velocities{}: the pose is a function of the coordinates, and \
                 the body's velocities are derived from it",
                through(w)
            ),
        );
        return false;
    }
    if let Some(w) = &value.deps.input {
        cx.error(
            w.span,
            format!(
                "a body's `{name}` must not depend on an input{}: inputs act through `forces` and `power`",
                through(w)
            ),
        );
        return false;
    }
    true
}

/// The largest estimated number of terms of a body's kinetic energy that is still expanded: beyond it (the
/// products of ṗ·ṗ and ωᵀ I ω of entries this long), the body takes the recursive path ([`super::kane`]) without
/// trying, as the attempt alone would take seconds.
const MAX_ESTIMATED_TERMS: usize = 4 * crate::symbolic::MAX_TERMS;

/// Whether a cheap estimate says the body's kinetic energy would be too large to expand: the square of the
/// longest entry of its position or rotation times the number of coordinates (each entry's time derivative has
/// up to that many times its terms).
fn expansion_too_large(fields: &Fields<'_>, n: u16) -> bool {
    let longest = |t: &Tensor| t.entries.iter().map(Series::len).max().unwrap_or(0);
    let mut worst = longest(&fields.position);
    if let Some(((r, _), _)) = &fields.rotation {
        worst = worst.max(longest(r));
    }
    too_large_to_expand(worst, n)
}

/// Whether a body whose longest position or rotation entry has `longest` terms, in `n` coordinates, has a kinetic
/// energy too large to expand: (`longest` · n)² beyond [`MAX_ESTIMATED_TERMS`].
pub(super) fn too_large_to_expand(longest: usize, n: u16) -> bool {
    let rate = longest.saturating_mul(usize::from(n).max(1));
    rate.saturating_mul(rate) > MAX_ESTIMATED_TERMS
}

/// Why a body's kinetic energy could not be formed.
enum BodyError {
    /// Beyond the symbolic engine's size limit: the body takes the recursive path.
    TooLarge,
    /// Any other failure, with its message.
    Other(String),
}

/// ½ m ṗ·ṗ + ½ ωᵀ I ω with ω̂ = Rᵀ Ṙ.
fn body_kinetic(pool: &mut Pool, n: u16, fields: &Fields) -> Result<Series, BodyError> {
    body_energy(pool, n, fields).map_err(|e| match e {
        ShapeError::Symbolic(SymError::TooLarge) => BodyError::TooLarge,
        e => BodyError::Other(e.to_string()),
    })
}

/// [`body_kinetic`] with the error as it came.
fn body_energy(pool: &mut Pool, n: u16, fields: &Fields) -> Result<Series, ShapeError> {
    let half = Coeff::ratio(1, 2).unwrap_or_else(|| Coeff::float(0.5));
    let velocity = fields.position.try_map(|e| pool.time_derivative(e, n))?;
    let speed2 = velocity.norm_squared(pool)?;
    let translation = pool.mul(&fields.mass.0, &speed2)?;
    let mut kinetic = pool.scale(&translation, half);
    if let Some(((r, _), (inertia, _))) = &fields.rotation {
        let rate = r.try_map(|e| pool.time_derivative(e, n))?;
        let omega = geometry::apply(pool, Geometry::BodyAngularVelocity, std::slice::from_ref(r), Some(&rate))?;
        let spin = inertia.mul(pool, &omega)?;
        let rotational = omega.dot(pool, &spin)?;
        kinetic = pool.add(&kinetic, &pool.scale(&rotational, half));
    }
    Ok(kinetic)
}

/// The potential energy of the bodies in gravity: −Σ m g · p.
///
/// # Errors
/// The body whose position's length differs from the gravity's, with the message; a symbolic failure.
pub(super) fn gravity_potential(
    pool: &mut Pool,
    bodies: &[LoweredBody<'_>],
    gravity: &Tensor,
) -> Result<Series, (Option<usize>, String)> {
    let mut parts = Vec::with_capacity(bodies.len());
    for (k, body) in bodies.iter().enumerate() {
        let work = gravity.dot(pool, &body.position).map_err(|_| {
            (
                Some(k),
                format!(
                    "this body's position is {}, and `gravity` is {}: both must have the same length",
                    body.position.shape, gravity.shape
                ),
            )
        })?;
        let weight = pool.mul(&body.mass, &work).map_err(|e: SymError| (Some(k), e.to_string()))?;
        parts.push(pool.neg(&weight));
    }
    Ok(pool.sum(&parts))
}
