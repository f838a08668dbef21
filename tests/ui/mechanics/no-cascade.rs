use lagrange::{actuated::Actuated, constrained::Constrained, prelude::*};

lagrangian! {
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [push],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py + push,
        forces: [push, 0.0],
        constraints: [dot(x)],
    }
}

fn main() {
    let p = CartPole::new();
    let x = CartPole::state(nalgebra::Vector2::zeros(), nalgebra::Vector2::zeros());
    let _ = p.rhs(0.0, &x, &nalgebra::Vector1::new(1.0));
    let _ = p.constrained_dynamics(0.0, &nalgebra::Vector2::zeros(), &nalgebra::Vector2::zeros(), &nalgebra::Vector1::new(1.0));
    let _ = p.input_matrix(0.0, &nalgebra::Vector2::zeros(), &nalgebra::Vector2::zeros());
}
