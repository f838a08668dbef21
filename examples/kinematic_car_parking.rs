//! Parallel parking a kinematic car: the Lie brackets say which maneuvers move it where its wheels cannot roll.
//!
//! The car (rear axle reference, wheelbase L) has the steering angle φ as a state driven by its rate ω, so it is
//! control-affine: g₁ drives (v), g₂ steers (ω). With φ as an input instead, θ̇ = v tan φ / L is not affine in the
//! inputs (asking for `brackets` is then a compile error at `tan(phi)`), and a real steering angle cannot jump. Following ε·g₁, ε·g₂, −ε·g₁, −ε·g₂ moves it by ε²[g₁, g₂] + O(ε³),
//! which for the car is a turn in place; the sideways motion is the length-3 bracket [g₁, [g₁, g₂]], reached by the
//! commutator of driving with that four-move maneuver: nine moves, displacement ε³[g₁, [g₁, g₂]] + O(ε⁴).
//!
//! Run with `cargo run --release --example kinematic_car_parking`; with `--features plot` it also draws the path of
//! the rear axle while parking into `target/pictures/car_parking.{png,svg}`.

use lagrange::kinematic::LieBrackets;
use lagrange::kinematic::integrate_piecewise;
use lagrange::nalgebra::{Vector2, Vector4};
use lagrange::prelude::*;

control_system! {
    /// The kinematic car: rear axle at (x, y), heading `theta`, steering angle `phi`, wheelbase `l`.
    pub struct Car {
        states: [x, y, theta, phi],
        inputs: [v, omega],
        parameters: [
            /// The wheelbase, in metres.
            l = 2.5,
        ],
        dynamics: [v * cos(theta), v * sin(theta), v / l * tan(phi), omega],
        brackets: 3,
    }
}

/// A value rounded to zero below the printed precision, so that rounding noise does not print as `-0.000`.
fn tidy(v: f64) -> f64 {
    if v.abs() < 5e-4 { 0.0 } else { v }
}

/// A move: drive (input 0) or steer (input 1) at unit rate for a signed time.
type Move = (usize, f64);

/// ε·g₁, ε·g₂, −ε·g₁, −ε·g₂.
fn four_moves(eps: f64) -> Vec<Move> {
    vec![(0, eps), (1, eps), (0, -eps), (1, -eps)]
}

/// The commutator of ε·g₁ with the four moves, adjacent moves along the same field merged: forward 2ε, steer,
/// back, unsteer, back, steer, forward, unsteer, back.
fn nine_moves(eps: f64) -> Vec<Move> {
    vec![(0, 2.0 * eps), (1, eps), (0, -eps), (1, -eps), (0, -eps), (1, eps), (0, eps), (1, -eps), (0, -eps)]
}

