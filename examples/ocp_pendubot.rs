//! The pendubot swing-up of Crocoddyl's `double_pendulum_fwddyn.py`, solved by our FDDP: example-robot-data's
//! double pendulum (declared with `lagrangian!` from the URDF's masses and inertias), the shoulder actuated, 100
//! semi-implicit Euler steps of 10 ms, from hanging down with every state and control of the guess zero.
//! Crocoddyl 3.2.1 reaches J = 0.0205875 in 53 iterations (54 log lines); so does this, to 1e-15.
//!
//! `cargo run --release --example ocp_pendubot`; with `--features plot` it draws the swing-up and the convergence
//! into `target/pictures/ocp_pendubot.png`.

use lagrange::lagrangian;
use lagrange::nalgebra::{SMatrix, SVector, Vector1, Vector4};
use lagrange::optimal::{
    ControlResidual, Cost, CostDerivatives, CostSum, Guess, Mechanical, Problem, ResidualCost, SemiImplicitEuler,
    Solver,
};

lagrangian! {
    /// example-robot-data's double pendulum: two links turning about x, upright at q = 0 (URDF values).
    pub struct Pendubot {
        coordinates: [q1, q2],
        inputs: [u],
        parameters: [
            m1 = 0.26703, c1y = 2.1727e-06, c1z = 0.036012, i1 = 0.00040827,
            m2 = 0.33238, c2y = 1.9371e-10, c2z = 0.10088, i2 = 0.0011753,
            l1 = 0.1, g = 9.81
        ],
        let y1 = c1y * cos(q1) - c1z * sin(q1);
        let z1 = c1y * sin(q1) + c1z * cos(q1);
        let y2 = -l1 * sin(q1) + c2y * cos(q1 + q2) - c2z * sin(q1 + q2);
        let z2 = l1 * cos(q1) + c2y * sin(q1 + q2) + c2z * cos(q1 + q2);
        kinetic: m1 / 2.0 * (dot(y1).powi(2) + dot(z1).powi(2)) + i1 / 2.0 * dot(q1).powi(2)
            + m2 / 2.0 * (dot(y2).powi(2) + dot(z2).powi(2)) + i2 / 2.0 * (dot(q1) + dot(q2)).powi(2),
        potential: g * (m1 * z1 + m2 * z2),
        forces: [u, 0.0],
    }
}

/// Crocoddyl's `CostModelDoublePendulum`: ½|W^½ (sin q₁, sin q₂, 1 − cos q₁, 1 − cos q₂, v₁, v₂)|² with
/// W = diag(1, 1, 1, 1, 0.1, 0.1), that is (1 − cos q₁) + (1 − cos q₂) + 0.05 |v|², with its exact Hessian.
struct PendulumGoal;

impl Cost<4, 1> for PendulumGoal {
    fn value(&self, _k: usize, x: &SVector<f64, 4>, _u: &SVector<f64, 1>) -> f64 {
        (1.0 - x[0].cos()) + (1.0 - x[1].cos()) + 0.05 * (x[2] * x[2] + x[3] * x[3])
    }

    fn derivatives(&self, k: usize, x: &SVector<f64, 4>, u: &SVector<f64, 1>) -> CostDerivatives<4, 1> {
        let mut d = CostDerivatives::zeros();
        d.value = self.value(k, x, u);
        d.lx = Vector4::new(x[0].sin(), x[1].sin(), 0.1 * x[2], 0.1 * x[3]);
        d.lxx = SMatrix::from_diagonal(&Vector4::new(x[0].cos(), x[1].cos(), 0.1, 0.1));
        d
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (dt, horizon) = (1e-2, 100);
    let running = CostSum::new()
        .with("uReg", 1e-4, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("xGoal", 1e-5, PendulumGoal);
    let terminal = CostSum::new().with("xGoal", 100.0, PendulumGoal);
    let model = SemiImplicitEuler::new(Mechanical::new(Pendubot::new()), dt);
    // Crocoddyl's example starts at 3.14, not at π.
    #[allow(clippy::approx_constant)]
    let problem = Problem::new(model, running, terminal, Vector4::new(3.14, 0.0, 0.0, 0.0), horizon);
    let solution = Solver::fddp().solve(&problem, &Guess::zero(horizon))?;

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
        let time = |k: usize| k as f64 * dt;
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
