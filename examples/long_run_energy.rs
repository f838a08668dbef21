//! The double pendulum over 10⁶ steps: the energy error of the symplectic methods stays bounded while that of RK4
//! and explicit Euler drifts, and Dormand-Prince's grows with the time too, more slowly.
//!
//! Run with `cargo run --release --features plot --example long_run_energy` for the picture of the energy error
//! against time (`target/pictures/long_run_energy.{png,svg}`); without the feature it prints the figures only.
//! The test `tests/integrators/variational.rs` checks the same behaviour over 10⁵ steps.

use std::time::Instant;

use lagrange::integrate::{GeneralizedLeapfrog, IntegrationFailure, Tolerances, Trajectory};
use lagrange::phase::TimeSeries;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2};

lagrangian! {
    /// The double pendulum with point masses and absolute angles.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th2);
        let y2 = y1 - l2 * cos(th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

/// The step of the fixed-step methods, in seconds.
const STEP: f64 = 0.01;

/// The number of steps.
const STEPS: usize = 1_000_000;

/// Every how many points the picture keeps the largest error.
const WINDOW: usize = 1000;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let span = (0.0, STEP * STEPS as f64);
    let energy = |x: &SVector<f64, 4>| {
        let (q, qd) = DoublePendulum::split_state(x);
        system.total_energy(&q, &qd)
    };
    let e0 = energy(&x0);
    println!("double pendulum from (th1, th2) = (1.0, 0.5) at rest, E₀ = {e0:.6} J, {STEPS} steps of {STEP} s");
    println!(
        "{:<34} {:>12} {:>12} {:>12} {:>12} {:>9}",
        "method", "|ΔE/E| 1st %", "last %", "max", "evaluations", "time"
    );

    let mut series = Vec::new();
    let mut report = |name: &str, run: Result<Trajectory<f64, 4>, IntegrationFailure<f64, 4>>, elapsed: f64| {
        let (trajectory, note) = match run {
            Ok(trajectory) => (trajectory, String::new()),
            Err(failure) => (failure.partial, format!(" (stopped: {})", failure.error)),
        };
        let errors: Vec<f64> = trajectory.states.iter().map(|x| ((energy(x) - e0) / e0).abs()).collect();
        let part = (errors.len() / 100).max(1);
        let worst = |slice: &[f64]| slice.iter().copied().fold(0.0, f64::max);
        println!(
            "{name:<34} {:>12.3e} {:>12.3e} {:>12.3e} {:>12} {:>8.2}s{note}",
            worst(&errors[..part]),
            worst(&errors[errors.len() - part..]),
            worst(&errors),
            trajectory.stats.rhs_evaluations,
            elapsed
        );
        // The envelope: the largest error of each window, floored for the logarithmic axis.
        let (times, values) = trajectory
            .times
            .chunks(WINDOW)
            .zip(errors.chunks(WINDOW))
            .map(|(t, e)| (t[0], worst(e).max(1e-16)))
            .unzip();
        series.push(TimeSeries { label: name.to_string(), times, values });
    };

    let timed = |f: &mut dyn FnMut() -> Result<Trajectory<f64, 4>, IntegrationFailure<f64, 4>>| {
        let start = Instant::now();
        let run = f();
        (run, start.elapsed().as_secs_f64())
    };
    let (run, time) = timed(&mut || Variational::new(STEP).integrate_free(&system, span, x0));
    report("variational (midpoint)", run, time);
    let (run, time) = timed(&mut || GeneralizedLeapfrog::new(STEP).integrate_free(&system, span, x0));
    report("generalized leapfrog", run, time);
    let (run, time) = timed(&mut || Rk4::new(STEP).integrate_free(&system, span, x0));
    report("RK4", run, time);
    let (run, time) = timed(&mut || Euler::new(STEP).integrate_free(&system, span, x0));
    report("explicit Euler", run, time);
    let dp = DormandPrince::from(Tolerances::new(1e-6, 1e-9).with_max_steps(10 * STEPS));
    let (run, time) = timed(&mut || dp.integrate_free(&system, span, x0));
    report("Dormand-Prince, rtol 1e-6 (adaptive)", run, time);

    #[cfg(feature = "plot")]
    {
        use lagrange::plot::{Chart, LegendPosition};
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        let chart = Chart::time_series(
            &format!("Double pendulum, {STEPS} steps of {STEP} s: energy error (largest per {WINDOW} points)"),
            "t (s)",
            "|E − E₀| / |E₀|",
            &series,
        )
        .with_log_y()
        .with_legend(LegendPosition::LowerRight);
        for extension in ["png", "svg"] {
            let path = dir.join(format!("long_run_energy.{extension}"));
            chart.save(&path, (1400, 800))?;
            println!("picture: {}", path.display());
        }
    }
    #[cfg(not(feature = "plot"))]
    {
        let _ = series;
        println!("no picture: run with `--features plot` to draw it");
    }
    Ok(())
}
