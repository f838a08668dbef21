//! The dependence rules of `lagrangian!`'s sections: what each expression must not depend on (velocities in V,
//! inputs in the energies, anything but constants in the Baumgarte rate), reported at the offending token.

use super::sections::Section;
use crate::ctxt::Ctxt;
use crate::front::lowered::{Lowered, Witness};

/// What a section must not depend on, for its messages: the subject of the sentence, such as "the kinetic energy".
fn subject(section: Section) -> &'static str {
    match section {
        Section::Kinetic => "the kinetic energy",
        Section::Potential => "the potential energy",
        Section::Dissipation => "the dissipation function",
        Section::Constraints => "a holonomic constraint",
        Section::VelocityConstraints => "a velocity constraint",
        Section::Contacts => "a contact",
        _ => "this expression",
    }
}

/// ", but `w` does" when the dependence comes through a `let`.
fn through(w: &Witness) -> String {
    w.via.as_ref().map(|l| format!(", but `{l}` does")).unwrap_or_default()
}

/// Reports the dependences a section's expression must not have.
pub(super) fn check_dependences(section: Section, value: &Lowered, cx: &Ctxt) {
    let forbids_inputs = matches!(
        section,
        Section::Kinetic
            | Section::Potential
            | Section::Dissipation
            | Section::Constraints
            | Section::VelocityConstraints
            | Section::Contacts
    );
    if forbids_inputs && let Some(w) = &value.input {
        cx.error(
            w.span,
            format!(
                "{} must not depend on an input{}: inputs act on the system only through `forces` and `power`",
                subject(section),
                through(w)
            ),
        );
    }
    if matches!(section, Section::Kinetic | Section::Potential)
        && let Some(k) = &value.nonsmooth
    {
        let (energy, symbol) = if section == Section::Kinetic { ("kinetic", "T") } else { ("potential", "V") };
        let via = k.via.as_ref().map(|l| format!(" (through `{l}`)")).unwrap_or_default();
        let what = if k.function == "if" { "a piecewise `if`".to_owned() } else { format!("`{}`", k.function) };
        cx.error(
            k.span,
            format!(
                "the {energy} energy must not use {what}{via}: it has a kink or a jump, and the Euler-Lagrange \
                 equations need the second derivatives of T and V, which a kink does not have; write {symbol} with \
                 smooth functions (a stiff penalty such as `k / 2.0 * x.powi(2)` for a one-sided wall, `contacts:` \
                 for an impact) and put non-smooth forces in `forces` or `dissipation`"
            ),
        );
    }
    match section {
        Section::Potential => {
            if let Some(w) = &value.velocity {
                let message = match &w.via {
                    Some(l) => format!(
                        "the potential energy must not depend on velocities, but `{l}` does: V is a function of the \
                         coordinates only; move velocity-dependent terms into `kinetic`"
                    ),
                    None => "the potential energy must not depend on velocities: V is a function of the coordinates only; move velocity-dependent terms into `kinetic`".to_owned(),
                };
                cx.error(w.span, message);
            }
        }
        Section::Constraints => {
            if let Some(w) = &value.velocity {
                cx.error(
                    w.span,
                    format!(
                        "a holonomic constraint must not depend on velocities{}: `constraints` restrict positions, \
                         φ(q, t) = 0; a condition on velocities belongs in `velocity_constraints`",
                        through(w)
                    ),
                );
            }
        }
        Section::Contacts => {
            // A contact's gap is a function of the configuration: the impact map reads φ(q) and J(q) = ∂φ/∂q.
            let found = [(&value.velocity, "velocities"), (&value.time, "time `t`")];
            if let Some((Some(w), what)) = found.into_iter().find(|(w, _)| w.is_some()) {
                cx.error(
                    w.span,
                    format!(
                        "a contact must not depend on {what}{}: `contacts` lists gaps φ(q) ≥ 0 of the coordinates \
                         alone, such as `contacts: [y]` for a floor at y = 0",
                        through(w)
                    ),
                );
            }
        }
        Section::Baumgarte => {
            let found = [
                (&value.time, "time `t`"),
                (&value.coordinate, "a coordinate"),
                (&value.velocity, "a velocity"),
                (&value.input, "an input"),
            ];
            if let Some((Some(w), what)) = found.into_iter().find(|(w, _)| w.is_some()) {
                let via = w.via.as_ref().map(|l| format!(" through `{l}`")).unwrap_or_default();
                cx.error(
                    w.span,
                    format!(
                        "the Baumgarte rate must be a constant, but it depends on {what}{via}: write it with \
                         parameters and numbers, such as `baumgarte: 10.0`"
                    ),
                );
            }
        }
        _ => {}
    }
}
