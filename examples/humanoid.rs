//! The Unitree G1 humanoid with its hands (43 joints) from its URDF on a floating base: its size, its mass and
//! centre of mass, and its forward dynamics and contact dynamics on both ankles at the neutral configuration.
//!
//! ```text
//! cargo run --release --example humanoid
//! ```
//!
//! `robot!` evaluates the recursive algorithms symbolically at compile time; this example is also the measure of a
//! humanoid's build time (BENCHMARKS.md).

use lagrange::multibody::{ConfigurationSpace, ContactSet, Multibody, PointContacts};
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! {
    /// The Unitree G1 with its hands, on a floating base, its ankles as point contacts.
    pub struct G1 {
        urdf: "robots/g1/g1.urdf",
        base: floating,
        contacts: [left_ankle_roll_link, right_ankle_roll_link],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let robot = G1::new();
    let q: SVector<f64, 50> = robot.neutral();
    let v = SVector::<f64, 49>::zeros();
    let mass = robot.centroidal_momentum_matrix(&q).column(0).norm();
    let com = robot.center_of_mass(&q);
    println!("G1: {} joints, nq = {}, nv = {}, {} frames", G1::JOINTS.len(), G1::NQ, G1::NV, G1::FRAMES.len());
    println!("mass {mass:.4} kg, centre of mass at ({:.4}, {:.4}, {:.4}) m", com[0], com[1], com[2]);
    let fall = robot.forward_dynamics(&q, &v, &SVector::zeros())?;
    println!("unsupported, the pelvis falls at {:.4} m/s² (gravity 9.81)", -fall[2]);
    let stance = robot.contact_dynamics(&q, &v, &SVector::zeros(), ContactSet::all(2))?;
    let lift: f64 = (0..2).map(|c| stance.forces[3 * c + 2]).sum();
    println!("on both ankles with limp joints, the ground lifts {lift:.3} N of its {:.3} N weight", mass * 9.81);
    Ok(())
}
