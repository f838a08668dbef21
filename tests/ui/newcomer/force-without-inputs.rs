use lagrange::lagrangian;

lagrangian! {
    pub struct Cart {
        coordinates: [x],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        forces: [push],
    }
}

fn main() {}
