use lagrange::nalgebra::Vector3;
use lagrange::{kinematic::LieBrackets, prelude::*};

control_system! {
    /// The kinematic car steered by its angle: `tan(phi)` is not linear in the input `phi`.
    pub struct Car {
        states: [x, y, theta],
        inputs: [v, phi],
        parameters: [l = 2.5],
        dynamics: [v * cos(theta), v * sin(theta), v / l * tan(phi)],
        brackets: 2,
    }
}

fn main() {
    // No cascade: the stub still has the brackets.
    let report = Car::new().lie_algebra_rank(&Vector3::zeros());
    println!("{report}");
}
