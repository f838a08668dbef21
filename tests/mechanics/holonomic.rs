//! Holonomic constraints with Lagrange multipliers: a pendulum in Cartesian coordinates follows the angle
//! formulation and reports the rod tension of the textbook, m(l θ̇² + g cos θ); Baumgarte stabilisation keeps the
//! drift bounded over 100 s where the unstabilised drift grows; the same constraint written in Pfaffian form moves
//! identically; a four-bar linkage keeps the positions of Freudenstein's closed-form position analysis and its
//! energy.

use lagrange::constrained::Constrained;
use lagrange::controller::ZeroInput;
use lagrange::prelude::*;
use nalgebra::{Matrix2, SVector, Vector1, Vector2, Vector3};

lagrangian! {
    /// A point mass at (x, y) held at distance `l` from the origin, gravity along −y; `w` is the Baumgarte rate.
    pub struct CartesianPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0, g = 9.81, w = 0.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        constraints: [x.powi(2) + y.powi(2) - l.powi(2)],
        baumgarte: w,
    }
}

lagrangian! {
    /// The same pendulum in its angle from the downward vertical.
    pub struct AnglePendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
    }
}

lagrangian! {
    /// The Cartesian pendulum with its constraint given at the velocity level, d/dt(x² + y²)/2 = 0.
    pub struct PfaffianPendulum {
        coordinates: [x, y],
        // The length is only the initial radius: the constraint holds it at the velocity level.
        parameters: [m = 1.0, #[allow(unused)] l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        velocity_constraints: [x * dot(x) + y * dot(y)],
    }
}

lagrangian! {
    /// A four-bar linkage of uniform rods: crank `a` pivoted at the origin, coupler `b`, rocker `c` pivoted at
    /// (d, 0); every angle absolute from the x axis, gravity along −y.
    pub struct FourBar {
        coordinates: [th1, th2, th3],
        parameters: [a = 1.0, b = 3.0, c = 2.5, d = 3.0, m1 = 1.0, m2 = 2.0, m3 = 1.5, g = 9.81],
        let ax = a * cos(th1);
        let ay = a * sin(th1);
        let cx2 = ax + b / 2.0 * cos(th2);
        let cy2 = ay + b / 2.0 * sin(th2);
        kinetic: m1 * a.powi(2) / 6.0 * dot(th1).powi(2)
            + m2 / 2.0 * (dot(cx2).powi(2) + dot(cy2).powi(2)) + m2 * b.powi(2) / 24.0 * dot(th2).powi(2)
            + m3 * c.powi(2) / 6.0 * dot(th3).powi(2),
        potential: g * (m1 * ay / 2.0 + m2 * cy2 + m3 * c / 2.0 * sin(th3)),
        constraints: [
            a * cos(th1) + b * cos(th2) - c * cos(th3) - d,
            a * sin(th1) + b * sin(th2) - c * sin(th3),
        ],
    }
}

/// The Cartesian state of the pendulum at angle θ from the downward vertical with rate θ̇.
fn cartesian(l: f64, theta: f64, theta_dot: f64) -> SVector<f64, 4> {
    let (s, c) = theta.sin_cos();
    CartesianPendulum::state(Vector2::new(l * s, -l * c), Vector2::new(l * c * theta_dot, l * s * theta_dot))
}

#[test]
fn cartesian_pendulum_follows_the_angle_form_and_reports_the_tension() {
    let (m, l, g) = (1.3, 0.8, 9.81);
    let cart = CartesianPendulum { m, l, g, w: 0.0 };
    let angle = AnglePendulum { m, l, g };
    let (theta0, rate0) = (1.2, 0.7);
    let dp = DormandPrince::with_tolerances(1e-11, 1e-11);
    let times: Vec<f64> = (0..=100).map(|i| f64::from(i) * 0.1).collect();
    let a = dp
        .integrate_dense(
            &angle,
            (0.0, 10.0),
            AnglePendulum::state(Vector1::new(theta0), Vector1::new(rate0)),
            ZeroInput,
            &times,
        )
        .unwrap();
    let c = dp.integrate_dense(&cart, (0.0, 10.0), cartesian(l, theta0, rate0), ZeroInput, &times).unwrap();
    let mut worst = (0.0_f64, 0.0_f64);
    for ((t, xa), (_, xc)) in a.iter().zip(c.iter()) {
        let want = cartesian(l, xa[0], xa[1]);
        worst.0 = worst.0.max((xc - want).amax());
        // The rod pulls toward the pivot with T = m (l θ̇² + g cos θ): the constraint force is −T (x, y) / l.
        let (q, qd) = CartesianPendulum::split_state(xc);
        let force = cart.constraint_force(t, &q, &qd, &Vector2::zeros()).unwrap();
        let tension = m * (l * xa[1] * xa[1] + g * xa[0].cos());
        worst.1 = worst.1.max((force + q * (tension / l)).norm() / tension.abs().max(1.0));
    }
    assert!(worst.0 < 1e-7, "positions differ by {:e}", worst.0);
    assert!(worst.1 < 1e-7, "tension differs by {:e}", worst.1);
    // The multiplier itself: Jᵀλ = λ (2x, 2y), so λ = −T / (2 l) at the bottom at rest: T = m g.
    let (q, qd) = (Vector2::new(0.0, -l), Vector2::zeros());
    let lambda = cart.constrained_dynamics(0.0, &q, &qd, &Vector2::zeros()).unwrap().lambda[0];
    assert!((lambda + m * g / (2.0 * l)).abs() < 1e-14, "{lambda}");
}

#[test]
fn baumgarte_keeps_the_drift_bounded_over_100_seconds() {
    // Fixed-step RK4 with h = 20 ms makes a truncation error every step; without stabilisation it accumulates in
    // φ = x² + y² − l², with it the error is damped at the rate ω = 10/s and stays at the size of one step's.
    let drift = |w: f64| {
        let p = CartesianPendulum { w, ..CartesianPendulum::new() };
        let traj = Rk4::new(0.02).integrate_free(&p, (0.0, 100.0), cartesian(p.l, 2.0, 1.0)).unwrap();
        let phi = |x: &SVector<f64, 4>| (x[0] * x[0] + x[1] * x[1] - p.l * p.l).abs();
        let early = traj.states[..traj.len() / 10].iter().map(phi).fold(0.0, f64::max);
        let late = traj.states[traj.len() * 9 / 10..].iter().map(phi).fold(0.0, f64::max);
        (early, late)
    };
    let (free_early, free_late) = drift(0.0);
    let (stabilised_early, stabilised_late) = drift(10.0);
    assert!(free_late > 5.0 * free_early, "without stabilisation the drift grows: {free_early:e} → {free_late:e}");
    assert!(stabilised_late < 2.0 * stabilised_early.max(1e-12), "{stabilised_early:e} → {stabilised_late:e}");
    println!("free {free_early:e} → {free_late:e}, stabilised {stabilised_early:e} → {stabilised_late:e}");
    assert!(stabilised_late < 1e-4 && stabilised_late < free_late / 1000.0, "{stabilised_late:e} vs {free_late:e}");
}

#[test]
fn a_holonomic_constraint_in_pfaffian_form_moves_identically() {
    let holonomic = CartesianPendulum::new();
    let pfaffian = PfaffianPendulum::new();
    assert_eq!(<CartesianPendulum as Constrained<2, 4, 2, 1>>::HOLONOMIC, 1);
    assert_eq!(<PfaffianPendulum as Constrained<2, 4, 2, 1>>::HOLONOMIC, 0);
    let x0 = cartesian(1.0, 0.9, -1.5);
    let dp = DormandPrince::with_tolerances(1e-11, 1e-11);
    let times: Vec<f64> = (0..=50).map(|i| f64::from(i) * 0.1).collect();
    let a = dp.integrate_dense(&holonomic, (0.0, 5.0), x0, ZeroInput, &times).unwrap();
    let b = dp.integrate_dense(&pfaffian, (0.0, 5.0), x0, ZeroInput, &times).unwrap();
    let worst = a.iter().zip(b.iter()).map(|((_, x), (_, y))| (x - y).amax()).fold(0.0, f64::max);
    assert!(worst < 1e-8, "{worst:e}");
    // The same constraint Jacobian up to the factor 2 of d(x² + y²)/dt.
    let q = Vector2::new(0.3, -0.9);
    assert_eq!(holonomic.constraint_jacobian(0.0, &q), pfaffian.constraint_jacobian(0.0, &q) * 2.0);
}

/// Freudenstein's position analysis of the four-bar: the rocker and coupler angles for a crank angle, on the branch
/// `sign` (+1 or −1) of the intersection of the circles about the crank pin A and the rocker pivot D.
fn four_bar_positions(p: &FourBar, th1: f64, sign: f64) -> (f64, f64) {
    let (ax, ay) = (p.a * th1.cos(), p.a * th1.sin());
    let (vx, vy) = (ax - p.d, ay);
    let r = (vx * vx + vy * vy).sqrt();
    let alpha = ((p.c * p.c + r * r - p.b * p.b) / (2.0 * p.c * r)).acos();
    let th3 = vy.atan2(vx) + sign * alpha;
    let (bx, by) = (p.d + p.c * th3.cos(), p.c * th3.sin());
    ((by - ay).atan2(bx - ax), th3)
}

/// The angle `a` brought within π of `b`.
fn unwrap_near(a: f64, b: f64) -> f64 {
    let tau = std::f64::consts::TAU;
    a - tau * ((a - b) / tau).round()
}

#[test]
fn four_bar_linkage_keeps_its_kinematics_and_energy() {
    let p = FourBar::new();
    // Grashof crank-rocker: s + l = 1 + 3 ≤ p + q = 2.5 + 3, the shortest link is the crank, which turns fully.
    let (th1, sign) = (0.5, 1.0);
    let (th2, th3) = four_bar_positions(&p, th1, sign);
    // project_position lands a perturbed guess back on the constraints, near where it started.
    let guess = Vector3::new(th1, th2 + 0.01, th3 - 0.02);
    let q = p.project_position(0.0, &guess).unwrap();
    assert!(p.constraint_residual(0.0, &q).norm() < 1e-14 && (q - guess).norm() < 0.05);
    let q = Vector3::new(th1, th2, th3);
    // Velocities from the crank rate: J [θ̇₂, θ̇₃]ᵀ = −J₁ θ̇₁.
    let j = p.constraint_jacobian(0.0, &q);
    let rate = 4.0;
    let tail = Matrix2::new(j[(0, 1)], j[(0, 2)], j[(1, 1)], j[(1, 2)]);
    let rest = tail.try_inverse().unwrap() * (-j.column(0) * rate);
    let qd = Vector3::new(rate, rest[0], rest[1]);
    let x0 = FourBar::state(q, qd);
    let dp = DormandPrince::with_tolerances(1e-11, 1e-11);
    let traj = dp.integrate_free(&p, (0.0, 10.0), x0).unwrap();
    let energy = |x: &SVector<f64, 6>| {
        let (q, qd) = FourBar::split_state(x);
        p.total_energy(&q, &qd)
    };
    let e0 = energy(&x0);
    let (mut drift, mut residual, mut kinematics, mut turns) = (0.0_f64, 0.0_f64, 0.0_f64, 0.0);
    for x in &traj.states {
        drift = drift.max((energy(x) - e0).abs() / e0.abs());
        let (q, qd) = FourBar::split_state(x);
        residual = residual.max(p.constraint_residual(0.0, &q).amax()).max(p.constraint_velocity(0.0, &q, &qd).amax());
        let (th2, th3) = four_bar_positions(&p, q[0], sign);
        kinematics = kinematics.max((unwrap_near(th2, q[1]) - q[1]).abs()).max((unwrap_near(th3, q[2]) - q[2]).abs());
        turns = (q[0] - th1) / std::f64::consts::TAU;
    }
    assert!(turns.abs() > 2.0, "the crank turns fully: {turns} turns");
    println!("energy drift {drift:e}, residual {residual:e}, kinematics {kinematics:e}, {turns} turns");
    assert!(drift < 1e-7, "energy drift {drift:e}");
    assert!(residual < 1e-8, "constraint residual {residual:e}");
    assert!(kinematics < 1e-7, "positions off the closed form by {kinematics:e}");
}

#[test]
fn projections_satisfy_the_constraints() {
    let p = CartesianPendulum::new();
    let q = p.project_position(0.0, &Vector2::new(0.5, -1.2)).unwrap();
    assert!((q.norm() - p.l).abs() < 1e-15);
    // The nearest point of the circle lies on the same ray.
    assert!((q.normalize() - Vector2::new(0.5, -1.2).normalize()).norm() < 1e-15);
    let qd = p.project_velocity(0.0, &q, &Vector2::new(1.0, 2.0)).unwrap();
    assert!(p.constraint_velocity(0.0, &q, &qd)[0].abs() < 1e-14);
    // The impulse is along the rod: the tangential velocity is kept.
    let tangent = Vector2::new(-q[1], q[0]);
    assert!((qd.dot(&tangent) - Vector2::new(1.0, 2.0).dot(&tangent)).abs() < 1e-14);
}
