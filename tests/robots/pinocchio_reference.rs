//! Proves the recorded Pinocchio reference data (`tests/data/pinocchio/*.json`) self-consistent.
//!
//! The data is the oracle of the URDF robots (issue 14), so it is checked here against the mechanics it must obey,
//! with arithmetic written in this file rather than taken from Pinocchio: M symmetric positive definite; the
//! manipulator equation M q̈ + C q̇ + g = τ for both the forward (ABA) and the inverse (RNEA) dynamics; the
//! Christoffel C rebuilt from ∂M/∂q; Ṁ − 2C skew-symmetric; rotations orthonormal; and every Jacobian column of a
//! revolute joint equal to the joint's world axis and its cross product with the lever arm, from the placements.

use crate::pinocchio;

use nalgebra::{DMatrix, DVector, Vector3};
use pinocchio::{Reference, State};

/// The relative bound of the manipulator-equation checks (one solve or one RNEA away from the recorded values;
/// measured worst 1.4e-14, the brief asked for 1e-9).
const DYNAMICS_TOL: f64 = 1e-12;
/// The bound of the checks that involve no solve and no accumulation (pure algebra on recorded values).
const ALGEBRA_TOL: f64 = 1e-12;

fn load_all() -> Vec<Reference> {
    pinocchio::ROBOTS.iter().map(|robot| pinocchio::load(robot).unwrap_or_else(|e| panic!("{e}"))).collect()
}

/// `|a − b|∞ / max(|a|∞, |b|∞, floor)`.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>, floor: f64) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(floor)
}

fn rel_v(a: &DVector<f64>, b: &DVector<f64>, floor: f64) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(floor)
}

#[test]
fn every_robot_has_ten_states_of_the_declared_size() {
    let expected = [("panda", 7, 13), ("ur5", 6, 11), ("kinova", 6, 13)];
    for (reference, (robot, nv, frames)) in load_all().iter().zip(expected) {
        assert_eq!(reference.robot, robot);
        assert_eq!(reference.nv, nv, "{robot}");
        assert_eq!(reference.joints.len(), nv, "{robot}: one joint per coordinate");
        assert_eq!(reference.states.len(), 10, "{robot}");
        assert_eq!(reference.gravity, Vector3::new(0.0, 0.0, -9.81), "{robot}");
        assert!(reference.pinocchio_version.starts_with("4."), "{robot}: {}", reference.pinocchio_version);
        for state in &reference.states {
            assert_eq!(state.frames.len(), frames, "{robot}");
            assert_eq!(state.dm_dq.len(), nv, "{robot}");
        }
    }
}

