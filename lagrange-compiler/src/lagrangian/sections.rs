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
    /// `bodies: [Body { mass: m, position: p, rotation: R, inertia: I }, ...]`, rigid bodies whose kinetic and
    /// potential energies join `kinetic` and `potential`.
    Bodies,
    /// `gravity: [0.0, 0.0, -g]`, the acceleration of gravity acting on the `bodies`.
    Gravity,
    /// `outputs: [tip = p, ...]`, named expressions emitted with their Jacobians.
    Outputs,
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
        Section::Bodies,
        Section::Gravity,
        Section::Outputs,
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
            Section::Bodies => "bodies",
            Section::Gravity => "gravity",
            Section::Outputs => "outputs",
        }
    }

    fn value_kind(self) -> ValueKind {
        match self {
            Section::Coordinates | Section::Inputs => ValueKind::Names,
            Section::Parameters => ValueKind::Params,
            Section::Forces
            | Section::Constraints
            | Section::VelocityConstraints
            | Section::Contacts
            | Section::Bodies
            | Section::Outputs => ValueKind::Exprs,
            Section::Kinetic
            | Section::Potential
            | Section::Dissipation
            | Section::Power
            | Section::Baumgarte
            | Section::Gravity => ValueKind::Expr,
        }
    }

    fn is_required(self) -> bool {
        matches!(self, Section::Coordinates | Section::Kinetic | Section::Potential)
    }

    fn supplied_by(self) -> Option<Section> {
        matches!(self, Section::Kinetic | Section::Potential).then_some(Section::Bodies)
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
            Section::Bodies => "the rigid bodies",
            Section::Gravity => "the acceleration of gravity",
            Section::Outputs => "the outputs",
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
                | Section::Bodies
                | Section::Outputs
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
            Section::Bodies => {
                "bodies: [Body { mass: m, position: p, rotation: rot_z(theta), inertia: diag(i1, i2, i3) }],"
            }
            Section::Gravity => "gravity: [0.0, 0.0, -g],",
            Section::Outputs => "outputs: [tip = [l * cos(theta), l * sin(theta), 0.0]],",
        }
    }
}
impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}
