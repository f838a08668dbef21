//! The Coriolis matrix in Christoffel form, C_ij = Σ_k Γ_ijk q̇_k with Γ_ijk = ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j −
//! ∂M_jk/∂q_i), from derivatives of the mass matrix's program taken in forward mode.
//!
//! Invariants: a derivative is a program over the same nodes (a node's derivative is built from its operands'
//! values and derivatives, once per node and coordinate), so the partial derivatives of M share every
//! subexpression with M itself and with each other; with this C, Ṁ − 2C is skew-symmetric.

use super::spatial::Graph;
use crate::program::{Node, NodeId};
use crate::symbolic::Var;

/// The derivatives ∂out/∂v of `outputs`; `None` for an operation without a derivative rule here (the robot
/// programs use only arithmetic and `sin`, `cos`).
pub(crate) fn derivatives(g: &mut Graph, outputs: &[NodeId], v: Var) -> Option<Vec<NodeId>> {
    let count = g.program.len();
    let live = g.program.reachable(outputs);
    let zero = g.c(0.0);
    let one = g.c(1.0);
    let mut d: Vec<NodeId> = vec![zero; count];
    for i in 0..count {
        if !live[i] {
            continue;
        }
        let id = NodeId::from_index(i);
        d[i] = match g.program.node(id) {
            Node::Var(w) => {
                if w == v {
                    one
                } else {
                    zero
                }
            }
            Node::Const(_) => zero,
            Node::Add(a, b) => g.add(d[a.index()], d[b.index()]),
            Node::Sub(a, b) => g.sub(d[a.index()], d[b.index()]),
            Node::Mul(a, b) => {
                let (x, y) = (g.mul(d[a.index()], b), g.mul(a, d[b.index()]));
                g.add(x, y)
            }
            Node::Neg(a) => g.neg(d[a.index()]),
            Node::Sin(a) => {
                let c = g.cos(a);
                g.mul(c, d[a.index()])
            }
            Node::Cos(a) => {
                let s = g.sin(a);
                let ds = g.mul(s, d[a.index()]);
                g.neg(ds)
            }
            _ => return None,
        };
    }
    Some(outputs.iter().map(|o| d[o.index()]).collect())
}

/// C(q, q̇) by rows from M(q) by rows.
pub(crate) fn coriolis_matrix(g: &mut Graph, mass: &[Vec<NodeId>]) -> Option<Vec<Vec<NodeId>>> {
    let n = mass.len();
    let flat: Vec<NodeId> = mass.iter().flatten().copied().collect();
    // dm[k][i][j] = ∂M_ij/∂q_k.
    let mut dm = Vec::with_capacity(n);
    for k in 0..n {
        let d = derivatives(g, &flat, Var::Coord(u16::try_from(k).ok()?))?;
        dm.push(d.chunks(n).map(<[NodeId]>::to_vec).collect::<Vec<_>>());
    }
    let half = g.c(0.5);
    let mut c = vec![vec![g.c(0.0); n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut terms = Vec::with_capacity(n);
            for k in 0..n {
                let a = g.add(dm[k][i][j], dm[j][i][k]);
                let gamma = g.sub(a, dm[i][j][k]);
                let qd = g.var(Var::Vel(u16::try_from(k).ok()?));
                terms.push(g.mul(gamma, qd));
            }
            let sum = g.sum(terms);
            c[i][j] = g.mul(half, sum);
        }
    }
    Some(c)
}
