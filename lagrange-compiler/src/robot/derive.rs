//! The derivation of a robot: its recursive algorithms evaluated symbolically ([`super::dynamics`]), the Coriolis
//! matrix from the mass matrix's derivatives ([`super::christoffel`]) and the damping's dissipation.
//!
//! Invariants: every output is a node of the one program of [`Derived::dynamics`], so the emission shares every
//! common subexpression between functions; `None` only when the program has an operation without a derivative
//! rule, which a URDF tree never produces.

use super::christoffel::coriolis_matrix;
use super::dynamics::{Dynamics, dynamics};
use super::tree::Tree;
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
}

/// Derives the robot `tree` under `gravity`.
pub(crate) fn derive(tree: &Tree, gravity: [f64; 3]) -> Option<Derived> {
    let mut dynamics = dynamics(tree, gravity);
    let n = dynamics.n;
    let coriolis = coriolis_matrix(&mut dynamics.graph, &dynamics.mass)?;
    let g = &mut dynamics.graph;
    let velocities: Vec<NodeId> = (0..n).map(|k| g.var(Var::Vel(index(k)))).collect();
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
    Some(Derived { dynamics, coriolis, dissipation, dissipation_force, energy })
}

fn index(k: usize) -> u16 {
    u16::try_from(k).unwrap_or(u16::MAX)
}
