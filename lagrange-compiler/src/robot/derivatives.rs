//! The partial derivatives of the inverse dynamics, ∂τ/∂q and ∂τ/∂q̇, and the Coriolis matrix, by the analytic
//! recursion of Carpentier and Mansard ("Analytical derivatives of rigid body dynamics algorithms", RSS 2018)
//! evaluated symbolically in the world frame, the geometry folded into constants as for M and C q̇.
//!
//! In the world frame every quantity X of the subtree below joint k moves rigidly with it, ∂X/∂q_k = S_k × X, and
//! such a rigid motion leaves every pairing S_j · F_j unchanged. Only what does not move with the subtree is left:
//! its bodies' velocities change by δv = dV_k = v_λ ×m S_k (λ the parent link) and their accelerations by
//! δa_i = A_k + δv ×m v_i, with A_k = a_λ ×m S_k + v_λ ×m dV_k for a coordinate and A_k = 2 dV_k, δv = S_k for a
//! velocity. A body's force f = I a + v ×f I v then changes by I A_k + B δv with B x = İ x + x ×f h, İ = v ×* I − I v ×
//! the inertia's rate (an inertia with no mass: ḣ = m v₀ + ω × h, Ī̇ = ω×Ī − Ī ω× − h v₀ᵀ − v₀ hᵀ + 2 (v₀·h) 1) and
//! h = I v the momentum. All three are linear in the body, so the subtree's composites I^c, İ^c and h^c carry the
//! sums, and for a joint j
//!
//! ```text
//! j below k (j ≻ k):   ∂τ_j/∂x_k = (I^c_j S_j) · A_k + (İ^c_j S_j − S_j ×f h^c_j) · δv_k
//! j above k (j ⪯ k):   ∂τ_j/∂x_k = S_j · (I^c_k A_k + B^c_k δv_k + [x = q] S_k ×f F_k)
//! ```
//!
//! F_k being the subtree's force from the Newton-Euler pass. I^c_j S_j is the mass matrix's column, so the same
//! nodes serve M and the derivatives. The velocity part depends neither on q̈ nor on gravity, and half of it is the
//! Coriolis matrix in Christoffel form ([`coriolis_matrix`]).
//!
//! A joint of several columns (a floating base's free flyer) is differentiated column by column in the tangent
//! space: x_k is the k-th component of δ in q ⊕ δ, the right (local) perturbation of `pinocchio::integrate`, which
//! moves the child by the world twist S_k δ, so the rule ∂X/∂x_k = S_k × X holds for it as for a scalar joint.
//! Its columns are fixed in its child and move with the subtree too, which changes two things: the entries between
//! two columns of the same joint leave out S_k ×f F_k (a pairing of two quantities that both move is invariant),
//! and a velocity's A_k is dV_k + v ×m S_k with v the child's velocity (the Ṡ q̇ of the columns below), where a
//! scalar joint's v ×m S_k is dV_k itself. Pinocchio's free-flyer derivatives are these (checked to 1e-12 against
//! its recorded `computeRNEADerivatives`).
//!
//! Invariants: every output is a node of the one program, shared with τ and M; the accelerations are nodes given
//! by the caller (the variables q̈ for the residual's Jacobians, the forward dynamics' q̈ for its derivatives);
//! a tree of scalar joints under at most one joint of several columns, whose columns are fixed in its child (the
//! free flyer); damping adds d to ∂τ/∂q̇'s diagonal.

use super::dynamics::{
    ByCoordinate, Inertia, NewtonEuler, Rigid, Sv, add_inertia, apply_inertia, cross_force, cross_motion, newton_euler,
    pair,
};
use super::spatial::{Graph, M3};
use super::tree::Tree;
use crate::program::NodeId;
use crate::symbolic::Var;

/// The inverse dynamics τ(q, q̇, q̈) of the recursive Newton-Euler algorithm and its partial derivatives, each
/// matrix by rows: entry (i, k) is ∂τ_i/∂q_k or ∂τ_i/∂q̇_k.
pub(crate) struct InverseJacobians {
    /// τ(q, q̇, q̈), damping included.
    pub(crate) tau: Vec<NodeId>,
    /// ∂τ/∂q.
    pub(crate) position: Vec<Vec<NodeId>>,
    /// ∂τ/∂q̇.
    pub(crate) velocity: Vec<Vec<NodeId>>,
}

