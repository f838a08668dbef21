use lagrange::prelude::*;

control_system! {
    /// An input that belongs to no player in a list of players.
    pub struct Loose {
        states: [x],
        inputs: [pursuer: [a], b],
        dynamics: [a + b],
    }
}

fn main() {}
