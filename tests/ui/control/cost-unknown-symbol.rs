use lagrange::prelude::*;

control_system! {
    /// A running cost that uses a misspelt input, and a terminal cost that uses a name that is nothing.
    pub struct Integrator {
        states: [x],
        inputs: [u],
        parameters: [r = 0.1],
        dynamics: [u],
        running_cost: x * x + r * uu * uu,
        terminal_cost: weight * x * x,
    }
}

fn main() {}
