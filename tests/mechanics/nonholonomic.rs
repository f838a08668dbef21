//! Nonholonomic (Pfaffian) constraints: the knife edge and the rolling disk follow their closed-form circles with
//! the constraints holding to the integrator's tolerance and the energy conserved (the constraint forces do no
//! work); the kinematic car, as a Lagrangian system driven by a force and a steering torque, gains exactly the work
//! of its inputs and turns with the curvature tan φ / L of the bicycle model.

use lagrange::actuated::Actuated;
use lagrange::constrained::Constrained;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2, Vector3, Vector4};

lagrangian! {
    /// A knife edge (or skate) on the plane: it cannot slide across its heading `theta`.
    pub struct KnifeEdge {
        coordinates: [x, y, theta],
        parameters: [m = 2.0, inertia = 0.3],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)) + inertia / 2.0 * dot(theta).powi(2),
        potential: 0.0,
        velocity_constraints: [dot(x) * sin(theta) - dot(y) * cos(theta)],
    }
}

lagrangian! {
    /// A vertical disk of radius `r` rolling without slipping: heading `theta`, rolling angle `phi`, a drive torque
    /// on the axle and a steering torque about the vertical.
    pub struct RollingDisk {
        coordinates: [x, y, theta, phi],
        inputs: [drive, steer],
        parameters: [m = 1.0, r = 0.5, spin = 0.125, turn = 0.0625],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)) + turn / 2.0 * dot(theta).powi(2)
            + spin / 2.0 * dot(phi).powi(2),
        potential: 0.0,
        power: drive * dot(phi) + steer * dot(theta),
        velocity_constraints: [dot(x) - r * cos(theta) * dot(phi), dot(y) - r * sin(theta) * dot(phi)],
    }
}

lagrangian! {
    /// The kinematic car as a Lagrangian system: rear axle at (x, y), heading `theta`, steering angle `phi`,
    /// wheelbase `wheelbase`; neither axle slides sideways. A drive force pushes along the heading and a torque steers.
    pub struct Car {
        coordinates: [x, y, theta, phi],
        inputs: [force, steering],
        parameters: [m = 1000.0, yaw = 1500.0, wheel = 5.0, wheelbase = 2.5],
        let fx = x + wheelbase * cos(theta);
        let fy = y + wheelbase * sin(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)) + yaw / 2.0 * dot(theta).powi(2)
            + wheel / 2.0 * dot(phi).powi(2),
        potential: 0.0,
        power: force * (dot(x) * cos(theta) + dot(y) * sin(theta)) + steering * dot(phi),
        velocity_constraints: [
            dot(x) * sin(theta) - dot(y) * cos(theta),
            dot(fx) * sin(theta + phi) - dot(fy) * cos(theta + phi),
        ],
    }
}

#[test]
fn knife_edge_turns_on_its_circle() {
    // Unforced, the heading turns at the constant rate Ω and the speed v along the heading is constant, so the
    // edge runs on the circle x = x₀ + v/Ω (sin θ − sin θ₀), y = y₀ − v/Ω (cos θ − cos θ₀), pushed inward by the
    // constraint force m v Ω.
    let p = KnifeEdge::new();
    let (theta0, v, omega): (f64, f64, f64) = (0.4, 1.5, 0.8);
    let q0 = Vector3::new(0.0, 0.0, theta0);
    let qd0 = Vector3::new(v * theta0.cos(), v * theta0.sin(), omega);
    let x0 = KnifeEdge::state(q0, qd0);
    let traj = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&p, (0.0, 20.0), x0).unwrap();
    let e0 = p.total_energy(&q0, &qd0);
    let (mut position, mut constraint, mut energy, mut force, mut power) =
        (0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64, 0.0_f64);
    for (t, x) in traj.iter() {
        let theta = theta0 + omega * t;
        let want =
            Vector3::new(v / omega * (theta.sin() - theta0.sin()), -v / omega * (theta.cos() - theta0.cos()), theta);
        let (q, qd) = KnifeEdge::split_state(x);
        position = position.max((q - want).amax());
        constraint = constraint.max(p.constraint_velocity(t, &q, &qd).amax());
        energy = energy.max((p.total_energy(&q, &qd) - e0).abs() / e0);
        let f = p.constraint_force(t, &q, &qd, &Vector3::zeros()).unwrap();
        force = force.max((f.fixed_rows::<2>(0).norm() - p.m * v * omega).abs());
        power = power.max(f.dot(&qd).abs());
    }
    assert!(position < 1e-7, "off the circle by {position:e}");
    assert!(constraint < 1e-9, "sideways velocity {constraint:e}");
    assert!(energy < 1e-9, "energy drift {energy:e}");
    assert!(force < 1e-8, "centripetal force off by {force:e}");
    assert!(power < 1e-8, "the constraint force does work: {power:e}");
}

