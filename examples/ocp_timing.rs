//! Time per iteration of our FDDP on the three Crocoddyl reference problems, to run in one go with Crocoddyl's
//! own timing: `scripts/crocoddyl-reference.sh --timing` (or `cargo run --release --example ocp_timing`). Each
//! problem is defined once, in examples/ocp_problems.rs (pendubot, cart-pole) and examples/ocp_panda.rs, for the
//! examples, this timing and the tests; the figures are the median over 50 solves of (wall time / iterations), as
//! the script measures Crocoddyl's (over 20), and the CPU time of this thread over all 50 solves divided by their
//! iterations (see [`thread_cpu_seconds`] for why not per solve; Crocoddyl's `process_time` has no such limit).
//!
//! The Panda's dynamics Jacobians are the ones `robot!` generates with `derivatives: true`; its Crocoddyl side uses
//! Pinocchio's analytic ABA derivatives. Both leave out the joints' damping (`damping: false` here).

use std::time::Instant;

#[path = "ocp_panda.rs"]
mod ocp_panda;
#[path = "ocp_problems.rs"]
mod ocp_problems;

use lagrange::optimal::{Cost, DiscreteModel, Guess, Problem, Solver};

/// The CPU time this thread has run, in seconds, from Linux's `/proc/thread-self/schedstat` (nanoseconds on the CPU,
/// then waiting, then time slices); NaN where it cannot be read. The solver runs on this one thread, so this is its
/// CPU time, which the other work on a shared machine disturbs far less than the wall clock. The kernel brings the
/// figure up to date only at scheduler events (a tick, a switch), so it is read around all the solves of a problem
/// rather than around each: a few milliseconds of granularity against a second or so of solving.
fn thread_cpu_seconds() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(f64::NAN, |ns| ns * 1e-9)
}

/// The median over `repeats` solves of (wall time / iterations) and the CPU time of all of them over their
/// iterations, with the cost and the iterations.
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
    let mut wall = Vec::with_capacity(repeats);
    let mut last = None;
    let mut total_iterations = 0;
    let cpu_start = thread_cpu_seconds();
    for _ in 0..repeats {
        let start = Instant::now();
        let solution = solver.solve(problem, guess)?;
        wall.push(start.elapsed().as_secs_f64() / solution.iterations as f64);
        total_iterations += solution.iterations;
        last = Some(solution);
    }
    let cpu = (thread_cpu_seconds() - cpu_start) / total_iterations as f64;
    wall.sort_by(f64::total_cmp);
    let solution = last.ok_or("no solve")?;
    println!(
        "{name}: lagrange FDDP cost {}, {} iterations, {:.4} ms per iteration, CPU {:.4} ms (median of {repeats} \
         solves, CPU over all of them, one thread)",
        solution.cost,
        solution.iterations,
        wall[repeats / 2] * 1e3,
        cpu * 1e3
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats = 50;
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
