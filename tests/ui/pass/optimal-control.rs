//! A declaration with a running cost, a terminal cost and bounds compiles without warnings and implements the
//! runtime's `HamiltonianDerivatives`, usable by the shooting solver.
#![deny(warnings, missing_docs)]
#![forbid(unsafe_code)]

use lagrange::nalgebra::Vector2;
use lagrange::optimal::{HamiltonianDerivatives, Pontryagin};
use lagrange::prelude::*;

control_system! {
    /// A double integrator pushed by a bounded force.
    pub struct Pushed {
        states: [p, v],
        inputs: [f],
        parameters: [f_max = 2.0],
        dynamics: [v, f],
        running_cost: p * p + 0.1 * f * f,
        terminal_cost: 10.0 * v * v,
        bounds: [-f_max..=f_max],
    }
}

fn solve<H: HamiltonianDerivatives<2, 1, Scalar = f64>>(system: &H) -> f64 {
    let x0 = Vector2::new(1.0, 0.0);
    let shooting = Pontryagin { intervals: 2, substeps: 2, max_iterations: 1, ..Pontryagin::default() };
    shooting.solve(system, &x0, 1.0, &[(x0, Vector2::zeros()); 2]).map_or(f64::NAN, |s| s.cost)
}

fn main() {
    let _ = solve(&Pushed::new());
}
