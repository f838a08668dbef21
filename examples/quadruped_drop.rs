//! Solo-12 dropped onto flat ground from 10 cm, rolled by 0.1 rad, under a joint-space balance controller: it lands
//! by plastic impacts, foot by foot, and settles standing on its four feet, the ground carrying its weight.
//!
//! ```text
//! cargo run --release --example quadruped_drop
//! ```
//!
//! The robot comes from its URDF with a floating base (`base: floating`) and its four feet as point contacts; the
//! simulation is the runtime's `GroundContact`: stance and flight of each foot as modes, touchdowns located in time
//! as plastic impacts, semi-implicit Euler steps on the Lie group with the contact-constrained dynamics. The
//! controller holds the joints at a standing posture by PD feedback, with the gravity torque of the stance
//! configuration as its feedforward.

use lagrange::hybrid::{ContactEventKind, GroundContact, HybridTrajectory};
use lagrange::multibody::{ConfigurationSpace, ContactSet, Multibody, PointContacts};
use lagrange::prelude::*;
use nalgebra::SVector;

robot! {
    /// Solo-12 on a floating base with its feet as point contacts.
    pub struct Solo12 {
        urdf: "robots/solo12/solo12.urdf",
        base: floating,
        contacts: [FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT],
    }
}

/// The standing posture: hip abduction 0, hip flexion ±0.8, knee ∓1.6 (front legs, then hind legs).
const POSTURE: [f64; 12] = [0.0, 0.8, -1.6, 0.0, 0.8, -1.6, 0.0, -0.8, 1.6, 0.0, -0.8, 1.6];

/// The configuration with the base rolled by `roll` and its lowest foot at `height`, the legs in the standing
/// posture.
fn standing(robot: &Solo12<f64>, height: f64, roll: f64) -> SVector<f64, 19> {
    let mut q: SVector<f64, 19> = robot.neutral();
    q.as_mut_slice()[7..].copy_from_slice(&POSTURE);
    let (s, c) = (0.5 * roll).sin_cos();
    q.as_mut_slice()[3..7].copy_from_slice(&[s, 0.0, 0.0, c]);
    let feet = robot.contact_positions(&q);
    let lowest = (0..4).map(|c| feet[3 * c + 2]).fold(f64::INFINITY, f64::min);
    q[2] = height - lowest;
    q
}

/// The summary of one drop, for the example's output and the tests.
pub(crate) struct Drop {
    /// Touchdown times, by foot.
    pub(crate) touchdowns: Vec<(usize, f64)>,
    /// The stance feet at the end.
    pub(crate) stance: ContactSet,
    /// The largest speed at the end, |v|∞.
    pub(crate) final_speed: f64,
    /// The total vertical contact force at the end, divided by the weight m g.
    pub(crate) load_ratio: f64,
    /// The base's height at the end.
    pub(crate) final_height: f64,
    /// The simulation as a hybrid trajectory: an arc per stance set, the touchdowns and liftoffs as jumps.
    pub(crate) hybrid: HybridTrajectory<f64, 37>,
}

/// Drops Solo-12 rolled by `roll` from `height` (its lowest foot's height) and simulates `duration` seconds with
/// steps of `step`.
///
/// # Errors
/// The simulation's failure.
pub(crate) fn drop(height: f64, roll: f64, duration: f64, step: f64) -> Result<Drop, Box<dyn std::error::Error>> {
    let robot = Solo12::<f64>::new();
    let q0 = standing(&robot, height, roll);
    let x0 = Solo12::state(q0, SVector::zeros());
    // The feedforward: the joint torques that hold the posture with the feet on the ground, from the contact
    // dynamics at rest with zero joint torques' complement (the gravity torque of the joints).
    let hold = robot.gravity(&standing(&robot, 0.0, 0.0));
    let (kp, kd) = (6.0, 0.3);
    let controller = |_: f64, q: &SVector<f64, 19>, v: &SVector<f64, 18>| {
        SVector::<f64, 18>::from_fn(|i, _| {
            if i < 6 { 0.0 } else { kp * (POSTURE[i - 6] - q[i + 1]) - kd * v[i] + 0.25 * hold[i] }
        })
    };
    let ground = GroundContact::new(step, 0.8);
    let run = ground.simulate(&robot, (0.0, duration), x0, ContactSet::NONE, controller)?;
    let (q, v) = Solo12::split_state(run.trajectory.final_state().ok_or("an empty simulation")?);
    let stance = *run.modes.last().ok_or("no mode")?;
    let forces = run.forces.last().ok_or("no forces")?;
    let weight = {
        let ag = robot.centroidal_momentum_matrix(&q);
        ag.fixed_view::<3, 1>(0, 0).norm() * 9.81
    };
    let vertical: f64 = (0..4).map(|c| forces[3 * c + 2]).sum();
    let touchdowns =
        run.events.iter().filter(|e| e.kind == ContactEventKind::Touchdown).map(|e| (e.contact, e.t)).collect();
    let _ = robot.potential_energy(&q);
    Ok(Drop {
        touchdowns,
        stance,
        final_speed: v.amax(),
        load_ratio: vertical / weight,
        final_height: q[2],
        hybrid: run.hybrid(),
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let result = drop(0.1, 0.1, 2.0, 1e-3)?;
    for (foot, t) in &result.touchdowns {
        println!("touchdown of {} at t = {t:.4} s", <Solo12<f64> as PointContacts<19, 18, 12>>::CONTACTS[*foot]);
    }
    let modes: Vec<String> = result.hybrid.mode_sequence().iter().map(|m| format!("{m:04b}")).collect();
    println!("stance sets visited (hind right to front left): {}", modes.join(" → "));
    println!(
        "after 2 s: {} feet in stance, base at {:.4} m, |v|∞ = {:.2e}, the ground carries {:.6} of the weight",
        result.stance.len(),
        result.final_height,
        result.final_speed,
        result.load_ratio
    );
    Ok(())
}
