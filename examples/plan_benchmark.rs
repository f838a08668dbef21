//! Our planners against OMPL 2.0.1 on the same three problems: success rate, median time to a first solution,
//! median path duration and tree size over 20 seeds with a 10 s budget, side by side with the numbers
//! `scripts/ompl-planning.sh` recorded into `tests/data/ompl/planning.json`.
//!
//! Run with `cargo run --release --example plan_benchmark --features plan-parallel`; options `--seeds N`
//! (default 20), `--time S` (the budget of RRT and EST, default 10 s), `--sst-time S` (SST's whole budget, default
//! 10 s) and `--parallel` (the seeds over the cores; the times are then not comparable with OMPL's, which ran one
//! at a time).
#![allow(dead_code)]

#[path = "plan_problems.rs"]
mod plan_problems;

use std::time::Duration;

use lagrange::FirstOrderSystem;
use lagrange::plan::{Budget, Est, Plan, PlanError, Planner, Problem, Query, Rrt, Sst};
use plan_problems::{Car, Pendulum, Unicycle, car_problem, pendulum_problem, unicycle_problem};

/// The summary of one planner's runs on one problem.
#[derive(Clone, Debug, Default)]
struct Summary {
    runs: usize,
    solved: usize,
    median_time: Option<f64>,
    median_duration: Option<f64>,
    median_tree: Option<f64>,
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    Some(if n % 2 == 1 { v[n / 2] } else { 0.5 * (v[n / 2 - 1] + v[n / 2]) })
}

/// Runs `planner` on `problem` for seeds 0..`seeds`.
fn run<S, const NX: usize, const NU: usize>(
    problem: &Problem<'_, S, NX, NU>,
    planner: &Planner,
    budget: Budget,
    seeds: u64,
    parallel: bool,
) -> Summary
where
    S: FirstOrderSystem<NX, NU, Scalar = f64> + Sync,
{
    let results: Vec<Result<Plan<NX, NU>, PlanError>> = if parallel {
        let queries: Vec<Query<NX>> = (0..seeds).map(|seed| Query { seed, start: None }).collect();
        problem.solve_many(planner, budget, &queries)
    } else {
        (0..seeds).map(|seed| problem.solve(planner, budget, seed)).collect()
    };
    let mut summary = Summary { runs: results.len(), ..Summary::default() };
    let (mut times, mut durations, mut trees) = (Vec::new(), Vec::new(), Vec::new());
    for result in &results {
        match result {
            Ok(plan) => {
                summary.solved += 1;
                times.push(plan.stats.first_solution.elapsed.as_secs_f64());
                durations.push(plan.duration());
                trees.push(plan.stats.tree_size as f64);
            }
            Err(PlanError::Exhausted { tree_size, .. }) => trees.push(*tree_size as f64),
            Err(e) => eprintln!("  {} failed: {e}", planner.name()),
        }
    }
    summary.median_time = median(times);
    summary.median_duration = median(durations);
    summary.median_tree = median(trees);
    summary
}

/// OMPL's recorded summary of `planner` on `problem`, if the file has it.
fn ompl(data: &serde_json::Value, problem: &str, planner: &str) -> Option<Summary> {
    let s = data.get("problems")?.get(problem)?.get("planners")?.get(planner)?;
    let number = |key: &str| s.get(key).and_then(serde_json::Value::as_f64);
    Some(Summary {
        runs: number("runs")? as usize,
        solved: number("solved")? as usize,
        median_time: number("median_time"),
        median_duration: number("median_duration"),
        median_tree: number("median_tree_size"),
    })
}

fn cell(v: Option<f64>, digits: usize) -> String {
    v.map_or_else(|| "—".to_owned(), |v| format!("{v:.digits$}"))
}

fn row(problem: &str, who: &str, s: &Summary) {
    println!(
        "| {problem} | {who} | {}/{} | {} | {} | {} |",
        s.solved,
        s.runs,
        cell(s.median_time.map(|t| t * 1e3), 2),
        cell(s.median_duration, 1),
        cell(s.median_tree, 0)
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let option = |name: &str| {
        args.iter().position(|a| a == name).and_then(|i| args.get(i + 1)).and_then(|v| v.parse::<f64>().ok())
    };
    let seeds = option("--seeds").map_or(20, |v| v as u64);
    let time = Duration::from_secs_f64(option("--time").unwrap_or(10.0));
    let sst_time = Duration::from_secs_f64(option("--sst-time").unwrap_or(10.0));
    let parallel = args.iter().any(|a| a == "--parallel");

    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ompl/planning.json");
    let data: serde_json::Value = match std::fs::read_to_string(path) {
        Ok(text) => serde_json::from_str(&text)?,
        Err(_) => serde_json::Value::Null,
    };
    let planners = [Planner::Rrt(Rrt::default()), Planner::Est(Est::default()), Planner::Sst(Sst::default())];
    println!("{seeds} seeds, RRT and EST {time:?} each, SST {sst_time:?}; times in ms, durations in s");
    println!();
    println!(
        "| problem | planner | solved | median time to first solution (ms) | median path duration (s) | median tree size |"
    );
    println!("| --- | --- | --- | --- | --- | --- |");
    let (car, pendulum, unicycle) = (Car::new(), Pendulum::new(), Unicycle::new());
    for name in ["car", "pendulum", "unicycle"] {
        for planner in &planners {
            let budget = Budget::time(if matches!(planner, Planner::Sst(_)) { sst_time } else { time });
            let summary = match name {
                "car" => run(&car_problem(&car), planner, budget, seeds, parallel),
                "pendulum" => run(&pendulum_problem(&pendulum), planner, budget, seeds, parallel),
                _ => run(&unicycle_problem(&unicycle), planner, budget, seeds, parallel),
            };
            row(name, &format!("lagrange {}", planner.name()), &summary);
        }
        for planner in ["RRT", "KPIECE1", "SST"] {
            if let Some(summary) = ompl(&data, name, planner) {
                row(name, &format!("OMPL {planner}"), &summary);
            }
        }
    }
    Ok(())
}
