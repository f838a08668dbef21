use lagrange::prelude::*;

lagrangian! {
    /// A damped spring pendulum: every optional section, attributes on names and a `let` binding.
    pub struct SpringPendulum {
        coordinates: [
            /// Radial distance.
            r,
            /// Angle from the downward vertical.
            theta,
        ],
        parameters: [
            /// The bob's mass.
            m = 1.0,
            k = 10.0,
            r0 = 1.0,
            g = 9.81,
            b = 0.1,
        ],
        let x = r * sin(theta);
        let y = -r * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: k / 2.0 * (r - r0).powi(2) + m * g * y,
        dissipation: b / 2.0 * (dot(r).powi(2) + dot(theta).powi(2)),
    }
}

fn main() {
    let s = SpringPendulum::default();
    let q = nalgebra::Vector2::new(1.2, 0.3);
    let qd = nalgebra::Vector2::new(0.1, -0.2);
    let _ = s.mass_matrix(&q);
    let _ = s.clone() == s;
    let _ = s.forward_dynamics(&q, &qd, &nalgebra::Vector2::zeros());
}
