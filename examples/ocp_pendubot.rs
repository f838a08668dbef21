//! The pendubot swing-up of Crocoddyl's `double_pendulum_fwddyn.py`, solved by our FDDP: example-robot-data's
//! double pendulum (declared with `lagrangian!` from the URDF's masses and inertias in `ocp_problems.rs`), the
//! shoulder actuated, 100
//! semi-implicit Euler steps of 10 ms, from hanging down with every state and control of the guess zero.
//! Crocoddyl 3.2.1 reaches J = 0.0205875 in 53 iterations (54 log lines); so does this, to 1e-15.
//!
//! `cargo run --release --example ocp_pendubot`; with `--features plot` it draws the swing-up and the convergence
//! into `target/pictures/ocp_pendubot.png`.

#[path = "ocp_problems.rs"]
mod ocp_problems;

use lagrange::optimal::Solver;
use ocp_problems::{pendubot_guess, pendubot_problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // The problem and guess of `ocp_problems.rs`, shared with the timing and the tests.
    let problem = pendubot_problem();
    let horizon = problem.horizon;
    let solution = Solver::fddp().solve(&problem, &pendubot_guess())?;

    println!("iter     cost          stop        gaps       step     reg");
    for r in &solution.log {
        println!(
            "{:4}  {:.6e}  {:.3e}  {:.3e}  {:.4}  {:.0e}",
            r.iteration, r.cost, r.stop, r.gaps, r.step, r.regularization
        );
    }
    let end = solution.xs[horizon];
    println!(
        "\nJ = {:.7} after {} iterations (Crocoddyl 3.2.1: 0.0205875, 53 + 1) in {:.1} ms, {:.3} ms per iteration",
        solution.cost,
        solution.iterations,
        solution.time.as_secs_f64() * 1e3,
        solution.time.as_secs_f64() * 1e3 / solution.iterations as f64
    );
    println!(
        "final state q = ({:.4}, {:.4}), v = ({:.4}, {:.4}); |u| ≤ {:.3} N m",
        end[0],
        end[1],
        end[2],
        end[3],
        solution.us.iter().map(|u| u[0].abs()).fold(0.0, f64::max)
    );

    #[cfg(feature = "plot")]
    {
        use lagrange::plot::{Chart, LegendPosition, LineStyle, palette, save_panels};
        let dir = std::path::Path::new("target/pictures");
        std::fs::create_dir_all(dir)?;
        let time = |k: usize| k as f64 * ocp_problems::PENDUBOT_DT;
        let mut motion = Chart::new("Pendubot swing-up (FDDP)", "t (s)", "angle (rad), torque (N m)")
            .with_legend(LegendPosition::UpperRight);
        motion.line(
            "q1 (shoulder)",
            solution.xs.iter().enumerate().map(|(k, x)| [time(k), x[0]]).collect(),
            LineStyle::solid(palette(0), 2.0),
        );
        motion.line(
            "q2 (elbow)",
            solution.xs.iter().enumerate().map(|(k, x)| [time(k), x[1]]).collect(),
            LineStyle::solid(palette(1), 2.0),
        );
        motion.line(
            "u (shoulder torque)",
            solution.us.iter().enumerate().map(|(k, u)| [time(k), u[0]]).collect(),
            LineStyle::solid(palette(2), 2.0),
        );
        let mut convergence = Chart::new("Convergence", "iteration", "cost, stopping value")
            .with_log_y()
            .with_legend(LegendPosition::UpperRight);
        convergence.line(
            "cost",
            solution.log.iter().map(|r| [r.iteration as f64, r.cost]).collect(),
            LineStyle::solid(palette(0), 2.0),
        );
        convergence.line(
            "|d1 + d2/2|",
            solution.log.iter().map(|r| [r.iteration as f64, r.stop.max(1e-16)]).collect(),
            LineStyle::solid(palette(3), 2.0),
        );
        let path = dir.join("ocp_pendubot.png");
        save_panels(&[motion, convergence], &path, (1600, 650))?;
        println!("\n  {}", path.display());
    }
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw the swing-up");
    Ok(())
}
