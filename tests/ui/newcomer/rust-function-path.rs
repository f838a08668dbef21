use lagrange::lagrangian;

lagrangian! {
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * f64::cos(theta),
    }
}

fn main() {}
