#![deny(warnings)]

use lagrange::lagrangian;

// One kind of warning silenced on its own: the unused `let` is quiet, the unused parameter still warns (here an
// error, under `deny(warnings)`); with both kinds silenced, nothing warns.
lagrangian! {
    /// A spring with a parameter and a binding it never reads.
    #[allow(lagrange::unused_let)]
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0, damping = 0.1],
        let unused_height = 2.0 * x;
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
    }
}

lagrangian! {
    /// The same spring with both kinds silenced, beside a lint rustc knows: no warning.
    #[allow(lagrange::unused_parameter, lagrange::unused_let, clippy::approx_constant)]
    pub struct QuietSpring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0, damping = 0.1],
        let unused_height = 2.0 * x;
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
    }
}

fn main() {}
