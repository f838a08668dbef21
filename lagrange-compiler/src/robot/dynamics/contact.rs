//! The contact-constrained dynamics of a floating robot as one program: M = Lᵀ D L factored from the leaves (the
//! tree's order reversed, so that M_ij ≠ 0 only for an ancestor pair and no fill-in occurs: every structural zero is
//! the constant zero and folds), the unconstrained v̇₀ = M⁻¹ (τ − b), Z = L⁻ᵀ Jᵀ (each contact's column stays on its
//! path to the root), the Schur complement G = J M⁻¹ Jᵀ = Zᵀ D⁻¹ Z and the right side −(J v̇₀ + γ); the emission
//! finishes v̇ = v̇₀ + L⁻¹ D⁻¹ Z λ at run time over L's nonzero entries.
//!
//! Invariants: in the reversed order (index i is velocity n − 1 − i) L is unit lower triangular with L_ik ≠ 0 only
//! for k a descendant of i; the pivots are D's, by velocity, each tested against M's diagonal as the unrolled LDLᵀ.

use crate::program::{Node, NodeId, Program};
use crate::symbolic::Var;

/// The program outputs of the contact dynamics.
pub(crate) struct ContactSolve {
    /// v̇₀ = M⁻¹ (τ − b), by velocity.
    pub(crate) unconstrained: Vec<NodeId>,
    /// Z = L⁻ᵀ Jᵀ, n × k by rows, in the reversed order.
    pub(crate) z: Vec<NodeId>,
    /// 1 / D, in the reversed order.
    pub(crate) inverse_pivots: Vec<NodeId>,
    /// L's entries that are not the constant zero: (row, column) in the reversed order, row > column.
    pub(crate) lower: Vec<(usize, usize)>,
    /// Their values, in the order of `lower`.
    pub(crate) lower_values: Vec<NodeId>,
    /// G = J M⁻¹ Jᵀ, k × k by rows.
    pub(crate) schur: Vec<NodeId>,
    /// −(J v̇₀ + γ).
    pub(crate) rhs: Vec<NodeId>,
    /// The pivots D, by velocity.
    pub(crate) pivots: Vec<NodeId>,
    /// M's diagonal, the pivots' scales, by velocity.
    pub(crate) diagonal: Vec<NodeId>,
}

impl ContactSolve {
    /// Every output, in the order of the fields.
    pub(crate) fn outputs(&self) -> Vec<NodeId> {
        [
            &self.unconstrained,
            &self.z,
            &self.inverse_pivots,
            &self.lower_values,
            &self.schur,
            &self.rhs,
            &self.pivots,
            &self.diagonal,
        ]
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
    let at = |i: usize| n - 1 - i;
    let one = program.constant(1.0);
    let zero = program.constant(0.0);
    // LDLᵀ in the reversed order: with w_ij = L_ij d_j, d_j = m_jj − Σ L_jk w_jk, L_ij = (m_ij − Σ L_ik w_jk) / d_j.
    let mut l = vec![vec![zero; n]; n];
    let mut w = vec![vec![zero; n]; n];
    let mut d = Vec::with_capacity(n);
    let mut inv = Vec::with_capacity(n);
    for j in 0..n {
        let mut dj = mass[at(j)][at(j)];
        for c in 0..j {
            let p = program.push(Node::Mul(l[j][c], w[j][c]));
            dj = program.push(Node::Sub(dj, p));
        }
        let ij = program.push(Node::Div(one, dj));
        d.push(dj);
        inv.push(ij);
        for i in j + 1..n {
            let mut sij = mass[at(i)][at(j)];
            for c in 0..j {
                let p = program.push(Node::Mul(l[i][c], w[j][c]));
                sij = program.push(Node::Sub(sij, p));
            }
            w[i][j] = sij;
            l[i][j] = program.push(Node::Mul(sij, ij));
        }
    }
    // L y = r, from the leaves towards the root.
    let forward = |program: &mut Program, r: &[NodeId]| -> Vec<NodeId> {
        let mut y: Vec<NodeId> = Vec::with_capacity(n);
        for i in 0..n {
            let mut yi = r[at(i)];
            for c in 0..i {
                let p = program.push(Node::Mul(l[i][c], y[c]));
                yi = program.push(Node::Sub(yi, p));
            }
            y.push(yi);
        }
        y
    };
    let force: Vec<NodeId> = (0..n)
        .map(|i| {
            let t = program.push(Node::Var(Var::force(i)));
            program.push(Node::Sub(t, bias[i]))
        })
        .collect();
    let y = forward(program, &force);
    let mut x = vec![zero; n];
    for i in (0..n).rev() {
        let mut xi = program.push(Node::Mul(y[i], inv[i]));
        for c in i + 1..n {
            let p = program.push(Node::Mul(l[c][i], x[c]));
            xi = program.push(Node::Sub(xi, p));
        }
        x[i] = xi;
    }
    let unconstrained: Vec<NodeId> = (0..n).map(|c| x[at(c)]).collect();
    let columns: Vec<Vec<NodeId>> = jacobian.iter().map(|row| forward(program, row)).collect();
    let dot = |program: &mut Program, a: &[NodeId], b: &[NodeId]| -> NodeId {
        a.iter().zip(b).fold(zero, |acc, (&x, &y)| {
            let p = program.push(Node::Mul(x, y));
            program.push(Node::Add(acc, p))
        })
    };
    let scaled: Vec<Vec<NodeId>> =
        columns.iter().map(|c| (0..n).map(|i| program.push(Node::Mul(c[i], inv[i]))).collect()).collect();
    let mut schur = vec![zero; k * k];
    for r in 0..k {
        for s in r..k {
            // G_rs = Σ_i Z_ir Z_is / D_i, over the velocities both contacts' paths share.
            let e = dot(program, &scaled[r], &columns[s]);
            schur[r * k + s] = e;
            schur[s * k + r] = e;
        }
    }
    let rhs: Vec<NodeId> = (0..k)
        .map(|r| {
            let j = dot(program, &jacobian[r], &unconstrained);
            let e = program.push(Node::Add(j, gamma[r]));
            program.push(Node::Neg(e))
        })
        .collect();
    let z: Vec<NodeId> = (0..n).flat_map(|i| columns.iter().map(move |c| c[i])).collect();
    let is_zero =
        |program: &Program, a: NodeId| matches!(program.node(a), Node::Const(bits) if f64::from_bits(bits) == 0.0);
    let lower: Vec<(usize, usize)> =
        (0..n).flat_map(|i| (0..i).map(move |c| (i, c))).filter(|&(i, c)| !is_zero(program, l[i][c])).collect();
    let lower_values = lower.iter().map(|&(i, c)| l[i][c]).collect();
    let pivots = (0..n).map(|c| d[at(c)]).collect();
    let diagonal = (0..n).map(|i| mass[i][i]).collect();
    ContactSolve { unconstrained, z, inverse_pivots: inv, lower, lower_values, schur, rhs, pivots, diagonal }
}
