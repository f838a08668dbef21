//! A spatial three-joint arm (base yaw, shoulder pitch, elbow pitch; links with full inertia tensors) whose
//! end effector tracks a circle under computed torque in task space, using nothing hand-written but the gains:
//! the `tip` output gives the forward kinematics x(q), its Jacobian J(q) and the bias J̇ q̇, and the generated
//! inverse dynamics the torque,
//!
//! ```text
//! q̈* = J⁻¹ (ẍ_d + K_d (ẋ_d − J q̇) + K_p (x_d − x) − J̇ q̇),     τ = M q̈* + C q̇ + g,
//! ```
//!
//! so the task-space error obeys ë + K_d ė + K_p e = 0 and decays as (e₀ + (ė₀ + ω e₀) t) e^(−ω t) for
//! K_p = ω², K_d = 2ω. Run with `cargo run --release --example spatial_arm`.

use lagrange::controller::feedback;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector3};

lagrangian! {
    /// Base yaw `q1` about the vertical, shoulder pitch `q2` and elbow pitch `q3` about the yawed y axis; links of
    /// 0.4 m (column), 0.5 m and 0.4 m with offset centres of mass and products of inertia.
    pub struct SpatialArm {
        coordinates: [q1, q2, q3],
        parameters: [g = 9.81],
        let r1 = rot_z(q1);
        let r2 = r1 * rot_y(q2);
        let r3 = r2 * rot_y(q3);
        let shoulder = [0.0, 0.0, 0.4];
        let elbow = shoulder + r2 * [0.5, 0.0, 0.0];
        bodies: [
            Body {
                mass: 3.0,
                position: r1 * [0.02, -0.01, 0.2],
                rotation: r1,
                inertia: inertia(0.06, 0.002, -0.003, 0.055, 0.001, 0.02),
            },
            Body {
                mass: 2.0,
                position: shoulder + r2 * [0.25, 0.015, -0.01],
                rotation: r2,
                inertia: inertia(0.008, 0.001, 0.0015, 0.045, -0.0008, 0.042),
            },
            Body {
                mass: 1.2,
                position: elbow + r3 * [0.18, -0.01, 0.02],
                rotation: r3,
                inertia: inertia(0.004, -0.0006, 0.0009, 0.02, 0.0004, 0.018),
            },
        ],
        gravity: [0.0, 0.0, -g],
        outputs: [tip = elbow + r3 * [0.4, 0.0, 0.0]],
    }
}

/// A horizontal circle of radius 0.15 m about (0.45, 0, 0.35), once every 2 s: position, velocity, acceleration.
fn circle(t: f64) -> [Vector3<f64>; 3] {
    let (centre, radius, rate) = (Vector3::new(0.45, 0.0, 0.35), 0.15, std::f64::consts::PI);
    let (s, c) = (rate * t).sin_cos();
    [
        centre + Vector3::new(radius * c, radius * s, 0.0),
        Vector3::new(-radius * rate * s, radius * rate * c, 0.0),
        Vector3::new(-radius * rate * rate * c, -radius * rate * rate * s, 0.0),
    ]
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arm = SpatialArm::new();
    let natural = 10.0; // ω of the error dynamics, rad/s: K_p = ω², K_d = 2ω.
    let controller = |t: f64, x: &SVector<f64, 6>| {
        let (q, qd) = SpatialArm::split_state(x);
        let [xd, vd, ad] = circle(t);
        let j = arm.tip_jacobian(&q);
        let command =
            ad + (vd - j * qd) * (2.0 * natural) + (xd - arm.tip(&q)) * (natural * natural) - arm.tip_bias(&q, &qd);
        // Away from the singular poses J is invertible; the zero command there is a safe fallback.
        let qdd = j.lu().solve(&command).unwrap_or_else(Vector3::zeros);
        arm.inverse_dynamics(&q, &qd, &qdd)
    };

    let q0 = Vector3::new(0.1, -0.4, 1.2);
    let x0 = SpatialArm::state(q0, Vector3::zeros());
    let e0 = circle(0.0)[0] - arm.tip(&q0);
    let edot0 = circle(0.0)[1];
    println!("tip starts at {:?}, {:.4} m from the circle", arm.tip(&q0).as_slice(), e0.norm());
    let trajectory =
        DormandPrince::with_tolerances(1e-12, 1e-12).integrate(&arm, (0.0, 4.0), x0, feedback(controller))?;

    println!("\n   t [s]    |e| [m]      closed form [m]   largest |τ| [N m]");
    let mut next = 0.0;
    let (mut late, mut largest) = (0.0_f64, 0.0_f64);
    for (t, x) in trajectory.iter() {
        let (q, _) = SpatialArm::split_state(x);
        let e = circle(t)[0] - arm.tip(&q);
        let tau = controller(t, x);
        largest = largest.max(tau.amax());
        if t >= 2.0 {
            late = late.max(e.norm());
        }
        if t >= next {
            let closed = (e0 + (edot0 + e0 * natural) * t) * (-natural * t).exp();
            println!("  {t:6.3}  {:11.3e}  {:14.3e}   {largest:10.3}", e.norm(), closed.norm());
            next += 0.25;
        }
    }
    println!(
        "\nafter 2 s the tip stays within {late:.2e} m of the circle ({} accepted steps)",
        trajectory.stats.accepted_steps
    );
    Ok(())
}
