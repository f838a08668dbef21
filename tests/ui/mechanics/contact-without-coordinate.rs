use lagrange::lagrangian;

lagrangian! {
    pub struct Ball {
        coordinates: [y],
        parameters: [m = 1.0, g = 9.81, h = 1.0],
        kinetic: m / 2.0 * dot(y).powi(2),
        potential: m * g * y,
        contacts: [y, h - 2.0],
    }
}

fn main() {}
