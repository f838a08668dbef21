//! The partial derivatives of the forward dynamics q̈ = M⁻¹ (τ − b) as one program: q̈ by the forward dynamics'
//! own unrolled solve, ∂τ/∂q and ∂τ/∂q̇ of the inverse dynamics at that q̈ ([`super::derivatives`]), then
//! ∂q̈/∂q = −M⁻¹ ∂τ/∂q, ∂q̈/∂q̇ = −M⁻¹ ∂τ/∂q̇ and ∂q̈/∂τ = M⁻¹ through the same LDLᵀ factors.
//!
//! A floating robot ([`floating_forward_derivatives`]) factors M leaves first: M = P Lᵀ D L Pᵀ with P reversing the
//! velocities, which are ordered parents first, so eliminating a joint fills in only entries of its ancestors, which
//! are nonzero already, and the factors keep the branch-induced sparsity of M (Featherstone's LTDL); the zeros are
//! constants, so the unrolled solves do no work on them, nor on the zero columns of ∂τ/∂q (a free flyer's
//! translation, to which gravity is blind).
//!
//! Invariants: M, b, q̈ and the factorization are the nodes the forward dynamics is made of (the program
//! hash-conses them), so each is computed once in a function that returns all of them; for a fixed base the pivot
//! tests are the forward dynamics' own, so a derivative is refused exactly where the forward dynamics is; for a
//! floating base a failed test reports the forward dynamics' error.

use super::derivatives::inverse_derivatives;
use super::dynamics::Rigid;
use super::spatial::Graph;
use super::tree::Tree;
use crate::program::{NodeId, forward_dynamics, forward_sensitivities, ldl_solve};
use crate::symbolic::Var;

/// The forward dynamics and its partial derivatives, matrices by rows.
pub(crate) struct ForwardJacobians {
    /// The outputs of [`crate::program::forward_dynamics`]: q̈, then the two sides of each pivot test.
    pub(crate) solve: Vec<NodeId>,
    /// ∂q̈/∂q.
    pub(crate) position: Vec<Vec<NodeId>>,
    /// ∂q̈/∂q̇.
    pub(crate) velocity: Vec<Vec<NodeId>>,
    /// ∂q̈/∂τ = M⁻¹.
    pub(crate) input: Vec<Vec<NodeId>>,
}

/// The forward dynamics of the tree with mass matrix `mass` and bias `bias` (damping included), and its
/// derivatives.
pub(crate) fn forward_derivatives(
    g: &mut Graph,
    tree: &Tree,
    rigid: &Rigid,
    damping: &[f64],
    mass: &[Vec<NodeId>],
    bias: &[NodeId],
) -> ForwardJacobians {
    let n = bias.len();
    let solve = forward_dynamics(&mut g.program, mass, bias);
    let qdd = solve[..n].to_vec();
    let inverse = inverse_derivatives(g, tree, rigid, damping, &|_: &mut Graph, c: usize| qdd[c]);
    let [position, velocity, input] = forward_sensitivities(&mut g.program, mass, &inverse.position, &inverse.velocity);
    ForwardJacobians { solve, position, velocity, input }
}

/// The forward dynamics of a floating robot and its derivatives, as [`forward_derivatives`] but through the
/// factorization M = P Lᵀ D L Pᵀ eliminating the velocities last to first (leaves before the base). The solve's
/// outputs are v̇ in the velocities' order, then the pivots and M's diagonal entries in the order of elimination
/// (velocity n − 1 first), the two sides of the tests `d_k > 4·N·ε·m_kk`.
pub(crate) fn floating_forward_derivatives(
    g: &mut Graph,
    tree: &Tree,
    rigid: &Rigid,
    damping: &[f64],
    mass: &[Vec<NodeId>],
    bias: &[NodeId],
) -> ForwardJacobians {
    let n = bias.len();
    let r = |i: usize| n - 1 - i;
    let permuted: Vec<Vec<NodeId>> = (0..n).map(|i| (0..n).map(|j| mass[r(i)][r(j)]).collect()).collect();
    // x = M⁻¹ b for b in the velocities' order, through the permuted factors.
    let solve = |g: &mut Graph, b: &[NodeId]| -> (Vec<NodeId>, Vec<NodeId>) {
        let b: Vec<NodeId> = (0..n).map(|i| b[r(i)]).collect();
        let (x, pivots) = ldl_solve(&mut g.program, &permuted, &b);
        ((0..n).map(|i| x[r(i)]).collect(), pivots)
    };
    let rhs: Vec<NodeId> = (0..n)
        .map(|i| {
            let t = g.var(Var::force(i));
            g.sub(t, bias[i])
        })
        .collect();
    let (qdd, pivots) = solve(g, &rhs);
    let mut outputs = qdd.clone();
    outputs.extend(&pivots);
    outputs.extend((0..n).map(|k| permuted[k][k]));
    let inverse = inverse_derivatives(g, tree, rigid, damping, &|_: &mut Graph, c: usize| qdd[c]);
    let minus_solved = |g: &mut Graph, j: &[Vec<NodeId>]| -> Vec<Vec<NodeId>> {
        let columns: Vec<Vec<NodeId>> = (0..n)
            .map(|k| {
                let column: Vec<NodeId> = (0..n).map(|i| j[i][k]).collect();
                solve(g, &column).0.into_iter().map(|x| g.neg(x)).collect()
            })
            .collect();
        (0..n).map(|i| (0..n).map(|k| columns[k][i]).collect()).collect()
    };
    let position = minus_solved(g, &inverse.position);
    let velocity = minus_solved(g, &inverse.velocity);
    let (zero, one) = (g.c(0.0), g.c(1.0));
    let columns: Vec<Vec<NodeId>> = (0..n)
        .map(|k| {
            let unit: Vec<NodeId> = (0..n).map(|i| if i == k { one } else { zero }).collect();
            solve(g, &unit).0
        })
        .collect();
    // M⁻¹ is symmetric: entry (i, k) is read from the column of the larger index (the smaller in the order of
    // elimination), whose entries at and beyond it the back substitution computes first.
    let input = (0..n).map(|i| (0..n).map(|k| columns[k.max(i)][k.min(i)]).collect()).collect();
    ForwardJacobians { solve: outputs, position, velocity, input }
}
