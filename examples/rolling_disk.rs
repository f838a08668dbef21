//! A vertical disk rolling without slipping on the plane: two nonholonomic (Pfaffian) constraints ẋ = r φ̇ cos θ,
//! ẏ = r φ̇ sin θ. Unforced it rolls on a circle of radius r φ̇/θ̇ with its energy conserved, since the constraint
//! forces do no work; under a drive torque it accelerates at τ/(J + m r²).

use lagrange::constrained::Constrained;
use lagrange::controller::ZeroInput;
use lagrange::prelude::*;
use nalgebra::{Vector2, Vector4};

lagrangian! {
    /// A disk of mass `m` and radius `r` at (x, y), heading `theta`, rolling angle `phi`; `spin` and `turn` are its
    /// moments of inertia about the axle and about the vertical. A drive torque acts on the axle, a steering torque
    /// about the vertical.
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

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = RollingDisk::new();
    for (k, c) in RollingDisk::<f64>::CONSTRAINTS.iter().enumerate() {
        println!("constraint {k}: {c}");
    }
    // Spin the disk about its axle and the vertical, then let the constraints set the rolling velocity: the
    // projection is the impulse of the ground.
    let q0 = Vector4::new(0.0, 0.0, 0.0, 0.0);
    let qd0 = p.project_velocity(0.0, &q0, &Vector4::new(0.0, 0.0, 0.5, 6.0))?;
    println!("\nafter the ground's impulse: velocities {:?}", qd0.as_slice());
    let (turn_rate, roll_rate) = (qd0[2], qd0[3]);
    let radius = p.r * roll_rate / turn_rate;
    let x0 = RollingDisk::state(q0, qd0);
    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    let times: Vec<f64> = (0..=8).map(|i| f64::from(i) * 1.5).collect();
    let traj = dp.integrate_dense(&p, (0.0, 12.0), x0, ZeroInput, &times)?;
    let e0 = p.total_energy(&q0, &qd0);
    println!("\nunforced: a circle of radius r φ̇/θ̇ = {radius:.6} m about (0, {radius:.6})");
    println!("  t [s]        x          y      distance from centre   |ψ|         (E − E₀)/E₀");
    for (t, x) in traj.iter() {
        let (q, qd) = RollingDisk::split_state(x);
        let distance = (q[0].powi(2) + (q[1] - radius).powi(2)).sqrt();
        let slip = p.constraint_velocity(t, &q, &qd).amax();
        let drift = (p.total_energy(&q, &qd) - e0) / e0;
        println!("  {t:5.1}  {:9.5}  {:9.5}  {distance:20.10}  {slip:9.2e}  {drift:12.2e}", q[0], q[1]);
    }

    // A drive torque from rest, going straight: (J + m r²) φ̈ = τ, and the ground pushes the disk forward.
    let tau = 0.3;
    let solved = p.constrained_dynamics(0.0, &q0, &Vector4::zeros(), &Vector2::new(tau, 0.0))?;
    let force = p.constraint_force(0.0, &q0, &Vector4::zeros(), &Vector2::new(tau, 0.0))?;
    println!(
        "\ndrive torque {tau} N·m from rest: φ̈ = {:.6} rad/s² (τ/(J + m r²) = {:.6}), ẍ = {:.6} m/s²",
        solved.qdd[3],
        tau / (p.spin + p.m * p.r * p.r),
        solved.qdd[0]
    );
    println!("  the ground's force on the disk: {:.6} N forward, {:.6} N·m back on the axle", force[0], force[3]);
    Ok(())
}
