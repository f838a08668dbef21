//! The recursive algorithms of a floating robot in the links' own frames, as Pinocchio runs them: the inverse
//! dynamics by the recursive Newton-Euler algorithm and the forward dynamics by the articulated-body algorithm
//! (ABA), each linear in the joints, with every body's inertia a constant and each joint's transform its constant
//! placement and its elementary motion.
//!
//! Conventions: a spatial motion (ω, v) and force (n, f) are in the body's frame, v the velocity of the body's origin
//! and n the moment about it; a body is a moving joint's child with every link fixed to it (their inertias merged in
//! f64 at compile time), or the root. The free flyer's quaternion enters only gravity, through the rotation of
//! q/|q| (divided by |q|² once).
//!
//! Invariants: the programs read q, v, and a (inverse) or τ (forward) and nothing else; the forward dynamics' pivots
//! are the ABA's D_i = S_iᵀ I^A_i S_i of the scalar joints and the LDLᵀ pivots of the base's 6 × 6 articulated
//! inertia, all positive exactly when M is positive definite (M = Lᵀ D L in the tree's leaf-first order).

use super::super::spatial::{Graph, M3, V3, rpy_matrix, transpose};
use super::super::tree::{JointKind, Tree};
use super::{Sv, apply_inertia, cross_force, cross_motion, quaternion_rotation};
use crate::program::NodeId;
use crate::symbolic::Var;

/// A symmetric 6 × 6 matrix acting on (ω, v): (n, f) = (A ω + B v, Bᵀ ω + C v), its blocks by rows.
#[derive(Clone, Copy)]
struct Sym6 {
    a: M3,
    b: M3,
    c: M3,
}

/// A constant placement: rotation (child axes in the parent's) and translation (the child's origin in the parent).
#[derive(Clone, Copy)]
struct Placement {
    rotation: [[f64; 3]; 3],
    translation: [f64; 3],
}

impl Placement {
    const IDENTITY: Placement =
        Placement { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0; 3] };

    /// `self` then `next` (next's placement in self's child frame).
    fn then(&self, next: &Placement) -> Placement {
        let r = &self.rotation;
        let mut rotation = [[0.0; 3]; 3];
        for (i, row) in rotation.iter_mut().enumerate() {
            for (j, e) in row.iter_mut().enumerate() {
                *e = (0..3).map(|k| r[i][k] * next.rotation[k][j]).sum();
            }
        }
        let translation =
            [0, 1, 2].map(|i| self.translation[i] + (0..3).map(|k| r[i][k] * next.translation[k]).sum::<f64>());
        Placement { rotation, translation }
    }
}

/// A body's mass, first moment and rotational inertia about its origin, in f64.
pub(super) type Constants = (f64, [f64; 3], [[f64; 3]; 3]);

/// A moving joint between two bodies: the parent body, its placement in the parent body's frame, its kind, axis and
/// velocity index.
pub(super) struct Link {
    pub(super) parent: usize,
    placement: Placement,
    pub(super) kind: JointKind,
    pub(super) axis: [f64; 3],
    pub(super) coordinate: usize,
    configuration: usize,
}

/// The bodies of a floating tree: body 0 is the root (the world), body b ≥ 1 the child of `joints[b − 1]`.
pub(super) struct Bodies {
    /// The moving joints, parents before children.
    pub(super) joints: Vec<Link>,
    /// Each body's mass, first moment and rotational inertia about its origin, in its frame.
    pub(super) inertia: Vec<Option<Constants>>,
    /// Each link's body and its placement in the body's frame.
    link: Vec<(usize, Placement)>,
}

