use lagrange::lagrangian;

lagrangian! {
    pub struct Mass {
        coordinates: [x],
        inputs: [u],
        parameters: [m = 1.0, c = 0.1],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        power: u * dot(x) - c * dot(x).powi(2),
    }
}

fn main() {}
