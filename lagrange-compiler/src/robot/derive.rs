//! The derivation of a robot: its recursive algorithms evaluated symbolically ([`super::dynamics`]), the Coriolis
//! matrix and the derivatives of the dynamics by the analytic recursions of [`super::derivatives`] and
//! [`super::forward_derivatives`], and the damping's dissipation.
//!
//! Invariants: every output is a node of the one program of [`Derived::dynamics`], so the emission shares every
//! common subexpression between functions.

use super::derivatives::{InverseJacobians, coriolis_matrix, inverse_derivatives};
use super::dynamics::{Dynamics, acceleration_of, dynamics};
use super::forward_derivatives::{ForwardJacobians, forward_derivatives};
use super::tree::Tree;
use crate::emit::dynamics::MAX_UNROLLED_SOLVE;
use crate::program::NodeId;
use crate::symbolic::Var;

/// Everything the emission writes, as outputs of one program.
pub(crate) struct Derived {
    /// Forward kinematics, M, the bias, gravity, energies and the frames.
    pub(crate) dynamics: Dynamics,
    /// C(q, q̇) in Christoffel form, by rows.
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
    // The Christoffel form's Γ are derivatives by the coordinates, which are the velocities' integrals only for a
    // tree of scalar joints; a floating base's Coriolis matrix is left out (`Multibody` has C v, not C).
    let coriolis = if tree.floats() { Vec::new() } else { coriolis_matrix(&mut dynamics.graph, tree, &dynamics.rigid) };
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
    let jacobians = (with_derivatives && !tree.floats())
        .then(|| inverse_derivatives(&mut dynamics.graph, tree, &dynamics.rigid, &dynamics.damping, &acceleration_of));
    let forward = jacobians.as_ref().filter(|_| n <= MAX_UNROLLED_SOLVE).map(|_| {
        let d = &mut dynamics;
        forward_derivatives(&mut d.graph, tree, &d.rigid, &d.damping, &d.mass, &d.bias)
    });
    Derived { dynamics, coriolis, dissipation, dissipation_force, energy, jacobians, forward }
}
