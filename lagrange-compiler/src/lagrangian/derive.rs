//! The derivation of `lagrangian!`: the lowered sections checked against their dependence rules, then the
//! mechanics, the forces, the constraints and the analysis derived into one [`System`].

use super::bodies::{LoweredBody, gravity_potential};
use super::check::Model;
use super::constraints::Constraints;
use super::dependences::check_dependences;
use super::diagnostics::{report_body_physics, report_constraints, report_forces, report_physics};
use super::forces::Forces;
use super::linearize::Analysis;
use super::lower::{LoweredList, LoweredSection, Lowering, lower_model};
use super::mechanics::{Derived, Energies, derive};
use super::outputs::derive_outputs;
use super::sections::Section;
use super::system::System;
use super::validity::RuntimeChecks;
use crate::ctxt::Ctxt;
use crate::symbolic::{Pool, Series, Var};

/// Derives the system of a checked declaration, or `None` after an error, recorded in `cx`.
///
/// The stages, each its own function below: [`lower_model`]; [`check_lowered`], the checks that need no
/// derivation; [`gather`], the series every later stage reads; [`derive_mechanics`], M, C and g from the
/// energies; [`derive_forces_and_constraints`]; [`derive_analysis`], the linearisation of a system without
/// constraints; then the one [`System`].
pub(super) fn derive_model<'a>(model: &Model<'a>, cx: &Ctxt) -> Option<(Pool, Derivation<'a>)> {
    if super::kane::prefers_recursive(model) {
        let (pool, recursive) = super::kane::derive(model, cx, true)?;
        return Some((pool, Derivation::Recursive(recursive)));
    }
    let lowering = lower_model(model, cx);
    check_lowered(model, &lowering, cx);
    // A body the estimate let through whose expansion still exceeded the engine's limit.
    if lowering.bodies.iter().flatten().any(|b| b.kinetic.is_none()) {
        if cx.has_errors() {
            return None;
        }
        let (pool, recursive) = super::kane::derive(model, cx, false)?;
        return Some((pool, Derivation::Recursive(recursive)));
    }
    let Lowering { mut pool, scope, sections, lists, bodies, gravity, outputs } = lowering;
    let lowered = Lowered { sections: &sections, lists: &lists };
    let (energies, gathered) = gather(model, &mut pool, &lowered, bodies, gravity, outputs, cx)?;
    let derived = derive_mechanics(model, &mut pool, &scope, &lowered, energies, cx)?;
    let (forces, constraints) = derive_forces_and_constraints(model, &mut pool, &lowered, &gathered, cx)?;
    let analysis = derive_analysis(model, &mut pool, &derived, &forces, constraints.is_some(), cx)?;
    let inputs = if forces.declared_inputs {
        model.inputs.iter().map(|u| u.name.to_string()).collect()
    } else {
        model.coordinates.iter().map(|c| format!("tau_{}", c.name)).collect()
    };
    let Gathered { contacts, outputs, body_checks, .. } = gathered;
    let system = System { derived, forces, constraints, analysis, inputs, contacts, outputs, body_checks };
    Some((pool, Derivation::Symbolic(Box::new(system))))
}

/// What a declaration derives to: the Euler-Lagrange system, or the recursive path of bodies too large for it.
pub(super) enum Derivation<'a> {
    /// M, C, g and the rest in normal form.
    Symbolic(Box<System>),
    /// Bodies by Kane's method on the program ([`super::kane`]).
    Recursive(super::kane::Recursive<'a>),
}

/// The lowered expression and list sections, found by their section.
struct Lowered<'l, 'a> {
    sections: &'l [LoweredSection<'a>],
    lists: &'l [LoweredList<'a>],
}

impl<'l, 'a> Lowered<'l, 'a> {
    /// The expression section `section`, if declared and lowered.
    fn find(&self, section: Section) -> Option<&'l LoweredSection<'a>> {
        self.sections.iter().find(|s| s.1 == section)
    }

    /// The list section `section`, if declared.
    fn list(&self, section: Section) -> Option<&'l LoweredList<'a>> {
        self.lists.iter().find(|l| l.section == section)
    }

    /// The series of a declared expression section: `Some(None)` when absent, `None` when declared and failed.
    fn optional(&self, model: &Model<'_>, section: Section) -> Option<Option<Series>> {
        match (model.sections.contains(&section), self.find(section)) {
            (true, None) => None,
            (_, found) => Some(found.map(|s| s.3.series.clone())),
        }
    }
}

