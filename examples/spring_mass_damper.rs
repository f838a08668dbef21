//! The underdamped spring-mass-damper against its closed-form solution: the error of Euler, RK4 and Dormand-Prince,
//! and the orders of Euler and RK4 measured by halving the step.

use lagrange::integrate::Trajectory;
use lagrange::prelude::*;
use nalgebra::Vector1;

lagrangian! {
    /// A mass `m` on a linear spring `k` with a linear damper `b`.
    pub struct SpringMassDamper {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0, b = 0.2],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: b / 2.0 * dot(x).powi(2),
    }
}

/// The span of every integration, in seconds: about three periods.
const T_END: f64 = 20.0;

/// The largest position error over the samples of a trajectory.
fn max_error(traj: &Trajectory<f64, 2>, exact: impl Fn(f64) -> f64) -> f64 {
    traj.iter().map(|(t, x)| (x[0] - exact(t)).abs()).fold(0.0, f64::max)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let s: SpringMassDamper = SpringMassDamper::default();
    let (x0, v0) = (1.0, 0.0);

    // m ẍ + b ẋ + k x = 0 with ω = √(k/m), ζ = b/(2√(k m)) < 1 has the solution
    // x(t) = e^(−ζω t)(A cos ω_d t + B sin ω_d t), ω_d = ω√(1 − ζ²), A = x₀, B = (v₀ + ζω x₀)/ω_d.
    let omega = (s.k / s.m).sqrt();
    let zeta = s.b / (2.0 * (s.k * s.m).sqrt());
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    let (a, b) = (x0, (v0 + zeta * omega * x0) / omega_d);
    let exact = |t: f64| (-zeta * omega * t).exp() * (a * (omega_d * t).cos() + b * (omega_d * t).sin());
    println!("omega = {omega}, zeta = {zeta}, omega_d = {omega_d:.6}, x(0) = {x0}, v(0) = {v0}, t in [0, {T_END}]");

    let start = SpringMassDamper::state(Vector1::new(x0), Vector1::new(v0));
    let span = (0.0, T_END);
    println!("\n{:<15} {:>12} {:>14} {:>10}", "method", "h or tol", "max |x - x*|", "rhs evals");

    // Fixed-step methods: the error ratio when h is halved is 2^p for a method of order p.
    let mut orders = Vec::new();
    for (name, steps) in [("Euler", [1e-2, 5e-3, 2.5e-3]), ("RK4", [1e-1, 5e-2, 2.5e-2])] {
        let mut errors = Vec::new();
        for h in steps {
            let traj = if name == "Euler" {
                Euler::new(h).integrate_free(&s, span, start)?
            } else {
                Rk4::new(h).integrate_free(&s, span, start)?
            };
            let e = max_error(&traj, exact);
            println!("{name:<15} {h:>12.1e} {e:>14.3e} {:>10}", traj.stats.rhs_evaluations);
            errors.push(e);
        }
        let measured: Vec<f64> = errors.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        orders.push((name, measured));
    }

    // The adaptive method: the error should track the tolerance, at a cost that grows slowly as it tightens.
    for tol in [1e-4, 1e-6, 1e-8, 1e-10] {
        let traj = DormandPrince::with_tolerances(tol, tol).integrate_free(&s, span, start)?;
        let e = max_error(&traj, exact);
        println!("{:<15} {tol:>12.1e} {e:>14.3e} {:>10}", "Dormand-Prince", traj.stats.rhs_evaluations);
    }

    println!();
    for (name, measured) in orders {
        let text: Vec<String> = measured.iter().map(|p| format!("{p:.3}")).collect();
        let expected = if name == "Euler" { 1 } else { 4 };
        println!("measured order of {name} from step halving: {} (theory: {expected})", text.join(", "));
    }
    Ok(())
}
