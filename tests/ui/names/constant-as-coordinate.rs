use lagrange::lagrangian;

lagrangian! {
    pub struct Wheel {
        coordinates: [PI],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * dot(PI).powi(2),
        potential: 0.0,
    }
}

fn main() {}