/// The bodies of `tree`, `None` when a floating joint is not a child of the root (then the world-frame programs are
/// used).
pub(super) fn bodies(tree: &Tree) -> Option<Bodies> {
    let links = tree.links.len();
    // Each link's body and its placement in the body's frame.
    let mut body: Vec<(usize, Placement)> = vec![(0, Placement::IDENTITY); links];
    let mut joints: Vec<Link> = Vec::new();
    for (k, joint) in tree.joints.iter().enumerate() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        let (pb, at) = body[parent];
        let origin = Placement { rotation: rpy_matrix(joint.origin.rpy), translation: joint.origin.xyz };
        let placement = at.then(&origin);
        match tree.coordinate[k] {
            Some(c) if joint.moves() => {
                if joint.kind == JointKind::Floating && pb != 0 {
                    return None;
                }
                joints.push(Link {
                    parent: pb,
                    placement,
                    kind: joint.kind,
                    axis: joint.axis,
                    coordinate: c,
                    configuration: tree.configuration[k].unwrap_or(c),
                });
                body[child] = (joints.len(), Placement::IDENTITY);
            }
            _ => body[child] = (pb, placement),
        }
    }
    let mut inertia: Vec<Option<Constants>> = vec![None; joints.len() + 1];
    for (l, link) in tree.links.iter().enumerate() {
        let Some(inertial) = &link.inertial else { continue };
        let (b, at) = body[l];
        let frame = at.then(&Placement { rotation: rpy_matrix(inertial.origin.rpy), translation: inertial.origin.xyz });
        let (r, c) = (frame.rotation, frame.translation);
        let [ixx, ixy, ixz, iyy, iyz, izz] = inertial.inertia;
        let local = [[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]];
        let m = inertial.mass;
        // R I_c Rᵀ + m (|c|² 1 − c cᵀ) about the body's origin.
        let mut i = [[0.0; 3]; 3];
        for a in 0..3 {
            for bb in 0..3 {
                let mut s = 0.0;
                for p in 0..3 {
                    for q in 0..3 {
                        s += r[a][p] * local[p][q] * r[bb][q];
                    }
                }
                let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
                i[a][bb] = s + m * (if a == bb { cc } else { 0.0 } - c[a] * c[bb]);
            }
        }
        let h = c.map(|x| m * x);
        inertia[b] = Some(match inertia[b] {
            None => (m, h, i),
            Some((m0, h0, i0)) => {
                (m0 + m, [0, 1, 2].map(|a| h0[a] + h[a]), [0, 1, 2].map(|a| [0, 1, 2].map(|bb| i0[a][bb] + i[a][bb])))
            }
        });
    }
    Some(Bodies { joints, inertia, link: body })
}

/// A joint's transform from its parent body to its child body: the constant placement, then the joint's rotation
/// `turn` (identity for a translation) about the joint frame's origin, then the translation `slide` along its axis.
pub(super) struct Transform {
    /// The constant placement's rotation.
    pub(super) fixed: M3,
    /// The joint's rotation.
    pub(super) turn: M3,
    /// The child's origin in the parent body's frame.
    pub(super) origin: V3,
}

impl Transform {
    /// Child coordinates of a parent vector: turnᵀ fixedᵀ x.
    fn to_child(&self, g: &mut Graph, x: V3) -> V3 {
        let y = g.mv(&transpose(&self.fixed), x);
        g.mv(&transpose(&self.turn), y)
    }

    /// Parent coordinates of a child vector: fixed turn x.
    pub(super) fn to_parent(&self, g: &mut Graph, x: V3) -> V3 {
        let y = g.mv(&self.turn, x);
        g.mv(&self.fixed, y)
    }

    /// A parent motion (ω, v) in the child: (E ω, E (v + ω × r)).
    fn motion(&self, g: &mut Graph, (w, v): Sv) -> Sv {
        let wr = g.cross(w, self.origin);
        let at = g.vadd(v, wr);
        (self.to_child(g, w), self.to_child(g, at))
    }

    /// A child force (n, f) in the parent: (Eᵀ n + r × Eᵀ f, Eᵀ f).
    pub(super) fn force(&self, g: &mut Graph, (n, f): Sv) -> Sv {
        let fp = self.to_parent(g, f);
        let np = self.to_parent(g, n);
        let rf = g.cross(self.origin, fp);
        (g.vadd(np, rf), fp)
    }

    /// A child inertia in the parent: Xᵀ I X.
    fn inertia(&self, g: &mut Graph, i: &Sym6) -> Sym6 {
        let rotated = rotate(g, &self.turn, i);
        let rotated = rotate(g, &self.fixed, &rotated);
        translate(g, self.origin, &rotated)
    }
}

