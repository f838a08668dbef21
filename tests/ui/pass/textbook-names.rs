//! Parameters named as a textbook names them (`M`, `L`, `J`, even `T`) compile without warnings, and the
//! system's constants and equations need no type annotation.
#![deny(warnings)]

use lagrange::lagrangian;

lagrangian! {
    /// A rotating rod on a cart, with the capital letters of the textbook.
    pub struct Textbook {
        coordinates: [x, theta],
        parameters: [M = 1.0, L = 0.5, J = 0.02, T = 0.1, g = 9.81],
        let px = x + L * sin(theta);
        let py = L * cos(theta);
        kinetic: M / 2.0 * (dot(px).powi(2) + dot(py).powi(2)) + J / 2.0 * dot(theta).powi(2) + M / 2.0 * dot(x).powi(2),
        potential: M * g * py + T * x,
    }
}

fn main() {
    assert_eq!(Textbook::STATES, ["x", "theta", "dot(x)", "dot(theta)"]);
    assert_eq!(Textbook::DOF, 2);
    assert!(!Textbook::equations().to_string().is_empty());
    assert_eq!(Textbook::new().M, 1.0);
}
