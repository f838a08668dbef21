//! The dynamics of a kinematic tree, evaluated symbolically into one straight-line program: forward kinematics, the
//! composite-rigid-body mass matrix, the recursive Newton-Euler bias, gravity, energies and every link frame's
//! placement and Jacobian, all in world coordinates with the fixed geometry folded into constants; next to them the
//! same quantities in the bodies' own frames ([`local`], [`crba`]), which the emission takes wherever they cost fewer
//! operations (the derivative recursions keep sharing the world-frame ones).
//!
//! Conventions (Featherstone's, in the world frame): a spatial motion is (ω, v₀), v₀ the velocity of the body
//! point at the world origin; a spatial force is (n₀, f), n₀ the moment about the origin. A joint's motion subspace
//! is S = (a, o × a) for a rotation about the unit axis a through o, and (0, a) for a translation; a floating
//! joint's six columns are (0, R eᵢ) for its linear velocity and (R eᵢ, p × R eᵢ) for its angular velocity, both in
//! the child's frame (R, p), so that a free flyer's v is Pinocchio's. A body of mass
//! m, centre c and inertia I_c has the spatial inertia (m, h = m c, Ī = I_c + m(|c|² 1 − c cᵀ)), acting as
//! I·(ω, v) = (Ī ω + h × v, m v − h × ω).
//!
//! Invariants: M is symmetric by construction (only i ≤ j is computed) and M_ij = S_iᵀ I^c_j S_j for the deeper
//! joint j of an ancestor pair, zero otherwise; the bias is C q̇ + g + d ∘ q̇ with gravity as a base acceleration
//! −g⃗; gravity alone is Sᵀ of the composite weight wrench; frame Jacobians are world-aligned, linear rows first.

pub(crate) mod contact;
pub(crate) mod crba;
pub(crate) mod local;

use super::spatial::{Graph, M3, V3, rpy_matrix};
use super::tree::{JointKind, Tree, WORLD};
use crate::program::NodeId;
use crate::symbolic::Var;

/// A spatial vector (angular or moment part, linear or force part).
pub(crate) type Sv = (V3, V3);

/// A joint's motion subspace: each column with the index of its velocity in v.
pub(crate) type Columns = Vec<(usize, Sv)>;

/// A quantity by coordinate, as a node made on demand (a velocity or acceleration variable, or a node computed
/// before).
pub(crate) type ByCoordinate<'a> = &'a dyn Fn(&mut Graph, usize) -> NodeId;

/// The spatial inertia (m, h, Ī) of a body or a composite about the world origin.
#[derive(Clone, Copy)]
pub(crate) struct Inertia {
    /// The mass.
    pub(crate) m: NodeId,
    /// The first moment m c.
    pub(crate) h: V3,
    /// The rotational inertia about the origin.
    pub(crate) i: M3,
}

/// The quantities of the tree the recursive algorithms start from, by joint and by link, for passes that run
/// after [`dynamics`] over the same program ([`super::derivatives`]).
pub(crate) struct Rigid {
    /// Each joint's motion subspace in the world, empty for a fixed joint.
    pub(crate) subspace: Vec<Columns>,
    /// Each link's spatial inertia about the world origin.
    pub(crate) inertia: Vec<Option<Inertia>>,
    /// Each link's composite inertia: its own and its subtree's.
    pub(crate) composite: Vec<Option<Inertia>>,
    /// The acceleration of gravity.
    pub(crate) gravity: [f64; 3],
}

/// One link frame's placement and Jacobian.
pub(crate) struct Frame {
    /// The link's name.
    pub(crate) name: String,
    /// Its rotation, link to world.
    pub(crate) rotation: M3,
    /// Its origin in the world.
    pub(crate) translation: V3,
    /// Its world-aligned Jacobian, by rows: three linear, then three angular, each of n entries.
    pub(crate) jacobian: Vec<Vec<NodeId>>,
    /// Its bias J̇ q̇: the origin's linear acceleration, then the angular acceleration, at q̈ = 0.
    pub(crate) bias: [NodeId; 6],
}

