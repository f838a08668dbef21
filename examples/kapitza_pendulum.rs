//! The Kapitza pendulum: a pendulum whose pivot oscillates vertically, y = a cos(ω t), declared with explicit time.
//! Released near upright, it stays up exactly when a²ω² > 2gl, and then oscillates slowly about upright at the
//! frequency Ω = √(a²ω²/(2l²) − g/l) of the averaged effective potential.

use lagrange::controller::ZeroInput;
use lagrange::prelude::*;
use nalgebra::Vector1;

lagrangian! {
    /// A point mass `m` on a rod of length `l`, angle `theta` from the downward vertical, hanging from a pivot that
    /// moves as y = a cos(w t).
    pub struct Kapitza {
        coordinates: [theta],
        parameters: [m = 1.0, l = 0.5, g = 9.81, a = 0.02, w = 200.0],
        let x = l * sin(theta);
        let y = a * cos(w * t) - l * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let pi = std::f64::consts::PI;
    let base = Kapitza::new();
    println!(
        "l = {} m, a = {} m, g = {} m/s²: the criterion a²ω² > 2gl needs ω > {:.1} rad/s",
        base.l,
        base.a,
        base.g,
        (2.0 * base.g * base.l).sqrt() / base.a
    );
    println!("released at rest 0.1 rad from upright, 10 s with Dormand-Prince (rtol = atol = 1e-9):\n");
    println!("  a²ω²/(2gl)   ω [rad/s]   max |θ − π|   verdict    slow period: measured   averaged theory");
    for ratio in [0.5, 0.9, 1.2, 2.0, 4.0] {
        let mut p = Kapitza::new();
        p.w = (ratio * 2.0 * p.g * p.l).sqrt() / p.a;
        let x0 = Kapitza::state(Vector1::new(pi + 0.1), Vector1::new(0.0));
        let times: Vec<f64> = (0..=20_000).map(|i| f64::from(i) * 5e-4).collect();
        let traj =
            DormandPrince::with_tolerances(1e-9, 1e-9).integrate_dense(&p, (0.0, 10.0), x0, ZeroInput, &times)?;
        let offsets: Vec<(f64, f64)> = traj.iter().map(|(t, x)| (t, x[0] - pi)).collect();
        let excursion = offsets.iter().map(|(_, d)| d.abs()).fold(0.0, f64::max);
        let stable = excursion < 0.5;
        // The slow oscillation's period from the upward zero crossings of θ − π, after averaging out the fast
        // jitter of amplitude ~ a/l by looking only at crossings far apart.
        let mut crossings = Vec::new();
        for w in offsets.windows(2) {
            if w[0].1 < 0.0 && w[1].1 >= 0.0 && crossings.last().is_none_or(|&c: &f64| w[1].0 - c > 0.5) {
                crossings.push(w[0].0 + (w[1].0 - w[0].0) * (-w[0].1) / (w[1].1 - w[0].1));
            }
        }
        let measured = if stable && crossings.len() >= 2 {
            format!("{:.3} s", (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64)
        } else {
            "-".to_owned()
        };
        let slow_squared = p.a * p.a * p.w * p.w / (2.0 * p.l * p.l) - p.g / p.l;
        let theory =
            if slow_squared > 0.0 { format!("{:.3} s", 2.0 * pi / slow_squared.sqrt()) } else { "-".to_owned() };
        println!(
            "  {ratio:10.1}   {:9.1}   {excursion:11.4}   {:8}   {measured:>20}   {theory:>15}",
            p.w,
            if stable { "stays up" } else { "falls" }
        );
    }
    Ok(())
}