#[test]
fn rolling_disk_rolls_on_its_circle_and_accelerates_under_its_drive() {
    let p = RollingDisk::new();
    // Unforced: θ̇ and φ̇ constant, x = x₀ + r φ̇/θ̇ (sin θ − sin θ₀), y = y₀ − r φ̇/θ̇ (cos θ − cos θ₀).
    let (theta0, spin_rate, turn_rate): (f64, f64, f64) = (0.0, 6.0, 0.5);
    let q0 = Vector4::new(1.0, -1.0, theta0, 0.0);
    let qd0 = p.project_velocity(0.0, &q0, &Vector4::new(0.0, 0.0, turn_rate, spin_rate)).unwrap();
    // The projection is the impulse that makes the disk roll: the angular momentum about the contact point is
    // kept, J φ̇₀ = (J + m r²) φ̇, and ẋ = r φ̇.
    let rolled = p.spin * spin_rate / (p.spin + p.m * p.r * p.r);
    assert!((qd0[3] - rolled).abs() < 1e-12 && (qd0[0] - p.r * rolled).abs() < 1e-12, "{qd0}");
    let x0 = RollingDisk::state(q0, qd0);
    let traj = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&p, (0.0, 10.0), x0).unwrap();
    let (phi_rate, theta_rate) = (qd0[3], qd0[2]);
    let radius = p.r * phi_rate / theta_rate;
    let e0 = p.total_energy(&q0, &qd0);
    let mut worst = (0.0_f64, 0.0_f64, 0.0_f64);
    for (t, x) in traj.iter() {
        let (q, qd) = RollingDisk::split_state(x);
        let theta = theta0 + theta_rate * t;
        let want =
            Vector2::new(1.0 + radius * (theta.sin() - theta0.sin()), -1.0 - radius * (theta.cos() - theta0.cos()));
        worst.0 = worst.0.max((q.fixed_rows::<2>(0) - want).amax()).max((q[3] - phi_rate * t).abs());
        worst.1 = worst.1.max(p.constraint_velocity(t, &q, &qd).amax());
        worst.2 = worst.2.max((p.total_energy(&q, &qd) - e0).abs() / e0);
    }
    assert!(worst.0 < 1e-7 && worst.1 < 1e-9 && worst.2 < 1e-9, "{worst:?}");
    // A constant drive torque τ on a disk going straight: (J + m r²) φ̈ = τ.
    let tau = 0.3;
    let solved = p.constrained_dynamics(0.0, &q0, &Vector4::zeros(), &Vector2::new(tau, 0.0)).unwrap();
    assert!((solved.qdd[3] - tau / (p.spin + p.m * p.r * p.r)).abs() < 1e-14, "{}", solved.qdd);
    assert!((solved.qdd[0] - p.r * solved.qdd[3]).abs() < 1e-14);
    // B(q): the drive acts on φ, the steering torque on θ.
    let b = p.input_matrix(0.0, &q0, &Vector4::zeros());
    assert_eq!(b, nalgebra::Matrix4x2::new(0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 0.0));
}

#[test]
fn kinematic_car_gains_the_work_of_its_inputs_only() {
    let p = Car::new();
    let speed = 2.0;
    let q0 = Vector4::new(0.0, 0.0, 0.3, 0.2);
    let qd0 =
        p.project_velocity(0.0, &q0, &Vector4::new(speed * 0.3f64.cos(), speed * 0.3f64.sin(), 0.0, 0.0)).unwrap();
    // With the steering held (φ̇ = 0) the car turns at θ̇ = v tan φ / L, the bicycle model's curvature.
    let v = qd0[0] * q0[2].cos() + qd0[1] * q0[2].sin();
    assert!((qd0[2] - v * q0[3].tan() / p.wheelbase).abs() < 1e-12, "{qd0}");
    // Under a drive force and a steering torque that vary in time, the energy gained equals the work of the
    // inputs: the constraint forces, which keep both axles from sliding, do none.
    let law = |t: f64, _x: &SVector<f64, 8>| Vector2::new(400.0 * (0.5 * t).cos(), 3.0 * (1.3 * t).sin());
    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    let times: Vec<f64> = (0..=2000).map(|i| f64::from(i) * 0.005).collect();
    let x0 = Car::state(q0, qd0);
    let traj = dp.integrate_dense(&p, (0.0, 10.0), x0, law, &times).unwrap();
    let power = |t: f64, x: &SVector<f64, 8>| {
        let (q, qd) = Car::split_state(x);
        p.generalized_force(t, &q, &qd, &law(t, x)).dot(&qd)
    };
    let energy = |x: &SVector<f64, 8>| {
        let (q, qd) = Car::split_state(x);
        p.total_energy(&q, &qd)
    };
    // Simpson's rule over the dense output: the work of the inputs.
    let points: Vec<(f64, SVector<f64, 8>)> = traj.iter().map(|(t, x)| (t, *x)).collect();
    let h = 0.005;
    let work: f64 = (0..(points.len() - 1) / 2)
        .map(|i| {
            let (a, b, c) = (&points[2 * i], &points[2 * i + 1], &points[2 * i + 2]);
            h / 3.0 * (power(a.0, &a.1) + 4.0 * power(b.0, &b.1) + power(c.0, &c.1))
        })
        .sum();
    let gained = energy(&points[points.len() - 1].1) - energy(&x0);
    assert!(gained.abs() > 100.0, "the inputs do work: {gained}");
    assert!((gained - work).abs() < 1e-6 * gained.abs(), "{gained} vs {work}");
    let constraint = points.iter().map(|(t, x)| {
        let (q, qd) = Car::split_state(x);
        p.constraint_velocity(*t, &q, &qd).amax()
    });
    let constraint = constraint.fold(0.0, f64::max);
    assert!(constraint < 1e-8, "the wheels slide: {constraint:e}");
    // The constraint forces' power, λ·(J q̇), is zero along the motion.
    let (q, qd) = Car::split_state(&points[1000].1);
    let force = p.constraint_force(5.0, &q, &qd, &law(5.0, &points[1000].1)).unwrap();
    assert!(force.dot(&qd).abs() < 1e-6 * force.norm() * qd.norm(), "{}", force.dot(&qd));
}
