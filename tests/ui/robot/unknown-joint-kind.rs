use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! {
    /// A tree written out with a joint kind URDF does not have.
    pub struct Arm {
        links: [Link { name: base }, Link { name: upper, mass: 1.0, center: [0.0, 0.0, 0.1] }],
        joints: [Joint { name: shoulder, kind: spherical, parent: base, child: upper, axis: [0.0, 0.0, 1.0] }],
    }
}

fn main() {
    let arm = Arm::new();
    let q = SVector::<f64, 1>::zeros();
    let g = arm.gravity(&q);
    println!("{g}");
}