/// The moves as piecewise-constant inputs ±e_k.
fn pieces(moves: &[Move]) -> Vec<(f64, Vector2<f64>)> {
    moves
        .iter()
        .map(|&(k, t)| {
            let mut u = Vector2::zeros();
            u[k] = t.signum();
            (t.abs(), u)
        })
        .collect()
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let car = Car::new();
    let x0 = Vector4::zeros();
    let b = car.brackets(&x0);
    println!("the car's brackets at the origin, heading along x, wheels straight (L = {} m):", car.l);
    for (j, name) in Car::BRACKETS.iter().enumerate() {
        let c = |i: usize| tidy(b[(i, j)]);
        println!("  {name:>15} = ({:+.3}, {:+.3}, {:+.3}, {:+.3})", c(0), c(1), c(2), c(3));
    }
    println!("  {}", car.lie_algebra_rank(&x0));
    println!("  rank with brackets up to length 1, 2, 3: {:?}", car.lie_algebra_rank(&x0).rank_by_length);

    let drive = |moves: &[Move], eps: f64| -> Result<Vector4<f64>, Box<dyn std::error::Error>> {
        let trajectory = integrate_piecewise(&Rk4::new(eps / 64.0), &car, 0.0, x0, &pieces(moves))?;
        Ok(trajectory.final_state().ok_or("empty trajectory")? - x0)
    };

    println!("\nfour moves ε·g1, ε·g2, −ε·g1, −ε·g2: the car turns by ε²·[g1, g2]_θ = −ε²/L");
    println!("  {:>7}  {:>12}  {:>12}  {:>6}  {:>12}", "ε", "Δθ", "−ε²/L", "ratio", "|Δ(x, y)|");
    for eps in [0.4, 0.2, 0.1, 0.05] {
        let d = drive(&four_moves(eps), eps)?;
        let predicted = eps * eps * b[(2, 2)];
        println!(
            "  {eps:>7}  {:>12.4e}  {predicted:>12.4e}  {:>6.3}  {:>12.2e}",
            d[2],
            d[2] / predicted,
            d[0].hypot(d[1])
        );
    }

    println!("\nnine moves: the car slides sideways by ε³·[g1, [g1, g2]]_y = ε³/L");
    println!("  {:>7}  {:>12}  {:>12}  {:>6}  {:>12}  {:>12}", "ε", "Δy", "ε³/L", "ratio", "Δx", "Δθ");
    for eps in [0.4, 0.2, 0.1, 0.05] {
        let d = drive(&nine_moves(eps), eps)?;
        let predicted = eps.powi(3) * b[(1, 3)];
        println!(
            "  {eps:>7}  {:>12.4e}  {predicted:>12.4e}  {:>6.3}  {:>12.2e}  {:>12.2e}",
            d[1],
            d[1] / predicted,
            d[0],
            d[2]
        );
    }

    // Park 0.5 m to the left by repeating the nine moves with ε = 0.5 (each about ε³/L = 5 cm).
    let (eps, target) = (0.5, 0.5);
    let repeats = (target / (eps * eps * eps * b[(1, 3)])).round() as usize;
    let maneuver: Vec<Move> = (0..repeats).flat_map(|_| nine_moves(eps)).collect();
    let trajectory = integrate_piecewise(&Rk4::new(eps / 64.0), &car, 0.0, x0, &pieces(&maneuver))?;
    let end = trajectory.final_state().ok_or("empty trajectory")?;
    println!(
        "\nparking {target} m to the left: {repeats} × nine moves with ε = {eps} end at x = {:+.3} m, y = {:+.3} m, \
         θ = {:+.3}, φ = {:+.3} (the O(ε⁴) terms add {:.0}% at this ε), after {:.1} s of driving and steering",
        end[0],
        end[1],
        tidy(end[2]),
        tidy(end[3]),
        100.0 * (end[1] / target - 1.0),
        trajectory.times.last().copied().unwrap_or(0.0)
    );

    #[cfg(feature = "plot")]
    pictures::draw(&trajectory)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw them");
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figure, drawn only with the `plot` feature.

    use lagrange::integrate::Trajectory;
    use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb};

    /// The rear axle's path while parking, with the start and the end.
    pub(super) fn draw(trajectory: &Trajectory<f64, 4>) -> Result<(), Box<dyn std::error::Error>> {
        let path: Vec<[f64; 2]> = trajectory.states.iter().map(|s| [s[0], s[1]]).collect();
        let end = path.last().copied().unwrap_or([0.0, 0.0]);
        let mut chart = Chart::new("Parallel parking by the bracket [g1, [g1, g2]]", "x (m)", "y (m)")
            .with_x_range((-0.4, 1.2))
            .with_y_range((-0.2, 0.7));
        chart
            .line("rear axle", path, LineStyle::solid(Rgb::BLUE, 1.5))
            .points("start", vec![[0.0, 0.0]], MarkerStyle::new(Marker::Dot, Rgb::BLACK, 5.0))
            .points("end", vec![end], MarkerStyle::new(Marker::Ring, Rgb::VERMILION, 6.0));
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        println!("\npictures in {}:", dir.display());
        for extension in ["png", "svg"] {
            let path = dir.join(format!("car_parking.{extension}"));
            chart.save(&path, (900, 560))?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
