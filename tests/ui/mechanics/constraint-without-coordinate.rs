use lagrange::lagrangian;

lagrangian! {
    pub struct Bead {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: 0.0,
        constraints: [l - 1.0],
    }
}

fn main() {}
