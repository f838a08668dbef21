use lagrange::prelude::*;

control_system! {
    /// The input squared in a binding, and the input in an exponential: both states are reported.
    pub struct Squared {
        states: [x, y],
        inputs: [u],
        let speed = u * u;
        dynamics: [speed, exp(u) + y],
        brackets: 2,
    }
}

fn main() {}
