//! Two boxes hung from ball joints, declared as a user would in `lagrangian!`, each body's attitude a unit
//! quaternion of its own (eight coordinates, two constraints, nothing added to T), against the same tree declared
//! in `robot!` with each ball joint as three revolute joints (z, y, x) through massless links. The two share no
//! code but the runtime's RK4: the recursive algorithms on one side, the Euler-Lagrange equations of the bodies
//! solved with their multipliers on the other. The chained z-y-x form in `bodies:`, beyond the symbolic engine,
//! takes the recursive path and is checked against the same tree in tree_bodies.rs.

use crate::common::assert_close;
use lagrange::prelude::*;
use nalgebra::{Matrix3, SVector, UnitQuaternion, Vector3, Vector4};

lagrangian! {
    /// Two boxes on ball joints, the first hung from the origin and the second from the first's far end.
    pub struct BallBoxes {
        coordinates: [w1, x1, y1, z1, w2, x2, y2, z2],
        parameters: [m1 = 1.0, m2 = 0.7, l = 0.5, g = 9.81],
        let r1 = quaternion_rotation(w1, x1, y1, z1);
        let r2 = quaternion_rotation(w2, x2, y2, z2);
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
        constraints: [
            w1.powi(2) + x1.powi(2) + y1.powi(2) + z1.powi(2) - 1.0,
            w2.powi(2) + x2.powi(2) + y2.powi(2) + z2.powi(2) - 1.0,
        ],
    }
}

robot! {
    /// The same two boxes, each ball joint three revolute joints about z, y and x through massless links.
    pub struct BallBoxesTree {
        links: [
            Link { name: base },
            Link { name: a1 },
            Link { name: b1 },
            Link { name: box1, mass: 1.0, center: [0.0, 0.0, -0.25], inertia: diag(0.03, 0.02, 0.01) },
            Link { name: a2 },
            Link { name: b2 },
            Link { name: box2, mass: 0.7, center: [0.0, 0.0, -0.25], inertia: diag(0.015, 0.02, 0.01) },
        ],
        joints: [
            Joint { name: z1, kind: continuous, parent: base, child: a1, axis: [0.0, 0.0, 1.0] },
            Joint { name: y1, kind: continuous, parent: a1, child: b1, axis: [0.0, 1.0, 0.0] },
            Joint { name: x1, kind: continuous, parent: b1, child: box1, axis: [1.0, 0.0, 0.0] },
            Joint { name: z2, kind: continuous, parent: box1, child: a2, origin: [0.0, 0.0, -0.5], axis: [0.0, 0.0, 1.0] },
            Joint { name: y2, kind: continuous, parent: a2, child: b2, axis: [0.0, 1.0, 0.0] },
            Joint { name: x2, kind: continuous, parent: b2, child: box2, axis: [1.0, 0.0, 0.0] },
        ],
    }
}

/// R_z(ψ) R_y(θ) R_x(φ) from nalgebra's rotations, for η = (ψ, θ, φ).
fn zyx(eta: &Vector3<f64>) -> Matrix3<f64> {
    *UnitQuaternion::from_euler_angles(eta[2], eta[1], eta[0]).to_rotation_matrix().matrix()
}

/// The body-frame angular velocity of R_z(ψ) R_y(θ) R_x(φ) at the rates η̇, written by hand.
fn zyx_rate(eta: &Vector3<f64>, rate: &Vector3<f64>) -> Vector3<f64> {
    let ((st, ct), (sf, cf)) = (eta[1].sin_cos(), eta[2].sin_cos());
    Vector3::new(rate[2] - st * rate[0], cf * rate[1] + sf * ct * rate[0], cf * ct * rate[0] - sf * rate[1])
}

/// The unit quaternion (w, x, y, z) of a rotation and its rate ½ q ⊗ (0, ω) for the body-frame ω.
fn quaternion_and_rate(r: &Matrix3<f64>, w: &Vector3<f64>) -> (Vector4<f64>, Vector4<f64>) {
    let q = UnitQuaternion::from_matrix(r);
    let (s, v) = (q.w, Vector3::new(q.i, q.j, q.k));
    let rate = w * s + v.cross(w);
    (Vector4::new(s, v[0], v[1], v[2]), Vector4::new(-v.dot(w), rate[0], rate[1], rate[2]) * 0.5)
}

