//! The contact-constrained dynamics of a floating robot as one program: M = Lᵀ D L factored from the leaves (the
//! tree's order reversed, so that M_ij ≠ 0 only for an ancestor pair and no fill-in occurs: every structural zero is
//! the constant zero and folds), the unconstrained v̇₀ = M⁻¹ (τ − b), Y = M⁻¹ Jᵀ through the same factor (L⁻ᵀ Jᵀ keeps
//! each contact's column on its path to the root), the Schur complement G = J Y and the right side −(J v̇₀ + γ).
//!
//! Invariants: the factor's nodes are the same for every solve (the program makes equal subexpressions one node),
//! so it is computed once; the pivots are D's, by velocity, each tested against M's diagonal as the unrolled LDLᵀ.

use crate::program::{NodeId, Program, ldl_solve};
use crate::symbolic::Var;

/// The program outputs of the contact dynamics, each block by rows.
pub(crate) struct ContactSolve {
    /// v̇₀ = M⁻¹ (τ − b).
    pub(crate) unconstrained: Vec<NodeId>,
    /// Y = M⁻¹ Jᵀ, n × k by rows.
    pub(crate) response: Vec<NodeId>,
    /// G = J M⁻¹ Jᵀ, k × k by rows.
    pub(crate) schur: Vec<NodeId>,
    /// −(J v̇₀ + γ).
    pub(crate) rhs: Vec<NodeId>,
    /// The pivots of M's factor, by velocity.
    pub(crate) pivots: Vec<NodeId>,
    /// M's diagonal, the pivots' scales.
    pub(crate) diagonal: Vec<NodeId>,
}

impl ContactSolve {
    /// Every output, in the order of the fields.
    pub(crate) fn outputs(&self) -> Vec<NodeId> {
        [&self.unconstrained, &self.response, &self.schur, &self.rhs, &self.pivots, &self.diagonal]
            .into_iter()
            .flatten()
            .copied()
            .collect()
    }
}

/// The contact solve of M (by rows, n × n), the bias b, the contact rows J (k rows of n) and their bias γ.
pub(crate) fn contact_solve(
    program: &mut Program,
    mass: &[Vec<NodeId>],
    bias: &[NodeId],
    jacobian: &[Vec<NodeId>],
    gamma: &[NodeId],
) -> ContactSolve {
    let n = bias.len();
    let k = jacobian.len();
    // The depth-first order reversed: every joint comes before its ancestors, so LDLᵀ in this order is M = Lᵀ D L.
    let reversed: Vec<Vec<NodeId>> = (0..n).map(|i| (0..n).map(|j| mass[n - 1 - i][n - 1 - j]).collect()).collect();
    let solve = |program: &mut Program, r: &[NodeId]| -> (Vec<NodeId>, Vec<NodeId>) {
        let r: Vec<NodeId> = (0..n).map(|i| r[n - 1 - i]).collect();
        let (x, d) = ldl_solve(program, &reversed, &r);
        ((0..n).map(|i| x[n - 1 - i]).collect(), (0..n).map(|i| d[n - 1 - i]).collect())
    };
    let force: Vec<NodeId> = (0..n)
        .map(|i| {
            let t = program.push(crate::program::Node::Var(Var::force(i)));
            program.push(crate::program::Node::Sub(t, bias[i]))
        })
        .collect();
    let (unconstrained, pivots) = solve(program, &force);
    let columns: Vec<Vec<NodeId>> = jacobian.iter().map(|row| solve(program, row).0).collect();
    let dot = |program: &mut Program, a: &[NodeId], b: &[NodeId]| -> NodeId {
        let zero = program.constant(0.0);
        a.iter().zip(b).fold(zero, |acc, (&x, &y)| {
            let p = program.push(crate::program::Node::Mul(x, y));
            program.push(crate::program::Node::Add(acc, p))
        })
    };
    let zero = program.constant(0.0);
    let mut schur = vec![zero; k * k];
    for r in 0..k {
        for s in r..k {
            // G_rs = J_s · Y_r, over the velocities of contact s's path only (J_s is zero elsewhere).
            let e = dot(program, &jacobian[s], &columns[r]);
            schur[r * k + s] = e;
            schur[s * k + r] = e;
        }
    }
    let rhs: Vec<NodeId> = (0..k)
        .map(|r| {
            let j = dot(program, &jacobian[r], &unconstrained);
            let e = program.push(crate::program::Node::Add(j, gamma[r]));
            program.push(crate::program::Node::Neg(e))
        })
        .collect();
    let response: Vec<NodeId> = (0..n).flat_map(|i| columns.iter().map(move |c| c[i])).collect();
    let diagonal = (0..n).map(|i| mass[i][i]).collect();
    ContactSolve { unconstrained, response, schur, rhs, pivots, diagonal }
}
