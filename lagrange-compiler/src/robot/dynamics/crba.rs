//! The composite-rigid-body algorithm in the bodies' own frames (Featherstone's CRBA, as Pinocchio runs it): each
//! body's composite inertia accumulated from the leaves to the root through the joints' transforms, then for each
//! joint i the force F = I^c_i S_i carried up its ancestors, M_ji = S_jᵀ F.
//!
//! Conventions: those of [`super::local`]; a composite inertia is kept as a rigid body's (m, h, Ī) about the body's
//! origin in its axes (m a constant, the masses being f64), so moving it to the parent is a rotation of h and Ī and
//! the parallel-axis theorem, not a 6 × 6 congruence. A floating base's block is its composite inertia in its own
//! frame, linear rows first, so M is Pinocchio's, and the quaternion never enters M.
//!
//! Invariants: M is symmetric by construction (only the deeper joint's column is computed and mirrored) and reads q
//! only through the scalar joints' elementary rotations and slides; M_ij is the constant zero unless i and j are an
//! ancestor pair.

use super::super::spatial::{Graph, M3};
use super::super::tree::{JointKind, Tree};
use super::local::{Bodies, Transform, bodies, transforms};
use super::{Inertia, Sv, apply_inertia, pair};
use crate::program::NodeId;

/// The composite inertia of a body moved into its parent's frame through `x`: h' = E h + m r and
/// Ī' = E Ī Eᵀ + (2 (E h)·r + m |r|²) 1 − ((E h) rᵀ + r (E h)ᵀ + m r rᵀ), E the rotation and r the origin.
fn to_parent(g: &mut Graph, x: &Transform, i: &Inertia) -> Inertia {
    let h = x.to_parent(g, i.h);
    let turned = g.congruence(&x.turn, &i.i);
    let rotated = g.congruence(&x.fixed, &turned);
    let r = x.origin;
    let mr = g.vscale(i.m, r);
    let hr = g.dot(h, r);
    let rr = g.dot(mr, r);
    let two = g.c(2.0);
    let twice = g.mul(two, hr);
    let shift = g.add(twice, rr);
    let mut out: M3 = rotated;
    for a in 0..3 {
        for b in a..3 {
            // (E h)_a r_b + r_a (E h)_b + m r_a r_b.
            let x1 = g.mul(h[a], r[b]);
            let x2 = g.mul(r[a], h[b]);
            let x3 = g.mul(mr[a], r[b]);
            let cross = g.add(x1, x2);
            let cross = g.add(cross, x3);
            let e = g.sub(rotated[a][b], cross);
            let e = if a == b { g.add(e, shift) } else { e };
            out[a][b] = e;
            out[b][a] = e;
        }
    }
    Inertia { m: i.m, h: g.vadd(h, mr), i: out }
}

/// The sum of two inertias, `None` standing for zero.
fn add(g: &mut Graph, a: Option<Inertia>, b: Inertia) -> Inertia {
    match a {
        Some(a) => super::add_inertia(g, &a, &b),
        None => b,
    }
}

/// The motion subspace of a scalar joint in its child: (a, 0) for a rotation, (0, a) for a translation.
fn subspace(g: &mut Graph, kind: JointKind, axis: [f64; 3]) -> Sv {
    let zero = g.c(0.0);
    let a = g.cv(axis);
    if kind == JointKind::Prismatic { ([zero; 3], a) } else { (a, [zero; 3]) }
}

/// The columns of a body's joint, each with its velocity index: a scalar joint's one, or a floating joint's six
/// (linear velocity first, then angular, in the body's axes).
fn columns(g: &mut Graph, bodies: &Bodies, b: usize) -> Vec<(usize, Sv)> {
    let j = &bodies.joints[b - 1];
    if j.kind != JointKind::Floating {
        return vec![(j.coordinate, subspace(g, j.kind, j.axis))];
    }
    let zero = g.c(0.0);
    let one = g.c(1.0);
    let unit = |i: usize| [0, 1, 2].map(|k| if k == i { one } else { zero });
    let linear = (0..3).map(|i| (j.coordinate + i, ([zero; 3], unit(i))));
    let angular = (0..3).map(|i| (j.coordinate + 3 + i, (unit(i), [zero; 3])));
    linear.chain(angular).collect()
}

/// M(q) by rows in the bodies' frames, `None` for a tree [`super::local`] does not cover.
pub(crate) fn mass_matrix(g: &mut Graph, tree: &Tree) -> Option<Vec<Vec<NodeId>>> {
    let bodies = bodies(tree)?;
    let n = tree.dof();
    let count = bodies.joints.len() + 1;
    let transforms = transforms(g, &bodies);
    let zero = g.c(0.0);
    // Composite inertias, leaves first (a body's index is greater than its parent's).
    let mut composite: Vec<Option<Inertia>> =
        bodies.inertia.iter().map(|i| i.map(|(m, h, i)| Inertia { m: g.c(m), h: g.cv(h), i: g.cm(i) })).collect();
    for b in (1..count).rev() {
        let parent = bodies.joints[b - 1].parent;
        if parent == 0 {
            continue;
        }
        if let Some(ic) = composite[b] {
            let moved = to_parent(g, &transforms[b - 1], &ic);
            composite[parent] = Some(add(g, composite[parent], moved));
        }
    }
    let mut mass = vec![vec![zero; n]; n];
    let no_force: Sv = ([zero; 3], [zero; 3]);
    for b in 1..count {
        let own = columns(g, &bodies, b);
        for &(ci, si) in &own {
            // F = I^c_b S_i in body b, then carried to each ancestor.
            let mut force = composite[b].map_or(no_force, |ic| apply_inertia(g, &ic, si));
            for &(cj, sj) in &own {
                if cj <= ci {
                    let e = pair(g, sj, force);
                    mass[cj][ci] = e;
                    mass[ci][cj] = e;
                }
            }
            let mut at = b;
            while bodies.joints[at - 1].parent != 0 {
                force = transforms[at - 1].force(g, force);
                at = bodies.joints[at - 1].parent;
                for (cj, sj) in columns(g, &bodies, at) {
                    let e = pair(g, sj, force);
                    mass[cj][ci] = e;
                    mass[ci][cj] = e;
                }
            }
        }
    }
    Some(mass)
}
