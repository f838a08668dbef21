//! Time per iteration of our FDDP on the three Crocoddyl reference problems, to run in one go with Crocoddyl's
//! own timing: `scripts/crocoddyl-reference.sh --timing` (or `cargo run --release --example ocp_timing`). Each
//! problem is defined once, in examples/ocp_problems.rs (pendubot, cart-pole) and examples/ocp_panda.rs, for the
//! examples, this timing and the tests; the figure is the median over 20 solves of (solve time / iterations), as
//! the script measures Crocoddyl's.
//!
//! The Panda's dynamics Jacobians are the ones `robot!` generates with `derivatives: true`; its Crocoddyl side uses
//! Pinocchio's analytic ABA derivatives. Both leave out the joints' damping (`damping: false` here).

use std::time::Instant;

#[path = "ocp_panda.rs"]
mod ocp_panda;
#[path = "ocp_problems.rs"]
mod ocp_problems;

use lagrange::optimal::{Cost, DiscreteModel, Guess, Problem, Solver};

/// The median over `repeats` solves of (solve time / iterations), the cost and the iterations.
fn time<M, C, CT, const NX: usize, const NU: usize>(
    name: &str,
    solver: &Solver,
    problem: &Problem<M, C, CT, NX, NU>,
    guess: &Guess<NX, NU>,
    repeats: usize,
) -> Result<(), Box<dyn std::error::Error>>
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
    C: Cost<NX, NU>,
    CT: Cost<NX, NU>,
{
    let mut per_iteration = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let solution = solver.solve(problem, guess)?;
        per_iteration.push(start.elapsed().as_secs_f64() / solution.iterations as f64);
        last = Some(solution);
    }
    per_iteration.sort_by(f64::total_cmp);
    let solution = last.ok_or("no solve")?;
    println!(
        "{name}: lagrange FDDP cost {}, {} iterations, {:.4} ms per iteration (median of {repeats})",
        solution.cost,
        solution.iterations,
        per_iteration[repeats / 2] * 1e3
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats = 20;
    let only: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let wanted = |name: &str| only.is_empty() || only.iter().any(|o| o == name);

    // The problems and guesses of `ocp_problems.rs` and `ocp_panda.rs`, shared with the examples and the tests.
    if wanted("pendubot") {
        let problem = ocp_problems::pendubot_problem();
        time("pendubot", &Solver::fddp(), &problem, &ocp_problems::pendubot_guess(), repeats)?;
    }
    if wanted("cart_pole") {
        let problem = ocp_problems::cart_pole_problem();
        time("cart_pole", &ocp_problems::cart_pole_solver(), &problem, &ocp_problems::cart_pole_guess(), repeats)?;
    }
    if wanted("panda") {
        let problem = ocp_panda::panda_problem()?;
        time("panda", &Solver::fddp(), &problem, &ocp_panda::panda_guess(), repeats)?;
    }
    Ok(())
}
