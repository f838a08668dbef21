//! Trees of rigid bodies declared with `bodies:` whose Euler-Lagrange expansion would be too large, derived on the
//! recursive path (Kane's method on the straight-line program, `lagrange-compiler/src/lagrangian/kane.rs`), against
//! the same trees in `robot!` (the recursive Newton-Euler, articulated-body and Coriolis algorithms), which share
//! no code with it: the Panda's seven links written as chains of `rot_z` and constant `rot_x(±π/2)` matrices, and
//! two boxes on ball joints written as chained z-y-x rotations; then the energy along an RK4 run.

use crate::common::{Rng, assert_close};
use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector};

lagrangian! {
    /// The Panda's seven moving links as rigid bodies, each rotation the product of the joints' down the chain.
    pub struct PandaBodies {
        coordinates: [q1, q2, q3, q4, q5, q6, q7],
        let down = [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]];
        let up = [[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]];
        let r1 = rot_z(q1);
        let r2 = r1 * down * rot_z(q2);
        let r3 = r2 * up * rot_z(q3);
        let r4 = r3 * up * rot_z(q4);
        let r5 = r4 * down * rot_z(q5);
        let r6 = r5 * up * rot_z(q6);
        let r7 = r6 * up * rot_z(q7);
        let o1 = [0.0, 0.0, 0.333];
        let o3 = o1 + r2 * [0.0, -0.316, 0.0];
        let o4 = o3 + r3 * [0.0825, 0.0, 0.0];
        let o5 = o4 + r4 * [-0.0825, 0.384, 0.0];
        let o7 = o5 + r6 * [0.088, 0.0, 0.0];
        bodies: [
            Body { mass: 4.970684, position: o1 + r1 * [0.003875, 0.002081, -0.04762], rotation: r1,
                   inertia: [[0.70337, -0.000139, 0.006772], [-0.000139, 0.70661, 0.019169], [0.006772, 0.019169, 0.009117]] },
            Body { mass: 0.646926, position: o1 + r2 * [-0.003141, -0.02872, 0.003495], rotation: r2,
                   inertia: [[0.007962, -0.003925, 0.010254], [-0.003925, 0.02811, 0.000704], [0.010254, 0.000704, 0.025995]] },
            Body { mass: 3.228604, position: o3 + r3 * [0.027518, 0.039252, -0.066502], rotation: r3,
                   inertia: [[0.037242, -0.004761, -0.011396], [-0.004761, 0.036155, -0.012805], [-0.011396, -0.012805, 0.01083]] },
            Body { mass: 3.587895, position: o4 + r4 * [-0.05317, 0.104419, 0.027454], rotation: r4,
                   inertia: [[0.025853, 0.007796, -0.001332], [0.007796, 0.019552, 0.008641], [-0.001332, 0.008641, 0.028323]] },
            Body { mass: 1.225946, position: o5 + r5 * [-0.011953, 0.041065, -0.038437], rotation: r5,
                   inertia: [[0.035549, -0.002117, -0.004037], [-0.002117, 0.029474, 0.000229], [-0.004037, 0.000229, 0.008627]] },
            Body { mass: 1.666555, position: o5 + r6 * [0.060149, -0.014117, -0.010517], rotation: r6,
                   inertia: [[0.001964, 0.000109, -0.001158], [0.000109, 0.004354, 0.000341], [-0.001158, 0.000341, 0.005433]] },
            Body { mass: 0.735522, position: o7 + r7 * [0.010517, -0.004252, 0.061597], rotation: r7,
                   inertia: [[0.012516, -0.000428, -0.001196], [-0.000428, 0.010027, -0.000741], [-0.001196, -0.000741, 0.004815]] },
        ],
        gravity: [0.0, 0.0, -9.81],
    }
}

