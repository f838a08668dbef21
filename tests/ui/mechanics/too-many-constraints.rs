use lagrange::lagrangian;

lagrangian! {
    pub struct Locked {
        coordinates: [x, y],
        parameters: [m = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: 0.0,
        constraints: [x - 1.0],
        velocity_constraints: [dot(y)],
    }
}

fn main() {}
