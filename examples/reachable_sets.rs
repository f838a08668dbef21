//! Reachable sets, the chapter's first picture: where random piecewise-constant controls take the free particle
//! and the unicycle in 1 s.
//!
//! The particle (ẋ = u₁, ẏ = u₂, |u| ≤ vmax) fills the disk of radius vmax; the unicycle (|v| ≤ 1, |ω| ≤ 1), which
//! cannot slide, stays in a thin lobe along its heading whose width grows as T² for a horizon T while its length
//! grows as T: the sideways direction is the bracket [g₁, g₂], reached only at second order.
//!
//! Run with `cargo run --release --example reachable_sets`; with `--features plot` it also draws both sets side by
//! side into `target/pictures/reachable_sets.{png,svg}`.

use lagrange::kinematic::LieBrackets;
use std::f64::consts::TAU;

use lagrange::kinematic::integrate_piecewise;
use lagrange::nalgebra::{SVector, Vector2, Vector3};
use lagrange::prelude::*;

control_system! {
    /// A free particle in the plane driven by its velocity.
    pub struct Particle {
        states: [x, y],
        inputs: [u1, u2],
        dynamics: [u1, u2],
        brackets: 2,
    }
}

control_system! {
    /// The unicycle.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta), omega],
        brackets: 2,
    }
}

/// SplitMix64, a small deterministic random number generator.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        lo + (hi - lo) * ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The endpoints after `horizon` under each control sequence, its pieces of equal length.
fn endpoints<S, const N: usize>(
    system: &S,
    horizon: f64,
    controls: &[Vec<Vector2<f64>>],
) -> Result<Vec<SVector<f64, N>>, Box<dyn std::error::Error>>
where
    S: FirstOrderSystem<N, 2, Scalar = f64>,
{
    let mut ends = Vec::with_capacity(controls.len());
    for sequence in controls {
        let piece = horizon / sequence.len() as f64;
        let pieces: Vec<(f64, Vector2<f64>)> = sequence.iter().map(|&u| (piece, u)).collect();
        let trajectory = integrate_piecewise(&Rk4::new(piece / 16.0), system, 0.0, SVector::zeros(), &pieces)?;
        ends.push(*trajectory.final_state().ok_or("empty trajectory")?);
    }
    Ok(ends)
}

/// Particle controls: 1, 2, 4 or 8 pieces, each velocity uniform in the disk of radius `vmax`.
fn particle_controls(rng: &mut Rng, count: usize, vmax: f64) -> Vec<Vec<Vector2<f64>>> {
    (0..count)
        .map(|i| {
            (0..1 << (i % 4))
                .map(|_| {
                    let (r, a) = (vmax * rng.uniform(0.0, 1.0).sqrt(), rng.uniform(0.0, TAU));
                    Vector2::new(r * a.cos(), r * a.sin())
                })
                .collect()
        })
        .collect()
}

/// Unicycle controls: four pieces, each input ±1 with probability ½ and uniform in [−1, 1] otherwise, and the four
/// corners of the input box held constant.
fn unicycle_controls(rng: &mut Rng, count: usize) -> Vec<Vec<Vector2<f64>>> {
    let draw = |rng: &mut Rng| {
        let a = rng.uniform(-1.0, 1.0);
        if rng.uniform(0.0, 1.0) < 0.5 { a.signum() } else { a }
    };
    let mut controls: Vec<Vec<Vector2<f64>>> =
        (0..count).map(|_| (0..4).map(|_| Vector2::new(draw(rng), draw(rng))).collect()).collect();
    for (v, w) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        controls.push(vec![Vector2::new(v, w); 4]);
    }
    controls
}

