//! Model-predictive control of the cart-pole under a push: every 20 ms, box-FDDP re-solves a 1 s horizon (50
//! semi-implicit Euler knots, the force bounded to ±5 N) from the measured state, warm-started from the previous
//! solution shifted by one knot, and the first force is applied; the plant is the same `lagrangian!` system
//! integrated by the runtime's RK4 with the force held over the sample. At t = 1 s a push sets the pole turning at
//! 1 rad/s; the controller saturates the force and brings it back upright.
//!
//! `cargo run --release --example ocp_cart_pole_mpc`; with `--features plot` it draws the closed loop into
//! `target/pictures/ocp_cart_pole_mpc.png`.

use lagrange::lagrangian;
use lagrange::nalgebra::{Vector1, Vector4};
use lagrange::optimal::{
    ControlResidual, CostSum, Mechanical, Mpc, Options, Problem, ResidualCost, SemiImplicitEuler, Solver, StateResidual,
};

lagrangian! {
    /// A 1 kg cart with a 0.1 kg point mass 0.5 m up a pole, upright at theta = 0, pushed by the force `f`.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let pz = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(pz).powi(2)),
        potential: mp * g * pz,
        forces: [f, 0.0],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (dt, horizon, force, push_at, push) = (0.02, 50, 5.0, 50, 1.0);
    let weights = Vector4::new(1.0, 5.0, 0.1, 0.1);
    let goal = || ResidualCost::quadratic(StateResidual { reference: Vector4::zeros() }, weights);
    let running = CostSum::new()
        .with("uReg", dt * 1e-2, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("xGoal", dt, goal());
    let terminal = CostSum::new().with("xGoal", 10.0, goal());
    let model = SemiImplicitEuler::new(Mechanical::new(CartPole::new()), dt);
    let x0 = Vector4::new(0.0, 0.1, 0.0, 0.0);
    let problem =
        Problem::new(model, running, terminal, x0, horizon).with_bounds(Vector1::new(-force), Vector1::new(force));
    // The per-sample budget: at most 10 iterations.
    let solver = Solver { options: Options::box_fddp().with_max_iterations(10) };
    let mut mpc = Mpc::new(problem, solver);
    let plant = CartPole::new();
    let rk4 = lagrange::integrate::Rk4::new(dt / 10.0);
    let record = mpc.closed_loop(&plant, &rk4, x0, dt, 200, |sample, x| {
        if sample == push_at {
            x[3] += push;
        }
    })?;

    println!("    t [s]    x [m]   theta [rad]   f [N]   iterations   solve [ms]");
    for (k, (x, solve)) in record.states.iter().zip(&record.solves).enumerate().step_by(10) {
        println!(
            "  {:6.2}  {:8.4}  {:10.5}  {:7.3}  {:6}  {:10.3}",
            record.times[k],
            x[0],
            x[1],
            solve.u[0],
            solve.iterations,
            solve.time.as_secs_f64() * 1e3
        );
    }
    let mut times: Vec<f64> = record.solves.iter().map(|s| s.time.as_secs_f64() * 1e3).collect();
    times.sort_by(f64::total_cmp);
    let end = record.states[record.states.len() - 1];
    let after_push = record.states[push_at + 1..].iter().map(|x| x[1].abs()).fold(0.0, f64::max);
    let saturated = record.inputs.iter().filter(|u| u[0].abs() >= force - 1e-9).count();
    println!(
        "\nsolve time: median {:.3} ms, worst {:.3} ms ({} solves, {:.1} iterations on average)",
        times[times.len() / 2],
        times[times.len() - 1],
        times.len(),
        record.solves.iter().map(|s| s.iterations as f64).sum::<f64>() / times.len() as f64
    );
    println!(
        "after the push the pole leans at most {after_push:.3} rad; the force saturates at ±{force} N on {saturated} samples; final |x| = {:.2e}",
        end.norm()
    );

    #[cfg(feature = "plot")]
    {
        use lagrange::plot::{Chart, LegendPosition, LineStyle, palette, save_panels};
        let dir = std::path::Path::new("target/pictures");
        std::fs::create_dir_all(dir)?;
        let mut state = Chart::new("Cart-pole under MPC, pushed at t = 1 s", "t (s)", "x (m), theta (rad)")
            .with_legend(LegendPosition::UpperRight);
        state.line(
            "cart x",
            record.times.iter().zip(&record.states).map(|(t, x)| [*t, x[0]]).collect(),
            LineStyle::solid(palette(0), 2.0),
        );
        state.line(
            "pole theta",
            record.times.iter().zip(&record.states).map(|(t, x)| [*t, x[1]]).collect(),
            LineStyle::solid(palette(1), 2.0),
        );
        let mut input = Chart::new("Force (bounded to ±5 N) and solve time", "t (s)", "f (N), solve time (ms)")
            .with_legend(LegendPosition::UpperRight);
        input.line(
            "f",
            record.times.iter().zip(&record.inputs).map(|(t, u)| [*t, u[0]]).collect(),
            LineStyle::solid(palette(2), 2.0),
        );
        input.line(
            "solve time",
            record.times.iter().zip(&record.solves).map(|(t, s)| [*t, s.time.as_secs_f64() * 1e3]).collect(),
            LineStyle::dashed(palette(3), 1.5),
        );
        let path = dir.join("ocp_cart_pole_mpc.png");
        save_panels(&[state, input], &path, (1600, 650))?;
        println!("\n  {}", path.display());
    }
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw the closed loop");
    Ok(())
}
