//! The compass-gait passive walker of Goswami, Thuilot and Espiau (1996) walking down a 3° slope: its periodic gait
//! found by Newton's method on the Poincaré return map, the map's eigenvalues, the energy of one step, and the limit
//! cycle of one leg in its phase plane (θ, θ̇), a stance arc and a swing arc joined by the two heel strikes.
//!
//! Run with `cargo run --release --features plot --example compass_gait` for the picture (written to
//! `target/pictures/`); without the feature it prints the numbers only. The model is `tests/support/compass_gait.rs`,
//! which `tests/hybrid/hybrid_compass_gait.rs` checks against the paper.

#[path = "../tests/support/compass_gait.rs"]
mod compass_gait;

use compass_gait::{CompassGait, GAMMA, HeelStrike, PUBLISHED, free_walker, on_guard, one_step, periodic_gait};
use compass_gait::{return_jacobian, tight};
use lagrange::controller::ZeroInput;
use lagrange::nalgebra::Vector3;
use lagrange::prelude::*;

/// One leg's limit cycle in its phase plane (θ, θ̇): the arc as stance leg, then the arc as swing leg.
struct LegCycle {
    stance: Vec<[f64; 2]>,
    swing: Vec<[f64; 2]>,
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let walker = CompassGait::new();
    let (z, residual) = periodic_gait(&walker, Vector3::new(PUBLISHED[1], PUBLISHED[2], PUBLISHED[3]))?;
    let x = on_guard(&z);
    println!("compass gait: m = {} kg, m_H = {} kg, a = b = {} m, slope {}°", walker.m, walker.mh, walker.a, 3);
    println!(
        "fixed point just after heel strike (θ_ns, θ_s, θ̇_ns, θ̇_s) = ({:.6}, {:.6}, {:.6}, {:.6})",
        x[0], x[1], x[2], x[3]
    );
    println!(
        "  published (Goswami et al., g = 9.8 m/s²)   = ({:.4}, {:.4}, {:.4}, {:.4})",
        PUBLISHED[0], PUBLISHED[1], PUBLISHED[2], PUBLISHED[3]
    );
    println!("  residual of the return map {residual:.1e}");
    let eigenvalues = return_jacobian(&walker, &z)?.complex_eigenvalues();
    for e in &eigenvalues {
        println!("  eigenvalue {:+.6} {:+.6} i, |λ| = {:.6}", e.re, e.im, e.norm());
    }

    let step = one_step(&walker, &x)?;
    let jump = &step.jumps[0];
    let period = jump.t;
    let (q, qd) = CompassGait::split_state(&jump.before);
    let (q_after, qd_after) = CompassGait::split_state(&jump.after);
    let lost = walker.kinetic_energy(&q, &qd) - walker.kinetic_energy(&q_after, &qd_after);
    let length = 2.0 * (walker.a + walker.b) * ((q[0] - q[1]) / 2.0).sin();
    let weight = (walker.mh + 2.0 * walker.m) * walker.g;
    println!("step: {period:.6} s, {length:.6} m, mean speed {:.6} m/s", length / period);
    println!("heel strike loses {lost:.6} J; one step down the slope releases {:.6} J", weight * length * GAMMA.sin());
    let strike = HeelStrike { free: free_walker(&walker) };
    let impact = strike.impact(&jump.before)?;
    println!("  the hip at ({:.6}, {:.6}) m from the stance foot at heel strike", impact.q[0], impact.q[1]);
    println!(
        "  hip speed {:.6} → {:.6} m/s",
        impact.before.fixed_rows::<2>(0).norm(),
        impact.after.fixed_rows::<2>(0).norm()
    );

    // On the periodic gait every step is the same arc with the legs' roles swapped, so one step holds the cycle.
    let samples = 400;
    let times: Vec<f64> = (0..=samples).map(|i| period * f64::from(i) / f64::from(samples)).collect();
    let arc = tight().integrate_dense(&walker, (0.0, period), x, ZeroInput, &times)?;
    let cycle = LegCycle {
        stance: arc.states.iter().map(|s| [s[1], s[3]]).collect(),
        swing: arc.states.iter().map(|s| [s[0], s[2]]).collect(),
    };
    println!(
        "one leg: stance from θ = {:.4} to {:.4} rad, swing from {:.4} to {:.4} rad",
        x[1], jump.before[1], x[0], jump.before[0]
    );

    let fastest = cycle.swing.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    let slowest = cycle.stance.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max);
    println!("  the swing leg peaks at {fastest:.4} rad/s, the stance leg slows to {:.4} rad/s", -slowest);

    #[cfg(feature = "plot")]
    pictures::draw(&cycle)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno picture: run with `--features plot` to draw the limit cycle");
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The limit cycle, drawn only with the `plot` feature.

    use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb};

    use super::LegCycle;

    /// Writes the cycle of one leg as PNG and SVG: the stance arc, the swing arc, the heel strikes dashed.
    pub(super) fn draw(cycle: &LegCycle) -> Result<(), Box<dyn std::error::Error>> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        let (first, last) = (|v: &[[f64; 2]]| v[0], |v: &[[f64; 2]]| v[v.len() - 1]);
        let mut chart =
            Chart::new("Compass gait on a 3° slope: the limit cycle of one leg", "θ (rad)", "dθ/dt (rad/s)");
        chart
            .line("stance", cycle.stance.clone(), LineStyle::solid(Rgb::BLUE, 2.5))
            .line("swing", cycle.swing.clone(), LineStyle::solid(Rgb::GREEN, 2.5))
            .line(
                "heel strike (stance → swing)",
                vec![last(&cycle.stance), first(&cycle.swing)],
                LineStyle::dashed(Rgb::VERMILION, 1.5),
            )
            .line(
                "heel strike (swing → stance)",
                vec![last(&cycle.swing), first(&cycle.stance)],
                LineStyle::dashed(Rgb::PURPLE, 1.5),
            )
            .points(
                "just after heel strike",
                vec![first(&cycle.stance), first(&cycle.swing)],
                MarkerStyle::new(Marker::Dot, Rgb::BLACK, 5.0),
            );
        println!("\npictures in {}:", dir.display());
        for extension in ["png", "svg"] {
            let path = dir.join(format!("compass_gait_limit_cycle.{extension}"));
            chart.save(&path, (1100, 800))?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