/// The least-squares slope of log(y) against log(x).
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = xs.iter().zip(ys).map(|(x, y)| (x.ln(), y.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    cov / lx.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut rng = Rng(2024);
    let vmax = 1.0;

    let particle: Vec<Vector2<f64>> = endpoints(&Particle::new(), 1.0, &particle_controls(&mut rng, 2000, vmax))?;
    let radii: Vec<f64> = particle.iter().map(|p| p.norm()).collect();
    let max_radius = radii.iter().copied().fold(0.0, f64::max);
    let sectors = (0..16)
        .filter(|&k| {
            particle.iter().any(|p| {
                let a = p[1].atan2(p[0]).rem_euclid(TAU);
                (a * 16.0 / TAU).floor() as usize == k && p.norm() > 0.9 * vmax
            })
        })
        .count();
    println!("free particle, |u| ≤ {vmax}, 1 s, {} random piecewise-constant controls:", particle.len());
    println!(
        "  largest distance {max_radius:.4} (the disk's radius is {vmax}); endpoints beyond 0.9·vmax in {sectors} of 16 directions"
    );
    println!("  {}", Particle::new().lie_algebra_rank(&Vector2::zeros()));

    let controls = unicycle_controls(&mut rng, 1000);
    let unicycle: Vec<Vector3<f64>> = endpoints(&Unicycle::new(), 1.0, &controls)?;
    println!("\nunicycle, |v| ≤ 1, |ω| ≤ 1, from (0, 0, 0), {} controls:", unicycle.len());
    println!("  {:>6}  {:>10}  {:>10}  {:>12}  {:>10}", "T", "max |x|", "max |y|", "1 − cos T", "width/length");
    let horizons = [1.0, 0.5, 0.25, 0.125, 0.0625];
    let (mut lengths, mut widths) = (Vec::new(), Vec::new());
    for &horizon in &horizons {
        let ends: Vec<Vector3<f64>> = endpoints(&Unicycle::new(), horizon, &controls)?;
        let length = ends.iter().map(|p| p[0].abs()).fold(0.0, f64::max);
        let width = ends.iter().map(|p| p[1].abs()).fold(0.0, f64::max);
        println!(
            "  {horizon:>6}  {length:>10.4e}  {width:>10.4e}  {:>12.4e}  {:>10.3}",
            1.0 - horizon.cos(),
            width / length
        );
        lengths.push(length);
        widths.push(width);
    }
    println!(
        "  fitted exponents: length ∝ T^{:.3}, width ∝ T^{:.3}: the sideways spread is of second order",
        slope(&horizons, &lengths),
        slope(&horizons, &widths)
    );
    println!("  {}", Unicycle::new().lie_algebra_rank(&Vector3::zeros()));

    #[cfg(feature = "plot")]
    pictures::draw(&particle, &unicycle, vmax)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw them");
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figure, drawn only with the `plot` feature.

    use std::f64::consts::TAU;

    use lagrange::nalgebra::{Vector2, Vector3};
    use lagrange::phase::Polyline;
    use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb, save_panels};

    /// The two reachable sets side by side, with the particle's disk and the unicycle's lateral bound 1 − cos 1.
    pub(super) fn draw(
        particle: &[Vector2<f64>],
        unicycle: &[Vector3<f64>],
        vmax: f64,
    ) -> Result<(), Box<dyn std::error::Error>> {
        let dots = |colour| MarkerStyle::new(Marker::Dot, colour, 1.6);
        let circle: Vec<[f64; 2]> =
            (0..200).map(|k| f64::from(k) * TAU / 200.0).map(|a| [vmax * a.cos(), vmax * a.sin()]).collect();
        let mut left =
            Chart::new("Free particle: a disk", "x (m)", "y (m)").with_x_range((-1.2, 1.2)).with_y_range((-1.2, 1.2));
        left.points("endpoints after 1 s", particle.iter().map(|p| [p[0], p[1]]).collect(), dots(Rgb::BLUE)).lines(
            "|x| = vmax",
            [Polyline { points: circle, closed: true }],
            LineStyle::dashed(Rgb::VERMILION, 1.5),
        );
        let mut right = Chart::new("Unicycle: a lobe along its heading", "x (m)", "y (m)")
            .with_x_range((-1.2, 1.2))
            .with_y_range((-1.2, 1.2));
        // The paths of the constant extreme controls v = ±1, ω = ±1, and the lateral bound |y| ≤ 1 − cos 1 they reach.
        let arc = |sign: f64| -> Vec<[f64; 2]> {
            (0..=100).map(|k| f64::from(k) / 50.0 - 1.0).map(|s| [s.sin(), sign * (1.0 - s.cos())]).collect()
        };
        let width = 1.0 - 1.0f64.cos();
        let bounds =
            [1.0, -1.0].map(|sign| Polyline { points: vec![[-1.1, sign * width], [1.1, sign * width]], closed: false });
        right
            .points("endpoints after 1 s", unicycle.iter().map(|p| [p[0], p[1]]).collect(), dots(Rgb::GREEN))
            .lines(
                "paths under v = ±1, ω = ±1",
                [Polyline { points: arc(1.0), closed: false }, Polyline { points: arc(-1.0), closed: false }],
                LineStyle::solid(Rgb::GREY, 1.2),
            )
            .lines("|y| = 1 − cos 1", bounds, LineStyle::dashed(Rgb::VERMILION, 1.5));
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        println!("\npictures in {}:", dir.display());
        for extension in ["png", "svg"] {
            let path = dir.join(format!("reachable_sets.{extension}"));
            save_panels(&[left.clone(), right.clone()], &path, (1200, 600))?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
