//! The Lotka-Volterra fishing problem (mintOC, Sager 2006) by Pontryagin's principle: minimise
//! ∫₀¹² (x₀ − 1)² + (x₁ − 1)² dt for prey x₀ and predators x₁ with ẋ₀ = x₀ − x₀x₁ − 0.4 x₀w,
//! ẋ₁ = −x₁ + x₀x₁ − 0.2 x₁w, x(0) = (0.5, 0.7), harvesting w ∈ [0, 1]. H is affine in w, so the optimal w is
//! bang-bang with a singular arc; multiple shooting solves the regularised problems (H + ε w², w = clamp(σ/2ε))
//! with ε from 0.1 to 0.001, each from the last. The published optimum of the relaxed problem is 1.34408.
//!
//! `cargo run --release --example ocp_lotka_volterra`; with `--features plot` it draws the populations, the
//! harvesting and the switching function into `target/pictures/ocp_lotka_volterra.png`.

use lagrange::nalgebra::{Vector1, Vector2};
use lagrange::optimal::{HamiltonianDerivatives, Pontryagin};

/// The fishing problem's Hamiltonian H = L + λᵀf + ε w² through its derivatives.
struct Fishing {
    epsilon: f64,
}

const C0: f64 = 0.4;
const C1: f64 = 0.2;

impl HamiltonianDerivatives<2, 1> for Fishing {
    fn dynamics(&self, _t: f64, x: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(x[0] - x[0] * x[1] - C0 * x[0] * w[0], -x[1] + x[0] * x[1] - C1 * x[1] * w[0])
    }
    fn running_cost(&self, _t: f64, x: &Vector2<f64>, _w: &Vector1<f64>) -> f64 {
        // The objective proper: the penalty ε w² shapes the minimiser only.
        (x[0] - 1.0).powi(2) + (x[1] - 1.0).powi(2)
    }
    fn state_gradient(&self, _t: f64, x: &Vector2<f64>, l: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(
            2.0 * (x[0] - 1.0) + l[0] * (1.0 - x[1] - C0 * w[0]) + l[1] * x[1],
            2.0 * (x[1] - 1.0) - l[0] * x[0] + l[1] * (-1.0 + x[0] - C1 * w[0]),
        )
    }
    fn input_gradient(&self, _t: f64, x: &Vector2<f64>, l: &Vector2<f64>, w: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(2.0 * self.epsilon * w[0] - C0 * x[0] * l[0] - C1 * x[1] * l[1])
    }
    fn minimizing_input(&self, _t: f64, x: &Vector2<f64>, l: &Vector2<f64>) -> Vector1<f64> {
        Vector1::new(((C0 * x[0] * l[0] + C1 * x[1] * l[1]) / (2.0 * self.epsilon)).clamp(0.0, 1.0))
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let x0 = Vector2::new(0.5, 0.7);
    let shooting =
        Pontryagin { intervals: 60, substeps: 40, max_iterations: 40, tolerance: 1e-9, ..Pontryagin::default() };
    let mut nodes = vec![(x0, Vector2::zeros()); shooting.intervals];
    let mut last = None;
    for epsilon in [1e-1, 3e-2, 1e-2, 3e-3, 1e-3] {
        let solution = shooting.solve(&Fishing { epsilon }, &x0, 12.0, &nodes)?;
        println!(
            "ε = {epsilon:.0e}: objective {:.6} ({} Newton iterations, residual {:.1e})",
            solution.cost, solution.iterations, solution.residual
        );
        nodes.clone_from(&solution.nodes);
        last = Some(solution);
    }
    let solution = last.ok_or("no solve")?;
    println!("published optimum of the relaxed problem: 1.34408");
    // Where the harvesting switches between its regimes.
    let mut regime = "";
    for (t, w) in solution.times.iter().zip(&solution.inputs) {
        let now = if w[0] <= 1e-9 {
            "w = 0"
        } else if w[0] >= 1.0 - 1e-9 {
            "w = 1"
        } else {
            "singular"
        };
        if now != regime {
            println!("  t = {t:6.3}: {now}");
            regime = now;
        }
    }

    #[cfg(feature = "plot")]
    {
        use lagrange::plot::{Chart, LegendPosition, LineStyle, palette, save_panels};
        let dir = std::path::Path::new("target/pictures");
        std::fs::create_dir_all(dir)?;
        let mut populations = Chart::new("Lotka-Volterra fishing: populations", "t", "population")
            .with_legend(LegendPosition::UpperRight);
        populations.line(
            "prey x0",
            solution.times.iter().zip(&solution.states).map(|(t, x)| [*t, x[0]]).collect(),
            LineStyle::solid(palette(0), 2.0),
        );
        populations.line(
            "predators x1",
            solution.times.iter().zip(&solution.states).map(|(t, x)| [*t, x[1]]).collect(),
            LineStyle::solid(palette(1), 2.0),
        );
        let mut control =
            Chart::new("Harvesting w and switching function", "t", "w, σ").with_legend(LegendPosition::UpperRight);
        control.line(
            "w",
            solution.times.iter().zip(&solution.inputs).map(|(t, w)| [*t, w[0]]).collect(),
            LineStyle::solid(palette(2), 2.0),
        );
        let sigma: Vec<[f64; 2]> = solution
            .times
            .iter()
            .zip(solution.states.iter().zip(&solution.costates))
            .map(|(t, (x, l))| [*t, C0 * x[0] * l[0] + C1 * x[1] * l[1]])
            .collect();
        control.line("σ = c0 x0 λ0 + c1 x1 λ1", sigma, LineStyle::dashed(palette(3), 1.5));
        let path = dir.join("ocp_lotka_volterra.png");
        save_panels(&[populations, control], &path, (1600, 650))?;
        println!("\n  {}", path.display());
    }
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw the solution");
    Ok(())
}
