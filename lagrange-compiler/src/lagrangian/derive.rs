//! The derivation of `lagrangian!`: the lowered sections checked against their dependence rules, then the
//! mechanics, the forces, the constraints and the analysis derived into one [`System`].

use super::bodies::{LoweredBody, gravity_potential};
use super::check::Model;
use super::dependences::check_dependences;
use super::diagnostics::{report_body_physics, report_constraints, report_forces, report_physics};
use super::lower::{Lowering, lower_model};
use super::mechanics::{Energies, derive};
use super::outputs::derive_outputs;
use super::sections::Section;
use super::system::System;
use crate::ctxt::Ctxt;
use crate::symbolic::{Pool, Series, Var};

pub(super) fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, System)> {
    let Lowering { mut pool, scope, sections, lists, bodies, gravity, outputs } = lower_model(model, cx);
    let lets = model.body.iter().filter_map(|item| match item {
        super::check::BodyItem::Let(l) => Some(&l.name),
        _ => None,
    });
    crate::front::scope::warn_unused(&scope, model.parameters.iter().map(|p| p.decl), lets, cx);
    let find = |section: Section| sections.iter().find(|s| s.1 == section);
    let list = |section: Section| lists.iter().find(|l| l.section == section);
    for (_, section, _, value) in &sections {
        check_dependences(*section, value, cx);
    }
    for l in &lists {
        for (_, value) in &l.entries {
            if let Some(value) = value {
                check_dependences(l.section, value, cx);
            }
        }
    }
    if let Some((keyword, _, _, value)) = find(Section::Dissipation)
        && !pool.depends_on_any(&value.series, |v| matches!(v, Var::Vel(_)))
    {
        cx.error(keyword.span(), "the dissipation function does not depend on any velocity, so it dissipates nothing: write R(q, q̇) such as `b / 2.0 * dot(x).powi(2)`");
    }
    let n = model.coordinates.len();
    if let Some(forces) = list(Section::Forces)
        && forces.entries.len() != n
        && n > 0
    {
        let names: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
        let (count, plural) = (forces.entries.len(), if forces.entries.len() == 1 { "y" } else { "ies" });
        cx.error(
            forces.brackets,
            format!(
                "`forces` has {count} entr{plural} but there {} {n} coordinate{} ({}): give one generalized force per \
                 coordinate, in order, `0.0` where none acts",
                if n == 1 { "is" } else { "are" },
                if n == 1 { "" } else { "s" },
                crate::ctxt::name_list(&names)
            ),
        );
    }
    let (kinetic, potential) = (find(Section::Kinetic), find(Section::Potential));
    let has_bodies = model.sections.contains(&Section::Bodies);
    if (kinetic.is_none() || potential.is_none()) && !has_bodies {
        return None;
    }
    let bodies: Vec<LoweredBody<'_>> = bodies.into_iter().collect::<Option<_>>()?;
    let body_energies = body_energies(&mut pool, &bodies, gravity, cx);
    let body_checks: Vec<_> =
        bodies.iter().enumerate().filter(|(_, b)| !b.checks.is_empty()).map(|(k, b)| (k, b.checks.clone())).collect();
    // The outputs that lowered are derived even when another did not, so that each error shows at once.
    let all_lowered = outputs.iter().all(Option::is_some);
    let outputs: Vec<_> = outputs.into_iter().flatten().collect();
    let outputs = derive_outputs(&mut pool, model.coordinates.len(), &outputs, cx).filter(|_| all_lowered);
    if cx.has_errors() || model.coordinates.is_empty() {
        return None;
    }
    let ((body_kinetic, body_potential), outputs) = (body_energies?, outputs?);
    let forces_series = match list(Section::Forces) {
        Some(l) => Some(l.series()?),
        None => None,
    };
    let holonomic = match list(Section::Constraints) {
        Some(l) => l.series()?,
        None => Vec::new(),
    };
    let pfaffian = match list(Section::VelocityConstraints) {
        Some(l) => l.series()?,
        None => Vec::new(),
    };
    let contacts = match list(Section::Contacts) {
        Some(l) => Some(contact_gaps(&mut pool, n, l, cx)?),
        None => None,
    };
    let power = match (model.sections.contains(&Section::Power), find(Section::Power)) {
        (true, None) => return None,
        (_, found) => found.map(|s| s.3.series.clone()),
    };
    let rate = match (model.sections.contains(&Section::Baumgarte), find(Section::Baumgarte)) {
        (true, None) => return None,
        (_, found) => found.map(|s| s.3.series.clone()),
    };
    if model.has_inputs && model.inputs.is_empty() {
        return None;
    }
    let energies = Energies {
        kinetic: pool.add(&kinetic.map_or_else(Series::zero, |k| k.3.series.clone()), &body_kinetic),
        potential: pool.add(&potential.map_or_else(Series::zero, |v| v.3.series.clone()), &body_potential),
        dissipation: find(Section::Dissipation).map_or_else(Series::zero, |s| s.3.series.clone()),
    };
    let derived = match derive(&mut pool, n, energies) {
        Ok(derived) => derived,
        Err(errors) => {
            for e in errors {
                match kinetic {
                    Some(kinetic) => report_physics(model, &pool, &scope, kinetic, &e, cx),
                    None => report_body_physics(model, &e, cx),
                }
            }
            return None;
        }
    };
    let keyword = kinetic.map(|k| k.0).or_else(|| section_keyword(model, Section::Bodies));
    if let Some(keyword) = keyword {
        check_constant_mass(model, &pool, &derived, keyword, cx);
    }
    let sources = super::forces::Sources {
        forces: forces_series.as_deref(),
        power: power.as_ref(),
        inputs: model.has_inputs.then_some(model.inputs.len()),
    };
    let forces = super::forces::derive(&mut pool, n, &sources);
    let constraints = (!holonomic.is_empty() || !pfaffian.is_empty())
        .then(|| super::constraints::derive(&mut pool, n, &holonomic, &pfaffian, rate.as_ref()));
    let mut failed = false;
    let forces = match forces {
        Ok(f) => Some(f),
        Err(errors) => {
            failed = true;
            for e in errors {
                report_forces(model, &e, list(Section::Forces), find(Section::Power), cx);
            }
            None
        }
    };
    let constraints = match constraints {
        Some(Ok(c)) => Some(c),
        Some(Err(errors)) => {
            failed = true;
            for e in errors {
                report_constraints(model, &e, list(Section::Constraints), list(Section::VelocityConstraints), cx);
            }
            None
        }
        None => None,
    };
    let forces = forces?;
    if failed {
        return None;
    }
    let analysis = match constraints {
        Some(_) => None,
        None => match super::linearize::derive(&mut pool, &derived, &forces) {
            Ok(a) => Some(a),
            Err(e) => {
                cx.error(model.decl.name.span(), format!("the derivation stopped: {e}"));
                return None;
            }
        },
    };
    let inputs = if forces.declared_inputs {
        model.inputs.iter().map(|u| u.name.to_string()).collect()
    } else {
        model.coordinates.iter().map(|c| format!("tau_{}", c.name)).collect()
    };
    Some((pool, System { derived, forces, constraints, analysis, inputs, contacts, outputs, body_checks }))
}