/// One column of every frame's Jacobian, by velocity: the linear velocity a unit velocity gives a point p is
/// `axis × (p − point)` about a joint's axis through `point` (`about_point`), else `point + axis × p` (the column's
/// spatial (ω, v₀) as `(axis, point)`: a translation's (0, a), a floating joint's columns); the angular is `axis`.
#[derive(Clone, Copy)]
pub(crate) struct Column {
    /// The angular velocity ω of a unit velocity.
    pub(crate) axis: V3,
    /// The point on a rotation's axis, or the velocity v₀ of the point at the world origin.
    pub(crate) point: V3,
    /// Whether `point` is on the axis of a rotation.
    pub(crate) about_point: bool,
}

/// The centre of mass c, its Jacobian and the centroidal momentum matrix A_G (h_G = A_G v, linear rows first, the
/// angular momentum about c in world axes), Pinocchio's `centerOfMass`, `jacobianCenterOfMass` and `ccrba`.
pub(crate) struct Centroidal {
    /// c in the world.
    pub(crate) center: V3,
    /// ∂ċ/∂v, by rows.
    pub(crate) jacobian: Vec<Vec<NodeId>>,
    /// A_G, by rows.
    pub(crate) momentum: Vec<Vec<NodeId>>,
}

/// The program of every function of a robot.
pub(crate) struct Dynamics {
    /// The program.
    pub(crate) graph: Graph,
    /// The number of coordinates.
    pub(crate) n: usize,
    /// M(q), by rows.
    pub(crate) mass: Vec<Vec<NodeId>>,
    /// C(q, q̇) q̇ + g(q) + d ∘ q̇.
    pub(crate) bias: Vec<NodeId>,
    /// C(q, q̇) q̇.
    pub(crate) coriolis_vector: Vec<NodeId>,
    /// g(q).
    pub(crate) gravity: Vec<NodeId>,
    /// The joints' viscous damping coefficients, by coordinate.
    pub(crate) damping: Vec<f64>,
    /// The kinetic energy ½ q̇ᵀ M q̇.
    pub(crate) kinetic: NodeId,
    /// The potential energy −Σ m g⃗ · c.
    pub(crate) potential: NodeId,
    /// Every link's frame.
    pub(crate) frames: Vec<Frame>,
    /// The frames' Jacobians' columns, by velocity.
    pub(crate) columns: Vec<Column>,
    /// The centre of mass and the centroidal momentum matrix.
    pub(crate) centroidal: Centroidal,
    /// The inverse dynamics τ(q, q̇, q̈) by the recursive Newton-Euler algorithm with the accelerations and gravity,
    /// damping included (see [`dynamics`]'s `with_inverse`).
    pub(crate) inverse: Option<Vec<NodeId>>,
    /// The inverse dynamics τ(q, q̇, q̈) by the recursive Newton-Euler algorithm in the links' own frames
    /// ([`local`]), damping included, for any robot it covers: the generated `inverse_dynamics` of a fixed base.
    pub(crate) recursive_inverse: Option<Vec<NodeId>>,
    /// The forward dynamics of a floating robot by the articulated-body algorithm in the links' frames: v̇, then
    /// the two sides of each pivot test ([`local`]); `None` for a fixed base or a tree it does not cover.
    pub(crate) forward: Option<Vec<NodeId>>,
    /// The same robot's bias C v + g + d ∘ v by the local-frame Newton-Euler pass at v̇ = 0, equal to `bias`.
    pub(crate) local_bias: Option<Vec<NodeId>>,
    /// M(q) by the composite-rigid-body algorithm in the bodies' frames ([`crba`]), equal to `mass`, for any tree
    /// [`local`] covers; `mass` stays the world-frame one the derivative recursions share.
    pub(crate) local_mass: Option<Vec<Vec<NodeId>>>,
    /// Each link origin's classical acceleration at v̇ = 0 without gravity in the link's axes, by link, from the
    /// local-frame velocities ([`local::Local::link_drift`]).
    pub(crate) link_drift: Option<Vec<V3>>,
    /// The subspaces and inertias the recursive algorithms start from.
    pub(crate) rigid: Rigid,
}

