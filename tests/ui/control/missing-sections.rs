use lagrange::prelude::*;

control_system! {
    /// Neither inputs nor dynamics.
    pub struct Nothing {
        states: [x],
    }
}

control_system! {
    /// No inputs at all.
    pub struct Empty {
        states: [x],
        inputs: [],
        dynamics: [x],
    }
}

fn main() {}
