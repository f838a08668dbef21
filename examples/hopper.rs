//! A one-legged hopper holding its hopping height: a 1 kg body on a 2000 N/m spring leg of 1 m, dropped from a
//! 1.2 m apex, whose controller lengthens the spring at the bottom of each stance in proportion to the apex-height
//! error until the apexes settle on 1.35 m. Prints the mode sequence, the jump times and the apex of every hop,
//! and, with the `plot` feature, draws the body's height against time.
//!
//! Run with `cargo run --release --example hopper` (add `--features plot` for the picture in `target/pictures/`).
//! The model is `tests/support/hopper.rs`, which `tests/hybrid/hybrid_hopper.rs` checks against the closed forms.

#[path = "../tests/support/hopper.rs"]
mod hopper;

use hopper::{COMPRESSION, FLIGHT, machine, tight};
use lagrange::controller::ZeroInput;
use lagrange::integrate::Tolerances;
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let hopper = machine(0.0);
    let x0 = SVector::<f64, 6>::from([0.0, 1.2, 0.0, 0.0, 0.0, hopper.rest]);
    // Steps of at most 5 ms, so that the arcs are drawn smoothly (a parabola is integrated exactly in one step).
    let method = DormandPrince { tolerances: Tolerances { max_step: Some(0.005), ..tight().tolerances }, ..tight() };
    let solution = hopper.automaton().integrate(&method, (0.0, 6.0), FLIGHT, x0, ZeroInput)?;
    let names = ["flight", "compression", "decompression"];
    let sequence: Vec<&str> = solution.mode_sequence().iter().take(7).map(|&m| names[m]).collect();
    println!(
        "target apex {} m; {} jumps in 6 s; modes {} …",
        hopper.control.target,
        solution.jumps.len(),
        sequence.join(" → ")
    );
    println!(
        "{:>4} {:>11} {:>11} {:>11} {:>10} {:>12} {:>12}",
        "hop", "touchdown s", "bottom s", "liftoff s", "thrust mm", "apex m", "E after J"
    );
    let apexes: Vec<_> = solution.observations_of(0).collect();
    for (hop, (jumps, apex)) in solution.jumps.chunks_exact(3).zip(&apexes).enumerate() {
        let thrust = jumps[1].after[5] - hopper.rest;
        let energy = hopper.mode(COMPRESSION).energy(&jumps[1].after);
        println!(
            "{:>4} {:>11.6} {:>11.6} {:>11.6} {:>10.4} {:>12.9} {:>12.6}",
            hop + 1,
            jumps[0].t,
            jumps[1].t,
            jumps[2].t,
            1e3 * thrust,
            apex.crossing.x[1],
            energy
        );
    }

    #[cfg(feature = "plot")]
    {
        use lagrange::plot::{Chart, LineStyle, Rgb, palette};
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        let mut chart =
            Chart::new("One-legged hopper: apex height held at 1.35 m by the thrust", "t (s)", "body height (m)");
        for (k, name) in names.iter().enumerate() {
            let arcs = solution.segments.iter().filter(|s| s.mode == k);
            for (i, arc) in arcs.enumerate() {
                let points = arc.trajectory.times.iter().zip(&arc.trajectory.states).map(|(t, x)| [*t, x[1]]).collect();
                let label = if i == 0 { (*name).to_owned() } else { String::new() };
                chart.line(label, points, LineStyle::solid(palette(k), 2.0));
            }
        }
        let target = hopper.control.target;
        chart.line("target apex", vec![[0.0, target], [6.0, target]], LineStyle::dashed(Rgb::GREY, 1.0));
        let path = dir.join("hopper_apex.png");
        chart.save(&path, (1100, 600))?;
        println!("\npicture: {}", path.display());
    }
    #[cfg(not(feature = "plot"))]
    println!("\nno picture: run with `--features plot` to draw the height against time");
    Ok(())
}