/// τ(q, q̇, q̈) with `accelerations` as q̈ (a node by coordinate), damping included, and its partial derivatives.
pub(crate) fn inverse_derivatives(
    g: &mut Graph,
    tree: &Tree,
    rigid: &Rigid,
    damping: &[f64],
    accelerations: ByCoordinate<'_>,
) -> InverseJacobians {
    let n = tree.dof();
    let zero = g.c(0.0);
    let z: Sv = ([zero; 3], [zero; 3]);
    let NewtonEuler { tau, velocity, acceleration, force } =
        newton_euler(g, tree, &rigid.subspace, &rigid.inertia, Some(accelerations), Some(rigid.gravity));
    let (mut rate, mut momentum) = body_rates(g, rigid, &velocity);
    // The forward pass: each joint's dV and A from its parent's velocity and acceleration.
    let mut motion: Vec<Vec<Motion>> = vec![Vec::new(); tree.joints.len()];
    for (k, joint) in tree.joints.iter().enumerate() {
        let columns = &rigid.subspace[k];
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        let (vp, ap, vc) = (velocity[parent], acceleration[parent], velocity[child]);
        motion[k] = columns
            .iter()
            .map(|&(c, s)| {
                let dv = cross_motion(g, vp, s);
                let (a1, a2) = (cross_motion(g, ap, s), cross_motion(g, vp, dv));
                // A joint of several columns has S fixed in its child, so a velocity's A is dV + v ×m S with v the
                // child's velocity; for one column v ×m S = dV and A = 2 dV is formed where it is used.
                let dqd = (columns.len() > 1).then(|| {
                    let turn = cross_motion(g, vc, s);
                    vadd(g, dv, turn)
                });
                Motion { c, s, dv, dq: vadd(g, a1, a2), dqd }
            })
            .collect();
    }
    // The backward pass, children first: a joint's subtree is complete when it is reached; its terms and its
    // entries with its ancestors follow at once (so that the straight-line code, which keeps the program's order,
    // holds only the ancestors' S, A and dV live), then its subtree joins its parent's.
    let mut position = vec![vec![zero; n]; n];
    let mut velocity_jacobian = vec![vec![zero; n]; n];
    for (k, joint) in tree.joints.iter().enumerate().rev() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        let several = motion[k].len() > 1;
        for mk in &motion[k] {
            let terms = match rigid.composite[child] {
                Some(composite) => {
                    let below =
                        Subtree { composite, rate: rate[child], momentum: momentum[child], force: force[child] };
                    subtree_terms(g, mk, &below)
                }
                None => {
                    let sf = cross_force(g, mk.s, force[child]);
                    Terms { y: z, b: z, fq: sf, own: z, fv: z }
                }
            };
            for &j in &tree.path(child) {
                for mj in &motion[j] {
                    // The joint's own columns move with its child, so S_j ×f F pairs to nothing with them.
                    let fq = if j == k && several { terms.own } else { terms.fq };
                    position[mj.c][mk.c] = pair(g, mj.s, fq);
                    velocity_jacobian[mj.c][mk.c] = pair(g, mj.s, terms.fv);
                    if j != k {
                        // k is below j.
                        let (a, b) = (pair(g, mj.dq, terms.y), pair(g, mj.dv, terms.b));
                        position[mk.c][mj.c] = g.add(a, b);
                        let (a, b) = (pair(g, mj.dqd.unwrap_or(mj.dv), terms.y), pair(g, mj.s, terms.b));
                        // One column's A is 2 dV.
                        let a = if mj.dqd.is_some() { a } else { g.add(a, a) };
                        velocity_jacobian[mk.c][mj.c] = g.add(a, b);
                    }
                }
            }
        }
        join(g, &mut rate, &mut momentum, parent, child);
    }
    let tau: Vec<NodeId> = (0..n)
        .map(|c| {
            let qd = g.var(Var::vel(c));
            let d = g.c(damping[c]);
            let friction = g.mul(d, qd);
            g.add(tau[c], friction)
        })
        .collect();
    for (c, row) in velocity_jacobian.iter_mut().enumerate() {
        let d = g.c(damping[c]);
        row[c] = g.add(row[c], d);
    }
    InverseJacobians { tau, position, velocity: velocity_jacobian }
}

