//! A gyroscope in two gimbals declared with `bodies:` against its Lagrangian evaluated numerically here with
//! nalgebra's rotations (each body's angular velocity composed from the joint axes, ω = ȧ ẑ + ḃ R₁x̂ + ċ R₂ŷ):
//! M by polarisation of the numeric T, C q̇ and g by central differences, and the conserved rotor momentum p_c,
//! outer-gimbal momentum p_a and energy over a long run.

use crate::common;

use common::{Rng, assert_close};
use lagrange::prelude::*;
use nalgebra::{Matrix3, Rotation3, SVector, Unit, Vector3};

lagrangian! {
    /// An outer gimbal turning by `a` about the vertical z axis, an inner gimbal turning by `b` about the outer
    /// gimbal's x axis, and a rotor spinning by `c` about the inner gimbal's y axis. The rotor is symmetric about
    /// its spin axis; the inner gimbal has products of inertia and its centre of mass a distance `e` along its z
    /// axis, so gravity acts on `b`.
    pub struct Gyroscope {
        coordinates: [a, b, c],
        parameters: [
            o1 = 0.03, o2 = 0.025, o3 = 0.04,
            mi = 0.4, e = 0.02, g = 9.81,
            ixx = 0.012, ixy = 0.001, ixz = -0.0015, iyy = 0.018, iyz = 0.0007, izz = 0.015,
            r1 = 0.004, r2 = 0.007,
        ],
        let outer = rot_z(a);
        let inner = outer * rot_x(b);
        let rotor = inner * rot_y(c);
        bodies: [
            Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: outer, inertia: diag(o1, o2, o3) },
            Body {
                mass: mi,
                position: inner * [0.0, 0.0, e],
                rotation: inner,
                inertia: inertia(ixx, ixy, ixz, iyy, iyz, izz),
            },
            Body { mass: 0.5, position: [0.0, 0.0, 0.0], rotation: rotor, inertia: diag(r1, r2, r1) },
        ],
        gravity: [0.0, 0.0, -g],
    }
}

fn rot(axis: Unit<Vector3<f64>>, angle: f64) -> Matrix3<f64> {
    *Rotation3::from_axis_angle(&axis, angle).matrix()
}

/// T(q, q̇) evaluated numerically: body rates Rᵢᵀ ωᵢ from the composed spatial rates, and the inner gimbal's centre
/// of mass moving with ω₂ × p.
fn kinetic(s: &Gyroscope, q: &Vector3<f64>, qd: &Vector3<f64>) -> f64 {
    let r1 = rot(Vector3::z_axis(), q[0]);
    let r2 = r1 * rot(Vector3::x_axis(), q[1]);
    let r3 = r2 * rot(Vector3::y_axis(), q[2]);
    let w1 = Vector3::z() * qd[0];
    let w2 = w1 + r1 * Vector3::x() * qd[1];
    let w3 = w2 + r2 * Vector3::y() * qd[2];
    let spin = |r: &Matrix3<f64>, w: &Vector3<f64>, i: &Matrix3<f64>| {
        let body = r.transpose() * w;
        0.5 * body.dot(&(i * body))
    };
    let outer = Matrix3::from_diagonal(&Vector3::new(s.o1, s.o2, s.o3));
    let inner = Matrix3::new(s.ixx, s.ixy, s.ixz, s.ixy, s.iyy, s.iyz, s.ixz, s.iyz, s.izz);
    let rotor = Matrix3::from_diagonal(&Vector3::new(s.r1, s.r2, s.r1));
    let v = w2.cross(&(r2 * Vector3::new(0.0, 0.0, s.e)));
    spin(&r1, &w1, &outer) + spin(&r2, &w2, &inner) + spin(&r3, &w3, &rotor) + 0.5 * s.mi * v.norm_squared()
}

fn potential(s: &Gyroscope, q: &Vector3<f64>) -> f64 {
    let r2 = rot(Vector3::z_axis(), q[0]) * rot(Vector3::x_axis(), q[1]);
    s.mi * s.g * (r2 * Vector3::new(0.0, 0.0, s.e)).z
}

