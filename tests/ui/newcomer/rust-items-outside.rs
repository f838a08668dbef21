use lagrange::lagrangian;

const GRAVITY: f64 = 9.81;

fn height(theta: f64) -> f64 {
    -theta.cos()
}

lagrangian! {
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * GRAVITY * l * height(theta),
    }
}

fn main() {}
