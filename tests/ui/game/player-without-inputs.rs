use lagrange::prelude::*;

control_system! {
    /// A player with nothing to play.
    pub struct Idle {
        states: [x],
        inputs: [pursuer: [a], evader: []],
        dynamics: [a],
    }
}

fn main() {}
