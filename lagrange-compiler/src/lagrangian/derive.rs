//! The derivation of `lagrangian!`: the lowered sections checked against their dependence rules, then the
//! mechanics, the forces, the constraints and the analysis derived into one [`System`].

use super::check::Model;
use super::dependences::check_dependences;
use super::diagnostics::{report_constraints, report_forces, report_physics};
use super::lower::{Lowering, lower_model};
use super::mechanics::{Energies, derive};
use super::sections::Section;
use super::system::System;
use crate::ctxt::Ctxt;
use crate::symbolic::{Pool, Series, Var};

pub(super) fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, System)> {
    let Lowering { mut pool, scope, sections, lists } = lower_model(model, cx);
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
    let (kinetic, potential) = (find(Section::Kinetic)?, find(Section::Potential)?);
    if cx.has_errors() || model.coordinates.is_empty() {
        return None;
    }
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
        kinetic: kinetic.3.series.clone(),
        potential: potential.3.series.clone(),
        dissipation: find(Section::Dissipation).map_or_else(Series::zero, |s| s.3.series.clone()),
    };
    let derived = match derive(&mut pool, n, energies) {
        Ok(derived) => derived,
        Err(errors) => {
            for e in errors {
                report_physics(model, &pool, &scope, kinetic, &e, cx);
            }
            return None;
        }
    };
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
    Some((pool, System { derived, forces, constraints, analysis, inputs }))
}
