//! The solves a program owns: inverse dynamics τ = M q̈ + b and forward dynamics M q̈ = τ − b by an unrolled LDLᵀ
//! factorization, or Cramer's rule for two coordinates, with the pivots the emission tests.
//!
//! Invariants: every node is pushed through [`Program::push`], so the solves share the program's subexpressions;
//! the pivots' left and right sides are outputs after q̈, in coordinate order.

use super::{Node, NodeId, Program};
use crate::symbolic::Var;

/// Inverse dynamics τ = M q̈ + b in the program, from M (by rows) and the bias b: its outputs are τ, reading the
/// accelerations as `Var::Acc`.
pub(crate) fn inverse_dynamics(program: &mut Program, m: &[Vec<NodeId>], b: &[NodeId]) -> Vec<NodeId> {
    let n = b.len();
    let acc: Vec<NodeId> = (0..n).map(|k| program.push(Node::Var(Var::acc(k)))).collect();
    (0..n)
        .map(|i| {
            let mut sum = b[i];
            for j in 0..n {
                let p = program.push(Node::Mul(m[i][j], acc[j]));
                sum = program.push(Node::Add(sum, p));
            }
            sum
        })
        .collect()
}

/// Forward dynamics in the program: the solve of M q̈ = τ − b, reading the generalized forces as `Var::Force`, by
/// Cramer's rule for two coordinates (one division, where the unrolled LDLᵀ needs two in sequence) and by an
/// unrolled LDLᵀ beyond.
///
/// Its outputs are q̈, then for each coordinate k the two sides of its pivot test `left_k > 4·N·ε · right_k`, which
/// holds for every k exactly when M is positive definite to working precision (NaN fails it): all left sides, then
/// all right sides. For the LDLᵀ, `left_k` is the pivot d_k and `right_k` is m_kk. For Cramer's rule the first test
/// is the same (d₀ = m₀₀) and the second is the first multiplied through by d₀ > 0: `det > 4·N·ε · m₀₀ m₁₁`, so the
/// pivot d₁ = det / m₀₀ (see [`pivot_divisor`]) is only computed when a test fails.
pub(crate) fn forward_dynamics(program: &mut Program, m: &[Vec<NodeId>], b: &[NodeId]) -> Vec<NodeId> {
    let n = b.len();
    let rhs: Vec<NodeId> = (0..n)
        .map(|i| {
            let t = program.push(Node::Var(Var::force(i)));
            program.push(Node::Sub(t, b[i]))
        })
        .collect();
    if n == CRAMER_SIZE {
        return cramer_solve(program, m, &rhs);
    }
    let (solution, pivots) = ldl_solve(program, m, &rhs);
    let mut outputs = solution;
    outputs.extend(&pivots);
    outputs.extend((0..n).map(|k| m[k][k]));
    outputs
}

/// The partial derivatives of the forward dynamics from those of the residual r = M q̈ + b − τ at the forward
/// dynamics' q̈: ∂q̈/∂q = −M⁻¹ ∂r/∂q, ∂q̈/∂q̇ = −M⁻¹ ∂r/∂q̇ and ∂q̈/∂τ = M⁻¹, matrices by rows.
///
/// Every solve is the forward dynamics' own (Cramer's rule for two coordinates, the unrolled LDLᵀ beyond), so the
/// factorization is the nodes [`forward_dynamics`] built and is computed once in a function that returns both;
/// M⁻¹ is read from the columns of the smaller index, whose entries at and below the diagonal the back
/// substitution computes first, so the entries above it are never emitted.
pub(crate) fn forward_sensitivities(
    program: &mut Program,
    m: &[Vec<NodeId>],
    position: &[Vec<NodeId>],
    velocity: &[Vec<NodeId>],
) -> [Vec<Vec<NodeId>>; 3] {
    let n = m.len();
    let position = minus_solved(program, m, position);
    let velocity = minus_solved(program, m, velocity);
    let (zero, one) = (program.constant(0.0), program.constant(1.0));
    let columns: Vec<Vec<NodeId>> = (0..n)
        .map(|k| {
            let unit: Vec<NodeId> = (0..n).map(|i| if i == k { one } else { zero }).collect();
            solve_with(program, m, &unit)
        })
        .collect();
    let inverse = (0..n).map(|i| (0..n).map(|k| columns[k.min(i)][k.max(i)]).collect()).collect();
    [position, velocity, inverse]
}

/// [`forward_sensitivities`] for a system whose inputs u enter through the generalized force Q(q, q̇, u): the
/// residual is r = M q̈ + b − Q, and the third matrix is ∂q̈/∂u = −M⁻¹ ∂r/∂u (`N` × `NU`, by rows) instead of M⁻¹.
pub(crate) fn input_sensitivities(
    program: &mut Program,
    m: &[Vec<NodeId>],
    [position, velocity, input]: [&[Vec<NodeId>]; 3],
) -> [Vec<Vec<NodeId>>; 3] {
    [minus_solved(program, m, position), minus_solved(program, m, velocity), minus_solved(program, m, input)]
}