/// The Coriolis matrix in Christoffel form, by rows: C = ½ ∂(C q̇)/∂q̇, since C q̇ = Σ Γ_ijk q̇_j q̇_k is quadratic
/// in q̇ and Γ_ijk symmetric in j and k, that is half the velocity part of [`inverse_derivatives`] without damping
/// (which depends neither on q̈ nor on gravity):
///
/// ```text
/// j ⪯ k:   C_jk = S_j · (I^c_k dV_k + ½ B^c_k S_k)
/// j ≻ k:   C_jk = (I^c_j S_j) · dV_k + ½ (İ^c_j S_j − S_j ×f h^c_j) · S_k
/// ```
///
/// Pinocchio's `computeCoriolisMatrix` is the same recursion. For a joint of several columns (a free flyer) dV_k
/// is Pinocchio's dJ_k = v ×m S_k with v the child's velocity, and the entries between its own columns take the
/// first form: C is then Pinocchio's, with C q̇ the bias's and Ṁ − 2C skew, but no longer ½ ∂(C q̇)/∂q̇ (a floating
/// base's C is not unique). Invariants: I^c_j S_j and the velocities are the mass matrix's and the bias's nodes.
pub(crate) fn coriolis_matrix(g: &mut Graph, tree: &Tree, rigid: &Rigid) -> Vec<Vec<NodeId>> {
    let n = tree.dof();
    let zero = g.c(0.0);
    let half = g.c(0.5);
    let velocity = newton_euler(g, tree, &rigid.subspace, &rigid.inertia, None, None).velocity;
    let (mut rate, mut momentum) = body_rates(g, rigid, &velocity);
    // The forward pass: dV per joint; the backward pass: each joint's terms and its entries with its ancestors.
    let mut motion: Vec<Vec<(usize, Sv, Sv)>> = vec![Vec::new(); tree.joints.len()];
    for (k, joint) in tree.joints.iter().enumerate() {
        let columns = &rigid.subspace[k];
        // dJ = v ×m S with v the child's velocity, Pinocchio's; for one column it is the parent's v_λ ×m S.
        let link = if columns.len() > 1 { &joint.child } else { &joint.parent };
        let v = velocity[tree.link(link)];
        motion[k] = columns.iter().map(|&(c, s)| (c, s, cross_motion(g, v, s))).collect();
    }
    let mut coriolis = vec![vec![zero; n]; n];
    for (k, joint) in tree.joints.iter().enumerate().rev() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        let Some(ic) = rigid.composite[child] else {
            join(g, &mut rate, &mut momentum, parent, child);
            continue;
        };
        for &(ck, sk, dvk) in &motion[k] {
            let y = apply_inertia(g, &ic, sk);
            let is = match &rate[child] {
                Some(r) => apply_inertia(g, r, sk),
                None => ([zero; 3], [zero; 3]),
            };
            let sh = cross_force(g, sk, momentum[child]);
            // ½ (İ^c S − S ×f h^c) and I^c dV + ½ (İ^c S + S ×f h^c).
            let (b, bs) = (vsub(g, is, sh), vadd(g, is, sh));
            let b = (g.vscale(half, b.0), g.vscale(half, b.1));
            let bs = (g.vscale(half, bs.0), g.vscale(half, bs.1));
            let idv = apply_inertia(g, &ic, dvk);
            let f = vadd(g, idv, bs);
            for &j in &tree.path(child) {
                for &(cj, sj, dvj) in &motion[j] {
                    coriolis[cj][ck] = pair(g, sj, f);
                    if j != k {
                        let (a, b) = (pair(g, dvj, y), pair(g, sj, b));
                        coriolis[ck][cj] = g.add(a, b);
                    }
                }
            }
        }
        join(g, &mut rate, &mut momentum, parent, child);
    }
    coriolis
}

/// Each body's inertia rate İ (massless) and momentum h = I v at the links' velocities, to be summed over the
/// subtrees by [`join`].
fn body_rates(g: &mut Graph, rigid: &Rigid, velocity: &[Sv]) -> (Vec<Option<Inertia>>, Vec<Sv>) {
    let zero = g.c(0.0);
    let links = rigid.inertia.len();
    let mut rate: Vec<Option<Inertia>> = vec![None; links];
    let mut momentum: Vec<Sv> = vec![([zero; 3], [zero; 3]); links];
    for l in 0..links {
        if let Some(i) = &rigid.inertia[l] {
            rate[l] = Some(inertia_rate(g, i, velocity[l]));
            momentum[l] = apply_inertia(g, i, velocity[l]);
        }
    }
    (rate, momentum)
}

/// Adds the subtree of `child` into its `parent`'s inertia rate and momentum.
fn join(g: &mut Graph, rate: &mut [Option<Inertia>], momentum: &mut [Sv], parent: usize, child: usize) {
    if let Some(c) = rate[child] {
        rate[parent] = Some(match rate[parent] {
            Some(p) => add_inertia(g, &p, &c),
            None => c,
        });
    }
    let h = momentum[child];
    momentum[parent] = (g.vadd(momentum[parent].0, h.0), g.vadd(momentum[parent].1, h.1));
}

