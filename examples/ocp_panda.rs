//! The Panda reaching a point with its hand, solved by our FDDP beside Crocoddyl 3.2.1's recorded run of the same
//! problem (`tests/data/crocoddyl/panda.json`): `robots/panda` with the fingers fixed in the file, T = 100 knots of
//! semi-implicit Euler with dt = 0.01 s, the frame `panda_hand_tcp` towards (0.4, 0.3, 0.4) plus state and control
//! regularisation, from the ready pose at rest with the guess "x₀ everywhere, u = g(q₀) everywhere".
//!
//! The dynamics' Jacobians are the ones `robot!` generates with `derivatives: true`, the frame's position and
//! Jacobian its `frame_placement` and `frame_jacobian`. Pinocchio's ABA, which Crocoddyl uses, has no joint damping,
//! so the robot is declared with `damping: false`. This file also defines the problem for the timing
//! (`examples/ocp_timing.rs`) and the test (`tests/optimal/optimal_panda.rs`), which include it as a module.
//!
//! `cargo run --release --example ocp_panda`; with `--features plot` it draws the hand's path and the convergence
//! into `target/pictures/ocp_panda.png`.
// Included as a module by the timing and the tests, each of which uses only some of it, with `pub` items that are
// public to no one there.
#![allow(dead_code, unreachable_pub)]

use lagrange::nalgebra::{SVector, Vector3};
use lagrange::optimal::{
    ControlResidual, CostSum, FrameTranslation, Guess, Mechanical, Problem, ResidualCost, SemiImplicitEuler, Solver,
    StateResidual,
};
use lagrange::{Lagrangian, robot};

robot! {
    /// The Franka Emika Panda, fingers fixed in the file, without the joints' damping as Pinocchio's ABA, with the
    /// derivatives of its dynamics.
    pub struct Panda { urdf: "robots/panda/panda.urdf", derivatives: true, damping: false }
}

/// The step, in seconds.
pub const PANDA_DT: f64 = 0.01;
/// The number of steps T.
pub const PANDA_HORIZON: usize = 100;
/// The ready pose q₀, at rest.
pub const PANDA_Q0: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
/// The hand's target, in metres.
pub const PANDA_TARGET: [f64; 3] = [0.4, 0.3, 0.4];
/// The frame that reaches.
pub const PANDA_FRAME: &str = "panda_hand_tcp";
/// The weights: running translation, state and control regularisation (each times dt, as Crocoddyl integrates
/// running costs), then the terminal translation and state regularisation.
pub const PANDA_WEIGHTS: [(&str, f64); 5] =
    [("translation", 1.0), ("xReg", 1e-2), ("uReg", 1e-4), ("terminal_translation", 1e3), ("terminal_xReg", 1e-2)];

/// The problem's type: the Panda by semi-implicit Euler with sums of costs.
pub type PandaProblem = Problem<SemiImplicitEuler<Mechanical<Panda, 7>, f64>, CostSum<14, 7>, CostSum<14, 7>, 14, 7>;

/// The initial state x₀ = (q₀, 0).
pub fn panda_x0() -> SVector<f64, 14> {
    Panda::state(SVector::from(PANDA_Q0), SVector::zeros())
}

/// The index of [`PANDA_FRAME`] among the robot's frames.
pub fn panda_frame() -> Option<usize> {
    Panda::<f64>::FRAMES.iter().position(|f| *f == PANDA_FRAME)
}

/// The running and terminal costs: ½|p(q) − target|² of the hand, ½|x − x₀|² and ½|u|², weighted.
///
/// # Errors
/// When the robot has no frame [`PANDA_FRAME`].
pub fn panda_costs() -> Result<(CostSum<14, 7>, CostSum<14, 7>), String> {
    let frame = panda_frame().ok_or_else(|| format!("the Panda has no frame `{PANDA_FRAME}`"))?;
    let (dt, x0, arm) = (PANDA_DT, panda_x0(), Panda::new());
    let reach = move || {
        ResidualCost::unit(FrameTranslation {
            frame: move |q: &SVector<f64, 7>| {
                let p = arm.frame_placement(frame, q).map_or(Vector3::zeros(), |(_, p)| p);
                let j =
                    arm.frame_jacobian(frame, q).map_or_else(Default::default, |j| j.fixed_rows::<3>(0).into_owned());
                (p, j)
            },
            target: Vector3::from(PANDA_TARGET),
        })
    };
    let regularise = || ResidualCost::unit(StateResidual { reference: x0 });
    let w = |name: &str| PANDA_WEIGHTS.iter().find(|(n, _)| *n == name).map_or(0.0, |(_, w)| *w);
    let running = CostSum::new()
        .with("translation", dt * w("translation"), reach())
        .with("xReg", dt * w("xReg"), regularise())
        .with("uReg", dt * w("uReg"), ResidualCost::unit(ControlResidual { reference: SVector::<f64, 7>::zeros() }));
    let terminal = CostSum::new().with("translation", w("terminal_translation"), reach()).with(
        "xReg",
        w("terminal_xReg"),
        regularise(),
    );
    Ok((running, terminal))
}

