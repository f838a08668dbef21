use lagrange::prelude::*;

lagrangian! {
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m * dot(x),
        potential: k / 2.0 * x.powi(2),
    }
}

fn main() {
    let s = Spring { m: 2.0, k: 1.0 };
    let _g = s.gravity(&nalgebra::Vector1::new(0.5));
}
