use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! {
    /// An arm whose description file is cut off in the middle of a link.
    pub struct Arm {
        urdf: "../../../../lagrange-compiler/tests/robots/malformed.urdf",
    }
}

fn main() {
    let arm = Arm::new();
    let q = SVector::<f64, 2>::zeros();
    let m = arm.mass_matrix(&q);
    println!("{m}");
}
