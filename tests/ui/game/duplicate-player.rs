use lagrange::prelude::*;

control_system! {
    /// The same player twice.
    pub struct Twice {
        states: [x],
        inputs: [pursuer: [a], pursuer: [b]],
        dynamics: [a + b],
    }
}

fn main() {}
