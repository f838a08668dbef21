//! Impact maps derived from the generated mass matrix, against closed forms: a point mass on a slope (plastic and
//! partly elastic, the momentum along the slope conserved), a two-link pendulum striking the floor with its tip
//! (the contact velocity reversed by e, the momentum the impulse cannot change conserved, the kinetic energy lost
//! exactly (1 − e²)/2 · (J q̇⁻)² / (J M⁻¹ Jᵀ), never gained), a two-row corner contact, and dependent rows.

use crate::common;

use common::Rng;
use common::systems::DoublePendulum;
use lagrange::controller::ZeroInput;
use lagrange::error::DynamicsError;
use lagrange::hybrid::impact_velocity;
use lagrange::hybrid::{Contact, HybridSystem, Impact, Transition, contact};
use lagrange::nalgebra::{Matrix1x2, Matrix2, Vector1, Vector2, Vector4};
use lagrange::prelude::*;

lagrangian! {
    /// A point mass `m` in the vertical plane under gravity `g`.
    pub struct PointMass {
        coordinates: [x, y],
        parameters: [m = 2.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

/// The slope's angle, and its unit tangent and normal.
const ALPHA: f64 = 0.3;

fn tangent() -> Vector2<f64> {
    Vector2::new(ALPHA.cos(), ALPHA.sin())
}

fn normal() -> Vector2<f64> {
    Vector2::new(-ALPHA.sin(), ALPHA.cos())
}

/// The slope through the origin at angle ALPHA: φ = n·(x, y) ≥ 0 above it.
fn slope() -> impl Contact<f64, 2, 1> {
    contact(|q: &Vector2<f64>| Vector1::new(normal().dot(q)), |_q: &Vector2<f64>| normal().transpose())
}

#[test]
fn an_impact_on_a_slope_keeps_the_momentum_along_it() {
    let mass = PointMass::new();
    let (q, v) = (Vector2::new(1.0, ALPHA.tan()), Vector2::new(1.5, -4.0));
    for e in [0.0, 0.6, 1.0] {
        let after = impact_velocity(&mass, &slope(), e, &q, &v).unwrap();
        // Along the slope nothing changes; across it the velocity is reversed and scaled by e.
        let exact = v.dot(&tangent()) * tangent() - e * v.dot(&normal()) * normal();
        assert!((after.qd - exact).norm() < 1e-14, "e = {e}: {} vs {exact}", after.qd);
        assert!((mass.m * after.qd.dot(&tangent()) - mass.m * v.dot(&tangent())).abs() < 1e-14);
        // The impulse: m (1 + e) times the approach speed.
        let impulse = -mass.m * (1.0 + e) * v.dot(&normal());
        assert!((after.impulse[0] - impulse).abs() < 1e-13, "{} vs {impulse}", after.impulse[0]);
    }
}

#[test]
fn a_bounce_on_the_slope_in_a_hybrid_integration() {
    let mass = PointMass::new();
    let impact = Impact::new(&mass, slope(), 0.6).unwrap();
    let system = HybridSystem::new([mass]).transition(Transition::new(0, 0, impact.guard(0), &impact));
    // Dropped from rest at height 1 above the slope's point at x = 0: it lands at the origin after √(2/g).
    let x0 = Vector4::new(0.0, 1.0, 0.0, 0.0);
    let t1 = (2.0 / mass.g).sqrt();
    let solution = system.integrate(&DormandPrince::with_tolerances(1e-12, 1e-12), (0.0, t1 + 0.01), 0, x0, ZeroInput);
    let jump = &solution.unwrap().jumps[0];
    assert!((jump.t - t1).abs() < 1e-14, "{} vs {t1}", jump.t);
    let v = Vector2::new(0.0, -mass.g * t1);
    let exact = v.dot(&tangent()) * tangent() - 0.6 * v.dot(&normal()) * normal();
    assert!((PointMass::split_state(&jump.after).1 - exact).norm() < 1e-13);
}

#[test]
fn a_two_link_impact_changes_only_what_the_contact_can() {
    let arm = DoublePendulum { m2: 1.5, l2: 0.7, ..DoublePendulum::new() };
    // The tip strikes a floor below the pivot: φ = y_tip + d, J = (l₁ sin θ₁, l₂ sin θ₂).
    let floor = contact(
        |q: &Vector2<f64>| Vector1::new(-q[0].cos() - 0.7 * q[1].cos() + 1.2),
        |q: &Vector2<f64>| Matrix1x2::new(q[0].sin(), 0.7 * q[1].sin()),
    );
    let mut rng = Rng::new(16);
    let (mut worst_loss, mut worst_gain) = (0.0f64, f64::NEG_INFINITY);
    for _ in 0..50 {
        let (q, qd, e) = (rng.vector::<2>(-1.5, 1.5), rng.vector::<2>(-3.0, 3.0), rng.uniform(0.0, 1.0));
        let after = impact_velocity(&arm, &floor, e, &q, &qd).unwrap().qd;
        let (j, m) = (floor.jacobian(&q), arm.mass_matrix(&q));
        let approach = (j * qd)[0];
        assert!(((j * after)[0] + e * approach).abs() < 1e-12 * (1.0 + approach.abs()));
        // The impulse Jᵀ Λ is orthogonal to every w with J w = 0: wᵀ M q̇ is conserved.
        let w = Vector2::new(j[1], -j[0]);
        let (before_momentum, after_momentum) = ((w.transpose() * m * qd)[0], (w.transpose() * m * after)[0]);
        assert!((after_momentum - before_momentum).abs() < 1e-12 * (1.0 + before_momentum.abs()));
        let (t_before, t_after) = (arm.kinetic_energy(&q, &qd), arm.kinetic_energy(&q, &after));
        let schur = (j * m.try_inverse().unwrap() * j.transpose())[0];
        let lost = (1.0 - e * e) * approach * approach / (2.0 * schur);
        let error = ((t_before - t_after) - lost).abs() / t_before;
        worst_loss = worst_loss.max(error);
        worst_gain = worst_gain.max((t_after - t_before) / t_before);
        assert!(error < 1e-12, "loss {} vs {lost}", t_before - t_after);
    }
    println!("worst relative error of the energy lost {worst_loss:e}; largest relative gain {worst_gain:e}");
    assert!(worst_gain <= 1e-15, "an impact with e ≤ 1 never adds energy: {worst_gain:e}");
    // Elastic: the kinetic energy is kept.
    let (q, qd) = (Vector2::new(0.4, -0.9), Vector2::new(-2.0, 1.0));
    let elastic = impact_velocity(&arm, &floor, 1.0, &q, &qd).unwrap().qd;
    let (t0, t1) = (arm.kinetic_energy(&q, &qd), arm.kinetic_energy(&q, &elastic));
    assert!((t1 - t0).abs() < 1e-14 * t0);
}

#[test]
fn a_corner_contact_stops_or_reverses_a_point_mass() {
    let mass = PointMass::new();
    let corner = contact(|q: &Vector2<f64>| *q, |_q: &Vector2<f64>| Matrix2::identity());
    let (q, v) = (Vector2::zeros(), Vector2::new(-1.0, -2.0));
    assert!(impact_velocity(&mass, &corner, 0.0, &q, &v).unwrap().qd.norm() < 1e-15);
    assert!((impact_velocity(&mass, &corner, 1.0, &q, &v).unwrap().qd + v).norm() < 1e-15);
    let twice =
        contact(|q: &Vector2<f64>| Vector2::new(q[1], q[1]), |_q: &Vector2<f64>| Matrix2::new(0.0, 1.0, 0.0, 1.0));
    let err = impact_velocity(&mass, &twice, 0.5, &q, &v).unwrap_err();
    assert!(matches!(err, DynamicsError::DependentConstraints { constraint: 1, .. }), "{err}");
}

lagrangian! {
    /// The point mass with the slope declared as its contact: φ(q) = n·q, with J = ∂φ/∂q derived.
    pub struct PointMassOnSlope {
        coordinates: [x, y],
        parameters: [m = 2.0, g = 9.81, alpha = 0.3],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        contacts: [-sin(alpha) * x + cos(alpha) * y],
    }
}

lagrangian! {
    /// The double pendulum of tests/common/systems.rs with its tip's height above a floor at y = −h as a contact.
    pub struct PendulumOverFloor {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81, h = 1.5],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th2);
        let y2 = y1 - l2 * cos(th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
        contacts: [y2 + h],
    }
}

#[test]
fn a_declared_contact_is_the_hand_written_one() {
    // The generated gap and Jacobian against the slope written above, and the same impact.
    let declared = PointMassOnSlope::new();
    let (q, v) = (Vector2::new(1.0, ALPHA.tan() + 0.2), Vector2::new(1.5, -4.0));
    assert!((declared.gap(&q)[0] - normal().dot(&q)).abs() < 1e-15);
    assert!((Contact::jacobian(&declared, &q) - normal().transpose()).norm() < 1e-15);
    let by_hand = impact_velocity(&PointMass::new(), &slope(), 0.6, &q, &v).unwrap();
    let generated = impact_velocity(&declared, &declared, 0.6, &q, &v).unwrap();
    assert!((by_hand.qd - generated.qd).norm() < 1e-14 && (by_hand.impulse - generated.impulse).norm() < 1e-13);

    // The tip's Jacobian, derived, against central differences of the derived gap.
    let pendulum = PendulumOverFloor::new();
    let q = Vector2::new(0.4, -1.2);
    let j = Contact::jacobian(&pendulum, &q);
    for k in 0..2 {
        let mut dq = Vector2::zeros();
        dq[k] = 1e-6;
        let numeric = (pendulum.gap(&(q + dq))[0] - pendulum.gap(&(q - dq))[0]) / 2e-6;
        assert!((j[(0, k)] - numeric).abs() < 1e-8, "∂φ/∂q{k}: {} vs {numeric}", j[(0, k)]);
    }
    // With the tip at the floor, the gap is zero: l1 cos th1 + l2 cos th2 = h.
    let at_floor = Vector2::new(0.0, (pendulum.h - pendulum.l1).acos());
    assert!(pendulum.gap(&at_floor)[0].abs() < 1e-15);
}
