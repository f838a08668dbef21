use lagrange::lagrangian;

lagrangian! {
    pub struct Skate {
        coordinates: [x, y, theta],
        parameters: [m = 1.0, i = 0.1],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)) + i / 2.0 * dot(theta).powi(2),
        potential: 0.0,
        velocity_constraints: [x * sin(theta) - y * cos(theta)],
    }
}

fn main() {}
