use lagrange::lagrangian;

lagrangian! {
    pub struct Spring {
        coordinates: [x],
        inputs: [anchor],
        parameters: [m = 1.0, k = 1.0],
        let stretch = x - anchor;
        kinetic: m / 2.0 * dot(x).powi(2) * anchor,
        potential: k / 2.0 * stretch.powi(2),
        forces: [anchor],
    }
}

fn main() {}
