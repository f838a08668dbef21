//! The spatial three-joint arm of `benches/support/rigid_bodies.rs` (links with full inertia tensors, products of
//! inertia included, and an end-effector output) against oracles that share none of its code: a recursive
//! Newton-Euler in 3D vectors for the inverse dynamics and the mass matrix, nalgebra's rotations for the forward
//! kinematics, central differences for the Jacobian and the bias, and the closed-form error of a computed-torque
//! controller tracking a circle, ë + K_d ė + K_p e = 0.

use crate::common;

use crate::rigid_body_models as rigid_bodies;

use common::{Rng, assert_close};
use lagrange::controller::feedback;
use lagrange::prelude::*;
use nalgebra::{Matrix3, SVector, Vector3};
use rigid_bodies::{ArmModel, SpatialArm};

/// A random state away from the elbow's straight-arm singularity.
fn random_state(rng: &mut Rng) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let mut q: Vector3<f64> = rng.vector(-3.0, 3.0);
    q[2] = rng.uniform(0.3, 2.8);
    (q, rng.vector(-2.0, 2.0), rng.vector(-4.0, 4.0))
}

#[test]
fn inverse_dynamics_and_mass_matrix_match_recursive_newton_euler() {
    let arm = SpatialArm::new();
    let model = ArmModel::of(&arm);
    let mut rng = Rng::new(11);
    for _ in 0..50 {
        let (q, qd, qdd) = random_state(&mut rng);
        let tau = model.inverse_dynamics(&q, &qd, &qdd, 1.0);
        assert_close("τ", &arm.inverse_dynamics(&q, &qd, &qdd), &tau, 1e-12);
        assert_close("M", &arm.mass_matrix(&q), &model.mass_matrix(&q), 1e-12);
        assert_close(
            "g",
            &arm.gravity(&q),
            &model.inverse_dynamics(&q, &Vector3::zeros(), &Vector3::zeros(), 1.0),
            1e-12,
        );
        let qdd_generated = arm.forward_dynamics(&q, &qd, &tau).unwrap();
        assert_close("q̈", &qdd_generated, &qdd, 1e-10);
        assert_close("q̈ by Newton-Euler", &model.forward_dynamics(&q, &qd, &tau).unwrap(), &qdd, 1e-10);
    }
}

#[test]
fn products_of_inertia_matter() {
    // The same arm with the products of inertia zeroed has a different mass matrix: the test above sees them.
    let arm = SpatialArm::new();
    let diagonal = SpatialArm {
        i1xy: 0.0,
        i1xz: 0.0,
        i1yz: 0.0,
        i2xy: 0.0,
        i2xz: 0.0,
        i2yz: 0.0,
        i3xy: 0.0,
        i3xz: 0.0,
        i3yz: 0.0,
        ..arm
    };
    let q = Vector3::new(0.3, -0.7, 1.1);
    let difference = (arm.mass_matrix(&q) - diagonal.mass_matrix(&q)).amax();
    assert!(difference > 1e-4, "the products of inertia change M by only {difference:e}");
    assert_close("M without products", &diagonal.mass_matrix(&q), &ArmModel::of(&diagonal).mass_matrix(&q), 1e-12);
}

#[test]
fn tip_jacobian_and_bias_against_finite_differences() {
    let arm = SpatialArm::new();
    let model = ArmModel::of(&arm);
    let mut rng = Rng::new(12);
    let h = 1e-6;
    for _ in 0..25 {
        let (q, qd, _) = random_state(&mut rng);
        assert_close("tip", &arm.tip(&q), &model.tip(&q), 1e-12);
        let mut fd = Matrix3::zeros();
        for k in 0..3 {
            let e = Vector3::ith(k, h);
            fd.set_column(k, &((arm.tip(&(q + e)) - arm.tip(&(q - e))) / (2.0 * h)));
        }
        let j = arm.tip_jacobian(&q);
        assert_close("J", &j, &fd, 1e-8);
        // The bias J̇ q̇ is d/dt (J(q(t)) q̇) at fixed q̇, the central difference of J along q̇.
        let along = (arm.tip_jacobian(&(q + qd * h)) - arm.tip_jacobian(&(q - qd * h))) / (2.0 * h) * qd;
        assert_close("J̇ q̇", &arm.tip_bias(&q, &qd), &along, 1e-7);
    }
}

/// The circle the tip tracks: centre, radius and angular rate, in the horizontal plane.
pub(crate) struct Circle {
    centre: Vector3<f64>,
    radius: f64,
    rate: f64,
}

impl Circle {
    /// Position, velocity and acceleration at time t.
    fn at(&self, t: f64) -> [Vector3<f64>; 3] {
        let (s, c) = (self.rate * t).sin_cos();
        let (r, w) = (self.radius, self.rate);
        [
            self.centre + Vector3::new(r * c, r * s, 0.0),
            Vector3::new(-r * w * s, r * w * c, 0.0),
            Vector3::new(-r * w * w * c, -r * w * w * s, 0.0),
        ]
    }
}

/// Computed torque in task space: q̈ = J⁻¹ (ẍ_d + K_d ė + K_p e − J̇ q̇), τ = M q̈ + C q̇ + g.
fn computed_torque(arm: &SpatialArm, circle: &Circle, natural: f64, t: f64, x: &SVector<f64, 6>) -> Vector3<f64> {
    let (q, qd) = SpatialArm::split_state(x);
    let [xd, vd, ad] = circle.at(t);
    let j = arm.tip_jacobian(&q);
    let (e, edot) = (xd - arm.tip(&q), vd - j * qd);
    let command = ad + edot * (2.0 * natural) + e * (natural * natural) - arm.tip_bias(&q, &qd);
    let qdd = j.lu().solve(&command).unwrap_or_else(Vector3::zeros);
    arm.inverse_dynamics(&q, &qd, &qdd)
}

#[test]
fn computed_torque_tracks_a_circle_with_the_closed_form_error() {
    let arm = SpatialArm::new();
    let circle = Circle { centre: Vector3::new(0.45, 0.0, 0.35), radius: 0.15, rate: std::f64::consts::PI };
    let natural = 10.0;
    let q0 = Vector3::new(0.1, -0.4, 1.2);
    let x0 = SpatialArm::state(q0, Vector3::zeros());
    // With the model exact, every component of e obeys ë + 2ω ė + ω² e = 0: e(t) = (e₀ + (ė₀ + ω e₀) t) e^(−ω t).
    let [xd0, vd0, _] = circle.at(0.0);
    let (e0, edot0) = (xd0 - arm.tip(&q0), vd0);
    let closed = |t: f64| (e0 + (edot0 + e0 * natural) * t) * (-natural * t).exp();
    let law = feedback(|t, x: &SVector<f64, 6>| computed_torque(&arm, &circle, natural, t, x));
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let trajectory = dp.integrate(&arm, (0.0, 4.0), x0, law).unwrap();
    let (mut against_closed, mut late) = (0.0_f64, 0.0_f64);
    for (t, x) in trajectory.iter() {
        let (q, _) = SpatialArm::split_state(x);
        let e = circle.at(t)[0] - arm.tip(&q);
        against_closed = against_closed.max((e - closed(t)).norm());
        if t >= 2.0 {
            late = late.max(e.norm());
        }
    }
    println!("initial error {:.4} m; |e − e_closed| ≤ {against_closed:.2e} m; after 2 s |e| ≤ {late:.2e} m", e0.norm());
    assert!(against_closed < 1e-8, "the tracking error departs from its closed form by {against_closed:e} m");
    assert!(late < 1e-6, "after 2 s the tip is still {late:e} m off the circle");
}
