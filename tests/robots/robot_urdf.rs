//! `robot!` against `lagrangian!`: the test arm of `tests/robots/test_arm.urdf` (revolute, continuous, prismatic
//! and fixed joints, rotated origins and inertials, products of inertia, damping) declared a second time as rigid
//! bodies, whose dynamics the symbolic Euler-Lagrange recipe derives with no code in common with the recursive
//! algorithms `robot!` evaluates. M, C, g, C q̇, the energies, inverse and forward dynamics and the tool frame's
//! placement and Jacobian must agree to 1e-12 relative at random states.

use crate::common;
// The Panda of `robots/panda/panda.urdf`, whose fingers `robots/import.py` turned into fixed joints.
use crate::models::{Panda as PandaFixedFingers, TestArm};

use common::{Rng, assert_close};
use lagrange::prelude::*;
use nalgebra::{Matrix3, SMatrix, Vector3};

lagrangian! {
    /// The test arm written as rigid bodies: URDF's rpy is Rz(yaw) Ry(pitch) Rx(roll), each link's frame the joint
    /// frame turned by its coordinate, each inertial at its origin with its axes.
    pub struct TestArmBodies {
        coordinates: [yaw, pitch, slide],
        let r1 = rot_z(yaw);
        let p1 = [0.0, 0.0, 0.3];
        let r2 = r1 * rot_x(1.5707963267948966) * rot_z(pitch);
        let p2 = p1 + r1 * [0.0, 0.05, 0.2];
        let r3 = r2 * rot_y(0.3);
        let axis = [0.6, 0.8, 0.0];
        let p3 = p2 + r2 * [0.4, 0.0, 0.0] + r3 * (slide * axis);
        let r4 = r3 * rot_z(0.5);
        let p4 = p3 + r3 * [0.1, 0.0, 0.0];
        bodies: [
            Body {
                mass: 2.0,
                position: p1 + r1 * [0.01, 0.02, 0.1],
                rotation: r1 * rot_z(0.3) * rot_y(0.2) * rot_x(0.1),
                inertia: inertia(0.03, 0.001, 0.002, 0.04, 0.003, 0.02),
            },
            Body { mass: 1.5, position: p2 + r2 * [0.2, 0.0, 0.01], rotation: r2, inertia: diag(0.002, 0.03, 0.03) },
            Body { mass: 0.5, position: p3 + r3 * [0.05, 0.0, 0.0], rotation: r3, inertia: diag(0.0001, 0.001, 0.001) },
            Body {
                mass: 0.2,
                position: p4 + r4 * [0.05, 0.0, 0.0],
                rotation: r4,
                inertia: inertia(0.0002, 0.00001, 0.0, 0.0003, 0.0, 0.0002),
            },
        ],
        gravity: [0.0, 0.0, -9.81],
        dissipation: 0.1 / 2.0 * dot(yaw).powi(2) + 0.05 / 2.0 * dot(pitch).powi(2),
        outputs: [tool = p4, tool_attitude = r4],
    }
}

#[test]
fn robot_matches_the_lagrangian_of_its_bodies() {
    let (arm, bodies) = (TestArm::new(), TestArmBodies::new());
    let mut rng = Rng::new(14);
    let tool = TestArm::FRAMES.iter().position(|f| *f == "tool").unwrap();
    for _ in 0..25 {
        let q: Vector3<f64> = rng.vector(-2.0, 2.0);
        let qd: Vector3<f64> = rng.vector(-3.0, 3.0);
        let tau: Vector3<f64> = rng.vector(-10.0, 10.0);
        assert_close("M", &arm.mass_matrix(&q), &bodies.mass_matrix(&q), 1e-12);
        assert_close("C", &arm.coriolis_matrix(&q, &qd), &bodies.coriolis_matrix(&q, &qd), 1e-12);
        assert_close("C q̇", &arm.coriolis_vector(&q, &qd), &bodies.coriolis_vector(&q, &qd), 1e-12);
        assert_close("C q̇ = C(q, q̇) q̇", &arm.coriolis_vector(&q, &qd), &(arm.coriolis_matrix(&q, &qd) * qd), 1e-12);
        assert_close("g", &arm.gravity(&q), &bodies.gravity(&q), 1e-12);
        let energies = |t: f64, v: f64| nalgebra::Vector2::new(t, v);
        assert_close(
            "T, V",
            &energies(arm.kinetic_energy(&q, &qd), arm.potential_energy(&q)),
            &energies(bodies.kinetic_energy(&q, &qd), bodies.potential_energy(&q)),
            1e-12,
        );
        assert_close("damping", &arm.dissipation_force(&q, &qd), &bodies.dissipation_force(&q, &qd), 1e-12);
        let qdd = arm.forward_dynamics(&q, &qd, &tau).unwrap();
        assert_close("q̈", &qdd, &bodies.forward_dynamics(&q, &qd, &tau).unwrap(), 1e-10);
        assert_close("τ", &arm.inverse_dynamics(&q, &qd, &qdd), &tau, 1e-10);
        let (r, p) = arm.frame_placement(tool, &q).unwrap();
        assert_close("tool position", &p, &bodies.tool(&q), 1e-12);
        assert_close("tool rotation", &r, &bodies.tool_attitude(&q), 1e-12);
        let j = arm.frame_jacobian(tool, &q).unwrap();
        let linear: SMatrix<f64, 3, 3> = j.fixed_rows::<3>(0).into();
        let angular: SMatrix<f64, 3, 3> = j.fixed_rows::<3>(3).into();
        assert_close("tool linear Jacobian", &linear, &bodies.tool_jacobian(&q), 1e-12);
        assert_close("tool angular Jacobian", &angular, &bodies.tool_attitude_jacobian(&q), 1e-12);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
        let bias = arm.frame_bias(tool, &q, &qd).unwrap();
        let (linear, angular): (Vector3<f64>, Vector3<f64>) =
            (bias.fixed_rows::<3>(0).into(), bias.fixed_rows::<3>(3).into());
        assert_close("tool linear bias", &linear, &bodies.tool_bias(&q, &qd), 1e-12);
        assert_close("tool angular bias", &angular, &bodies.tool_attitude_bias(&q, &qd), 1e-12);
    }
}