/// The checks of the lowered sections that need no derivation: unused parameters and `let`s (warnings), every
/// section against its dependence rules, a dissipation that depends on no velocity and a `forces` list of the
/// wrong length.
///
/// Invariant: it only records diagnostics; whether the derivation goes on is decided by the stages after it.
fn check_lowered(model: &Model<'_>, lowering: &Lowering<'_>, cx: &Ctxt) {
    let lets = model.body.iter().filter_map(|item| match item {
        super::check::BodyItem::Let(l) => Some(&l.name),
        _ => None,
    });
    crate::front::scope::warn_unused(&lowering.scope, model.parameters.iter().map(|p| p.decl), lets, cx);
    let lowered = Lowered { sections: &lowering.sections, lists: &lowering.lists };
    for (_, section, _, value) in lowered.sections {
        check_dependences(*section, value, cx);
    }
    for l in lowered.lists {
        for (_, value) in &l.entries {
            if let Some(value) = value {
                check_dependences(l.section, value, cx);
            }
        }
    }
    if let Some((keyword, _, _, value)) = lowered.find(Section::Dissipation)
        && !lowering.pool.depends_on_any(&value.series, |v| matches!(v, Var::Vel(_)))
    {
        cx.error(keyword.span(), "the dissipation function does not depend on any velocity, so it dissipates nothing: write R(q, q̇) such as `b / 2.0 * dot(x).powi(2)`");
    }
    let n = model.coordinates.len();
    if let Some(forces) = lowered.list(Section::Forces)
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
}

/// The series the derivation reads besides the energies, every section lowered and the outputs derived.
struct Gathered {
    /// The `forces` list.
    forces: Option<Vec<Series>>,
    /// The holonomic constraints φ(q) = 0.
    holonomic: Vec<Series>,
    /// The velocity constraints A(q) q̇ = 0.
    pfaffian: Vec<Series>,
    /// The contacts and their Jacobian.
    contacts: Option<super::system::Contacts>,
    /// The `power` expression.
    power: Option<Series>,
    /// The Baumgarte rate.
    rate: Option<Series>,
    /// The derived outputs.
    outputs: Vec<super::outputs::Output>,
    /// What the bodies leave for run time.
    body_checks: Vec<(usize, RuntimeChecks)>,
}

/// Gathers the energies (T, V and R, the bodies' energies added to the written ones) and the series of every
/// other section, with the outputs derived.
///
/// Invariants: `None` when an energy is missing without bodies, a section or body failed, or an error was recorded
/// (each reported where it happened, so that `None` adds no error); the bodies' energies and the outputs that
/// lowered are derived even when another part failed, so that each of their errors shows at once.
fn gather<'a>(
    model: &Model<'_>,
    pool: &mut Pool,
    lowered: &Lowered<'_, 'a>,
    bodies: Vec<Option<LoweredBody<'a>>>,
    gravity: Option<(&'a syn::Ident, &'a syn::Expr, Option<crate::front::lowered::Value>)>,
    outputs: Vec<Option<super::outputs::LoweredOutput<'a>>>,
    cx: &Ctxt,
) -> Option<(Energies, Gathered)> {
    let (kinetic, potential) = (lowered.find(Section::Kinetic), lowered.find(Section::Potential));
    if (kinetic.is_none() || potential.is_none()) && !model.sections.contains(&Section::Bodies) {
        return None;
    }
    let bodies: Vec<LoweredBody<'_>> = bodies.into_iter().collect::<Option<_>>()?;
    let body_energies = body_energies(pool, &bodies, gravity, cx);
    let body_checks: Vec<_> =
        bodies.iter().enumerate().filter(|(_, b)| !b.checks.is_empty()).map(|(k, b)| (k, b.checks.clone())).collect();
    let all_lowered = outputs.iter().all(Option::is_some);
    let outputs: Vec<_> = outputs.into_iter().flatten().collect();
    let outputs = derive_outputs(pool, model.coordinates.len(), &outputs, cx).filter(|_| all_lowered);
    if cx.has_errors() || model.coordinates.is_empty() {
        return None;
    }
    let ((body_kinetic, body_potential), outputs) = (body_energies?, outputs?);
    let n = model.coordinates.len();
    let forces = match lowered.list(Section::Forces) {
        Some(l) => Some(l.series()?),
        None => None,
    };
    let listed = |section| lowered.list(section).map_or(Some(Vec::new()), super::lower::LoweredList::series);
    let (holonomic, pfaffian) = (listed(Section::Constraints)?, listed(Section::VelocityConstraints)?);
    let contacts = match lowered.list(Section::Contacts) {
        Some(l) => Some(contact_gaps(pool, n, l, cx)?),
        None => None,
    };
    let power = lowered.optional(model, Section::Power)?;
    let rate = lowered.optional(model, Section::Baumgarte)?;
    if model.has_inputs && model.inputs.is_empty() {
        return None;
    }
    let energies = Energies {
        kinetic: pool.add(&kinetic.map_or_else(Series::zero, |k| k.3.series.clone()), &body_kinetic),
        potential: pool.add(&potential.map_or_else(Series::zero, |v| v.3.series.clone()), &body_potential),
        dissipation: lowered.find(Section::Dissipation).map_or_else(Series::zero, |s| s.3.series.clone()),
    };
    Some((energies, Gathered { forces, holonomic, pfaffian, contacts, power, rate, outputs, body_checks }))
}

