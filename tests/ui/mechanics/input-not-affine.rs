use lagrange::lagrangian;

lagrangian! {
    pub struct Mass {
        coordinates: [x, y],
        inputs: [u],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: 0.0,
        forces: [u, sin(u)],
    }
}

fn main() {}
