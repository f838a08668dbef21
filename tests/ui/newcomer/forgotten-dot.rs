use lagrange::lagrangian;

lagrangian! {
    pub struct Pendulum {
        coordinates: [theta, phi],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * l.powi(2) * (dot(theta).powi(2) + sin(theta).powi(2) * phi.powi(2)),
        potential: -m * g * l * cos(theta),
    }
}

fn main() {}
