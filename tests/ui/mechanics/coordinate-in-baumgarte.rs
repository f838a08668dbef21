use lagrange::lagrangian;

lagrangian! {
    pub struct CartesianPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let r = x.powi(2) + y.powi(2);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        constraints: [r - l.powi(2)],
        baumgarte: 10.0 * r,
    }
}

fn main() {}
