//! A kinematic tree written directly in Rust syntax, for robots that have no description file:
//!
//! ```text
//! links: [
//!     Link { name: base },
//!     Link { name: upper, mass: 2.0, center: [0.0, 0.0, 0.1], inertia: inertia(0.03, 0.0, 0.0, 0.04, 0.0, 0.02) },
//! ],
//! joints: [
//!     Joint { name: shoulder, kind: revolute, parent: base, child: upper, origin: [0.0, 0.0, 0.3],
//!             axis: [0.0, 0.0, 1.0], damping: 0.1, lower: -2.9, upper: 2.9, effort: 87.0, velocity: 2.0 },
//! ],
//! ```
//!
//! Invariants: the fields mean what URDF's elements of the same names mean (`origin` and `rpy` of the joint frame
//! in the parent link, `center` and `axes` (roll-pitch-yaw) of the inertial, `inertia` about the centre of mass in
//! those axes), so a tree written here and the same tree in a file give the same [`Tree`]; every field is a number
//! literal, a vector of three, `inertia(ixx, ixy, ixz, iyy, iyz, izz)` or `diag(a, b, c)`, and every error points at
//! the token at fault.

use syn::{Expr, ExprStruct, Member};

use super::tree::{Inertial, Joint, JointKind, Limits, Link, Pose};
use crate::ctxt::Ctxt;
use crate::front::depth::spanning;

/// The fields of a link, for messages.
const LINK_FIELDS: &str = "`name`, `mass`, `center`, `axes` and `inertia`";
/// The fields of a joint, for messages.
const JOINT_FIELDS: &str =
    "`name`, `kind`, `parent`, `child`, `origin`, `rpy`, `axis`, `damping`, `lower`, `upper`, `effort`, `velocity`";

/// Reads `links: [...]`; errors are recorded in `cx`.
pub(super) fn links(exprs: &[Expr], cx: &Ctxt) -> Vec<Link> {
    exprs.iter().filter_map(|e| link(e, cx)).collect()
}

/// Reads `joints: [...]`; errors are recorded in `cx`.
pub(super) fn joints(exprs: &[Expr], cx: &Ctxt) -> Vec<Joint> {
    exprs.iter().filter_map(|e| joint(e, cx)).collect()
}

fn fields<'e>(expr: &'e Expr, what: &str, cx: &Ctxt) -> Option<&'e ExprStruct> {
    match expr {
        Expr::Struct(s) if s.path.is_ident(what) && s.rest.is_none() => Some(s),
        _ => {
            let example = if what == "Link" {
                "Link { name: upper, mass: 1.0, ... }"
            } else {
                "Joint { name: j1, kind: revolute, parent: base, child: upper, ... }"
            };
            cx.error_spanned_by(spanning(expr), format!("expected `{example}`"));
            None
        }
    }
}

fn link(expr: &Expr, cx: &Ctxt) -> Option<Link> {
    let s = fields(expr, "Link", cx)?;
    let (mut name, mut mass, mut center, mut axes, mut inertia) = (None, None, [0.0; 3], [0.0; 3], None);
    let mut ok = true;
    // The fields written, valid or not: a field whose value was wrong has its own error, not a "missing" one.
    let mut written: Vec<String> = Vec::new();
    for f in &s.fields {
        let Member::Named(key) = &f.member else { continue };
        let value = &f.expr;
        written.push(key.to_string());
        ok &= match key.to_string().as_str() {
            "name" => ident(value, cx).map(|n| name = Some(n)).is_some(),
            "mass" => number(value, cx).map(|m| mass = Some(m)).is_some(),
            "center" => vector(value, cx).map(|v| center = v).is_some(),
            "axes" => vector(value, cx).map(|v| axes = v).is_some(),
            "inertia" => tensor(value, cx).map(|i| inertia = Some(i)).is_some(),
            other => {
                cx.error(key.span(), format!("unknown field `{other}` of a link (its fields are {LINK_FIELDS})"));
                false
            }
        };
    }
    let Some(name) = name else {
        cx.error_spanned_by(&s.path, "this link has no `name`");
        return None;
    };
    let inertial = match (mass, inertia) {
        (Some(mass), inertia) => {
            if mass < 0.0 {
                cx.error_spanned_by(&s.path, format!("link `{name}` has a negative mass {mass}"));
                return None;
            }
            Some(Inertial { mass, origin: Pose { xyz: center, rpy: axes }, inertia: inertia.unwrap_or([0.0; 6]) })
        }
        // A `mass` written with a wrong value has its own error.
        (None, Some(_)) if written.iter().any(|w| w == "mass") => return None,
        (None, Some(_)) => {
            cx.error_spanned_by(&s.path, format!("link `{name}` has an inertia but no `mass`"));
            return None;
        }
        (None, None) => None,
    };
    ok.then_some(Link { name, line: 0, inertial })
}

