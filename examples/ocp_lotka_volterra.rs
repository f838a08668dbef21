//! The Lotka-Volterra fishing problem (mintOC, Sager 2006) by Pontryagin's principle: minimise
//! ∫₀¹² (x₀ − 1)² + (x₁ − 1)² dt for prey x₀ and predators x₁ with ẋ₀ = x₀ − x₀x₁ − 0.4 x₀w,
//! ẋ₁ = −x₁ + x₀x₁ − 0.2 x₁w, x(0) = (0.5, 0.7), harvesting w ∈ [0, 1]. The problem is declared with
//! `control_system!`, which derives H = L + λᵀf, ∂H/∂x, ∂H/∂u and ∂²H/∂u² at compile time. H is affine in w, so the
//! optimal w is bang-bang with a singular arc; multiple shooting solves the regularised problems (H + ε w², whose
//! minimiser is w = clamp(σ/2ε, 0, 1)) with ε from 0.1 to 0.001, each from the last. The published optimum of the
//! relaxed problem is 1.34408.
//!
//! `cargo run --release --example ocp_lotka_volterra`; with `--features plot` it draws the populations, the
//! harvesting and the switching function into `target/pictures/ocp_lotka_volterra.png`.

use lagrange::control_system;
use lagrange::nalgebra::Vector2;
use lagrange::optimal::Pontryagin;

control_system! {
    /// The predator-prey system harvested at the rate `w`, steered towards the equilibrium (1, 1).
    pub struct Fishing {
        states: [prey, predator],
        inputs: [w],
        parameters: [c0 = 0.4, c1 = 0.2],
        dynamics: [prey - prey * predator - c0 * prey * w, -predator + prey * predator - c1 * predator * w],
        running_cost: (prey - 1.0).powi(2) + (predator - 1.0).powi(2),
        bounds: [0.0..=1.0],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let x0 = Vector2::new(0.5, 0.7);
    let system = Fishing::new();
    let mut shooting =
        Pontryagin { intervals: 60, substeps: 40, max_iterations: 40, tolerance: 1e-9, ..Pontryagin::default() };
    let mut nodes = vec![(x0, Vector2::zeros()); shooting.intervals];
    let mut last = None;
    for epsilon in [1e-1, 3e-2, 1e-2, 3e-3, 1e-3] {
        shooting.input_regularization = epsilon;
        let solution = shooting.solve(&system, &x0, 12.0, &nodes)?;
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
            .map(|(t, (x, l))| [*t, system.c0 * x[0] * l[0] + system.c1 * x[1] * l[1]])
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