/// x = M⁻¹ r by the forward dynamics' own solve: Cramer's rule for two coordinates, the unrolled LDLᵀ beyond.
fn solve_with(program: &mut Program, m: &[Vec<NodeId>], r: &[NodeId]) -> Vec<NodeId> {
    let n = m.len();
    if n == CRAMER_SIZE { cramer_solve(program, m, r)[..n].to_vec() } else { ldl_solve(program, m, r).0 }
}

/// −M⁻¹ J for J given by rows (`N` rows of any number of columns), solved a column at a time and returned by rows.
fn minus_solved(program: &mut Program, m: &[Vec<NodeId>], j: &[Vec<NodeId>]) -> Vec<Vec<NodeId>> {
    let n = m.len();
    let width = j.first().map_or(0, Vec::len);
    let columns: Vec<Vec<NodeId>> = (0..width)
        .map(|k| {
            let column: Vec<NodeId> = (0..n).map(|i| j[i][k]).collect();
            solve_with(program, m, &column).into_iter().map(|x| program.push(Node::Neg(x))).collect()
        })
        .collect();
    (0..n).map(|i| (0..width).map(|k| columns[k][i]).collect()).collect()
}

/// The number of coordinates whose forward dynamics is solved by Cramer's rule.
pub(crate) const CRAMER_SIZE: usize = 2;

/// The pivot a failed test `k` of [`forward_dynamics`] reports is its left side divided by the left side this
/// returns, if any: d₁ = det / m₀₀ for Cramer's second test; the LDLᵀ's left sides are the pivots themselves.
pub(crate) fn pivot_divisor(n: usize, k: usize) -> Option<usize> {
    (n == CRAMER_SIZE && k == 1).then_some(0)
}

/// x = M⁻¹ r for a 2 × 2 symmetric `m` by Cramer's rule, with the two sides of the pivot tests of
/// [`forward_dynamics`]. `m` is given by rows; only its lower triangle is read.
fn cramer_solve(program: &mut Program, m: &[Vec<NodeId>], r: &[NodeId]) -> Vec<NodeId> {
    let (m00, m10, m11) = (m[0][0], m[1][0], m[1][1]);
    let diagonal = program.push(Node::Mul(m00, m11));
    let square = program.push(Node::Mul(m10, m10));
    let det = program.push(Node::Sub(diagonal, square));
    let one = program.constant(1.0);
    let inverse = program.push(Node::Div(one, det));
    let (a, c) = (program.push(Node::Mul(m11, r[0])), program.push(Node::Mul(m10, r[1])));
    let first = program.push(Node::Sub(a, c));
    let (a, c) = (program.push(Node::Mul(m00, r[1])), program.push(Node::Mul(m10, r[0])));
    let second = program.push(Node::Sub(a, c));
    let x0 = program.push(Node::Mul(first, inverse));
    let x1 = program.push(Node::Mul(second, inverse));
    vec![x0, x1, m00, det, m00, diagonal]
}

/// The solution of `m x = r` for a symmetric positive definite `m` by an unrolled LDLᵀ factorization, and the
/// pivots `d`, which are all positive exactly when `m` is positive definite.
///
/// `m` is given by rows; only its lower triangle is read. With `w_ij = L_ij d_j` kept from the elimination,
/// `d_j = m_jj − Σ_k L_jk w_jk` and `L_ij = (m_ij − Σ_k L_ik w_jk) / d_j`, then `L y = r`, `z = y / d`, `Lᵀ x = z`:
/// one division per pivot and no square root.
pub(crate) fn ldl_solve(program: &mut Program, m: &[Vec<NodeId>], r: &[NodeId]) -> (Vec<NodeId>, Vec<NodeId>) {
    let n = r.len();
    let one = program.constant(1.0);
    let mut l = vec![vec![one; n]; n];
    let mut w = vec![vec![one; n]; n];
    let mut d = Vec::with_capacity(n);
    let mut inv = Vec::with_capacity(n);
    for j in 0..n {
        let mut dj = m[j][j];
        for k in 0..j {
            let p = program.push(Node::Mul(l[j][k], w[j][k]));
            dj = program.push(Node::Sub(dj, p));
        }
        let ij = program.push(Node::Div(one, dj));
        d.push(dj);
        inv.push(ij);
        for i in j + 1..n {
            let mut sij = m[i][j];
            for k in 0..j {
                let p = program.push(Node::Mul(l[i][k], w[j][k]));
                sij = program.push(Node::Sub(sij, p));
            }
            w[i][j] = sij;
            l[i][j] = program.push(Node::Mul(sij, ij));
        }
    }
    let mut y = Vec::with_capacity(n);
    for i in 0..n {
        let mut yi = r[i];
        for k in 0..i {
            let p = program.push(Node::Mul(l[i][k], y[k]));
            yi = program.push(Node::Sub(yi, p));
        }
        y.push(yi);
    }
    let mut x = vec![one; n];
    for i in (0..n).rev() {
        let mut xi = program.push(Node::Mul(y[i], inv[i]));
        for k in i + 1..n {
            let p = program.push(Node::Mul(l[k][i], x[k]));
            xi = program.push(Node::Sub(xi, p));
        }
        x[i] = xi;
    }
    (x, d)
}