#[test]
fn states_lie_within_the_joint_limits() {
    for reference in load_all() {
        for state in &reference.states {
            for (i, joint) in reference.joints.iter().enumerate() {
                if joint.kind == "continuous" {
                    assert!(state.q[i].abs() <= std::f64::consts::PI, "{}: {}", reference.robot, joint.name);
                    continue;
                }
                let (lo, hi) = (joint.lower.unwrap(), joint.upper.unwrap());
                assert!(lo <= state.q[i] && state.q[i] <= hi, "{}: {} = {}", reference.robot, joint.name, state.q[i]);
                if let Some(speed) = joint.velocity {
                    assert!(state.v[i].abs() <= speed, "{}: {} velocity", reference.robot, joint.name);
                }
            }
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for reference in load_all() {
        for state in &reference.states {
            assert_eq!(state.m, state.m.transpose(), "{}", reference.robot);
            let cholesky = state.m.clone().cholesky();
            assert!(cholesky.is_some(), "{}: M is not positive definite", reference.robot);
            // Positive definite with room to spare: the smallest eigenvalue is not lost in rounding.
            let eigen = state.m.clone().symmetric_eigen().eigenvalues;
            assert!(eigen.min() > 1e-10 * eigen.max(), "{}: eigenvalues {eigen}", reference.robot);
        }
    }
}

/// M q̈ + C q̇ + g with the given C, the manipulator equation's left side.
fn manipulator(state: &State, c: &DMatrix<f64>, qdd: &DVector<f64>) -> DVector<f64> {
    &state.m * qdd + c * &state.v + &state.g
}

#[test]
fn forward_dynamics_satisfies_the_manipulator_equation() {
    let mut worst: f64 = 0.0;
    for reference in load_all() {
        for state in &reference.states {
            for c in [&state.c, &state.c_christoffel] {
                let d = rel_v(&manipulator(state, c, &state.aba), &state.tau, 1e-12);
                worst = worst.max(d);
                assert!(d <= DYNAMICS_TOL, "{}: M·ABA(τ) + C q̇ + g − τ = {d:e} relative", reference.robot);
            }
        }
    }
    eprintln!("M·ABA(τ) + C q̇ + g = τ, worst relative residual {worst:.1e}");
}

#[test]
fn inverse_dynamics_satisfies_the_manipulator_equation() {
    let mut worst: f64 = 0.0;
    for reference in load_all() {
        for state in &reference.states {
            let d = rel_v(&manipulator(state, &state.c, &state.a), &state.rnea, 1e-12);
            worst = worst.max(d);
            assert!(d <= DYNAMICS_TOL, "{}: RNEA(q, v, a) against M a + C q̇ + g: {d:e}", reference.robot);
            // RNEA of the forward dynamics' answer gives back τ: RNEA is M a + C q̇ + g (just checked, at the
            // same q and v), so this is M·ABA(τ) + C q̇ + g = τ once more, through RNEA's own C q̇ + g.
            let bias = &state.rnea - &state.m * &state.a;
            let back = &state.m * &state.aba + bias;
            let d = rel_v(&back, &state.tau, 1e-12);
            assert!(d <= DYNAMICS_TOL, "{}: RNEA(q, v, ABA(q, v, τ)) − τ: {d:e}", reference.robot);
        }
    }
    eprintln!("RNEA(q, v, a) = M a + C q̇ + g, worst relative residual {worst:.1e}");
}

#[test]
fn christoffel_matrix_is_rebuilt_from_the_mass_matrix_derivatives() {
    let mut worst: f64 = 0.0;
    for reference in load_all() {
        let n = reference.nv;
        for state in &reference.states {
            // Relative to the largest derivative: M does not depend on the first joint's angle at all, so that
            // derivative is rounding noise around zero.
            let scale = state.dm_dq.iter().map(DMatrix::amax).fold(0.0, f64::max);
            for (k, dm) in state.dm_dq.iter().enumerate() {
                let d = rel(dm, &dm.transpose(), scale);
                assert!(d <= ALGEBRA_TOL, "{}: ∂M/∂q_{k} not symmetric: {d:e}", reference.robot);
            }
            // C_ij = Σ_k ½ (∂_k M_ij + ∂_j M_ik − ∂_i M_jk) q̇_k, written out again here.
            let c = DMatrix::from_fn(n, n, |i, j| {
                (0..n)
                    .map(|k| {
                        0.5 * (state.dm_dq[k][(i, j)] + state.dm_dq[j][(i, k)] - state.dm_dq[i][(j, k)]) * state.v[k]
                    })
                    .sum()
            });
            let d = rel(&c, &state.c_christoffel, 1e-12);
            assert!(d <= ALGEBRA_TOL, "{}: Christoffel C rebuilt: {d:e}", reference.robot);
            // Pinocchio's own Coriolis matrix is the Christoffel one on these robots, not merely another
            // factorisation with the same C q̇.
            let d = rel(&state.c, &state.c_christoffel, 1e-12);
            worst = worst.max(d);
            assert!(d <= 1e-12, "{}: computeCoriolisMatrix against the Christoffel C: {d:e}", reference.robot);
        }
    }
    eprintln!("computeCoriolisMatrix = Christoffel C, worst relative difference {worst:.1e}");
}

#[test]
fn mass_matrix_rate_less_twice_coriolis_is_skew_symmetric() {
    for reference in load_all() {
        for state in &reference.states {
            let mdot = state
                .dm_dq
                .iter()
                .zip(state.v.iter())
                .map(|(dm, v)| dm * *v)
                .fold(DMatrix::zeros(reference.nv, reference.nv), |acc, term| acc + term);
            let n = &mdot - 2.0 * &state.c;
            let d = (&n + n.transpose()).amax() / mdot.amax().max(state.c.amax()).max(1e-12);
            assert!(d <= ALGEBRA_TOL, "{}: Ṁ − 2C + (Ṁ − 2C)ᵀ = {d:e} relative", reference.robot);
        }
    }
}

#[test]
fn frame_rotations_are_proper_and_orthonormal() {
    for reference in load_all() {
        for state in &reference.states {
            for frame in &state.frames {
                let r = frame.rotation;
                let d = (r.transpose() * r - nalgebra::Matrix3::identity()).amax();
                assert!(d <= 1e-14, "{} {}: RᵀR − 1 = {d:e}", reference.robot, frame.name);
                assert!((r.determinant() - 1.0).abs() <= 1e-14, "{} {}", reference.robot, frame.name);
            }
        }
    }
}

#[test]
fn jacobian_columns_are_the_joint_axes_and_their_levers() {
    for reference in load_all() {
        for state in &reference.states {
            let frame = |name: &str| state.frames.iter().find(|f| f.name == name).unwrap();
            for (j, joint) in reference.joints.iter().enumerate() {
                assert!(matches!(joint.kind.as_str(), "revolute" | "continuous"), "{}", joint.kind);
                // A URDF joint's child link frame sits on the joint and turns with it.
                let child = frame(&joint.child);
                let axis = child.rotation * joint.axis.normalize();
                let mut moved = 0;
                for f in &state.frames {
                    let linear = f.jacobian.fixed_view::<3, 1>(0, j).into_owned();
                    let angular = f.jacobian.fixed_view::<3, 1>(3, j).into_owned();
                    if angular == Vector3::zeros() {
                        // Not downstream of the joint: the joint moves neither its origin nor its orientation.
                        assert_eq!(linear, Vector3::zeros(), "{} {} column {j}", reference.robot, f.name);
                        continue;
                    }
                    moved += 1;
                    let lever = f.translation - child.translation;
                    assert!((angular - axis).amax() <= 1e-14, "{} {}: column {j} angular", reference.robot, f.name);
                    let want = axis.cross(&lever);
                    // Relative to the lever, in metres, with a floor for the joint's own child frame (lever 0).
                    let d = (linear - want).amax() / lever.amax().max(0.1);
                    assert!(d <= 1e-13, "{} {}: column {j} linear {d:e}", reference.robot, f.name);
                }
                assert!(moved >= 1, "{}: joint {} moves no frame", reference.robot, joint.name);
            }
        }
    }
}

#[test]
fn states_are_distinct_and_exercise_every_term() {
    // A recording that repeats one state, or has zero velocities, would leave C and the Jacobians untested.
    for reference in load_all() {
        for (i, a) in reference.states.iter().enumerate() {
            assert!(a.v.amax() > 0.0 && a.c.amax() > 0.0, "{}: state {i} has no Coriolis term", reference.robot);
            for b in &reference.states[i + 1..] {
                assert!((&a.q - &b.q).amax() > 1e-3, "{}: repeated state", reference.robot);
            }
        }
    }
}
