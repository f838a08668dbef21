use lagrange::prelude::*;

control_system! {
    /// `dot` has no meaning here: the section is the derivative.
    pub struct Integrator {
        states: [x, y],
        inputs: [u],
        let w = dot(x);
        dynamics: [u, x.dot() + w],
    }
}

fn main() {}