/// The reach problem with the generated dynamics Jacobians.
///
/// # Errors
/// When the robot has no frame [`PANDA_FRAME`].
pub fn panda_problem() -> Result<PandaProblem, String> {
    let (running, terminal) = panda_costs()?;
    let model = SemiImplicitEuler::new(Mechanical::new(Panda::new()), PANDA_DT);
    Ok(Problem::new(model, running, terminal, panda_x0(), PANDA_HORIZON))
}

/// Crocoddyl's guess: x₀ everywhere, u = g(q₀) everywhere.
pub fn panda_guess() -> Guess<14, 7> {
    let u = Panda::new().gravity(&SVector::from(PANDA_Q0));
    Guess::trajectory(vec![panda_x0(); PANDA_HORIZON + 1], vec![u; PANDA_HORIZON])
}

/// Crocoddyl's recorded figures: the cost, the iterations (log lines) and its time per iteration in seconds.
fn crocoddyl_figures() -> Result<(f64, u64, f64), Box<dyn std::error::Error>> {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/crocoddyl/panda.json");
    let data: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path)?)?;
    let cost = data["result"]["cost"].as_f64().ok_or("no cost")?;
    let iterations = data["result"]["log_iterations"].as_u64().ok_or("no iterations")?;
    let time = data["time_per_iteration_s"].as_f64().ok_or("no time")?;
    Ok((cost, iterations, time))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let problem = panda_problem()?;
    let guess = panda_guess();
    // The first solve warms the caches; the figures are the median of a few.
    let mut per_iteration = Vec::new();
    let mut solution = Solver::fddp().solve(&problem, &guess)?;
    for _ in 0..5 {
        solution = Solver::fddp().solve(&problem, &guess)?;
        per_iteration.push(solution.time.as_secs_f64() / solution.iterations as f64);
    }
    per_iteration.sort_by(f64::total_cmp);
    let ours = per_iteration[per_iteration.len() / 2];
    let (cost, iterations, time) = crocoddyl_figures()?;
    println!("iter     cost          stop        gaps       step");
    for r in &solution.log {
        println!("{:4}  {:.8e}  {:.3e}  {:.3e}  {:.4}", r.iteration, r.cost, r.stop, r.gaps, r.step);
    }
    println!(
        "\nlagrange FDDP: J = {:.10}, {} iterations, {:.3} ms per iteration (median of 5 solves)",
        solution.cost,
        solution.iterations,
        ours * 1e3
    );
    println!("Crocoddyl 3.2.1 (recorded): J = {cost:.10}, {iterations} iterations, {:.3} ms per iteration", time * 1e3);
    println!(
        "relative cost difference {:.1e}; time per iteration {:.2} of Crocoddyl's recorded one (a recorded figure, \
         not a side-by-side measurement: scripts/crocoddyl-reference.sh --timing runs both)",
        (solution.cost - cost).abs() / cost,
        ours / time
    );
    let frame = panda_frame().ok_or("no hand frame")?;
    let arm = Panda::new();
    let hand: Vec<Vector3<f64>> = solution
        .xs
        .iter()
        .map(|x| arm.frame_placement(frame, &x.fixed_rows::<7>(0).into_owned()).map(|(_, p)| p))
        .collect::<Option<_>>()
        .ok_or("no hand frame")?;
    let target = Vector3::from(PANDA_TARGET);
    let last = hand.last().copied().unwrap_or_default();
    println!("the hand ends at {:?}, {:.2} mm from the target", last.as_slice(), (last - target).norm() * 1e3);

    #[cfg(feature = "plot")]
    {
        use lagrange::plot::{Chart, LegendPosition, LineStyle, palette, save_panels};
        let dir = std::path::Path::new("target/pictures");
        std::fs::create_dir_all(dir)?;
        let time = |k: usize| k as f64 * PANDA_DT;
        let mut path =
            Chart::new("Panda reach (FDDP): the hand", "t (s)", "position (m)").with_legend(LegendPosition::LowerRight);
        for (axis, name) in ["x", "y", "z"].iter().enumerate() {
            path.line(
                format!("hand {name}"),
                hand.iter().enumerate().map(|(k, p)| [time(k), p[axis]]).collect(),
                LineStyle::solid(palette(axis), 2.0),
            );
            path.line(
                format!("target {name}"),
                vec![[0.0, target[axis]], [time(PANDA_HORIZON), target[axis]]],
                LineStyle::dashed(palette(axis), 1.0),
            );
        }
        let mut convergence = Chart::new("Convergence beside Crocoddyl's", "iteration", "cost")
            .with_log_y()
            .with_legend(LegendPosition::UpperRight);
        convergence.line(
            "lagrange FDDP",
            solution.log.iter().map(|r| [r.iteration as f64, r.cost]).collect(),
            LineStyle::solid(palette(0), 2.0),
        );
        let data: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/crocoddyl/panda.json"
        ))?)?;
        let theirs: Vec<[f64; 2]> = data["result"]["log_costs"]
            .as_array()
            .ok_or("no log")?
            .iter()
            .enumerate()
            .filter_map(|(k, c)| Some([k as f64, c.as_f64()?]))
            .collect();
        convergence.line("Crocoddyl FDDP", theirs, LineStyle::dashed(palette(3), 2.0));
        let file = dir.join("ocp_panda.png");
        save_panels(&[path, convergence], &file, (1600, 650))?;
        println!("\n  {}", file.display());
    }
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw the reach");
    Ok(())
}
