use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! {
    /// A chain of 12 links, refused under a build-memory limit it exceeds (6 GB by default, which 86 joints
    /// in a chain would exceed): the error states the joints, the estimate and what to do instead.
    pub struct Chain {
        urdf: "../../../../tests/ui/robot/chain12.urdf",
        build_memory: 0.25,
    }
}

fn main() {
    let chain = Chain::new();
    let q = SVector::<f64, 12>::zeros();
    println!("{}", chain.mass_matrix(&q));
}
