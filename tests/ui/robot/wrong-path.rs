use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

fn main() {
    robot! {
        /// An arm whose description file is not where the declaration says.
        pub struct Arm {
            urdf: "robots/no_such_arm.urdf",
        }
    }

    let arm = Arm::new();
    let q = SVector::<f64, 7>::zeros();
    let m = arm.mass_matrix(&q);
    let tau = arm.inverse_dynamics(&q, &q, &q);
    let qdd = arm.forward_dynamics(&q, &q, &tau).unwrap_or_default();
    let placement = arm.frame_placement(Arm::FRAMES.len() - 1, &q);
    println!("{m} {qdd} {:?} {}", placement, Arm::DOF);
}
