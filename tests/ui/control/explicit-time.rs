use lagrange::prelude::*;

control_system! {
    /// A time-varying system.
    pub struct Forced {
        states: [x],
        inputs: [u],
        dynamics: [u + sin(t)],
    }
}

fn main() {}
