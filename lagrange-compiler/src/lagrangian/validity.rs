//! The physical validity of a rigid body's constants, judged at compile time: a positive mass, a symmetric inertia
//! tensor that is positive definite and whose principal moments satisfy the triangle inequality, and a rotation that
//! is orthogonal with determinant one.
//!
//! Invariants: symmetry is judged symbolically, for any inertia; the numeric tests judge a quantity that depends on
//! constants and parameters only, at the parameters' defaults (a parameter without a default leaves it unjudged);
//! a rotation whose RᵀR depends on the coordinates is judged only when RᵀR is a multiple of the identity (a
//! quaternion rotation, orthogonal on its constraint, passes); each error points at the field it concerns. What
//! depends on parameters is also left for run time ([`RuntimeChecks`]), where the generated `validate()` judges it
//! with the parameters' values.

use syn::Expr;

use crate::ctxt::Ctxt;
use crate::front::depth::spanning;
use crate::front::tensor::Tensor;
use crate::symbolic::{Pool, Series, Var};

/// The relative tolerance of the numeric tests: rounding of the folded constants, not physics.
const TOLERANCE: f64 = 1e-12;

/// The parameters' defaults, `None` for a parameter without one.
pub(super) type Defaults<'a> = &'a [Option<f64>];

/// The value of a series that depends on constants and parameters only, at the parameters' defaults, and whether
/// it depends on a parameter; `None` when it depends on anything else or on a parameter without a default.
fn value_at_defaults(pool: &Pool, s: &Series, defaults: Defaults<'_>) -> Option<(f64, bool)> {
    if pool.depends_on_any(s, |v| !matches!(v, Var::Param(_))) {
        return None;
    }
    let known = |v: Var| match v {
        Var::Param(k) => defaults.get(usize::from(k)).copied().flatten(),
        _ => None,
    };
    if pool.depends_on_any(s, |v| known(v).is_none()) {
        return None;
    }
    let value = pool.eval(s, &|v| known(v).unwrap_or(f64::NAN));
    Some((value, pool.depends_on_any(s, |v| matches!(v, Var::Param(_)))))
}

/// The suffix of a message about a value computed from parameters.
fn at_defaults(parametric: bool) -> &'static str {
    if parametric { " at the parameters' defaults" } else { "" }
}

/// Reports a negative mass at the field.
pub(super) fn check_mass(pool: &Pool, mass: &Series, expr: &Expr, defaults: Defaults<'_>, cx: &Ctxt) -> bool {
    match value_at_defaults(pool, mass, defaults) {
        Some((m, parametric)) if m < 0.0 => {
            cx.error_spanned_by(
                spanning(expr),
                format!(
                    "a body's `mass` is negative ({m}){}: a mass is positive, and a negative one makes the kinetic \
                     energy negative",
                    at_defaults(parametric)
                ),
            );
            false
        }
        _ => true,
    }
}

