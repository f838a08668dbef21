//! The system `lagrangian!` derives from a declaration: the mechanics, the forces, the constraints and the
//! analysis, as one value below every pass that reads it.

use super::constraints::Constraints;
use super::forces::Forces;
use super::linearize::Analysis;

/// Everything derived from a declaration: the mechanics, the generalized forces, the constraints and, for a system
/// without constraints, the linearisation and Hamiltonian quantities.
pub(crate) struct System {
    /// M, C, g and the rest.
    pub derived: super::mechanics::Derived,
    /// The generalized forces and the input matrix.
    pub forces: Forces,
    /// The constraints, when the declaration has any.
    pub constraints: Option<Constraints>,
    /// The residual's Jacobians, momenta and ∂L/∂q, for a system without constraints.
    pub analysis: Option<Analysis>,
    /// The names of the inputs: the declared ones, or `tau_<coordinate>`.
    pub inputs: Vec<String>,
    /// The unilateral contacts φ(q) ≥ 0 and their Jacobian ∂φ/∂q (by rows), when the declaration has any.
    pub contacts: Option<Contacts>,
    /// The named outputs with their Jacobians, in declaration order.
    pub outputs: Vec<super::outputs::Output>,
    /// What the rigid bodies' validity leaves for run time, by the body's index in `bodies`; only the bodies that
    /// leave something, so that it is empty when no body depends on a parameter.
    pub body_checks: Vec<(usize, super::validity::RuntimeChecks)>,
}

/// The gaps of a declaration's contacts and their Jacobian, for impacts.
pub(crate) struct Contacts {
    /// φ(q), one per contact.
    pub gap: Vec<crate::symbolic::Series>,
    /// ∂φ/∂q, one row per contact.
    pub jacobian: Vec<Vec<crate::symbolic::Series>>,
}

impl System {
    /// Whether the system is what a declaration without the sections of inputs, forces, time and constraints gives:
    /// its `FirstOrderSystem` is the forward dynamics with u = τ.
    #[must_use]
    pub(crate) fn is_classic(&self) -> bool {
        !self.forces.declared_inputs && !self.forces.applied && self.constraints.is_none() && !self.derived.time_varying
    }
}
