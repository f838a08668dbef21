use lagrange::prelude::*;

control_system! {
    /// Brackets longer than the limit.
    pub struct Long {
        states: [x, y],
        inputs: [u1, u2],
        dynamics: [u1, u2],
        brackets: 7,
    }
}

control_system! {
    /// A bracket length that is not a number.
    pub struct Named {
        states: [x, y],
        inputs: [u1, u2],
        dynamics: [u1, u2],
        brackets: two,
    }
}

control_system! {
    /// Three inputs to length 6: more brackets than the limit.
    pub struct Many {
        states: [x, y, z],
        inputs: [a, b, c],
        dynamics: [a, b * x, c * y],
        brackets: 6,
    }
}

fn main() {}