/// The rotation of a quaternion read as q/|q|, from nalgebra.
fn rotation(q: &[f64]) -> Matrix3<f64> {
    let unit = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    *unit.to_rotation_matrix().matrix()
}

/// The far end of the second box from the two absolute attitudes.
fn tip(r1: &Matrix3<f64>, r2: &Matrix3<f64>) -> Vector3<f64> {
    let down = Vector3::new(0.0, 0.0, -0.5);
    r1 * down + r2 * down
}

#[test]
fn ball_joints_as_quaternions_move_as_the_recursive_tree() {
    let (bodies, tree) = (BallBoxes::new(), BallBoxesTree::new());
    let (eta1, eta2) = (Vector3::new(0.3, 0.4, -0.2), Vector3::new(-0.5, 0.3, 0.6));
    let (rate1, rate2) = (Vector3::new(1.0, -0.5, 0.8), Vector3::new(-0.7, 1.2, 0.4));
    let mut x_tree = SVector::<f64, 12>::zeros();
    x_tree.fixed_rows_mut::<3>(0).copy_from(&eta1);
    x_tree.fixed_rows_mut::<3>(3).copy_from(&eta2);
    x_tree.fixed_rows_mut::<3>(6).copy_from(&rate1);
    x_tree.fixed_rows_mut::<3>(9).copy_from(&rate2);
    // The same state as absolute attitudes and body rates: ω₂ = R_rel₂ᵀ ω₁ + W(η₂) η̇₂.
    let (relative, w1) = (zyx(&eta2), zyx_rate(&eta1, &rate1));
    let w2 = relative.transpose() * w1 + zyx_rate(&eta2, &rate2);
    let (r1, r2) = (zyx(&eta1), zyx(&eta1) * relative);
    let ((q1, q1d), (q2, q2d)) = (quaternion_and_rate(&r1, &w1), quaternion_and_rate(&r2, &w2));
    let mut x_bodies = SVector::<f64, 16>::zeros();
    x_bodies.fixed_rows_mut::<4>(0).copy_from(&q1);
    x_bodies.fixed_rows_mut::<4>(4).copy_from(&q2);
    x_bodies.fixed_rows_mut::<4>(8).copy_from(&q1d);
    x_bodies.fixed_rows_mut::<4>(12).copy_from(&q2d);
    // Both energies of one state agree before anything moves.
    let (q, qd) = BallBoxes::split_state(&x_bodies);
    let e_bodies = bodies.kinetic_energy(&q, &qd) + bodies.potential_energy(&q);
    let (qt, vt) = (x_tree.fixed_rows::<6>(0).into_owned(), x_tree.fixed_rows::<6>(6).into_owned());
    let e_tree = tree.kinetic_energy(&qt, &vt) + tree.potential_energy(&qt);
    assert!((e_bodies - e_tree).abs() < 1e-12, "{e_bodies} against {e_tree}");

    let (h, end) = (1e-3, 1.5);
    let a = Rk4::new(h).integrate_free(&bodies, (0.0, end), x_bodies).unwrap();
    let b = Rk4::new(h).integrate_free(&tree, (0.0, end), x_tree).unwrap();
    assert_eq!(a.states.len(), b.states.len());
    let mut farthest = 0.0_f64;
    for (xa, xb) in a.states.iter().zip(b.states) {
        let (ra1, ra2) = (rotation(&xa.as_slice()[0..4]), rotation(&xa.as_slice()[4..8]));
        let rb1 = zyx(&xb.fixed_rows::<3>(0).into_owned());
        let rb2 = rb1 * zyx(&xb.fixed_rows::<3>(3).into_owned());
        assert_close("tip", &tip(&ra1, &ra2), &tip(&rb1, &rb2), 1e-7);
        farthest = farthest.max((tip(&ra1, &ra2) - tip(&r1, &r2)).norm());
        let (q, qd) = BallBoxes::split_state(xa);
        let energy = bodies.kinetic_energy(&q, &qd) + bodies.potential_energy(&q);
        assert!((energy - e_bodies).abs() < 1e-8, "energy {energy} from {e_bodies}");
        for k in [0, 4] {
            assert!((xa.fixed_rows::<4>(k).norm() - 1.0).abs() < 1e-9, "|q| = {}", xa.fixed_rows::<4>(k).norm());
        }
    }
    // The boxes really swing: the tip moves by a good part of its length.
    assert!(farthest > 0.3, "the tip moved only {farthest} m");
}