/// Evaluates the dynamics of `tree` under gravity `g` (the acceleration of gravity, such as (0, 0, −9.81)); with
/// `with_inverse`, also the inverse dynamics by one recursive Newton-Euler pass over q, q̇ and q̈.
pub(crate) fn dynamics(tree: &Tree, gravity: [f64; 3], with_inverse: bool) -> Dynamics {
    let mut g = Graph::default();
    let n = tree.dof();
    let links = tree.links.len();
    let identity = g.cm([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let zero = g.c(0.0);
    let origin = [zero; 3];
    // Forward kinematics in depth-first order: each joint's parent pose is known when it is reached.
    let mut rotation = vec![identity; links];
    let mut translation = vec![origin; links];
    let mut subspace: Vec<Columns> = vec![Vec::new(); tree.joints.len()];
    for (k, joint) in tree.joints.iter().enumerate() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        let fixed = g.cm(rpy_matrix(joint.origin.rpy));
        let r_joint = g.mm(&rotation[parent], &fixed);
        let offset = g.cv(joint.origin.xyz);
        let moved = g.mv(&rotation[parent], offset);
        let p_joint = g.vadd(translation[parent], moved);
        let axis = g.cv(joint.axis);
        let world_axis = g.mv(&r_joint, axis);
        match (joint.kind, tree.coordinate[k]) {
            (JointKind::Revolute | JointKind::Continuous, Some(c)) => {
                let q = g.var(Var::coord(tree.configuration[k].unwrap_or(c)));
                let turn = g.axis_rotation(joint.axis, q);
                rotation[child] = g.mm(&r_joint, &turn);
                translation[child] = p_joint;
                subspace[k] = vec![(c, (world_axis, g.cross(p_joint, world_axis)))];
            }
            (JointKind::Prismatic, Some(c)) => {
                let q = g.var(Var::coord(tree.configuration[k].unwrap_or(c)));
                let slide = g.vscale(q, world_axis);
                rotation[child] = r_joint;
                translation[child] = g.vadd(p_joint, slide);
                subspace[k] = vec![(c, ([zero; 3], world_axis))];
            }
            (JointKind::Floating, Some(c)) => {
                let at = tree.configuration[k].unwrap_or(0);
                let position = [0, 1, 2].map(|i| g.var(Var::coord(at + i)));
                let quaternion = [3, 4, 5, 6].map(|i| g.var(Var::coord(at + i)));
                let turn = quaternion_rotation(&mut g, quaternion);
                let r = g.mm(&r_joint, &turn);
                let moved = g.mv(&r_joint, position);
                let p = g.vadd(p_joint, moved);
                let axes = super::spatial::transpose(&r);
                let linear = (0..3).map(|i| (c + i, ([zero; 3], axes[i])));
                let angular: Vec<(usize, Sv)> = (0..3).map(|i| (c + 3 + i, (axes[i], g.cross(p, axes[i])))).collect();
                subspace[k] = linear.chain(angular).collect();
                rotation[child] = r;
                translation[child] = p;
            }
            _ => {
                rotation[child] = r_joint;
                translation[child] = p_joint;
            }
        }
    }
    // Each link's spatial inertia about the world origin, and its centre of mass for the potential.
    let mut inertia: Vec<Option<Inertia>> = vec![None; links];
    let mut weight = Vec::new();
    for (l, link) in tree.links.iter().enumerate() {
        let Some(inertial) = &link.inertial else { continue };
        let m = g.c(inertial.mass);
        let offset = g.cv(inertial.origin.xyz);
        let moved = g.mv(&rotation[l], offset);
        let c = g.vadd(translation[l], moved);
        let [ixx, ixy, ixz, iyy, iyz, izz] = inertial.inertia;
        let local = g.cm([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]]);
        let axes = g.cm(rpy_matrix(inertial.origin.rpy));
        let r = g.mm(&rotation[l], &axes);
        let i_c = g.congruence(&r, &local);
        // Ī = I_c + m (|c|² 1 − c cᵀ), the parallel-axis theorem about the origin.
        let h = g.vscale(m, c);
        let mut i = i_c;
        for a in 0..3 {
            for b in a..3 {
                let hc = g.mul(h[a], c[b]);
                let e = if a == b {
                    let hh = g.dot(h, c);
                    let d = g.sub(hh, hc);
                    g.add(i[a][b], d)
                } else {
                    g.sub(i[a][b], hc)
                };
                i[a][b] = e;
                i[b][a] = e;
            }
        }
        inertia[l] = Some(Inertia { m, h, i });
        let grav = g.cv(gravity);
        let work = g.dot(c, grav);
        weight.push(g.mul(m, work));
    }
    let potential = {
        let total = g.sum(weight);
        g.neg(total)
    };
    // Composite inertias, children before parents (reverse depth-first order).
    let mut composite: Vec<Option<Inertia>> = inertia.clone();
    for joint in tree.joints.iter().rev() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        if let Some(c) = composite[child] {
            composite[parent] = Some(match composite[parent] {
                Some(p) => add_inertia(&mut g, &p, &c),
                None => c,
            });
        }
    }
    let moving: Vec<usize> = (0..tree.joints.len()).filter(|&k| tree.coordinate[k].is_some()).collect();
    let child_of = |k: usize| tree.link(&tree.joints[k].child);
    // The whole robot's composite inertia gives its centre of mass; column j of A_G is the momentum I^c_j S_j of
    // the subtree that velocity j moves, its moment taken about the centre of mass.
    let (total_mass, center) = match composite[tree.root] {
        Some(all) => {
            let one = g.c(1.0);
            let inverse = g.div(one, all.m);
            (all.m, g.vscale(inverse, all.h))
        }
        None => (g.c(0.0), origin),
    };
    let mut momentum = vec![vec![zero; n]; 6];
    let mut com_jacobian = vec![vec![zero; n]; 3];
    // M_ij = S_iᵀ I^c_j S_j for i an ancestor of (or equal to) j.
    let mut mass = vec![vec![zero; n]; n];
    for &j in &moving {
        for &(cj, sj) in &subspace[j] {
            let force = match composite[child_of(j)] {
                Some(ic) => apply_inertia(&mut g, &ic, sj),
                None => ([zero; 3], [zero; 3]),
            };
            let arm = g.cross(center, force.1);
            let moment = g.vsub(force.0, arm);
            for r in 0..3 {
                momentum[r][cj] = force.1[r];
                momentum[3 + r][cj] = moment[r];
                com_jacobian[r][cj] = g.div(force.1[r], total_mass);
            }
            for &i in &tree.path(child_of(j)) {
                for &(ci, si) in &subspace[i] {
                    let e = pair(&mut g, si, force);
                    mass[ci][cj] = e;
                    mass[cj][ci] = e;
                }
            }
        }
    }
    // Gravity: τ_k = S_kᵀ (−h_c × g⃗, −m_c g⃗) of the composite below joint k.
    let grav = g.cv(gravity);
    let mut gravity_torque = vec![zero; n];
    for &k in &moving {
        let Some(ic) = composite[child_of(k)] else { continue };
        let moment = g.cross(ic.h, grav);
        let moment = [0, 1, 2].map(|a| g.neg(moment[a]));
        let force = g.vscale(ic.m, grav);
        let force = [0, 1, 2].map(|a| g.neg(force[a]));
        for &(c, s) in &subspace[k] {
            gravity_torque[c] = pair(&mut g, s, (moment, force));
        }
    }
    let NewtonEuler { tau: coriolis_vector, velocity, acceleration, .. } =
        newton_euler(&mut g, tree, &subspace, &inertia, None, None);
    let damping: Vec<f64> = tree.joints.iter().flat_map(|j| std::iter::repeat_n(j.damping, j.nv())).collect();
    let bias: Vec<NodeId> = (0..n)
        .map(|c| {
            let cg = g.add(coriolis_vector[c], gravity_torque[c]);
            let qd = g.var(Var::vel(c));
            let d = g.c(damping[c]);
            let friction = g.mul(d, qd);
            g.add(cg, friction)
        })
        .collect();
    let kinetic = {
        let mut terms = Vec::with_capacity(n * n);
        for a in 0..n {
            let qa = g.var(Var::vel(a));
            let row: Vec<NodeId> = (0..n)
                .map(|b| {
                    let qb = g.var(Var::vel(b));
                    g.mul(mass[a][b], qb)
                })
                .collect();
            let mqa = g.sum(row);
            terms.push(g.mul(qa, mqa));
        }
        let total = g.sum(terms);
        let half = g.c(0.5);
        g.mul(half, total)
    };
    let mut columns = vec![Column { axis: origin, point: origin, about_point: false }; n];
    for &k in &moving {
        let about_point = matches!(tree.joints[k].kind, JointKind::Revolute | JointKind::Continuous);
        let point = about_point.then(|| tree_joint_point(&mut g, tree, k, &rotation, &translation));
        for &(c, (w, v0)) in &subspace[k] {
            columns[c] = Column { axis: w, point: point.unwrap_or(v0), about_point };
        }
    }
    let frames = tree
        .links
        .iter()
        .enumerate()
        // The world a floating base floats in is no frame of the robot.
        .filter(|&(l, link)| !(l == tree.root && tree.floats() && link.name == WORLD))
        .map(|(l, link)| {
            let mut jacobian = vec![vec![zero; n]; 6];
            for k in tree.path(l) {
                if tree.joints[k].kind == JointKind::Floating {
                    // A column (ω, v₀) moves the origin p at v₀ + ω × p.
                    for &(c, (w, v0)) in &subspace[k] {
                        let turn = g.cross(w, translation[l]);
                        let linear = g.vadd(v0, turn);
                        for r in 0..3 {
                            jacobian[r][c] = linear[r];
                            jacobian[3 + r][c] = w[r];
                        }
                    }
                    continue;
                }
                let Some(&(c, (w, v))) = subspace[k].first() else { continue };
                // A translation's subspace is (0, a), a rotation's (a, o × a).
                let a = if tree.joints[k].kind == JointKind::Prismatic { v } else { w };
                let linear = if tree.joints[k].kind == JointKind::Prismatic {
                    a
                } else {
                    let o = tree_joint_point(&mut g, tree, k, &rotation, &translation);
                    let arm = g.vsub(translation[l], o);
                    g.cross(a, arm)
                };
                let angular = if tree.joints[k].kind == JointKind::Prismatic { [zero; 3] } else { a };
                for r in 0..3 {
                    jacobian[r][c] = linear[r];
                    jacobian[3 + r][c] = angular[r];
                }
            }
            // The classical acceleration of the origin p from the spatial (ω̇, a₀) at q̈ = 0:
            // p̈ = a₀ + ω̇ × p + ω × v_p, with v_p = v₀ + ω × p.
            let ((w, v0), (w_dot, a0)) = (velocity[l], acceleration[l]);
            let p = translation[l];
            let wp = g.cross(w, p);
            let vp = g.vadd(v0, wp);
            let (turn, spin) = (g.cross(w_dot, p), g.cross(w, vp));
            let linear = g.vadd(a0, turn);
            let linear = g.vadd(linear, spin);
            let bias = [linear[0], linear[1], linear[2], w_dot[0], w_dot[1], w_dot[2]];
            Frame { name: link.name.clone(), rotation: rotation[l], translation: translation[l], jacobian, bias }
        })
        .collect();
    // A floating robot's inverse and forward dynamics in the links' own frames, where each inertia is a constant.
    // A fixed base takes only the inverse dynamics from them: linear in the joints, where M q̈ + b is quadratic.
    let local = local::local_dynamics(&mut g, tree, gravity, &damping);
    let local_mass = crba::mass_matrix(&mut g, tree);
    let recursive_inverse = local.as_ref().map(|l| l.inverse.clone());
    // The kinetic energy from the bodies' own velocities, linear in the joints, where ½ q̇ᵀ M q̇ reads all of M.
    let kinetic = local.as_ref().map_or(kinetic, |l| l.kinetic);
    let local_bias = local.as_ref().map(|l| l.bias.clone());
    let link_drift = local.as_ref().map(|l| l.link_drift.clone());
    let (local_inverse, forward) = match local {
        Some(l) if with_inverse && tree.floats() => (Some(l.inverse), Some(l.forward)),
        _ => (None, None),
    };
    let inverse = local_inverse.or_else(|| {
        with_inverse.then(|| {
            let tau = newton_euler(&mut g, tree, &subspace, &inertia, Some(&acceleration_of), Some(gravity)).tau;
            (0..n)
                .map(|c| {
                    let qd = g.var(Var::vel(c));
                    let d = g.c(damping[c]);
                    let friction = g.mul(d, qd);
                    g.add(tau[c], friction)
                })
                .collect()
        })
    });
    Dynamics {
        graph: g,
        n,
        mass,
        bias,
        coriolis_vector,
        gravity: gravity_torque,
        damping,
        kinetic,
        potential,
        frames,
        columns,
        centroidal: Centroidal { center, jacobian: com_jacobian, momentum },
        inverse,
        recursive_inverse,
        forward,
        local_bias,
        local_mass,
        link_drift,
        rigid: Rigid { subspace, inertia, composite, gravity },
    }
}

