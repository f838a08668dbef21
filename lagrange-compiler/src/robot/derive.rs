//! The derivation of a robot: its recursive algorithms evaluated symbolically ([`super::dynamics`]), the Coriolis
//! matrix and the derivatives of the dynamics by the analytic recursions of [`super::derivatives`] and
//! [`super::forward_derivatives`], and the damping's dissipation.
//!
//! Invariants: every output is a node of the one program of [`Derived::dynamics`], so the emission shares every
//! common subexpression between functions.

use super::derivatives::{InverseJacobians, coriolis_matrix, inverse_derivatives};
use super::dynamics::{Dynamics, acceleration_of, dynamics};
use super::forward_derivatives::{ForwardJacobians, floating_forward_derivatives, forward_derivatives};
use super::tree::Tree;
use crate::emit::dynamics::MAX_UNROLLED_SOLVE;
use crate::program::NodeId;
use crate::symbolic::Var;

/// Everything the emission writes, as outputs of one program.
pub(crate) struct Derived {
    /// Forward kinematics, M, the bias, gravity, energies and the frames.
    pub(crate) dynamics: Dynamics,
    /// C(q, q̇) by rows: the Christoffel form for a fixed base, Pinocchio's for a floating one (empty for a floating
    /// robot without `derivatives: true`).
    pub(crate) coriolis: Vec<Vec<NodeId>>,
    /// The Rayleigh dissipation ½ Σ dᵢ q̇ᵢ².
    pub(crate) dissipation: NodeId,
    /// The dissipative force −d ∘ q̇.
    pub(crate) dissipation_force: Vec<NodeId>,
    /// The energy T + V.
    pub(crate) energy: NodeId,
    /// The partial derivatives of the inverse dynamics, when the declaration asks for them.
    pub(crate) jacobians: Option<InverseJacobians>,
    /// The forward dynamics and its partial derivatives, with the inverse dynamics' when the forward dynamics is
    /// unrolled.
    pub(crate) forward: Option<ForwardJacobians>,
}

/// Derives the robot `tree` under `gravity`, with the inverse dynamics' partial derivatives when `with_derivatives`.
///
/// The derivatives are the analytic recursion of [`super::derivatives`] over the same nodes, so they share every
/// subexpression with τ, M and each other; the expanded Euler-Lagrange equations never appear.
pub(crate) fn derive(tree: &Tree, gravity: [f64; 3], with_derivatives: bool) -> Derived {
    // A floating robot's inverse dynamics is the recursive program itself, linear in the links.
    let mut dynamics = dynamics(tree, gravity, with_derivatives || tree.floats());
    let n = dynamics.n;
    // A floating base's Coriolis matrix (Pinocchio's form, not the Christoffel one) belongs to its derivatives.
    let coriolis = if tree.floats() && !with_derivatives {
        Vec::new()
    } else {
        coriolis_matrix(&mut dynamics.graph, tree, &dynamics.rigid)
    };
    let g = &mut dynamics.graph;
    let velocities: Vec<NodeId> = (0..n).map(|k| g.var(Var::vel(k))).collect();
    let terms: Vec<NodeId> = (0..n)
        .map(|k| {
            let d = g.c(dynamics.damping[k] / 2.0);
            let v2 = g.mul(velocities[k], velocities[k]);
            g.mul(d, v2)
        })
        .collect();
    let dissipation = g.sum(terms);
    let dissipation_force: Vec<NodeId> = (0..n)
        .map(|k| {
            let d = g.c(-dynamics.damping[k]);
            g.mul(d, velocities[k])
        })
        .collect();
    let energy = g.add(dynamics.kinetic, dynamics.potential);
    let jacobians = with_derivatives
        .then(|| inverse_derivatives(&mut dynamics.graph, tree, &dynamics.rigid, &dynamics.damping, &acceleration_of));
    // A floating robot's factors keep M's sparsity (eliminated leaves first), so its size is not bounded by a dense
    // solve's.
    let forward = jacobians.as_ref().filter(|_| tree.floats() || n <= MAX_UNROLLED_SOLVE).map(|_| {
        let d = &mut dynamics;
        let assemble = if tree.floats() { floating_forward_derivatives } else { forward_derivatives };
        assemble(&mut d.graph, tree, &d.rigid, &d.damping, &d.mass, &d.bias)
    });
    Derived { dynamics, coriolis, dissipation, dissipation_force, energy, jacobians, forward }
}