/// M, C, g and the rest from the energies, then the test of a constant mass matrix.
///
/// Invariant: `None` only after every physics error of the derivation was reported, at `kinetic` when it was
/// written and at the coordinates otherwise.
fn derive_mechanics(
    model: &Model<'_>,
    pool: &mut Pool,
    scope: &crate::front::scope::Scope,
    lowered: &Lowered<'_, '_>,
    energies: Energies,
    cx: &Ctxt,
) -> Option<Derived> {
    let kinetic = lowered.find(Section::Kinetic);
    let derived = match derive(pool, model.coordinates.len(), energies) {
        Ok(derived) => derived,
        Err(errors) => {
            for e in errors {
                match kinetic {
                    Some(kinetic) => report_physics(model, pool, scope, kinetic, &e, cx),
                    None => report_body_physics(model, &e, cx),
                }
            }
            return None;
        }
    };
    let keyword = kinetic.map(|k| k.0).or_else(|| model.section_keyword(Section::Bodies));
    if let Some(keyword) = keyword {
        check_constant_mass(model, pool, &derived, keyword, cx);
    }
    Some(derived)
}

/// The generalized forces and, when declared, the constraints.
///
/// Invariant: both are derived before either's failure stops the derivation, so that the errors of both show.
fn derive_forces_and_constraints(
    model: &Model<'_>,
    pool: &mut Pool,
    lowered: &Lowered<'_, '_>,
    gathered: &Gathered,
    cx: &Ctxt,
) -> Option<(Forces, Option<Constraints>)> {
    let n = model.coordinates.len();
    let sources = super::forces::Sources {
        forces: gathered.forces.as_deref(),
        power: gathered.power.as_ref(),
        inputs: model.has_inputs.then_some(model.inputs.len()),
    };
    let forces = super::forces::derive(pool, n, &sources);
    let (holonomic, pfaffian) = (&gathered.holonomic, &gathered.pfaffian);
    let constraints = (!holonomic.is_empty() || !pfaffian.is_empty())
        .then(|| super::constraints::derive(pool, n, holonomic, pfaffian, gathered.rate.as_ref()));
    let mut failed = false;
    let forces = match forces {
        Ok(f) => Some(f),
        Err(errors) => {
            failed = true;
            for e in errors {
                report_forces(model, &e, lowered.list(Section::Forces), lowered.find(Section::Power), cx);
            }
            None
        }
    };
    let constraints = match constraints {
        Some(Ok(c)) => Some(c),
        Some(Err(errors)) => {
            failed = true;
            for e in errors {
                let (holonomic, pfaffian) =
                    (lowered.list(Section::Constraints), lowered.list(Section::VelocityConstraints));
                report_constraints(model, &e, holonomic, pfaffian, cx);
            }
            None
        }
        None => None,
    };
    let forces = forces?;
    if failed {
        return None;
    }
    Some((forces, constraints))
}

/// The residual's Jacobians, momenta and ∂L/∂q of a system without constraints: `Some(None)` for a constrained
/// one, `None` after an error, reported at the declaration's name.
fn derive_analysis(
    model: &Model<'_>,
    pool: &mut Pool,
    derived: &Derived,
    forces: &Forces,
    constrained: bool,
    cx: &Ctxt,
) -> Option<Option<Analysis>> {
    if constrained {
        return Some(None);
    }
    match super::linearize::derive(pool, derived, forces) {
        Ok(a) => Some(Some(a)),
        Err(e) => {
            cx.error(model.decl.name.span(), format!("the derivation stopped: {e}"));
            None
        }
    }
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
    let kinetic = pool.sum(bodies.iter().filter_map(|b| b.kinetic.as_ref()));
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