/// M from the numeric T by polarisation: T is exactly quadratic in q̇, so this is exact up to rounding.
fn mass(s: &Gyroscope, q: &Vector3<f64>) -> Matrix3<f64> {
    let t = |v: Vector3<f64>| kinetic(s, q, &v);
    Matrix3::from_fn(|i, j| {
        let (ei, ej) = (Vector3::ith(i, 1.0), Vector3::ith(j, 1.0));
        if i == j { 2.0 * t(ei) } else { t(ei + ej) - t(ei) - t(ej) }
    })
}

#[test]
fn mass_matrix_coriolis_and_gravity_match_the_numeric_lagrangian() {
    let gyro = Gyroscope::new();
    let mut rng = Rng::new(31);
    let h = 1e-5;
    for _ in 0..25 {
        let (q, qd): (Vector3<f64>, Vector3<f64>) = (rng.vector(-3.0, 3.0), rng.vector(-4.0, 4.0));
        assert_close("M", &gyro.mass_matrix(&q), &mass(&gyro, &q), 1e-12);
        assert!((gyro.kinetic_energy(&q, &qd) - kinetic(&gyro, &q, &qd)).abs() < 1e-13 * kinetic(&gyro, &q, &qd));
        let central = |f: &dyn Fn(&Vector3<f64>) -> f64, k: usize| {
            let e = Vector3::ith(k, h);
            (f(&(q + e)) - f(&(q - e))) / (2.0 * h)
        };
        let g = Vector3::from_fn(|k, _| central(&|p| potential(&gyro, p), k));
        assert_close("g", &gyro.gravity(&q), &g, 1e-8);
        assert!((gyro.gravity(&q)[1] + gyro.mi * gyro.g * gyro.e * q[1].sin()).abs() < 1e-15);
        // C q̇ = d/dt(M q̇) at q̈ = 0 − ∂T/∂q, both by central differences of the numeric Lagrangian.
        let m_dot_qd = (mass(&gyro, &(q + qd * h)) - mass(&gyro, &(q - qd * h))) / (2.0 * h) * qd;
        let dt_dq = Vector3::from_fn(|k, _| central(&|p| kinetic(&gyro, p, &qd), k));
        assert_close("C q̇", &gyro.coriolis_vector(&q, &qd), &(m_dot_qd - dt_dq), 1e-7);
    }
}

#[test]
fn rotor_momentum_outer_momentum_and_energy_are_conserved() {
    let gyro = Gyroscope::new();
    // A fast rotor (300 rad/s) in tilted gimbals that swing and precess.
    let x0 = Gyroscope::state(Vector3::new(0.2, 0.6, 0.0), Vector3::new(0.5, -0.8, 300.0));
    let momenta = |x: &SVector<f64, 6>| {
        let (q, qd) = Gyroscope::split_state(x);
        gyro.mass_matrix(&q) * qd
    };
    let energy = |x: &SVector<f64, 6>| {
        let (q, qd) = Gyroscope::split_state(x);
        gyro.total_energy(&q, &qd)
    };
    let (p0, e0) = (momenta(&x0), energy(&x0));
    let trajectory = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&gyro, (0.0, 20.0), x0).unwrap();
    let (mut dpa, mut dpc, mut de, mut swing) = (0.0_f64, 0.0_f64, 0.0_f64, (f64::MAX, f64::MIN));
    for x in &trajectory.states {
        let p = momenta(x);
        dpa = dpa.max((p[0] - p0[0]).abs() / p0.norm());
        dpc = dpc.max((p[2] - p0[2]).abs() / p0[2].abs());
        de = de.max((energy(x) - e0).abs() / e0.abs());
        swing = (swing.0.min(x[1]), swing.1.max(x[1]));
    }
    println!(
        "over 20 s: |Δp_a|/|p| ≤ {dpa:.1e}, |Δp_c|/|p_c| ≤ {dpc:.1e}, |ΔE|/|E| ≤ {de:.1e}; b in [{:.4}, {:.4}]",
        swing.0, swing.1
    );
    assert!(dpc < 1e-10, "the rotor's momentum p_c drifts by {dpc:e}");
    assert!(dpa < 1e-10, "the outer gimbal's momentum p_a drifts by {dpa:e}");
    assert!(de < 1e-10, "the energy drifts by {de:e}");
    // The inner gimbal nutates: b moves, so the test is not a rest state.
    assert!(swing.1 - swing.0 > 1e-3, "b stays in [{}, {}]", swing.0, swing.1);
}
