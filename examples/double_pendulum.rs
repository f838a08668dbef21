//! The textbook's double pendulum: declared by its energies, derived at compile time, integrated for 5 s.

use lagrange::prelude::*;

lagrangian! {
    /// Planar double pendulum with point masses; `th2` is measured relative to link 1.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

fn main() {
    let system = DoublePendulum::default();
    let q = nalgebra::Vector2::new(3.0, 0.5);
    let qd = nalgebra::Vector2::zeros();
    println!("M = {}", system.mass_matrix(&q));
    println!("g = {}", system.gravity(&q));
    println!("qdd = {:?}", system.forward_dynamics(&q, &qd, &nalgebra::Vector2::zeros()));
}