/// Reports an inertia tensor that is not symmetric, not positive definite, has a zero principal moment or principal
/// moments that violate the triangle inequality.
pub(super) fn check_inertia(pool: &Pool, inertia: &Tensor, expr: &Expr, defaults: Defaults<'_>, cx: &Ctxt) -> bool {
    for (i, j) in [(0, 1), (0, 2), (1, 2)] {
        if inertia.at(i, j) != inertia.at(j, i) {
            cx.error_spanned_by(
                spanning(expr),
                format!(
                    "a body's `inertia` is not symmetric: its entries [({i}, {j})] and [({j}, {i})] differ, and an \
                     inertia tensor is symmetric; write each product of inertia once, as \
                     `inertia(ixx, ixy, ixz, iyy, iyz, izz)` does"
                ),
            );
            return false;
        }
    }
    let mut m = [[0.0; 3]; 3];
    let mut parametric = false;
    for (i, row) in m.iter_mut().enumerate() {
        for (j, entry) in row.iter_mut().enumerate() {
            let Some((v, p)) = value_at_defaults(pool, inertia.at(i, j), defaults) else { return true };
            *entry = v;
            parametric |= p;
        }
    }
    let at = at_defaults(parametric);
    let (moments, axes) = principal_moments(m);
    let scale = moments.iter().fold(0.0_f64, |a, l| a.max(l.abs())).max(f64::MIN_POSITIVE);
    // Moments within rounding of zero are shown as zero.
    let show = |l: f64| if l.abs() <= TOLERANCE * scale { "0".to_owned() } else { round(l) };
    let shown = format!("{}, {} and {}", show(moments[0]), show(moments[1]), show(moments[2]));
    let message = if moments.iter().any(|l| l.is_nan()) {
        Some(format!("a body's `inertia` is not a number{at}"))
    } else if moments[0] < -TOLERANCE * scale {
        Some(format!(
            "a body's `inertia` is not positive definite{at}: its principal moments are {shown}, and a moment of \
             inertia is positive"
        ))
    } else if moments[0] <= TOLERANCE * scale {
        Some(format!(
            "a body's `inertia` has a zero principal moment{at}, about {}: a body with no inertia about an axis \
             cannot turn about it (its mass matrix is singular); give it a small moment, or make it a point mass \
             without `rotation` and `inertia`",
            axis_name(axes[0])
        ))
    } else if moments[2] > moments[0] + moments[1] + TOLERANCE * scale {
        Some(format!(
            "a body's `inertia` violates the triangle inequality{at}: its principal moments are {shown}, and no mass \
             distribution has one moment larger than the sum of the other two ({} > {} + {})",
            show(moments[2]),
            show(moments[0]),
            show(moments[1])
        ))
    } else {
        None
    };
    if let Some(message) = message {
        cx.error_spanned_by(spanning(expr), message);
        return false;
    }
    true
}

/// Reports a rotation that is not orthogonal or is a reflection.
pub(super) fn check_rotation(
    pool: &mut Pool,
    rotation: &Tensor,
    expr: &Expr,
    defaults: Defaults<'_>,
    cx: &Ctxt,
) -> bool {
    let Ok(gram) = rotation.transpose().mul(pool, rotation) else { return true };
    let identity = (0..3).all(|i| {
        (0..3).all(|j| {
            let e = gram.at(i, j);
            if i == j { e.as_constant().is_some_and(|c| c.to_f64() == 1.0) } else { e.is_zero() }
        })
    });
    if identity {
        return check_determinant(pool, rotation, expr, defaults, cx);
    }
    let scalar = (0..3).all(|i| (0..3).all(|j| i == j || gram.at(i, j).is_zero()))
        && gram.at(0, 0) == gram.at(1, 1)
        && gram.at(1, 1) == gram.at(2, 2);
    if scalar {
        // RᵀR = c I: a scaled rotation when c is a constant, a rotation on its constraint when it varies.
        let Some((c, parametric)) = value_at_defaults(pool, gram.at(0, 0), defaults) else { return true };
        if (c - 1.0).abs() <= TOLERANCE {
            return true;
        }
        cx.error_spanned_by(
            spanning(expr),
            format!(
                "a body's `rotation` is not orthogonal{}: RᵀR is {} times the identity, which would scale the \
                 angular velocity by {} and the rotational energy by {}; a rotation has RᵀR = I, so drop the factor",
                at_defaults(parametric),
                round(c),
                round(c),
                round(c * c)
            ),
        );
        return false;
    }
    let mut worst: Option<(usize, usize, f64)> = None;
    let mut parametric = false;
    for i in 0..3 {
        for j in 0..3 {
            let Some((v, p)) = value_at_defaults(pool, gram.at(i, j), defaults) else { return true };
            parametric |= p;
            let deviation = (v - if i == j { 1.0 } else { 0.0 }).abs();
            if deviation > TOLERANCE && worst.is_none_or(|(_, _, w)| deviation > w) {
                worst = Some((i, j, v));
            }
        }
    }
    let Some((i, j, v)) = worst else { return true };
    let want = if i == j { 1 } else { 0 };
    cx.error_spanned_by(
        spanning(expr),
        format!(
            "a body's `rotation` is not orthogonal{}: (RᵀR)[({i}, {j})] is {}, where a rotation has {want}; build it \
             from `rot_x`, `rot_y`, `rot_z` or `axis_angle` with a unit axis",
            at_defaults(parametric),
            round(v)
        ),
    );
    false
}

