use lagrange::prelude::*;

control_system! {
    /// A misspelt state, and a name that is nothing, at every use.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        parameters: [l = 1.0],
        dynamics: [v * cos(thetta), v * sin(thetta) * zeta, omega / l],
    }
}

fn main() {}