/// Each moving joint's transform from its parent body to its child body, in the order of `bodies.joints`.
pub(super) fn transforms(g: &mut Graph, bodies: &Bodies) -> Vec<Transform> {
    bodies
        .joints
        .iter()
        .map(|j| {
            let fixed = g.cm(j.placement.rotation);
            let origin = g.cv(j.placement.translation);
            let identity = g.cm(Placement::IDENTITY.rotation);
            match j.kind {
                JointKind::Revolute | JointKind::Continuous => {
                    let q = g.var(Var::coord(j.configuration));
                    Transform { fixed, turn: g.axis_rotation(j.axis, q), origin }
                }
                JointKind::Prismatic => {
                    let q = g.var(Var::coord(j.configuration));
                    let axis = g.cv(j.axis);
                    let along = g.mv(&fixed, axis);
                    let slide = g.vscale(q, along);
                    Transform { fixed, turn: identity, origin: g.vadd(origin, slide) }
                }
                _ => {
                    // The free flyer: position in the parent's axes of the joint frame, then the quaternion's turn.
                    let at = j.configuration;
                    let position = [0, 1, 2].map(|i| g.var(Var::coord(at + i)));
                    let quaternion = [3, 4, 5, 6].map(|i| g.var(Var::coord(at + i)));
                    let turn = quaternion_rotation(g, quaternion);
                    let moved = g.mv(&fixed, position);
                    Transform { fixed, turn, origin: g.vadd(origin, moved) }
                }
            }
        })
        .collect()
}

/// R I Rᵀ blockwise: the inertia in axes rotated by R (child to parent), about the same origin.
fn rotate(g: &mut Graph, r: &M3, i: &Sym6) -> Sym6 {
    let rt = transpose(r);
    let b = g.mm(r, &i.b);
    Sym6 { a: g.congruence(r, &i.a), b: g.mm(&b, &rt), c: g.congruence(r, &i.c) }
}

/// The inertia about an origin moved by −r (the inertia's origin at r in the new frame): A' = A + [r]× Bᵀ + B' [r]×ᵀ,
/// B' = B + [r]× C, C' = C.
fn translate(g: &mut Graph, r: V3, i: &Sym6) -> Sym6 {
    let zero = g.c(0.0);
    let neg = r.map(|x| g.neg(x));
    let rx = [[zero, neg[2], r[1]], [r[2], zero, neg[0]], [neg[1], r[0], zero]];
    let rxc = g.mm(&rx, &i.c);
    let b = g.madd(&i.b, &rxc);
    let rbt = g.mm(&rx, &transpose(&i.b));
    let brt = g.mm(&b, &transpose(&rx));
    let mut a = i.a;
    for p in 0..3 {
        for q in p..3 {
            let s = g.add(rbt[p][q], brt[p][q]);
            a[p][q] = g.add(i.a[p][q], s);
            a[q][p] = a[p][q];
        }
    }
    Sym6 { a, b, c: i.c }
}

/// I x for a symmetric 6 × 6 I.
fn apply(g: &mut Graph, i: &Sym6, (w, v): Sv) -> Sv {
    let aw = g.mv(&i.a, w);
    let bv = g.mv(&i.b, v);
    let btw = g.mv(&transpose(&i.b), w);
    let cv = g.mv(&i.c, v);
    (g.vadd(aw, bv), g.vadd(btw, cv))
}

fn add6(g: &mut Graph, x: &Sym6, y: &Sym6) -> Sym6 {
    Sym6 { a: g.madd(&x.a, &y.a), b: g.madd(&x.b, &y.b), c: g.madd(&x.c, &y.c) }
}

fn sv_add(g: &mut Graph, x: Sv, y: Sv) -> Sv {
    (g.vadd(x.0, y.0), g.vadd(x.1, y.1))
}

/// The entry (r, s) of a Sym6 in (ω, v) order, 0 ≤ r, s < 6.
fn entry(i: &Sym6, r: usize, s: usize) -> NodeId {
    match (r < 3, s < 3) {
        (true, true) => i.a[r][s],
        (true, false) => i.b[r][s - 3],
        (false, true) => i.b[s][r - 3],
        (false, false) => i.c[r - 3][s - 3],
    }
}

/// What the local-frame programs give: τ(q, v, a) and the bias by coordinate, and the forward dynamics' outputs in the layout of
/// [`crate::program::forward_dynamics`] (q̈, the pivots, the pivots' scales).
pub(crate) struct Local {
    /// The inverse dynamics, damping included.
    pub(crate) inverse: Vec<NodeId>,
    /// The bias C v + g + d ∘ v, the inverse dynamics at v̇ = 0.
    pub(crate) bias: Vec<NodeId>,
    /// v̇, then the left and the right sides of the pivot tests, by velocity.
    pub(crate) forward: Vec<NodeId>,
    /// The kinetic energy ½ Σ vᵢᵀ Iᵢ vᵢ over the bodies, linear in the joints where ½ q̇ᵀ M q̇ is quadratic.
    pub(crate) kinetic: NodeId,
    /// Each link origin's classical acceleration at v̇ = 0 without gravity, in the link's axes: the frame bias's
    /// linear part rotated by the link's world rotation, from the velocities the bias pass shares.
    pub(crate) link_drift: Vec<V3>,
}