/// Reports an orthogonal rotation whose determinant is −1, a reflection, when the determinant is a constant.
fn check_determinant(pool: &mut Pool, r: &Tensor, expr: &Expr, defaults: Defaults<'_>, cx: &Ctxt) -> bool {
    let Some(det) = determinant(pool, r) else { return true };
    let Some((d, parametric)) = value_at_defaults(pool, &det, defaults) else { return true };
    if d > 0.0 {
        return true;
    }
    cx.error_spanned_by(
        spanning(expr),
        format!(
            "a body's `rotation` is a reflection{}: its determinant is {}, and a rotation's is 1; flip the sign of \
             one axis",
            at_defaults(parametric),
            round(d)
        ),
    );
    false
}

/// The determinant of a 3×3 matrix by cofactors; `None` when the arithmetic fails.
fn determinant(pool: &mut Pool, r: &Tensor) -> Option<Series> {
    let mut terms = Vec::with_capacity(3);
    for (j, (a, b)) in [(1, 2), (2, 0), (0, 1)].into_iter().enumerate() {
        let first = pool.mul(r.at(1, a), r.at(2, b)).ok()?;
        let second = pool.mul(r.at(1, b), r.at(2, a)).ok()?;
        let minor = pool.add(&first, &pool.neg(&second));
        terms.push(pool.mul(r.at(0, j), &minor).ok()?);
    }
    Some(pool.sum(&terms))
}

/// What a body's validity leaves for run time: each quantity that depends on parameters and on nothing else, for
/// the generated `validate()` to judge with the parameters' values (the compile-time checks judge it only at the
/// defaults, and not at all for a parameter without one). `None` for a constant, which the compile-time check
/// judged whole, and for a quantity of the coordinates, which no check judges.
#[derive(Clone, Debug, Default)]
pub(crate) struct RuntimeChecks {
    /// The mass.
    pub(crate) mass: Option<Series>,
    /// RᵀR of the rotation, row-major, when it is not the identity already.
    pub(crate) gram: Option<Vec<Series>>,
    /// The determinant of the rotation.
    pub(crate) determinant: Option<Series>,
    /// The inertia tensor, row-major.
    pub(crate) inertia: Option<Vec<Series>>,
}

impl RuntimeChecks {
    /// The quantities a body's mass, rotation and inertia leave for run time.
    pub(crate) fn of(pool: &mut Pool, mass: &Series, rotation: Option<(&Tensor, &Tensor)>) -> RuntimeChecks {
        let mut checks = RuntimeChecks {
            mass: parametric(pool, std::slice::from_ref(mass)).then(|| mass.clone()),
            ..RuntimeChecks::default()
        };
        let Some((rotation, inertia)) = rotation else { return checks };
        if let Ok(gram) = rotation.transpose().mul(pool, rotation) {
            let identity = (0..3).all(|i| {
                (0..3).all(|j| {
                    let e = gram.at(i, j);
                    if i == j { e.as_constant().is_some_and(|c| c.to_f64() == 1.0) } else { e.is_zero() }
                })
            });
            checks.gram = (!identity && parametric(pool, &gram.entries)).then(|| gram.entries.clone());
        }
        checks.determinant = determinant(pool, rotation).filter(|d| parametric(pool, std::slice::from_ref(d)));
        checks.inertia = parametric(pool, &inertia.entries).then(|| inertia.entries.clone());
        checks
    }

    /// Whether nothing is left for run time.
    pub(crate) fn is_empty(&self) -> bool {
        self.mass.is_none() && self.gram.is_none() && self.determinant.is_none() && self.inertia.is_none()
    }
}