robot! {
    /// The test arm again, its tree written in the declaration instead of read from the file.
    pub struct TestArmInRust {
        links: [
            Link { name: base },
            Link {
                name: upper,
                mass: 2.0,
                center: [0.01, 0.02, 0.1],
                axes: [0.1, 0.2, 0.3],
                inertia: inertia(0.03, 0.001, 0.002, 0.04, 0.003, 0.02),
            },
            Link { name: fore, mass: 1.5, center: [0.2, 0.0, 0.01], inertia: diag(0.002, 0.03, 0.03) },
            Link { name: rod, mass: 0.5, center: [0.05, 0.0, 0.0], inertia: diag(0.0001, 0.001, 0.001) },
            Link { name: tool, mass: 0.2, center: [0.05, 0.0, 0.0], inertia: inertia(0.0002, 0.00001, 0.0, 0.0003, 0.0, 0.0002) },
        ],
        joints: [
            Joint {
                name: yaw, kind: revolute, parent: base, child: upper, origin: [0.0, 0.0, 0.3], axis: [0.0, 0.0, 1.0],
                lower: -2.9, upper: 2.9, effort: 87.0, velocity: 2.1, damping: 0.1,
            },
            Joint {
                name: pitch, kind: continuous, parent: upper, child: fore, origin: [0.0, 0.05, 0.2],
                rpy: [1.5707963267948966, 0.0, 0.0], axis: [0.0, 0.0, 1.0], damping: 0.05,
            },
            Joint {
                name: slide, kind: prismatic, parent: fore, child: rod, origin: [0.4, 0.0, 0.0], rpy: [0.0, 0.3, 0.0],
                axis: [0.6, 0.8, 0.0], lower: 0.0, upper: 0.3, effort: 100.0, velocity: 0.5,
            },
            Joint { name: tool_mount, kind: fixed, parent: rod, child: tool, origin: [0.1, 0.0, 0.0], rpy: [0.0, 0.0, 0.5] },
        ],
    }
}

#[test]
fn a_tree_written_in_rust_is_the_tree_of_the_file() {
    let (file, rust) = (TestArm::new(), TestArmInRust::new());
    assert_eq!(TestArm::COORDINATES, TestArmInRust::COORDINATES);
    assert_eq!(TestArm::FRAMES, TestArmInRust::FRAMES);
    assert_eq!(TestArm::LOWER_LIMITS, TestArmInRust::LOWER_LIMITS);
    assert_eq!(TestArm::DAMPING, TestArmInRust::DAMPING);
    let mut rng = Rng::new(15);
    for _ in 0..10 {
        let q: Vector3<f64> = rng.vector(-2.0, 2.0);
        let qd: Vector3<f64> = rng.vector(-3.0, 3.0);
        // The same numbers read the same way give the same program, so the results are equal to the last bit.
        assert_eq!(file.mass_matrix_and_bias(&q, &qd), rust.mass_matrix_and_bias(&q, &qd));
        assert_eq!(file.frame_jacobian(4, &q), rust.frame_jacobian(4, &q));
    }
}

#[test]
fn robot_reads_names_and_limits() {
    assert_eq!(TestArm::COORDINATES, ["yaw", "pitch", "slide"]);
    assert_eq!(TestArm::FRAMES, ["base", "upper", "fore", "rod", "tool"]);
    assert_eq!(TestArm::LOWER_LIMITS, [-2.9, f64::NEG_INFINITY, 0.0]);
    assert_eq!(TestArm::UPPER_LIMITS, [2.9, f64::INFINITY, 0.3]);
    assert_eq!(TestArm::EFFORT_LIMITS, [87.0, f64::INFINITY, 100.0]);
    assert_eq!(TestArm::DAMPING, [0.1, 0.05, 0.0]);
    assert!(TestArm::new().frame_placement(5, &Vector3::zeros()).is_none());
}

robot! {
    /// The Panda of example-robot-data as it is, its mimic fingers locked by name.
    pub struct PandaLocked {
        urdf: "robots/panda/panda_with_fingers.urdf",
        locked: [panda_finger_joint1, panda_finger_joint2],
    }
}

/// Locking the mimic fingers by name gives the arm whose file fixes them (checked by the import script against
/// Pinocchio's reduced model): the same seven coordinates, mass matrix and gravity; frames are found by name in
/// constant contexts.
#[test]
fn locked_fingers_are_the_fixed_fingers() {
    const HAND: usize = match PandaLocked::frame_index("panda_hand") {
        Some(k) => k,
        None => panic!("the Panda has a hand"),
    };
    assert_eq!(PandaLocked::FRAMES[HAND], "panda_hand");
    assert_eq!(PandaLocked::frame_index("panda_thumb"), None);
    assert_eq!(PandaLocked::COORDINATES, PandaFixedFingers::COORDINATES);
    let (a, b) = (PandaLocked::new(), PandaFixedFingers::new());
    for k in 0..5 {
        let q = nalgebra::SVector::<f64, 7>::from_fn(|i, _| ((k * 7 + i) as f64 * 0.91).sin());
        assert!((a.mass_matrix(&q) - b.mass_matrix(&q)).amax() < 1e-14);
        assert!((a.gravity(&q) - b.gravity(&q)).amax() < 1e-12);
    }
}