/// Rejects a mass matrix that is constant (no coordinate, no time) and not positive definite at the parameters'
/// defaults, such as the one of a kinetic energy written with the wrong sign: it would compile and fail at the first
/// call of the forward dynamics. The test is an LDLᵀ factorization in `f64`; the coordinate whose pivot is not
/// positive is named. A matrix that depends on a parameter without a default is not judged.
fn check_constant_mass(
    model: &Model<'_>,
    pool: &Pool,
    derived: &super::mechanics::Derived,
    keyword: &syn::Ident,
    cx: &Ctxt,
) {
    let n = derived.n;
    let varying = |s: &Series| pool.depends_on_any(s, |v| matches!(v, Var::Coord(_) | Var::Time));
    if derived.mass.iter().flatten().any(varying) {
        return;
    }
    let defaults: Option<Vec<f64>> = model.parameters.iter().map(|p| p.default.as_ref().map(|d| d.0)).collect();
    let Some(defaults) = defaults else { return };
    let env = |v: Var| match v {
        Var::Param(k) => defaults.get(usize::from(k)).copied().unwrap_or(f64::NAN),
        _ => f64::NAN,
    };
    let m: Vec<Vec<f64>> = derived.mass.iter().map(|row| row.iter().map(|s| pool.eval(s, &env)).collect()).collect();
    // LDLᵀ: d_j = m_jj − Σ_k L_jk² d_k, L_ij = (m_ij − Σ_k L_ik L_jk d_k) / d_j.
    let mut l = vec![vec![0.0; n]; n];
    let mut d = vec![0.0; n];
    for j in 0..n {
        d[j] = m[j][j] - (0..j).map(|k| l[j][k] * l[j][k] * d[k]).sum::<f64>();
        let scale = m[j][j].abs().max(f64::MIN_POSITIVE);
        // NaN fails the test too, comparing as unordered.
        if d[j].partial_cmp(&(1e-12 * scale)) != Some(std::cmp::Ordering::Greater) {
            let c = &model.coordinates[j].name;
            let signs = if d[j] < 0.0 { "negative" } else { "zero" };
            cx.error(
                keyword.span(),
                format!(
                    "the mass matrix is constant and not positive definite at the parameters' defaults: the pivot of \
                     coordinate `{c}` is {signs} ({:.3e}), so no motion of `{c}` has positive kinetic energy; check \
                     the sign of `kinetic` and that every velocity enters it squared",
                    d[j]
                ),
            );
            return;
        }
        for i in j + 1..n {
            l[i][j] = (m[i][j] - (0..j).map(|k| l[i][k] * l[j][k] * d[k]).sum::<f64>()) / d[j];
        }
    }
}

