//! The spring-mass-damper's phase portraits: ellipses of constant energy for b = 0, spirals into the origin for
//! b > 0, and the decay rate of the oscillation measured from the trajectory against the theory, −b / (2m).
//!
//! Run with `cargo run --release --features plot --example spring_mass_phase_portrait` for the pictures (written
//! to `target/pictures/`); without the feature it prints the numbers only.

use lagrange::controller::ZeroInput;
use lagrange::phase::{
    ExponentialFit, Orbit, PhaseGrid, PhasePortrait, TrajectoryOptions, level_sets, orbit, peak_decay_rate,
    phase_energy,
};
use lagrange::prelude::*;
use nalgebra::Vector1;

lagrangian! {
    /// A mass `m` on a linear spring `k` with a linear damper `b`.
    pub struct SpringMassDamper {
        coordinates: [x],
        parameters: [m = 1.0, k = 4.0, b = 0.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: b / 2.0 * dot(x).powi(2),
    }
}

/// The window of both portraits: amplitudes up to 2.5 m, so velocities up to ω · 2.5 = 5 m/s.
const WINDOW: ((f64, f64), (f64, f64)) = ((-2.5, 2.5), (-5.5, 5.5));

/// The damping of the spiralling portrait, in N·s/m.
const DAMPING: f64 = 0.4;

/// b = 0: trajectories from rest at four amplitudes trace the ellipses k x² + m v² = 2E.
fn undamped(s: &SpringMassDamper) -> Result<PhasePortrait, Box<dyn std::error::Error>> {
    let arrows = PhaseGrid::new(WINDOW.0, WINDOW.1, 23, 23);
    let fine = PhaseGrid::new(WINDOW.0, WINDOW.1, 301, 301);
    let mut portrait = PhasePortrait::new(s, &arrows, ZeroInput)?;
    let energy_at = |amplitude: f64| s.k / 2.0 * amplitude * amplitude;
    portrait.level_sets = level_sets(phase_energy(s), &fine, &[0.75, 1.25, 1.75, 2.25].map(energy_at))?;
    // One period is 2π/ω = π s; a little more closes every ellipse.
    let options = TrajectoryOptions::new((0.0, 3.3), 800);
    portrait.add_orbits(
        "b = 0: ellipses of constant E",
        s,
        &[[0.5, 0.0], [1.0, 0.0], [1.5, 0.0], [2.0, 0.0]],
        &options,
        ZeroInput,
    );
    Ok(portrait)
}

/// b > 0: trajectories spiral into the origin.
fn damped(s: &SpringMassDamper) -> Result<PhasePortrait, Box<dyn std::error::Error>> {
    let arrows = PhaseGrid::new(WINDOW.0, WINDOW.1, 23, 23);
    let mut portrait = PhasePortrait::new(s, &arrows, ZeroInput)?;
    let options = TrajectoryOptions::new((0.0, 25.0), 5000);
    for start in [[2.2, 0.0], [0.0, -5.0]] {
        let label = format!("b = {DAMPING}, from ({}, {})", start[0], start[1]);
        portrait.add_orbits(label, s, &[start], &options, ZeroInput);
    }
    Ok(portrait)
}

/// The position's decay rate measured from 30 s of motion from rest at x = 2.
fn measure(s: &SpringMassDamper) -> (Orbit<2>, Option<ExponentialFit>) {
    let options = TrajectoryOptions::new((0.0, 30.0), 6001);
    let run = orbit(s, SpringMassDamper::state(Vector1::new(2.0), Vector1::new(0.0)), &options, ZeroInput);
    let x: Vec<f64> = run.trajectory.states.iter().map(|state| state[0]).collect();
    // Peaks below 1e-6 m are left out: the integration's tolerance is 1e-9, relative to x and absolute.
    let fit = peak_decay_rate(&run.trajectory.times, &x, 1e-6);
    (run, fit)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let free = SpringMassDamper::new();
    let lossy = SpringMassDamper { b: DAMPING, ..free };
    let ellipses = undamped(&free)?;
    let spirals = damped(&lossy)?;

    println!("m = {}, k = {}: ω = √(k/m) = {}", free.m, free.k, (free.k / free.m).sqrt());
    for (name, portrait) in [("b = 0", &ellipses), ("b = 0.4", &spirals)] {
        for e in &portrait.equilibria {
            println!("{name}: rest point x = {:.3e} ({:?})", e.q, e.kind);
        }
    }
    let energy = phase_energy(&free);
    for o in &ellipses.families[0].orbits {
        let e: Vec<f64> = o.phase_points().iter().map(|p| energy(p[0], p[1])).collect();
        let spread =
            e.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v)) - e.iter().fold(f64::INFINITY, |m, v| m.min(*v));
        println!("b = 0, x0 = {}: E = {:.6} along the ellipse, spread {spread:.1e}", o.start[0], e[0]);
    }

    println!("\ndecay rate of the peaks of x(t), from rest at x = 2, 30 s:");
    println!("{:>6} {:>12} {:>12} {:>11}", "b", "measured", "-b/(2m)", "|rel. error|");
    let mut decay = None;
    for b in [0.1, DAMPING, 1.0, 2.0] {
        let system = SpringMassDamper { b, ..free };
        let (run, fit) = measure(&system);
        let expected = -b / (2.0 * system.m);
        match fit {
            Some(fit) => {
                let error = (fit.rate - expected) / expected;
                println!(
                    "{b:>6} {:>12.6} {expected:>12.6} {:>10.4}% ({} peaks)",
                    fit.rate,
                    100.0 * error.abs(),
                    fit.points
                );
            }
            None => println!("{b:>6} {:>12} {expected:>12.6}", "no peaks"),
        }
        if b == DAMPING {
            decay = Some((run, fit));
        }
    }

    #[cfg(feature = "plot")]
    if let Some((run, fit)) = &decay {
        pictures::draw(&ellipses, &spirals, run, fit.as_ref())?;
    }
    #[cfg(not(feature = "plot"))]
    {
        let _ = decay;
        println!("\nno pictures: run with `--features plot` to draw them");
    }
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figures, drawn only with the `plot` feature.

    use lagrange::phase::{ExponentialFit, Orbit, PhasePortrait, Polyline, TimeSeries, peaks};
    use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb, save_panels};

    /// Writes the two portraits side by side and the decaying position with its fitted envelope.
    pub(crate) fn draw(
        ellipses: &PhasePortrait,
        spirals: &PhasePortrait,
        run: &Orbit<2>,
        fit: Option<&ExponentialFit>,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        println!("\npictures in {}:", dir.display());
        let (x, v) = ("x (m)", "dx/dt (m/s)");
        let portraits = [
            Chart::phase_portrait(ellipses, "Spring-mass, b = 0: ellipses", x, v),
            Chart::phase_portrait(spirals, "Spring-mass-damper, b = 0.4: spirals", x, v),
        ];
        for extension in ["png", "svg"] {
            let path = dir.join(format!("spring_mass_phase_portrait.{extension}"));
            save_panels(&portraits, &path, (1800, 850))?;
            println!("  {}", path.display());
        }

        let position = TimeSeries::from_fn(&run.trajectory, "x(t)", |_, state| state[0]);
        let mut chart =
            Chart::time_series("Spring-mass-damper, b = 0.4: x(t) and its envelope", "t (s)", x, &[position]);
        let t = &run.trajectory.times;
        let x_values: Vec<f64> = run.trajectory.states.iter().map(|state| state[0]).collect();
        chart.points(
            "peaks",
            peaks(t, &x_values).into_iter().map(|(t, x)| [t, x]).collect(),
            MarkerStyle::new(Marker::Dot, Rgb::BLACK, 3.5),
        );
        if let Some(fit) = fit {
            let envelope: Vec<[f64; 2]> = t.iter().map(|&t| [t, fit.value_at(t)]).collect();
            let mirrored = envelope.iter().map(|p| [p[0], -p[1]]).collect();
            let label =
                format!("fitted envelope ±{:.3} e^({:.4} t)", fit.value_at(0.0), fit.rate).replace('-', "\u{2212}");
            chart.lines(
                label,
                [Polyline { points: envelope, closed: false }, Polyline { points: mirrored, closed: false }],
                LineStyle::dashed(Rgb::VERMILION, 2.0),
            );
        }
        for extension in ["png", "svg"] {
            let path = dir.join(format!("spring_mass_decay.{extension}"));
            chart.save(&path, (1100, 600))?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
