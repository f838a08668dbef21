use lagrange::lagrangian;

lagrangian! {
    pub struct Bead {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: 0.0,
        constraints: [x.powi(2) + y.powi(2) - l.powi(2), x * dot(x)],
    }
}

fn main() {}
