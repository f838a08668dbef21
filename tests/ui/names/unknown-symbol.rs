use lagrange::lagrangian;

lagrangian! {
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * l.powi(2) * (dot(th1).powi(2) + dot(th2).powi(2)),
        potential: -m * g * l * (cos(th1) + cos(th3)),
    }
}

fn main() {}
