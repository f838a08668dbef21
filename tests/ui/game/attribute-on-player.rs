use lagrange::prelude::*;

control_system! {
    /// A doc comment on a player rather than on its inputs.
    pub struct Documented {
        states: [x],
        inputs: [
            /// The one who chases.
            pursuer: [a],
            evader: [b],
        ],
        dynamics: [a - b],
    }
}

fn main() {}