/// The gaps of `contacts: [...]` and their Jacobian; a gap that depends on no coordinate is reported at its entry.
fn contact_gaps(
    pool: &mut Pool,
    n: usize,
    list: &super::lower::LoweredList<'_>,
    cx: &Ctxt,
) -> Option<super::system::Contacts> {
    let gap = list.series()?;
    let mut jacobian = Vec::with_capacity(gap.len());
    let mut ok = true;
    for (phi, (expr, _)) in gap.iter().zip(&list.entries) {
        if !pool.depends_on_any(phi, |v| matches!(v, Var::Coord(_))) {
            cx.error_spanned_by(
                crate::front::depth::spanning(expr),
                "this contact depends on no coordinate, so nothing can ever touch: write the gap φ(q) ≥ 0 as an \
                 expression of the coordinates, such as `contacts: [y]` for a floor at y = 0",
            );
            ok = false;
            continue;
        }
        let row: Result<Vec<Series>, _> = (0..n).map(|k| pool.diff(phi, Var::coord(k))).collect();
        match row {
            Ok(row) => jacobian.push(row),
            Err(e) => {
                cx.error_spanned_by(crate::front::depth::spanning(expr), format!("the derivation stopped: {e}"));
                ok = false;
            }
        }
    }
    ok.then_some(super::system::Contacts { gap, jacobian })
}

/// The kinetic and potential energies of the bodies; `gravity` must be a vector of the bodies' length that depends
/// on parameters only.
fn body_energies(
    pool: &mut Pool,
    bodies: &[LoweredBody<'_>],
    gravity: Option<(&syn::Ident, &syn::Expr, Option<crate::front::lowered::Value>)>,
    cx: &Ctxt,
) -> Option<(Series, Series)> {
    let kinetic = pool.sum(bodies.iter().map(|b| &b.kinetic));
    let Some((keyword, expr, gravity)) = gravity else {
        return Some((kinetic, Series::zero()));
    };
    let gravity = gravity?;
    let deps = &gravity.deps;
    if let Some(w) = deps.coordinate.as_ref().or(deps.velocity.as_ref()).or(deps.input.as_ref()).or(deps.time.as_ref())
    {
        cx.error(w.span, "`gravity` is a constant vector: it may depend on parameters only, as in `[0.0, 0.0, -g]`");
        return None;
    }
    if gravity.tensor.shape.vector_len().is_none() {
        cx.error_spanned_by(
            crate::front::depth::spanning(expr),
            format!("`gravity` is a vector such as `[0.0, 0.0, -g]`, found {}", gravity.tensor.shape),
        );
        return None;
    }
    if bodies.is_empty() {
        cx.error(
            keyword.span(),
            "`gravity` acts on `bodies`, and there are none: add `bodies: [...]` or write the weight into `potential`",
        );
        return None;
    }
    // A length that no body shares is the gravity's mistake, reported once at it; otherwise each body whose
    // length differs from the rest is reported at the body, by `gravity_potential`.
    let length = gravity.tensor.shape.vector_len();
    if bodies.iter().all(|b| b.position.shape.vector_len() != length) {
        let shapes: std::collections::BTreeSet<String> = bodies.iter().map(|b| b.position.shape.to_string()).collect();
        let shapes: Vec<String> = shapes.into_iter().collect();
        let which = if bodies.len() == 1 { "the body's position is" } else { "the positions are" };
        cx.error_spanned_by(
            crate::front::depth::spanning(expr),
            format!(
                "`gravity` is {}, and no body's position has its length ({which} {}): give `gravity` the length of \
                 the positions",
                gravity.tensor.shape,
                shapes.join(" or ")
            ),
        );
        return None;
    }
    match gravity_potential(pool, bodies, &gravity.tensor) {
        Ok(potential) => Some((kinetic, potential)),
        Err((body, message)) => {
            match body {
                Some(k) => cx.error_spanned_by(crate::front::depth::spanning(bodies[k].expr), message),
                None => cx.error(keyword.span(), message),
            }
            None
        }
    }
}

/// The keyword token of a section, if the declaration has it.
fn section_keyword<'a>(model: &Model<'a>, section: Section) -> Option<&'a syn::Ident> {
    model.decl.items.iter().find_map(|item| match item {
        crate::front::ast::Item::Section(s) if s.section == section => Some(&s.keyword),
        _ => None,
    })
}
