use lagrange::lagrangian;

lagrangian! {
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [push, torque],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
        forces: [push, 0.0],
    }
}

fn main() {}