impl Dynamics {
    /// M by rows for a function that evaluates it alone: the local-frame program when it has fewer operations than
    /// the world-frame one.
    pub(crate) fn evaluated_mass(&self) -> &[Vec<NodeId>] {
        let program = &self.graph.program;
        let flat = |m: &[Vec<NodeId>]| -> usize { program.count(&m.concat()).arithmetic() };
        match &self.local_mass {
            Some(local) if flat(local) < flat(&self.mass) => local,
            _ => &self.mass,
        }
    }

    /// M by rows then the bias, for `mass_matrix_and_bias`: of the local-frame and the world-frame programs of each,
    /// the pair with the fewest operations together.
    pub(crate) fn mass_and_bias(&self) -> Vec<NodeId> {
        let program = &self.graph.program;
        let masses = [Some(&self.mass), self.local_mass.as_ref()];
        let biases = [Some(&self.bias), self.local_bias.as_ref()];
        masses
            .into_iter()
            .flatten()
            .flat_map(|m| biases.into_iter().flatten().map(move |b| m.concat().into_iter().chain(b.iter().copied())))
            .map(Iterator::collect::<Vec<NodeId>>)
            .min_by_key(|outputs| program.count(outputs).arithmetic())
            .unwrap_or_default()
    }
}

impl Dynamics {
    /// The contacts' γ = J̇ v (their origins' world-aligned classical accelerations at v̇ = 0) for the links
    /// `contacts`, in the order given: the frames' world-frame bias, or the local-frame drift turned by each
    /// link's world rotation, whichever costs fewer operations next to `with` (the outputs it is evaluated with).
    pub(crate) fn contact_bias(&mut self, tree: &Tree, contacts: &[String], with: &[NodeId]) -> Vec<NodeId> {
        let frame = |name: &String| self.frames.iter().find(|f| &f.name == name);
        let world: Vec<NodeId> = contacts.iter().filter_map(frame).flat_map(|f| f.bias[..3].to_vec()).collect();
        let rotations: Vec<(usize, M3)> =
            contacts.iter().filter_map(|c| frame(c).map(|f| (tree.link(c), f.rotation))).collect();
        let Some(drift) = &self.link_drift else { return world };
        let local: Vec<NodeId> = rotations.iter().flat_map(|&(l, r)| self.graph.mv(&r, drift[l])).collect();
        let program = &self.graph.program;
        let cost = |gamma: &[NodeId]| program.count(&[with, gamma].concat()).arithmetic();
        if cost(&local) < cost(&world) { local } else { world }
    }
}

