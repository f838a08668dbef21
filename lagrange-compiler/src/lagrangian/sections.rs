//! The sections of `lagrangian!` as typed constants: its vocabulary for the shared front end.

use std::fmt;

use crate::front::{ValueKind, Vocabulary};

/// A section of a `lagrangian!` declaration, introduced by `name:`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Section {
    /// `coordinates: [q1, q2]`, the generalized coordinates.
    Coordinates,
    /// `inputs: [u1, u2]`, the named inputs u; without it the inputs are one generalized force per coordinate.
    Inputs,
    /// `parameters: [m = 1.0, l]`, the named parameters, with optional defaults.
    Parameters,
    /// `kinetic: expr`, the kinetic energy T(q, q̇, t).
    Kinetic,
    /// `potential: expr`, the potential energy V(q, t).
    Potential,
    /// `dissipation: expr`, the Rayleigh dissipation function R(q, q̇, t).
    Dissipation,
    /// `forces: [Q1, Q2]`, one generalized force Q_i(q, q̇, t, u) per coordinate.
    Forces,
    /// `power: expr`, the power P = Q·q̇ of the applied forces, linear in q̇: Q_i = ∂P/∂q̇_i.
    Power,
    /// `constraints: [phi1, ...]`, holonomic constraints φ(q, t) = 0.
    Constraints,
    /// `velocity_constraints: [psi1, ...]`, Pfaffian constraints A(q, t) q̇ + b(q, t) = 0.
    VelocityConstraints,
    /// `baumgarte: expr`, the rate ω of Baumgarte's stabilisation of the constraints.
    Baumgarte,
    /// `contacts: [phi1, ...]`, unilateral contacts φ(q) ≥ 0, for impacts (`hybrid::Contact`).
    Contacts,
}

impl Vocabulary for Section {
    const MACRO: &'static str = "lagrangian!";
    const ALL: &'static [Section] = &[
        Section::Coordinates,
        Section::Inputs,
        Section::Parameters,
        Section::Kinetic,
        Section::Potential,
        Section::Dissipation,
        Section::Forces,
        Section::Power,
        Section::Constraints,
        Section::VelocityConstraints,
        Section::Baumgarte,
        Section::Contacts,
    ];
    const BODY_EXAMPLE: &'static str = "coordinates: [...], ...";
    const ITEM_EXAMPLE: &'static str = "`kinetic: <expression>`";

    fn keyword(self) -> &'static str {
        match self {
            Section::Coordinates => "coordinates",
            Section::Inputs => "inputs",
            Section::Parameters => "parameters",
            Section::Kinetic => "kinetic",
            Section::Potential => "potential",
            Section::Dissipation => "dissipation",
            Section::Forces => "forces",
            Section::Power => "power",
            Section::Constraints => "constraints",
            Section::VelocityConstraints => "velocity_constraints",
            Section::Baumgarte => "baumgarte",
            Section::Contacts => "contacts",
        }
    }

    fn value_kind(self) -> ValueKind {
        match self {
            Section::Coordinates | Section::Inputs => ValueKind::Names,
            Section::Parameters => ValueKind::Params,
            Section::Forces | Section::Constraints | Section::VelocityConstraints | Section::Contacts => {
                ValueKind::Exprs
            }
            Section::Kinetic | Section::Potential | Section::Dissipation | Section::Power | Section::Baumgarte => {
                ValueKind::Expr
            }
        }
    }

    fn is_required(self) -> bool {
        matches!(self, Section::Coordinates | Section::Kinetic | Section::Potential)
    }

    fn meaning(self) -> &'static str {
        match self {
            Section::Coordinates => "the generalized coordinates",
            Section::Inputs => "the inputs",
            Section::Parameters => "the parameters",
            Section::Kinetic => "the kinetic energy",
            Section::Potential => "the potential energy",
            Section::Dissipation => "the Rayleigh dissipation function",
            Section::Forces => "the generalized forces",
            Section::Power => "the power of the applied forces",
            Section::Constraints => "the holonomic constraints",
            Section::VelocityConstraints => "the velocity constraints",
            Section::Baumgarte => "the Baumgarte stabilisation rate",
            Section::Contacts => "the unilateral contacts",
        }
    }

    fn meaning_is_plural(self) -> bool {
        matches!(
            self,
            Section::Coordinates
                | Section::Inputs
                | Section::Parameters
                | Section::Forces
                | Section::Constraints
                | Section::VelocityConstraints
                | Section::Contacts
        )
    }

    fn example(self) -> &'static str {
        match self {
            Section::Coordinates => "coordinates: [theta],",
            Section::Inputs => "inputs: [torque],",
            Section::Parameters => "parameters: [m = 1.0, l = 1.0],",
            Section::Kinetic => "kinetic: m / 2.0 * (l * dot(theta)).powi(2),",
            Section::Potential => "potential: -m * g * l * cos(theta),",
            Section::Dissipation => "dissipation: b / 2.0 * dot(theta).powi(2),",
            Section::Forces => "forces: [torque],",
            Section::Power => "power: torque * dot(theta),",
            Section::Constraints => "constraints: [x.powi(2) + y.powi(2) - l.powi(2)],",
            Section::VelocityConstraints => "velocity_constraints: [dot(x) * sin(theta) - dot(y) * cos(theta)],",
            Section::Baumgarte => "baumgarte: 10.0,",
            Section::Contacts => "contacts: [y],",
        }
    }
}
impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}