/// The local-frame inverse and forward dynamics of the floating `tree` under `gravity`, with the joints' viscous
/// `damping` by velocity; `None` for a tree these programs do not cover (a floating joint below another joint).
pub(crate) fn local_dynamics(g: &mut Graph, tree: &Tree, gravity: [f64; 3], damping: &[f64]) -> Option<Local> {
    let bodies = bodies(tree)?;
    let n = tree.dof();
    let count = bodies.joints.len() + 1;
    let zero = g.c(0.0);
    let z: Sv = ([zero; 3], [zero; 3]);
    let inertia: Vec<Option<(NodeId, V3, M3)>> =
        bodies.inertia.iter().map(|i| i.map(|(m, h, i)| (g.c(m), g.cv(h), g.cm(i)))).collect();
    let rigid: Vec<Option<super::Inertia>> =
        inertia.iter().map(|i| i.map(|(m, h, i)| super::Inertia { m, h, i })).collect();
    let transforms = transforms(g, &bodies);
    let down = g.cv(gravity.map(|a| -a));
    // The motion subspace of a scalar joint, in its child: (a, 0) for a rotation, (0, a) for a translation.
    let subspace = |g: &mut Graph, j: &Link| -> Sv {
        let a = g.cv(j.axis);
        if j.kind == JointKind::Prismatic { ([zero; 3], a) } else { (a, [zero; 3]) }
    };
    let scalar = |g: &mut Graph, s: Sv, x: NodeId| -> Sv { (g.vscale(x, s.0), g.vscale(x, s.1)) };
    // The base's velocity (ω, v) from v's six components (linear first).
    let twist = |g: &mut Graph, c: usize, of: fn(usize) -> Var| -> Sv {
        let lin = [0, 1, 2].map(|i| g.var(of(c + i)));
        let ang = [3, 4, 5].map(|i| g.var(of(c + i)));
        (ang, lin)
    };

    // Velocities, and the velocity-product accelerations c = v ×m S q̇ of the scalar joints.
    let mut velocity: Vec<Sv> = vec![z; count];
    let mut product: Vec<Sv> = vec![z; count];
    for (k, j) in bodies.joints.iter().enumerate() {
        let b = k + 1;
        if j.kind == JointKind::Floating {
            velocity[b] = twist(g, j.coordinate, Var::vel);
            continue;
        }
        let vp = transforms[k].motion(g, velocity[j.parent]);
        let s = subspace(g, j);
        let qd = g.var(Var::vel(j.coordinate));
        let sq = scalar(g, s, qd);
        velocity[b] = sv_add(g, vp, sq);
        product[b] = cross_motion(g, velocity[b], sq);
    }
    // Each body's gyroscopic force v ×f I v, and the kinetic energy ½ Σ vᵀ I v from the same momenta.
    let mut gyro: Vec<Sv> = vec![z; count];
    let mut twice_kinetic = Vec::with_capacity(count);
    for b in 1..count {
        if let Some(i) = &rigid[b] {
            let iv = apply_inertia(g, i, velocity[b]);
            gyro[b] = cross_force(g, velocity[b], iv);
            twice_kinetic.push(super::pair(g, velocity[b], iv));
        }
    }
    let kinetic = {
        let sum = twice_kinetic.into_iter().fold(zero, |acc, e| g.add(acc, e));
        let half = g.c(0.5);
        g.mul(half, sum)
    };
    // The bodies' accelerations at v̇ = 0 without gravity (the root at rest), then each link origin's classical
    // acceleration p̈ = a + ω̇ × t + ω × (v + ω × t) at its offset t in its body, turned into the link's axes.
    let mut drift: Vec<Sv> = vec![z; count];
    for (k, j) in bodies.joints.iter().enumerate() {
        let b = k + 1;
        if j.kind != JointKind::Floating {
            let ap = transforms[k].motion(g, drift[j.parent]);
            drift[b] = sv_add(g, ap, product[b]);
        }
    }
    let link_drift: Vec<V3> = bodies
        .link
        .iter()
        .map(|&(b, at)| {
            let ((w, v), (w_dot, a)) = (velocity[b], drift[b]);
            let t = g.cv(at.translation);
            let wt = g.cross(w, t);
            let vt = g.vadd(v, wt);
            let turn = g.cross(w_dot, t);
            let spin = g.cross(w, vt);
            let p = g.vadd(a, turn);
            let p = g.vadd(p, spin);
            let axes = g.cm(at.rotation);
            g.mv(&transpose(&axes), p)
        })
        .collect();

    // Inverse dynamics: accelerations outward (the root at −g⃗), forces inward; at v̇ = 0 it is the bias.
    let newton_euler = |g: &mut Graph, with_accelerations: bool| -> Vec<NodeId> {
        let acc = |g: &mut Graph, c: usize| if with_accelerations { g.var(Var::acc(c)) } else { zero };
        let mut acceleration: Vec<Sv> = vec![([zero; 3], down); count];
        for (k, j) in bodies.joints.iter().enumerate() {
            let b = k + 1;
            let ap = transforms[k].motion(g, acceleration[j.parent]);
            acceleration[b] = if j.kind == JointKind::Floating {
                let lin = [0, 1, 2].map(|i| acc(g, j.coordinate + i));
                let ang = [3, 4, 5].map(|i| acc(g, j.coordinate + i));
                sv_add(g, ap, (ang, lin))
            } else {
                let s = subspace(g, j);
                let qdd = acc(g, j.coordinate);
                let sa = scalar(g, s, qdd);
                let a = sv_add(g, ap, product[b]);
                sv_add(g, a, sa)
            };
        }
        let mut force: Vec<Sv> = vec![z; count];
        for b in 1..count {
            if let Some(i) = &rigid[b] {
                let ia = apply_inertia(g, i, acceleration[b]);
                force[b] = sv_add(g, ia, gyro[b]);
            }
        }
        let mut tau = vec![zero; n];
        for (k, j) in bodies.joints.iter().enumerate().rev() {
            let b = k + 1;
            let f = force[b];
            if j.kind == JointKind::Floating {
                for i in 0..3 {
                    tau[j.coordinate + i] = f.1[i];
                    tau[j.coordinate + 3 + i] = f.0[i];
                }
            } else {
                let s = subspace(g, j);
                tau[j.coordinate] = super::pair(g, s, f);
            }
            if j.parent != 0 {
                let fp = transforms[k].force(g, f);
                force[j.parent] = sv_add(g, force[j.parent], fp);
            }
        }
        (0..n)
            .map(|c| {
                let qd = g.var(Var::vel(c));
                let d = g.c(damping[c]);
                let friction = g.mul(d, qd);
                g.add(tau[c], friction)
            })
            .collect()
    };
    let inverse = newton_euler(g, true);
    let bias = newton_euler(g, false);

    // Forward dynamics by the articulated-body algorithm.
    let forward = {
        let zero3 = [[zero; 3]; 3];
        let empty = Sym6 { a: zero3, b: zero3, c: zero3 };
        let mut articulated: Vec<Sym6> = (0..count)
            .map(|b| match inertia[b] {
                Some((m, h, i)) => {
                    let mh = h.map(|x| g.neg(x));
                    // I = [[Ī, [h]×], [[h]×ᵀ, m 1]].
                    let hx = [[zero, mh[2], h[1]], [h[2], zero, mh[0]], [mh[1], h[0], zero]];
                    Sym6 { a: i, b: hx, c: [[m, zero, zero], [zero, m, zero], [zero, zero, m]] }
                }
                None => empty,
            })
            .collect();
        let mut bias: Vec<Sv> = gyro.clone();
        // The generalized force minus damping, τ − d ∘ v.
        let force_of = |g: &mut Graph, c: usize| -> NodeId {
            let t = g.var(Var::force(c));
            let qd = g.var(Var::vel(c));
            let d = g.c(damping[c]);
            let friction = g.mul(d, qd);
            g.sub(t, friction)
        };
        let mut u_of = vec![zero; count];
        let mut d_inv = vec![zero; count];
        let mut uvec: Vec<Sv> = vec![z; count];
        let mut left = vec![zero; n];
        let mut right = vec![zero; n];
        let mut base: Option<(usize, Vec<NodeId>, Vec<NodeId>)> = None;
        for (k, j) in bodies.joints.iter().enumerate().rev() {
            let b = k + 1;
            let ia = articulated[b];
            let pa = bias[b];
            if j.kind == JointKind::Floating {
                // The base's 6 × 6 system in the velocities' order (linear, then angular).
                let order = [3, 4, 5, 0, 1, 2];
                let m: Vec<Vec<NodeId>> =
                    order.iter().map(|&r| order.iter().map(|&s| entry(&ia, r, s)).collect()).collect();
                let rhs: Vec<NodeId> = (0..6)
                    .map(|i| {
                        let t = force_of(g, j.coordinate + i);
                        let p = if i < 3 { pa.1[i] } else { pa.0[i - 3] };
                        g.sub(t, p)
                    })
                    .collect();
                let (x, d) = crate::program::ldl_solve(&mut g.program, &m, &rhs);
                for i in 0..6 {
                    left[j.coordinate + i] = d[i];
                    right[j.coordinate + i] = m[i][i];
                }
                base = Some((b, x, Vec::new()));
                continue;
            }
            let s = subspace(g, j);
            let u = apply(g, &ia, s);
            let dd = super::pair(g, s, u);
            let one = g.c(1.0);
            let inv = g.div(one, dd);
            let spa = super::pair(g, s, pa);
            let t = force_of(g, j.coordinate);
            let uu = g.sub(t, spa);
            left[j.coordinate] = dd;
            // D_i is at least the body's own inertia about the axis (the children's articulated inertias are
            // positive semi-definite), the scale of its test.
            right[j.coordinate] = match &rigid[b] {
                Some(i) => {
                    let own = apply_inertia(g, i, s);
                    super::pair(g, s, own)
                }
                None => zero,
            };
            u_of[b] = uu;
            d_inv[b] = inv;
            uvec[b] = u;
            if j.parent == 0 {
                continue;
            }
            // I^a = I^A − U Uᵀ / D, p^a = p^A + I^a c + U u / D.
            let un = (u.0.map(|x| g.mul(x, inv)), u.1.map(|x| g.mul(x, inv)));
            let flat = |x: Sv, r: usize| if r < 3 { x.0[r] } else { x.1[r - 3] };
            let mut projected = ia;
            for r in 0..6 {
                for s2 in r..6 {
                    let p = g.mul(flat(un, r), flat(u, s2));
                    let e = g.sub(entry(&ia, r, s2), p);
                    match (r < 3, s2 < 3) {
                        (true, true) => {
                            projected.a[r][s2] = e;
                            projected.a[s2][r] = e;
                        }
                        (true, false) => projected.b[r][s2 - 3] = e,
                        (false, false) => {
                            projected.c[r - 3][s2 - 3] = e;
                            projected.c[s2 - 3][r - 3] = e;
                        }
                        (false, true) => unreachable!("r ≤ s"),
                    }
                }
            }
            let ic = apply(g, &projected, product[b]);
            let pu = (un.0.map(|x| g.mul(x, uu)), un.1.map(|x| g.mul(x, uu)));
            let pa = sv_add(g, pa, ic);
            let pa = sv_add(g, pa, pu);
            let moved = transforms[k].inertia(g, &projected);
            articulated[j.parent] = add6(g, &articulated[j.parent], &moved);
            let fp = transforms[k].force(g, pa);
            bias[j.parent] = sv_add(g, bias[j.parent], fp);
        }
        let mut qdd = vec![zero; n];
        let mut acceleration: Vec<Sv> = vec![([zero; 3], down); count];
        for (k, j) in bodies.joints.iter().enumerate() {
            let b = k + 1;
            let ap = transforms[k].motion(g, acceleration[j.parent]);
            if j.kind == JointKind::Floating {
                let Some((_, x, _)) = &base else { continue };
                // The base's acceleration with gravity's offset; v̇ is it less that offset.
                acceleration[b] = ([x[3], x[4], x[5]], [x[0], x[1], x[2]]);
                for i in 0..3 {
                    qdd[j.coordinate + i] = g.sub(x[i], ap.1[i]);
                    qdd[j.coordinate + 3 + i] = g.sub(x[3 + i], ap.0[i]);
                }
                continue;
            }
            let a = sv_add(g, ap, product[b]);
            let ua = super::pair(g, uvec[b], a);
            let r = g.sub(u_of[b], ua);
            let x = g.mul(d_inv[b], r);
            qdd[j.coordinate] = x;
            let s = subspace(g, j);
            let sx = scalar(g, s, x);
            acceleration[b] = sv_add(g, a, sx);
        }
        let mut out = qdd;
        out.extend(left);
        out.extend(right);
        out
    };
    Some(Local { inverse, bias, forward, kinetic, link_drift })
}
