//! The double pendulum's sensitivity to initial conditions: two starts 10⁻⁹ rad apart separate exponentially until
//! the distance is as large as the motion, and the slope of ln(distance) estimates the largest Lyapunov exponent.
//! Also the coordinates and the energy over time, and both trajectories as CSV files.
//!
//! Run with `cargo run --release --features plot --example double_pendulum_chaos` for the pictures; the CSV files
//! and the numbers come without the feature too. Everything is written to `target/pictures/`.

use lagrange::controller::ZeroInput;
use lagrange::phase::{TimeSeries, TrajectoryOptions, divergence};
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2, Vector4};

lagrangian! {
    /// The textbook's double pendulum with point masses and absolute angles, both from the downward vertical.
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

/// The span, in seconds.
const T_END: f64 = 20.0;

/// The separation of the two starts, in th1 (rad).
const OFFSET: f64 = 1e-9;

/// The distance above which the separation no longer grows exponentially: the fit of the Lyapunov exponent stops
/// there.
const SATURATION: f64 = 1e-2;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = DoublePendulum::new();
    // The textbook's start: th1 = 3.0, th2 = 0.5 at rest, the upper link nearly upright.
    let x0 = DoublePendulum::state(Vector2::new(3.0, 0.5), Vector2::zeros());
    // Tolerances far below the offset, so that integration errors do not pass for divergence.
    let options =
        TrajectoryOptions { span: (0.0, T_END), samples: 4001, method: DormandPrince::with_tolerances(1e-12, 1e-12) };
    let run = divergence(&system, x0, Vector4::new(OFFSET, 0.0, 0.0, 0.0), &options, ZeroInput);
    for (name, orbit) in [("reference", &run.reference), ("perturbed", &run.perturbed)] {
        if let Some(error) = &orbit.error {
            println!("the {name} integration stopped early ({error}); keeping its {} samples", orbit.trajectory.len());
        }
    }

    let energy = |x: &SVector<f64, 4>| {
        let (q, qd) = DoublePendulum::split_state(x);
        system.total_energy(&q, &qd)
    };
    let e0 = energy(&x0);
    let drift =
        TimeSeries::from_fn(&run.reference.trajectory, "(E − E₀) / |E₀|", |_, x| (energy(x) - e0) / e0.abs());
    let worst = drift.values.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    println!("double pendulum from (th1, th2) = (3.0, 0.5) at rest, {T_END} s, Dormand-Prince rtol = atol = 1e-12");
    println!("  E(0) = {e0:.6} J, largest relative energy error {worst:.2e}");
    println!(
        "  {} samples, {} accepted steps",
        run.reference.trajectory.len(),
        run.reference.trajectory.stats.accepted_steps
    );

    let fit = run.lyapunov_fit(SATURATION);
    println!("\ntwo starts {OFFSET:e} rad apart in th1:");
    for t in [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 15.0, 20.0] {
        if let Some(k) = run.times.iter().position(|&s| s >= t) {
            println!("  t = {:>5.1} s: distance {:.3e}", run.times[k], run.distances[k]);
        }
    }
    match &fit {
        Some(fit) => println!(
            "  largest Lyapunov exponent ≈ {:.3} 1/s (slope of ln d over t = {:.2}..{:.2} s, until d > {SATURATION:e}; \
             e-folding time {:.2} s)",
            fit.rate,
            fit.window.0,
            fit.window.1,
            1.0 / fit.rate
        ),
        None => println!("  too few samples before the distance saturates to fit an exponent"),
    }

    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
    std::fs::create_dir_all(&dir)?;
    println!("\nfiles in {}:", dir.display());
    for (name, orbit) in [("reference", &run.reference), ("perturbed", &run.perturbed)] {
        let path = dir.join(format!("double_pendulum_{name}.csv"));
        orbit.trajectory.write_csv(&path, &DoublePendulum::<f64>::STATES)?;
        println!("  {} (columns t,{})", path.display(), DoublePendulum::<f64>::STATES.join(","));
    }

    #[cfg(feature = "plot")]
    pictures::draw(&dir, &run, &drift, e0, fit.as_ref())?;
    #[cfg(not(feature = "plot"))]
    {
        let _ = (drift, fit);
        println!("\nno pictures: run with `--features plot` to draw them");
    }
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figures, drawn only with the `plot` feature.

    use std::path::Path;

    use lagrange::phase::{Divergence, ExponentialFit, TimeSeries};
    use lagrange::plot::{Chart, LegendPosition, LineStyle, Rgb, save_panels};

    use super::{DoublePendulum, OFFSET, SATURATION};

    /// Writes the time series of the reference motion and the divergence of the two starts.
    pub(crate) fn draw(
        dir: &Path,
        run: &Divergence<4>,
        drift: &TimeSeries,
        e0: f64,
        fit: Option<&ExponentialFit>,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let names = DoublePendulum::<f64>::STATES;
        let coordinates = &TimeSeries::components(&run.reference.trajectory, &names)[..2];
        let motion = [
            Chart::time_series("Double pendulum: the coordinates", "t (s)", "angle (rad)", coordinates)
                .with_legend(LegendPosition::UpperLeft),
            Chart::time_series(
                &format!("The energy, relative to E₀ = {e0:.4} J"),
                "t (s)",
                "relative energy error",
                std::slice::from_ref(drift),
            ),
        ];
        save(dir, "double_pendulum_time_series", &motion, (1800, 650))?;

        let both = [
            TimeSeries::from_fn(&run.reference.trajectory, "th1, reference", |_, x| x[0]),
            TimeSeries::from_fn(&run.perturbed.trajectory, format!("th1, started {OFFSET:e} rad away"), |_, x| x[0]),
        ];
        let mut distance = Chart::time_series(
            "Distance between the two trajectories",
            "t (s)",
            "|x_a(t) − x_b(t)|",
            &[run.series("distance in phase space")],
        )
        .with_log_y()
        .with_legend(LegendPosition::LowerRight);
        if let Some(fit) = fit {
            let (t0, t1) = fit.window;
            let line = vec![[t0, fit.value_at(t0)], [t1, fit.value_at(t1)]];
            let label = format!("fit e^(λt), λ = {:.3} 1/s", fit.rate);
            distance.line(label, line, LineStyle::dashed(Rgb::VERMILION, 2.0));
            let end = run.times[run.times.len() - 1];
            let level = vec![[run.times[0], SATURATION], [end, SATURATION]];
            distance.line(format!("end of the fit, d = {SATURATION:e}"), level, LineStyle::dashed(Rgb::GREY, 1.0));
        }
        let divergence = [
            Chart::time_series("Sensitivity to initial conditions", "t (s)", "th1 (rad)", &both)
                .with_legend(LegendPosition::UpperLeft),
            distance,
        ];
        save(dir, "double_pendulum_divergence", &divergence, (1800, 650))
    }

    /// Writes `charts` side by side as PNG and SVG.
    fn save(dir: &Path, name: &str, charts: &[Chart], size: (u32, u32)) -> Result<(), Box<dyn std::error::Error>> {
        for extension in ["png", "svg"] {
            let path = dir.join(format!("{name}.{extension}"));
            save_panels(charts, &path, size)?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
