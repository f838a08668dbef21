use lagrange::prelude::*;

control_system! {
    /// A terminal cost that depends on an input directly, and one that does through a `let`.
    pub struct Integrator {
        states: [x],
        inputs: [u],
        dynamics: [u],
        running_cost: x * x + u * u,
        terminal_cost: x * x + u,
    }
}

control_system! {
    /// The input reaches the terminal cost through `effort`.
    pub struct Through {
        states: [x],
        inputs: [u],
        let effort = u * u;
        dynamics: [u],
        running_cost: x * x + effort,
        terminal_cost: 2.0 * effort,
    }
}

fn main() {}
