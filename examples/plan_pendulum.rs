//! The torque-limited pendulum swing-up: with |τ| ≤ 2 N·m, a fifth of m g l, the planners find the pumping
//! swings that lift it upright.
//!
//! Run with `cargo run --release --example plan_pendulum --features plan`; with `--features plan,plot` it also
//! draws SST's tree and plan in the phase plane (θ, θ̇) into `target/pictures/plan_pendulum_tree.png`.

#[path = "plan_problems.rs"]
mod plan_problems;

use lagrange::plan::{Budget, Est, Planner, Rrt, Sst};
use plan_problems::{Pendulum, pendulum_problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let pendulum = Pendulum::new();
    let problem = pendulum_problem(&pendulum);
    let budget = Budget::iterations(20_000);
    println!("swing-up from hanging at rest to within 0.3 of upright, |τ| ≤ 2 N·m (m g l = 9.81 N·m)");
    let mut last = None;
    for planner in [Planner::Rrt(Rrt::default()), Planner::Est(Est::default()), Planner::Sst(Sst::default())] {
        let plan = problem.solve(&planner, budget, 3)?;
        let swings = plan.segments.windows(2).filter(|w| w[0].end[1] * w[1].end[1] < 0.0).count();
        println!(
            "  {}: {:.2} s, {} segments, {} reversals of the swing, {} nodes, {:.1} ms",
            planner.name(),
            plan.duration(),
            plan.segments.len(),
            swings,
            plan.stats.tree_size,
            plan.stats.elapsed.as_secs_f64() * 1e3
        );
        last = Some(plan);
    }
    #[cfg(feature = "plot")]
    if let Some(plan) = &last {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        let chart =
            lagrange::plan::picture::tree_chart(&problem, plan, [0, 1], "SST: the swing-up in the phase plane")?;
        chart.save(dir.join("plan_pendulum_tree.png"), (900, 700))?;
        println!("\npicture in {}: plan_pendulum_tree.png", dir.display());
    }
    #[cfg(not(feature = "plot"))]
    {
        let _ = last;
        println!("\nno picture: run with `--features plan,plot` to draw it");
    }
    Ok(())
}