/// The world point on a joint's axis: the joint frame's origin.
fn tree_joint_point(g: &mut Graph, tree: &Tree, k: usize, rotation: &[M3], translation: &[V3]) -> V3 {
    let parent = tree.link(&tree.joints[k].parent);
    let offset = g.cv(tree.joints[k].origin.xyz);
    let moved = g.mv(&rotation[parent], offset);
    g.vadd(translation[parent], moved)
}

/// What [`newton_euler`] computes, by coordinate and by link.
pub(crate) struct NewtonEuler {
    /// The joints' torques, by coordinate.
    pub(crate) tau: Vec<NodeId>,
    /// Each link's spatial velocity.
    pub(crate) velocity: Vec<Sv>,
    /// Each link's spatial acceleration, gravity's −g⃗ included when given.
    pub(crate) acceleration: Vec<Sv>,
    /// The force each link's subtree needs: its own f = I a + v ×f I v and its descendants'.
    pub(crate) force: Vec<Sv>,
}

/// The recursive Newton-Euler algorithm: velocities and accelerations outward from the base, forces f = I a + v ×f I v
/// inward, each joint's torque Sᵀ of the force its subtree needs; with every link's spatial velocity and
/// acceleration, for the frames' biases. With `accelerations` (a node by coordinate) the joints accelerate by them
/// (else q̈ = 0), and with `gravity` the base accelerates at −g⃗ so that gravity acts on every link: at q̈ = 0
/// without gravity the torques are C(q, q̇) q̇, with both they are τ(q, q̇, q̈) without damping (one pass, linear in
/// the links, where M q̈ + b through the composite inertias is quadratic).
pub(crate) fn newton_euler(
    g: &mut Graph,
    tree: &Tree,
    subspace: &[Columns],
    inertia: &[Option<Inertia>],
    accelerations: Option<ByCoordinate<'_>>,
    gravity: Option<[f64; 3]>,
) -> NewtonEuler {
    let zero = g.c(0.0);
    let z = ([zero; 3], [zero; 3]);
    let links = tree.links.len();
    let down = match gravity {
        Some(gravity) => g.cv(gravity.map(|a| -a)),
        None => [zero; 3],
    };
    let mut velocity = vec![z; links];
    let mut acceleration = vec![([zero; 3], down); links];
    for (k, joint) in tree.joints.iter().enumerate() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        let (vp, ap) = (velocity[parent], acceleration[parent]);
        if subspace[k].is_empty() {
            velocity[child] = vp;
            acceleration[child] = ap;
            continue;
        }
        let sq = combination(g, &subspace[k], &velocity_of);
        velocity[child] = (g.vadd(vp.0, sq.0), g.vadd(vp.1, sq.1));
        // Ṡ q̇ = v_parent ×m (S q̇), S being fixed in the child (and, for one column, in the parent too).
        let product = cross_motion(g, vp, sq);
        let sa = accelerations.map(|qdd| combination(g, &subspace[k], qdd));
        let a = (g.vadd(ap.0, product.0), g.vadd(ap.1, product.1));
        acceleration[child] = match sa {
            Some(sa) => (g.vadd(a.0, sa.0), g.vadd(a.1, sa.1)),
            None => a,
        };
    }
    let mut force: Vec<Sv> = vec![z; links];
    for l in 0..links {
        if let Some(i) = &inertia[l] {
            let ia = apply_inertia(g, i, acceleration[l]);
            let iv = apply_inertia(g, i, velocity[l]);
            let gyro = cross_force(g, velocity[l], iv);
            force[l] = (g.vadd(ia.0, gyro.0), g.vadd(ia.1, gyro.1));
        }
    }
    let mut tau = vec![zero; tree.dof()];
    for (k, joint) in tree.joints.iter().enumerate().rev() {
        let (parent, child) = (tree.link(&joint.parent), tree.link(&joint.child));
        for &(c, s) in &subspace[k] {
            tau[c] = pair(g, s, force[child]);
        }
        let f = force[child];
        force[parent] = (g.vadd(force[parent].0, f.0), g.vadd(force[parent].1, f.1));
    }
    NewtonEuler { tau, velocity, acceleration, force }
}

