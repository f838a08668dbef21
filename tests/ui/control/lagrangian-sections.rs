use lagrange::prelude::*;

control_system! {
    /// Sections of `lagrangian!`, and a misspelt one.
    pub struct Confused {
        coordinates: [x],
        inputs: [u],
        kinetic: dot(x).powi(2) / 2.0,
        dynamic: [u],
    }
}

fn main() {}
