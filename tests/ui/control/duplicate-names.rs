use lagrange::prelude::*;

control_system! {
    /// A name declared twice, once as a state and once as an input, and a reserved one.
    pub struct Twice {
        states: [x, v],
        inputs: [v, PI],
        dynamics: [v, x],
    }
}

fn main() {}
