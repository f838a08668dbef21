//! The kinematic car through a field of boxes: RRT finds a way over the first wall and under the second, SST a
//! shorter one for the same number of iterations.
//!
//! Run with `cargo run --release --example plan_car --features plan`; with `--features plan,plot` it also draws
//! SST's tree, the boxes and the path into `target/pictures/plan_car_tree.png`, and the car's manoeuvre, its body
//! every half second along the path, into `target/pictures/plan_car_manoeuvre.png`.

#[path = "plan_problems.rs"]
mod plan_problems;

use lagrange::plan::{Budget, Planner, Rrt, Sst};
use plan_problems::{Car, car_problem};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let car = Car::new();
    let problem = car_problem(&car);
    let budget = Budget::iterations(40_000);
    println!(
        "the kinematic car from (1, 1) to within 0.5 m of (9, 9), {} obstacles",
        plan_problems::car_obstacles().len()
    );
    let rrt = problem.solve(&Planner::Rrt(Rrt::default()), budget, 1)?;
    println!(
        "  RRT: {} segments, {:.1} s of driving, {} nodes, first solution after {} iterations ({:.1} ms)",
        rrt.segments.len(),
        rrt.duration(),
        rrt.stats.tree_size,
        rrt.stats.first_solution.iteration,
        rrt.stats.first_solution.elapsed.as_secs_f64() * 1e3
    );
    let sst = problem.solve(&Planner::Sst(Sst::default()), budget, 1)?;
    println!(
        "  SST: {} segments, {:.1} s of driving (its first solution {:.1} s), {} nodes kept of {} created, {:.0} ms",
        sst.segments.len(),
        sst.duration(),
        sst.stats.first_solution.duration,
        sst.stats.tree_size,
        sst.stats.nodes_created,
        sst.stats.elapsed.as_secs_f64() * 1e3
    );
    let end = sst.end();
    println!("  SST's plan ends at ({:.3}, {:.3}) heading {:.2} rad", end[0], end[1], end[2]);

    #[cfg(feature = "plot")]
    pictures::draw(&problem, &sst)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plan,plot` to draw them");
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figures, drawn only with the `plot` feature.

    use lagrange::phase::Polyline;
    use lagrange::plan::picture::{path_states, tree_chart};
    use lagrange::plan::{Plan, Problem};
    use lagrange::plot::{Chart, LegendPosition, LineStyle, Marker, MarkerStyle, Rgb};

    use super::Car;

    /// The car's body, 0.8 m by 0.4 m from 0.15 m behind the rear axle, at state x.
    fn body(x: &[f64]) -> Vec<[f64; 2]> {
        let (s, c) = x[2].sin_cos();
        [(-0.15, -0.2), (0.65, -0.2), (0.65, 0.2), (-0.15, 0.2)]
            .iter()
            .map(|(a, b)| [x[0] + c * a - s * b, x[1] + s * a + c * b])
            .collect()
    }

    pub(super) fn draw(problem: &Problem<'_, Car, 3, 2>, plan: &Plan<3, 2>) -> Result<(), Box<dyn std::error::Error>> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        let tree = tree_chart(problem, plan, [0, 1], "SST: the tree, the boxes and the plan")?;
        tree.save(dir.join("plan_car_tree.png"), (900, 900))?;

        let states = path_states(problem, plan)?;
        let mut chart =
            Chart::new("The car's manoeuvre, every 0.5 s (the rear axle is the point checked)", "x (m)", "y (m)")
                .with_x_range((0.0, 10.0))
                .with_y_range((0.0, 10.0))
                .with_equal_aspect()
                .with_legend(LegendPosition::LowerRight);
        if let Some(w) = &problem.validity.workspace {
            let boxes = w.obstacles.iter().map(|o| Polyline { points: o.outline(), closed: true });
            chart.lines("obstacles", boxes, LineStyle::solid(Rgb::BLACK, 1.8));
        }
        let bodies = states.iter().step_by(5).map(|x| Polyline { points: body(x.as_slice()), closed: true });
        chart.lines("car body", bodies, LineStyle::solid(Rgb::ORANGE, 1.2));
        chart.line("rear axle", states.iter().map(|x| [x[0], x[1]]).collect(), LineStyle::solid(Rgb::BLUE, 2.0));
        // The reversals, where the speed changes sign: the manoeuvres of a car that cannot turn on the spot.
        let reversals: Vec<[f64; 2]> = plan
            .segments
            .windows(2)
            .filter(|w| w[0].control[0] * w[1].control[0] < 0.0)
            .map(|w| [w[0].end[0], w[0].end[1]])
            .collect();
        println!("  {} reversals of the speed along SST's plan", reversals.len());
        chart.points("reversal", reversals, MarkerStyle::new(Marker::Ring, Rgb::VERMILION, 4.0));
        chart.save(dir.join("plan_car_manoeuvre.png"), (900, 900))?;
        println!("\npictures in {}: plan_car_tree.png, plan_car_manoeuvre.png", dir.display());
        Ok(())
    }
}
