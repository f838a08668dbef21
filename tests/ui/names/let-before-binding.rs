use lagrange::lagrangian;

lagrangian! {
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(s).powi(2),
        let s = 2.0 * x;
        potential: k / 2.0 * x.powi(2),
    }
}

fn main() {}