/// A moving joint's column and the changes of its subtree's motion that do not move with it.
#[derive(Clone, Copy)]
struct Motion {
    /// The coordinate.
    c: usize,
    /// S.
    s: Sv,
    /// dV = v_λ ×m S.
    dv: Sv,
    /// A = a_λ ×m S + v_λ ×m dV, for the coordinate.
    dq: Sv,
    /// A = dV + v ×m S for the velocity of a joint of several columns (v its child's velocity); `None` for one
    /// column, whose A is 2 dV.
    dqd: Option<Sv>,
}

/// A joint's subtree: its composite inertia, inertia rate, momentum and force.
struct Subtree {
    composite: Inertia,
    rate: Option<Inertia>,
    momentum: Sv,
    force: Sv,
}

/// What a joint's subtree contributes to the entries of its coordinate with its ancestors'.
struct Terms {
    /// I^c S, the mass matrix's column.
    y: Sv,
    /// İ^c S − S ×f h^c.
    b: Sv,
    /// ∂F/∂q_k = I^c A + B^c dV + S ×f F.
    fq: Sv,
    /// I^c A + B^c dV, what the joint's own columns (which move with F) pair with.
    own: Sv,
    /// ∂F/∂q̇_k = I^c A + B^c S, A = 2 dV for one column.
    fv: Sv,
}

/// The [`Terms`] of joint `m` with the subtree `below`, B^c x = İ^c x + x ×f h^c.
fn subtree_terms(g: &mut Graph, m: &Motion, below: &Subtree) -> Terms {
    let (ic, h) = (&below.composite, below.momentum);
    let y = apply_inertia(g, ic, m.s);
    let (is, idv) = match &below.rate {
        Some(r) => (Some(apply_inertia(g, r, m.s)), Some(apply_inertia(g, r, m.dv))),
        None => (None, None),
    };
    let sh = cross_force(g, m.s, h);
    let zero = g.c(0.0);
    let is = is.unwrap_or(([zero; 3], [zero; 3]));
    let b = vsub(g, is, sh);
    let bs = vadd(g, is, sh);
    let ia = apply_inertia(g, ic, m.dq);
    let dvh = cross_force(g, m.dv, h);
    let bdv = match idv {
        Some(idv) => vadd(g, idv, dvh),
        None => dvh,
    };
    let sf = cross_force(g, m.s, below.force);
    let own = vadd(g, ia, bdv);
    let fq = vadd(g, own, sf);
    let dqd = match m.dqd {
        Some(dqd) => dqd,
        None => vadd(g, m.dv, m.dv),
    };
    let i2dv = apply_inertia(g, ic, dqd);
    let fv = vadd(g, i2dv, bs);
    Terms { y, b, fq, own, fv }
}

/// İ = v ×* I − I v× of a body's world inertia `i` moving at `(ω, v₀)`, an inertia with no mass:
/// ḣ = m v₀ + ω × h and Ī̇ = ω×Ī − Ī ω× − h v₀ᵀ − v₀ hᵀ + 2 (v₀·h) 1, symmetric.
fn inertia_rate(g: &mut Graph, i: &Inertia, (w, v): Sv) -> Inertia {
    let mv = g.vscale(i.m, v);
    let wh = g.cross(w, i.h);
    let h_dot = g.vadd(mv, wh);
    // W = ω×Ī by columns; Ī ω× = −Wᵀ since Ī is symmetric.
    let columns = [0, 1, 2].map(|b| {
        let column = [i.i[0][b], i.i[1][b], i.i[2][b]];
        g.cross(w, column)
    });
    let vh = g.dot(v, i.h);
    let two_vh = g.add(vh, vh);
    let zero = g.c(0.0);
    let mut rate: M3 = [[zero; 3]; 3];
    for a in 0..3 {
        for b in a..3 {
            let turn = g.add(columns[b][a], columns[a][b]);
            let (x, y) = (g.mul(i.h[a], v[b]), g.mul(v[a], i.h[b]));
            let outer = g.add(x, y);
            let mut e = g.sub(turn, outer);
            if a == b {
                e = g.add(e, two_vh);
            }
            rate[a][b] = e;
            rate[b][a] = e;
        }
    }
    Inertia { m: zero, h: h_dot, i: rate }
}

/// The sum of two spatial vectors.
fn vadd(g: &mut Graph, a: Sv, b: Sv) -> Sv {
    (g.vadd(a.0, b.0), g.vadd(a.1, b.1))
}

/// The difference of two spatial vectors.
fn vsub(g: &mut Graph, a: Sv, b: Sv) -> Sv {
    (g.vsub(a.0, b.0), g.vsub(a.1, b.1))
}