fn joint(expr: &Expr, cx: &Ctxt) -> Option<Joint> {
    let s = fields(expr, "Joint", cx)?;
    let (mut name, mut kind, mut parent, mut child) = (None, None, None, None);
    let (mut origin, mut axis, mut limits, mut damping) = (Pose::default(), [1.0, 0.0, 0.0], Limits::default(), 0.0);
    let mut ok = true;
    // The fields written, valid or not: a field whose value was wrong has its own error, not a "missing" one.
    let mut written: Vec<String> = Vec::new();
    for f in &s.fields {
        let Member::Named(key) = &f.member else { continue };
        let value = &f.expr;
        written.push(key.to_string());
        ok &= match key.to_string().as_str() {
            "name" => ident(value, cx).map(|n| name = Some(n)).is_some(),
            "parent" => ident(value, cx).map(|n| parent = Some(n)).is_some(),
            "child" => ident(value, cx).map(|n| child = Some(n)).is_some(),
            "kind" => {
                let k = match ident(value, cx).as_deref() {
                    Some("revolute") => Some(JointKind::Revolute),
                    Some("continuous") => Some(JointKind::Continuous),
                    Some("prismatic") => Some(JointKind::Prismatic),
                    Some("fixed") => Some(JointKind::Fixed),
                    Some(_) => {
                        cx.error_spanned_by(
                            value,
                            "a joint's `kind` is `revolute`, `continuous`, `prismatic` or `fixed`",
                        );
                        None
                    }
                    None => None,
                };
                kind = kind.or(k);
                k.is_some()
            }
            "origin" => vector(value, cx).map(|v| origin.xyz = v).is_some(),
            "rpy" => vector(value, cx).map(|v| origin.rpy = v).is_some(),
            "axis" => vector(value, cx).map(|v| axis = v).is_some(),
            "damping" => number(value, cx).map(|d| damping = d).is_some(),
            "lower" => number(value, cx).map(|v| limits.lower = Some(v)).is_some(),
            "upper" => number(value, cx).map(|v| limits.upper = Some(v)).is_some(),
            "effort" => number(value, cx).map(|v| limits.effort = Some(v)).is_some(),
            "velocity" => number(value, cx).map(|v| limits.velocity = Some(v)).is_some(),
            other => {
                cx.error(key.span(), format!("unknown field `{other}` of a joint (its fields are {JOINT_FIELDS})"));
                false
            }
        };
    }
    let missing: Vec<&str> =
        ["name", "kind", "parent", "child"].into_iter().filter(|f| !written.iter().any(|w| w == f)).collect();
    if !missing.is_empty() {
        cx.error_spanned_by(&s.path, format!("this joint has no `{}`", missing.join("`, no `")));
        return None;
    }
    let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    if norm < 1e-12 {
        cx.error_spanned_by(&s.path, "this joint's `axis` is zero");
        return None;
    }
    if damping < 0.0 {
        cx.error_spanned_by(&s.path, format!("this joint's damping {damping} is negative"));
        return None;
    }
    let (name, kind, parent, child) = (name?, kind?, parent?, child?);
    ok.then(|| Joint {
        name,
        line: 0,
        kind,
        parent,
        child,
        origin,
        axis: axis.map(|a| a / norm),
        limits,
        damping,
        friction: 0.0,
    })
}

fn ident(e: &Expr, cx: &Ctxt) -> Option<String> {
    match e {
        Expr::Path(p) if p.qself.is_none() => {
            if let Some(i) = p.path.get_ident() {
                return Some(i.to_string());
            }
        }
        Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => return Some(s.value()),
        _ => {}
    }
    cx.error_spanned_by(spanning(e), "expected a name, such as `upper` or `\"upper\"`");
    None
}

/// A number literal, optionally negated, read as Rust reads it.
fn number(e: &Expr, cx: &Ctxt) -> Option<f64> {
    let value = match e {
        Expr::Lit(syn::ExprLit { lit: syn::Lit::Float(f), .. }) => f.base10_digits().parse::<f64>().ok(),
        Expr::Lit(syn::ExprLit { lit: syn::Lit::Int(i), .. }) => i.base10_digits().parse::<f64>().ok(),
        Expr::Unary(syn::ExprUnary { op: syn::UnOp::Neg(_), expr, .. }) => {
            return number(expr, cx).map(|v| -v);
        }
        _ => None,
    };
    match value {
        Some(v) if v.is_finite() => Some(v),
        _ => {
            cx.error_spanned_by(spanning(e), "expected a number literal such as `0.5`");
            None
        }
    }
}

fn vector(e: &Expr, cx: &Ctxt) -> Option<[f64; 3]> {
    let Expr::Array(a) = e else {
        cx.error_spanned_by(spanning(e), "expected three numbers, such as `[0.0, 0.0, 0.1]`");
        return None;
    };
    let values: Vec<f64> = a.elems.iter().map(|x| number(x, cx)).collect::<Option<_>>()?;
    match <[f64; 3]>::try_from(values) {
        Ok(v) => Some(v),
        Err(_) => {
            cx.error_spanned_by(spanning(e), "expected three numbers, such as `[0.0, 0.0, 0.1]`");
            None
        }
    }
}

/// `inertia(ixx, ixy, ixz, iyy, iyz, izz)` or `diag(ixx, iyy, izz)`.
fn tensor(e: &Expr, cx: &Ctxt) -> Option<[f64; 6]> {
    if let Expr::Call(c) = e
        && let Expr::Path(p) = &*c.func
    {
        let args: Option<Vec<f64>> = c.args.iter().map(|x| number(x, cx)).collect();
        let args = args?;
        match (p.path.get_ident().map(ToString::to_string).as_deref(), args.as_slice()) {
            (Some("inertia"), &[a, b, c2, d, e2, f]) => return Some([a, b, c2, d, e2, f]),
            (Some("diag"), &[a, d, f]) => return Some([a, 0.0, 0.0, d, 0.0, f]),
            _ => {}
        }
    }
    cx.error_spanned_by(
        spanning(e),
        "expected `inertia(ixx, ixy, ixz, iyy, iyz, izz)` or `diag(ixx, iyy, izz)` of number literals",
    );
    None
}
