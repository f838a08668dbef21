use lagrange::lagrangian;

lagrangian! {
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * l.powi(2) * (dot(th1).powi(2) + dot(th3).powi(2)),
        potentail: -m * g * l * cos(th1),
        dissipation: bb * dot(th1).powi(2),
    }
}

fn main() {}