/// The velocity q̇_c as a node.
fn velocity_of(g: &mut Graph, c: usize) -> NodeId {
    g.var(Var::vel(c))
}

/// The acceleration q̈_c as a node.
pub(crate) fn acceleration_of(g: &mut Graph, c: usize) -> NodeId {
    g.var(Var::acc(c))
}

/// Σ S_c x_c over a joint's columns, x_c the node `of(c)` (its velocity or acceleration).
fn combination(g: &mut Graph, columns: &[(usize, Sv)], of: ByCoordinate<'_>) -> Sv {
    let zero = g.c(0.0);
    let mut out = ([zero; 3], [zero; 3]);
    for &(c, (w, v)) in columns {
        let x = of(g, c);
        let (sw, sv) = (g.vscale(x, w), g.vscale(x, v));
        out = (g.vadd(out.0, sw), g.vadd(out.1, sv));
    }
    out
}

/// The rotation of the quaternion (x, y, z, w), scalar last, divided by its squared norm so that any nonzero
/// quaternion gives the rotation of q/|q|: R = (1/|q|²) [[w²+x²−y²−z², 2(xy−wz), 2(xz+wy)], …].
fn quaternion_rotation(g: &mut Graph, [x, y, z, w]: [crate::program::NodeId; 4]) -> M3 {
    let (xx, yy, zz, ww) = (g.mul(x, x), g.mul(y, y), g.mul(z, z), g.mul(w, w));
    let (xy, xz, yz) = (g.mul(x, y), g.mul(x, z), g.mul(y, z));
    let (wx, wy, wz) = (g.mul(w, x), g.mul(w, y), g.mul(w, z));
    let norm = g.sum([xx, yy, zz, ww]);
    let one = g.c(1.0);
    let inverse = g.div(one, norm);
    let two = g.c(2.0);
    let scale = g.mul(two, inverse);
    let diagonal = |g: &mut Graph, plus: [NodeId; 2], minus: [NodeId; 2]| {
        let p = g.add(plus[0], plus[1]);
        let m = g.add(minus[0], minus[1]);
        let d = g.sub(p, m);
        g.mul(d, inverse)
    };
    let off = |g: &mut Graph, a: NodeId, b: NodeId, sign: f64| {
        let e = if sign > 0.0 { g.add(a, b) } else { g.sub(a, b) };
        g.mul(e, scale)
    };
    [
        [diagonal(g, [ww, xx], [yy, zz]), off(g, xy, wz, -1.0), off(g, xz, wy, 1.0)],
        [off(g, xy, wz, 1.0), diagonal(g, [ww, yy], [xx, zz]), off(g, yz, wx, -1.0)],
        [off(g, xz, wy, -1.0), off(g, yz, wx, 1.0), diagonal(g, [ww, zz], [xx, yy])],
    ]
}

