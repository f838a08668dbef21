use lagrange::prelude::*;

control_system! {
    /// Two inputs multiplied: bilinear, not affine.
    pub struct Bilinear {
        states: [x, y],
        inputs: [a, b],
        dynamics: [a, x + 2.0 * (a * b)],
        brackets: 2,
    }
}

fn main() {}
