use lagrange::lagrangian;

lagrangian! {
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, sin = 1.0],
        kinetic: m / 2.0 * dot(theta).powi(2),
        potential: -m * sin * cos(theta),
    }
}

fn main() {}