robot! {
    /// The same seven links as in `robots/panda/panda.urdf` (without the hand, fingers and damping), in `robot!`.
    pub struct PandaTree {
        links: [
            Link { name: link0 },
            Link { name: link1, mass: 4.970684, center: [0.003875, 0.002081, -0.04762], inertia: inertia(0.70337, -0.000139, 0.006772, 0.70661, 0.019169, 0.009117) },
            Link { name: link2, mass: 0.646926, center: [-0.003141, -0.02872, 0.003495], inertia: inertia(0.007962, -0.003925, 0.010254, 0.02811, 0.000704, 0.025995) },
            Link { name: link3, mass: 3.228604, center: [0.027518, 0.039252, -0.066502], inertia: inertia(0.037242, -0.004761, -0.011396, 0.036155, -0.012805, 0.01083) },
            Link { name: link4, mass: 3.587895, center: [-0.05317, 0.104419, 0.027454], inertia: inertia(0.025853, 0.007796, -0.001332, 0.019552, 0.008641, 0.028323) },
            Link { name: link5, mass: 1.225946, center: [-0.011953, 0.041065, -0.038437], inertia: inertia(0.035549, -0.002117, -0.004037, 0.029474, 0.000229, 0.008627) },
            Link { name: link6, mass: 1.666555, center: [0.060149, -0.014117, -0.010517], inertia: inertia(0.001964, 0.000109, -0.001158, 0.004354, 0.000341, 0.005433) },
            Link { name: link7, mass: 0.735522, center: [0.010517, -0.004252, 0.061597], inertia: inertia(0.012516, -0.000428, -0.001196, 0.010027, -0.000741, 0.004815) },
        ],
        joints: [
            Joint { name: q1, kind: continuous, parent: link0, child: link1, origin: [0.0, 0.0, 0.333], axis: [0.0, 0.0, 1.0] },
            Joint { name: q2, kind: continuous, parent: link1, child: link2, rpy: [-1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0] },
            Joint { name: q3, kind: continuous, parent: link2, child: link3, origin: [0.0, -0.316, 0.0], rpy: [1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0] },
            Joint { name: q4, kind: continuous, parent: link3, child: link4, origin: [0.0825, 0.0, 0.0], rpy: [1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0] },
            Joint { name: q5, kind: continuous, parent: link4, child: link5, origin: [-0.0825, 0.384, 0.0], rpy: [-1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0] },
            Joint { name: q6, kind: continuous, parent: link5, child: link6, rpy: [1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0] },
            Joint { name: q7, kind: continuous, parent: link6, child: link7, origin: [0.088, 0.0, 0.0], rpy: [1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0] },
        ],
    }
}

lagrangian! {
    /// Two boxes on ball joints, each joint's rotation written as z-y-x angles and the second composed on the
    /// first: the form whose expansion is too large for the symbolic engine.
    pub struct ChainedBoxes {
        coordinates: [z1, y1, x1, z2, y2, x2],
        parameters: [m1 = 1.0, m2 = 0.7, l = 0.5, g = 9.81],
        let r1 = rot_z(z1) * rot_y(y1) * rot_x(x1);
        let r2 = r1 * rot_z(z2) * rot_y(y2) * rot_x(x2);
        bodies: [
            Body { mass: m1, position: r1 * [0.0, 0.0, -l / 2.0], rotation: r1, inertia: diag(0.03, 0.02, 0.01) },
            Body {
                mass: m2,
                position: r1 * [0.0, 0.0, -l] + r2 * [0.0, 0.0, -l / 2.0],
                rotation: r2,
                inertia: diag(0.015, 0.02, 0.01),
            },
        ],
        gravity: [0.0, 0.0, -g],
    }
}

/// The recursive tree of the two boxes: the one of `ball_joints.rs`.
use super::ball_joints::BallBoxesTree;

/// Compares every function of the two declarations of one tree at random states, to `tol` relative, and checks
/// the declared bodies' C against its own bias and Ṁ − 2C against skew-symmetry (C is not unique, so `robot!`'s
/// is not compared entry by entry).
fn compare<A, B, const N: usize>(bodies: &A, tree: &B, seed: u64, tol: f64)
where
    A: Lagrangian<N, Scalar = f64>,
    B: Lagrangian<N, Scalar = f64>,
{
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let q: SVector<f64, N> = rng.vector(-3.0, 3.0);
        let qd: SVector<f64, N> = rng.vector(-2.0, 2.0);
        let qdd: SVector<f64, N> = rng.vector(-2.0, 2.0);
        let tau: SVector<f64, N> = rng.vector(-5.0, 5.0);
        assert_close("M", &bodies.mass_matrix(&q), &tree.mass_matrix(&q), tol);
        assert_close("C q̇", &bodies.coriolis_vector(&q, &qd), &tree.coriolis_vector(&q, &qd), tol);
        assert_close("g", &bodies.gravity(&q), &tree.gravity(&q), tol);
        let (m, b) = bodies.mass_matrix_and_bias(&q, &qd);
        let (mt, bt) = tree.mass_matrix_and_bias(&q, &qd);
        assert_close("M of M and b", &m, &mt, tol);
        assert_close("bias", &b, &bt, tol);
        assert_close(
            "inverse dynamics",
            &bodies.inverse_dynamics(&q, &qd, &qdd),
            &tree.inverse_dynamics(&q, &qd, &qdd),
            tol,
        );
        let forward = bodies.forward_dynamics(&q, &qd, &tau).unwrap();
        assert_close("forward dynamics", &forward, &tree.forward_dynamics(&q, &qd, &tau).unwrap(), 1e3 * tol);
        let energy = |s: f64, t: f64| SMatrix::<f64, 1, 1>::new(s + t);
        assert_close(
            "energy",
            &energy(bodies.kinetic_energy(&q, &qd), bodies.potential_energy(&q)),
            &energy(tree.kinetic_energy(&q, &qd), tree.potential_energy(&q)),
            tol,
        );
        // The declared bodies' own Coriolis matrix: C q̇ is the bias, and Ṁ − 2C is skew (Ṁ by central differences).
        let c = bodies.coriolis_matrix(&q, &qd);
        assert_close("C q̇ from C", &(c * qd), &bodies.coriolis_vector(&q, &qd), tol);
        let h = 1e-6;
        let m_dot = (bodies.mass_matrix(&(q + qd * h)) - bodies.mass_matrix(&(q - qd * h))) / (2.0 * h);
        let n = m_dot - c * 2.0;
        let skew = (n + n.transpose()).amax() / n.amax().max(1.0);
        assert!(skew < 1e-7, "Ṁ − 2C is not skew: {skew:e}");
    }
}