/// I·(ω, v) = (Ī ω + h × v, m v − h × ω).
pub(crate) fn apply_inertia(g: &mut Graph, i: &Inertia, (w, v): Sv) -> Sv {
    let iw = g.mv(&i.i, w);
    let hv = g.cross(i.h, v);
    let mv = g.vscale(i.m, v);
    let hw = g.cross(i.h, w);
    (g.vadd(iw, hv), g.vsub(mv, hw))
}

/// The sum of two spatial inertias.
pub(crate) fn add_inertia(g: &mut Graph, a: &Inertia, b: &Inertia) -> Inertia {
    Inertia { m: g.add(a.m, b.m), h: g.vadd(a.h, b.h), i: g.madd(&a.i, &b.i) }
}

/// The power of a motion on a force: ω · n₀ + v₀ · f.
pub(crate) fn pair(g: &mut Graph, (w, v): Sv, (n, f): Sv) -> NodeId {
    let a = g.dot(w, n);
    let b = g.dot(v, f);
    g.add(a, b)
}

/// (ω, v) ×m (ω₂, v₂) = (ω × ω₂, ω × v₂ + v × ω₂).
pub(crate) fn cross_motion(g: &mut Graph, (w, v): Sv, (w2, v2): Sv) -> Sv {
    let a = g.cross(w, w2);
    let b = g.cross(w, v2);
    let c = g.cross(v, w2);
    (a, g.vadd(b, c))
}

/// (ω, v) ×f (n, f) = (ω × n + v × f, ω × f).
pub(crate) fn cross_force(g: &mut Graph, (w, v): Sv, (n, f): Sv) -> Sv {
    let a = g.cross(w, n);
    let b = g.cross(v, f);
    let c = g.cross(w, f);
    (g.vadd(a, b), c)
}
