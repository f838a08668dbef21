use lagrange::prelude::*;

control_system! {
    /// Three states, two derivatives.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta)],
    }
}

control_system! {
    /// Two states, three derivatives.
    pub struct Particle {
        states: [x, y],
        inputs: [u1, u2],
        dynamics: [u1, u2, u1 + u2],
    }
}

fn main() {
    let _ = (Unicycle::new(), Particle::new());
}
