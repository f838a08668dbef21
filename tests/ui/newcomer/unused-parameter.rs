#![deny(warnings)]

use lagrange::lagrangian;

lagrangian! {
    /// A damped spring whose damping was declared and never used.
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0, damping = 0.1],
        let unused_height = 2.0 * x;
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
    }
}

fn main() {}
