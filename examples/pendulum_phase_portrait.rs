//! The pendulum's phase portraits: the separatrix E = 2 m g l through the saddles (±π, 0) between oscillations and
//! rotations, the damped pendulum spiralling into (0, 0), and a constant torque moving the equilibria to
//! θ* = asin(τ / (m g l)) and π − θ*.
//!
//! Run with `cargo run --release --features plot --example pendulum_phase_portrait` for the pictures (written to
//! `target/pictures/`); without the feature it prints the numbers only.

use std::f64::consts::PI;

use lagrange::controller::{ConstantInput, ZeroInput};
use lagrange::phase::{
    EquilibriumKind, LevelSet, PhaseGrid, PhasePortrait, TrajectoryOptions, level_sets, level_through, phase_energy,
};
use lagrange::prelude::*;
use nalgebra::Vector1;

lagrangian! {
    /// A point mass `m` on a massless rod of length `l`, with viscous damping `b` at the pivot.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.0],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * (1.0 - cos(theta)),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

/// The window of every portrait: two turns of θ and enough θ̇ for the fastest rotations shown.
const WINDOW: ((f64, f64), (f64, f64)) = ((-2.0 * PI, 2.0 * PI), (-10.0, 10.0));

/// The grid of the arrows (coarse) and the grid of the level sets (fine, for smooth curves).
fn grids() -> (PhaseGrid, PhaseGrid) {
    (PhaseGrid::new(WINDOW.0, WINDOW.1, 29, 23), PhaseGrid::new(WINDOW.0, WINDOW.1, 401, 321))
}

/// The undamped pendulum: level sets of E, the separatrix through (π, 0), oscillations and rotations.
fn undamped(p: &Pendulum) -> Result<PhasePortrait, Box<dyn std::error::Error>> {
    let (arrows, fine) = grids();
    let mgl = p.m * p.g * p.l;
    let energy = phase_energy(p);
    let mut portrait = PhasePortrait::new(p, &arrows, ZeroInput)?;
    portrait.level_sets = level_sets(&energy, &fine, &[0.5 * mgl, mgl, 3.0 * mgl, 4.5 * mgl])?;
    portrait.separatrices.push(level_through(&energy, &fine, [PI, 0.0])?);

    let oscillate = TrajectoryOptions::new((0.0, 6.0), 1500);
    let starts: Vec<[f64; 2]> = [0.6, 1.2, 1.8, 2.4, 2.9, 3.1].iter().map(|&t| [t, 0.0]).collect();
    portrait.add_orbits("oscillations (E < 2mgl)", p, &starts, &oscillate, ZeroInput);

    // Rotations start at the bottom θ = ∓2π with more kinetic energy than the separatrix's 2 m g l.
    let rotate = TrajectoryOptions::new((0.0, 3.0), 1500);
    let starts = [[-2.0 * PI, 7.0], [-2.0 * PI, 8.5], [2.0 * PI, -7.0], [2.0 * PI, -8.5]];
    portrait.add_orbits("rotations (E > 2mgl)", p, &starts, &rotate, ZeroInput);
    Ok(portrait)
}

/// The damped pendulum, b = 0.5: every trajectory spirals into a rest point at the bottom, (2πk, 0).
fn damped(p: &Pendulum) -> Result<PhasePortrait, Box<dyn std::error::Error>> {
    let (arrows, _) = grids();
    let mut portrait = PhasePortrait::new(p, &arrows, ZeroInput)?;
    let options = TrajectoryOptions::new((0.0, 25.0), 5000);
    let starts = [[-2.0 * PI, 9.5], [-2.0 * PI, 6.0], [2.0 * PI, -9.5], [2.0 * PI, -6.0], [3.0, 0.0], [-1.0, 5.0]];
    portrait.add_orbits("damped trajectories, b = 0.5", p, &starts, &options, ZeroInput);
    Ok(portrait)
}

/// A constant torque τ = m g l / 2: the conserved quantity is H = E − τ θ, whose level through the saddle
/// (π − θ*, 0) is the separatrix, a loop around the centre (θ*, 0).
fn torqued(p: &Pendulum, tau: f64) -> Result<PhasePortrait, Box<dyn std::error::Error>> {
    let (arrows, fine) = grids();
    let input = ConstantInput(Vector1::new(tau));
    let energy = phase_energy(p);
    let h = |q: f64, qd: f64| energy(q, qd) - tau * q;
    let mut portrait = PhasePortrait::new(p, &arrows, input)?;
    portrait.energy_symbol = "H".to_owned();
    // H is not periodic in θ, so each saddle has a separatrix of its own.
    for saddle in portrait.equilibria.iter().filter(|e| e.kind == EquilibriumKind::Saddle) {
        portrait.separatrices.push(level_through(h, &fine, [saddle.q, 0.0])?);
    }
    let theta_star = (tau / (p.m * p.g * p.l)).asin();
    let options = TrajectoryOptions::new((0.0, 6.0), 1500);
    let inside: Vec<[f64; 2]> = [0.3, 0.7, 1.1, 1.5].iter().map(|&d| [theta_star + d, 0.0]).collect();
    portrait.add_orbits("oscillations about θ*", p, &inside, &options, input);
    let outside = [[3.2, 0.0], [0.0, 7.0], [-2.0 * PI, 5.0], [-2.0 * PI, 9.0]];
    portrait.add_orbits("running away", p, &outside, &options, input);
    Ok(portrait)
}

/// Prints the rest points and how each family of orbits moves.
fn summarise(name: &str, portrait: &PhasePortrait) {
    println!("{name}:");
    for e in &portrait.equilibria {
        println!("  rest point θ = {:>9.5} ({:?}; ∂θ̈/∂θ = {:.4}, ∂θ̈/∂θ̇ = {:.4})", e.q, e.kind, e.stiffness, e.damping);
    }
    for set in &portrait.separatrices {
        let closed = set.curves.iter().filter(|c| c.closed).count();
        println!("  separatrix at level {:.6}: {} curves ({closed} closed)", set.level, set.curves.len());
    }
    for family in &portrait.families {
        for orbit in &family.orbits {
            let theta: Vec<f64> = orbit.trajectory.states.iter().map(|x| x[0]).collect();
            let max = theta.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
            let monotone = theta.windows(2).all(|w| w[1] >= w[0]) || theta.windows(2).all(|w| w[1] <= w[0]);
            let last = orbit.trajectory.final_state().map_or([f64::NAN; 2], |x| [x[0], x[1]]);
            println!(
                "  {:<32} from ({:>6.3}, {:>6.3}): max |θ| = {max:>7.3}, θ monotone: {monotone:<5}, end ({:>7.3}, {:>7.3})",
                family.label, orbit.start[0], orbit.start[1], last[0], last[1]
            );
        }
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = Pendulum::new();
    let mgl = p.m * p.g * p.l;
    let tau = 0.5 * mgl;

    let free = undamped(&p)?;
    let friction = damped(&Pendulum { b: 0.5, ..p })?;
    let torque = torqued(&p, tau)?;

    let separatrix: &LevelSet = &free.separatrices[0];
    println!("m g l = {mgl}; the separatrix through (π, 0) has E = {} (2 m g l = {})\n", separatrix.level, 2.0 * mgl);
    summarise("undamped", &free);
    summarise("damped, b = 0.5", &friction);
    summarise(&format!("constant torque τ = {tau} (θ* = asin(τ/mgl) = {:.6})", (tau / mgl).asin()), &torque);

    #[cfg(feature = "plot")]
    pictures::draw(&free, &friction, &torque)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw them");
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figures, drawn only with the `plot` feature.

    use lagrange::phase::PhasePortrait;
    use lagrange::plot::{Chart, LegendPosition, save_panels};

    /// Writes the three portraits, one file each as PNG and SVG, and all three side by side.
    pub(crate) fn draw(
        free: &PhasePortrait,
        damped: &PhasePortrait,
        torque: &PhasePortrait,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        let (x, y) = ("θ (rad)", "dθ/dt (rad/s)");
        let charts = [
            Chart::phase_portrait(free, "Pendulum: oscillations, rotations and the separatrix", x, y),
            Chart::phase_portrait(damped, "Damped pendulum (b = 0.5): spirals into (2πk, 0)", x, y),
            Chart::phase_portrait(torque, "Constant torque τ = mgl/2: equilibria at θ* and π − θ*", x, y)
                .with_legend(LegendPosition::LowerLeft),
        ];
        let names = ["pendulum_phase_portrait", "pendulum_damped_phase_portrait", "pendulum_torque_phase_portrait"];
        println!("\npictures in {}:", dir.display());
        for (chart, name) in charts.iter().zip(names) {
            for extension in ["png", "svg"] {
                let path = dir.join(format!("{name}.{extension}"));
                chart.save(&path, (1100, 800))?;
                println!("  {}", path.display());
            }
        }
        let path = dir.join("pendulum_phase_portraits.png");
        save_panels(&charts, &path, (2400, 800))?;
        println!("  {} (the three side by side)", path.display());
        Ok(())
    }
}
