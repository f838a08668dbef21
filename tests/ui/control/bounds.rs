use lagrange::prelude::*;

control_system! {
    /// A half-open range and a bound that is no range.
    pub struct Plane {
        states: [x, y],
        inputs: [u, v],
        parameters: [u_max = 1.0],
        dynamics: [u, v],
        running_cost: u * u + v * v,
        bounds: [0.0..u_max, u_max],
    }
}

control_system! {
    /// Bounds that depend on a state and on an input.
    pub struct Moving {
        states: [x],
        inputs: [u, v],
        parameters: [u_max = 1.0],
        dynamics: [u + v],
        running_cost: u * u + v * v,
        bounds: [-x..=u_max, ..=2.0 * u],
    }
}

control_system! {
    /// An empty range.
    pub struct Empty {
        states: [x],
        inputs: [u],
        dynamics: [u],
        running_cost: u * u,
        bounds: [1.0..=-1.0],
    }
}

control_system! {
    /// Two ranges for one input.
    pub struct Counted {
        states: [x],
        inputs: [u],
        dynamics: [u],
        running_cost: u * u,
        bounds: [-1.0..=1.0, ..],
    }
}

control_system! {
    /// Bounds without a cost: there is no optimal-control problem to bound.
    pub struct Uncosted {
        states: [x],
        inputs: [u],
        dynamics: [u],
        bounds: [-1.0..=1.0],
    }
}

fn main() {}