/// Whether these series depend on parameters and on nothing else: constants and parameters only, one parameter at
/// least.
fn parametric(pool: &Pool, entries: &[Series]) -> bool {
    entries.iter().all(|s| !pool.depends_on_any(s, |v| !matches!(v, Var::Param(_))))
        && entries.iter().any(|s| pool.depends_on_any(s, |v| matches!(v, Var::Param(_))))
}

/// A value for a message: rounded to nine significant digits, so that the folding's rounding does not show.
fn round(v: f64) -> String {
    let text = format!("{v:.9e}");
    text.parse::<f64>().map_or(text, |r| format!("{r}"))
}

/// "the z axis" for a coordinate axis, the direction otherwise.
fn axis_name(axis: [f64; 3]) -> String {
    for (k, name) in ["x", "y", "z"].iter().enumerate() {
        if (axis[k].abs() - 1.0).abs() < 1e-9 {
            return format!("the body's {name} axis");
        }
    }
    format!("the body-frame direction [{}, {}, {}]", round(axis[0]), round(axis[1]), round(axis[2]))
}

/// The eigenvalues of a symmetric 3×3 matrix in ascending order, with their unit eigenvectors, by cyclic Jacobi
/// rotations (each zeroes one off-diagonal entry; a few sweeps reach rounding).
fn principal_moments(mut a: [[f64; 3]; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
    let mut v = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    for _ in 0..50 {
        let off = a[0][1].abs() + a[0][2].abs() + a[1][2].abs();
        if off <= f64::EPSILON * (a[0][0].abs() + a[1][1].abs() + a[2][2].abs()) || off == 0.0 {
            break;
        }
        for (p, q) in [(0, 1), (0, 2), (1, 2)] {
            if a[p][q] == 0.0 {
                continue;
            }
            let theta = (a[q][q] - a[p][p]) / (2.0 * a[p][q]);
            let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
            let t = if theta == 0.0 { 1.0 } else { t };
            let c = 1.0 / (t * t + 1.0).sqrt();
            let s = t * c;
            // A ← Jᵀ A J with J the rotation in the (p, q) plane.
            for k in 0..3 {
                let (akp, akq) = (a[k][p], a[k][q]);
                a[k][p] = c * akp - s * akq;
                a[k][q] = s * akp + c * akq;
            }
            for k in 0..3 {
                let (apk, aqk) = (a[p][k], a[q][k]);
                a[p][k] = c * apk - s * aqk;
                a[q][k] = s * apk + c * aqk;
            }
            for row in &mut v {
                let (vp, vq) = (row[p], row[q]);
                row[p] = c * vp - s * vq;
                row[q] = s * vp + c * vq;
            }
        }
    }
    let mut order = [0, 1, 2];
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let values = order.map(|k| a[k][k]);
    let vectors = order.map(|k| [v[0][k], v[1][k], v[2][k]]);
    (values, vectors)
}

#[cfg(test)]
mod tests {
    use super::principal_moments;

    #[test]
    fn principal_moments_of_known_tensors() {
        // A rotated diagonal tensor: the eigenvalues of R D Rᵀ are D's, computed independently here.
        let (c, s) = (0.6_f64, 0.8_f64);
        let d = [1.0, 2.0, 5.0];
        let r = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]];
        let mut m = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                m[i][j] = (0..3).map(|k| r[i][k] * d[k] * r[j][k]).sum();
            }
        }
        let (values, vectors) = principal_moments(m);
        for k in 0..3 {
            assert!((values[k] - d[k]).abs() < 1e-12, "{values:?}");
        }
        // The smallest moment's axis is R's first column, up to sign.
        assert!((vectors[0][0].abs() - c).abs() < 1e-12 && (vectors[0][1].abs() - s).abs() < 1e-12);
        // [[2, 1, 0], [1, 2, 0], [0, 0, 3]] has eigenvalues 1, 3, 3.
        let (values, _) = principal_moments([[2.0, 1.0, 0.0], [1.0, 2.0, 0.0], [0.0, 0.0, 3.0]]);
        assert!((values[0] - 1.0).abs() < 1e-12 && (values[1] - 3.0).abs() < 1e-12 && (values[2] - 3.0).abs() < 1e-12);
    }
}
