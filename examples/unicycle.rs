//! The unicycle, ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω: the textbook's worked example, the errors of Euler and RK4,
//! the Lie bracket that lets it move sideways, and the rank test.
//!
//! Run with `cargo run --release --example unicycle`; with `--features plot` it also draws the trajectory over the
//! unicycle's vector field into `target/pictures/unicycle_trajectory.{png,svg}`.

use lagrange::kinematic::ControlSystem;
use lagrange::kinematic::LieBrackets;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use lagrange::controller::ConstantInput;
use lagrange::nalgebra::{Vector2, Vector3};
use lagrange::prelude::*;

control_system! {
    /// The unicycle: it rolls along its heading and turns, but cannot slide sideways.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta), omega],
        brackets: 2,
    }
}

/// The worked example: v = 1 and ω = π/4 from the origin for 2 s, a quarter circle of radius 4/π.
const INPUT: [f64; 2] = [1.0, FRAC_PI_4];
const HORIZON: f64 = 2.0;

fn endpoint<I: Integrator<f64>>(method: &I) -> Result<Vector3<f64>, Box<dyn std::error::Error>> {
    let trajectory =
        method.integrate(&Unicycle::new(), (0.0, HORIZON), Vector3::zeros(), ConstantInput(Vector2::from(INPUT)))?;
    Ok(*trajectory.final_state().ok_or("empty trajectory")?)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let system = Unicycle::new();
    let exact = Vector3::new(4.0 / PI, 4.0 / PI, FRAC_PI_2);

    println!("the worked example: v = 1, ω = π/4 from (0, 0, 0) for 2 s");
    let rk4 = endpoint(&Rk4::new(1e-3))?;
    println!("  exact  (4/π, 4/π, π/2) = ({:.12}, {:.12}, {:.12})", exact[0], exact[1], exact[2]);
    println!("  RK4, h = 1e-3          = ({:.12}, {:.12}, {:.12})", rk4[0], rk4[1], rk4[2]);
    println!("  error {:.2e}", (rk4 - exact).norm());

    println!("\nglobal error |x(2) − x_exact| against the step h");
    println!("  {:>8}  {:>12}  {:>6}  {:>12}  {:>6}", "h", "Euler", "ratio", "RK4", "ratio");
    let mut previous: Option<(f64, f64)> = None;
    for h in [0.2, 0.1, 0.05, 0.025, 0.0125] {
        let (euler, rk4) = ((endpoint(&Euler::new(h))? - exact).norm(), (endpoint(&Rk4::new(h))? - exact).norm());
        let ratios = previous.map(|(e, r)| (e / euler, r / rk4));
        let show = |r: Option<f64>| r.map_or_else(|| "".to_owned(), |r| format!("{r:.2}"));
        println!(
            "  {h:>8}  {euler:>12.3e}  {:>6}  {rk4:>12.3e}  {:>6}",
            show(ratios.map(|r| r.0)),
            show(ratios.map(|r| r.1))
        );
        previous = Some((euler, rk4));
    }
    println!("  halving h halves Euler's error (order 1) and divides RK4's by 16 (order 4)");

    let x = Vector3::new(0.0, 0.0, 0.3);
    let b = system.brackets(&x);
    println!("\nthe vector fields and their bracket at θ = 0.3:");
    for (j, name) in Unicycle::BRACKETS.iter().enumerate() {
        println!("  {name:>9} = ({:+.4}, {:+.4}, {:+.4})", b[(0, j)], b[(1, j)], b[(2, j)]);
    }
    println!("  [g1, g2] = (sin θ, −cos θ, 0): the sideways direction no input moves along directly");
    println!("  {}", system.lie_algebra_rank(&x));

    // No slip: the velocity along the worked example is always along the heading.
    let trajectory =
        Rk4::new(1e-3).integrate(&system, (0.0, HORIZON), Vector3::zeros(), ConstantInput(Vector2::from(INPUT)))?;
    let worst = trajectory
        .states
        .iter()
        .map(|s| {
            let f = system.dynamics(s, &Vector2::from(INPUT));
            (f[0] * s[2].sin() - f[1] * s[2].cos()).abs()
        })
        .fold(0.0, f64::max);
    println!("\nno slip: max |ẋ sin θ − ẏ cos θ| along the trajectory = {worst:.1e}");

    #[cfg(feature = "plot")]
    pictures::draw(&system, &trajectory)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw them");
    Ok(())
}

#[cfg(feature = "plot")]
mod pictures {
    //! The figure, drawn only with the `plot` feature.

    use super::{INPUT, Unicycle};
    use lagrange::integrate::Trajectory;
    use lagrange::kinematic::ControlSystem;
    use lagrange::nalgebra::{Vector2, Vector3};
    use lagrange::phase::{Arrow, PhaseGrid, VectorField};
    use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb};

    /// The trajectory in the (x, y) plane over the unicycle's vector field on the surface where the heading is
    /// tangent to the circles about the worked example's centre (0, 4/π): the field is evaluated by the generated
    /// dynamics at (x, y, θ(x, y)), and the trajectory is one of its orbits.
    pub(super) fn draw(system: &Unicycle, trajectory: &Trajectory<f64, 3>) -> Result<(), Box<dyn std::error::Error>> {
        let radius = 4.0 / std::f64::consts::PI;
        let grid = PhaseGrid::new((-0.5, 2.5), (-0.5, 2.5), 13, 13);
        let mut arrows = Vec::new();
        for j in 0..grid.qd_points {
            for i in 0..grid.q_points {
                let (x, y) = (grid.q(i), grid.qd(j));
                // The heading of counter-clockwise motion about the centre.
                let theta = x.atan2(radius - y);
                let f = system.dynamics(&Vector3::new(x, y, theta), &Vector2::from(INPUT));
                arrows.push(Arrow { at: [x, y], velocity: [f[0], f[1]], direction: [0.0, 0.0], speed: 0.0 });
            }
        }
        let field = VectorField { grid, arrows, failures: 0 };
        let path: Vec<[f64; 2]> = trajectory.states.iter().map(|s| [s[0], s[1]]).collect();
        let end = trajectory.final_state().copied().unwrap_or_else(Vector3::zeros);
        let mut chart = Chart::new("Unicycle: v = 1, ω = π/4 for 2 s", "x (m)", "y (m)")
            .with_x_range(grid.q_range)
            .with_y_range(grid.qd_range);
        chart
            .field(&field, Rgb::GREY)
            .line("trajectory", path, LineStyle::solid(Rgb::BLUE, 2.5))
            .points("start (0, 0)", vec![[0.0, 0.0]], MarkerStyle::new(Marker::Dot, Rgb::BLACK, 5.0))
            .points("end (4/π, 4/π)", vec![[end[0], end[1]]], MarkerStyle::new(Marker::Ring, Rgb::VERMILION, 6.0));
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        println!("\npictures in {}:", dir.display());
        for extension in ["png", "svg"] {
            let path = dir.join(format!("unicycle_trajectory.{extension}"));
            chart.save(&path, (700, 700))?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