/// The Panda declared as seven bodies matches the Panda declared as a `robot!` tree (another derivation: the
/// recursive algorithms), including the forward dynamics, which `robot!` computes by the articulated-body
/// algorithm and the bodies by an LDLᵀ solve of M and b.
#[test]
fn the_panda_as_bodies_matches_the_panda_as_a_robot() {
    compare(&PandaBodies::new(), &PandaTree::new(), 24, 1e-12);
}

/// The two boxes on chained z-y-x rotations match the `robot!` tree of `ball_joints.rs`.
#[test]
fn chained_ball_joints_match_the_recursive_tree() {
    compare(&ChainedBoxes::new(), &BallBoxesTree::new(), 7, 1e-12);
}

/// The total energy of the free Panda and of the free boxes is conserved along RK4 runs to the method's order:
/// the largest drift over one second is small and falls by more than eight times when the step is halved (a
/// fourth-order method's error falls sixteen times), while the systems move far.
#[test]
fn energy_is_conserved_along_rk4() {
    fn drift<S, const N: usize, const NX: usize>(system: &S, x0: SVector<f64, NX>, h: f64) -> f64
    where
        S: Lagrangian<N, Scalar = f64> + FirstOrderSystem<NX, N, Scalar = f64>,
    {
        let energy = |x: &SVector<f64, NX>| {
            let (q, qd) = (x.fixed_rows::<N>(0).into_owned(), x.fixed_rows::<N>(N).into_owned());
            system.kinetic_energy(&q, &qd) + system.potential_energy(&q)
        };
        let e0 = energy(&x0);
        let path = Rk4::new(h).integrate_free(system, (0.0, 1.0), x0).unwrap();
        let mut moved = 0.0_f64;
        let mut worst = 0.0_f64;
        for x in &path.states {
            worst = worst.max((energy(x) - e0).abs() / e0.abs().max(1.0));
            moved = moved.max((x.fixed_rows::<N>(0) - x0.fixed_rows::<N>(0)).amax());
        }
        assert!(moved > 0.3, "the system moved only {moved} rad");
        worst
    }
    fn check<S, const N: usize, const NX: usize>(system: &S, x0: SVector<f64, NX>)
    where
        S: Lagrangian<N, Scalar = f64> + FirstOrderSystem<NX, N, Scalar = f64>,
    {
        let (coarse, fine) = (drift(system, x0, 1e-3), drift(system, x0, 5e-4));
        assert!(coarse < 1e-6, "relative energy drift {coarse:e}");
        assert!(coarse > 8.0 * fine, "the drift fell from {coarse:e} to {fine:e} only");
    }
    let mut rng = Rng::new(3);
    let mut x = SVector::<f64, 14>::zeros();
    x.fixed_rows_mut::<7>(0).copy_from(&rng.vector::<7>(-1.0, 1.0));
    x.fixed_rows_mut::<7>(7).copy_from(&rng.vector::<7>(-1.0, 1.0));
    check::<_, 7, 14>(&PandaBodies::new(), x);
    let mut x = SVector::<f64, 12>::zeros();
    x.fixed_rows_mut::<6>(0).copy_from(&rng.vector::<6>(-1.0, 1.0));
    x.fixed_rows_mut::<6>(6).copy_from(&rng.vector::<6>(-1.0, 1.0));
    check::<_, 6, 12>(&ChainedBoxes::new(), x);
}
