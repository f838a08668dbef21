use lagrange::lagrangian;

lagrangian! {
    pub struct Ball {
        coordinates: [y],
        parameters: [m = 1.0, g = 9.81],
        kinetic: m / 2.0 * dot(y).powi(2),
        potential: m * g * y,
        contacts: [y + 0.1 * dot(y)],
    }
}

fn main() {}
