//! The unforced cart-pole: M(q), C and g at a state, the pole falling from a small offset (timed against a
//! quadrature of the energy integral), and the conservation of T + V.

use lagrange::controller::ZeroInput;
use lagrange::prelude::*;
use nalgebra::{Vector2, Vector4};

lagrangian! {
    /// A cart of mass `mc` on a frictionless rail with a point mass `mp` on a rod of length `l`; `theta` is measured
    /// from upright.
    pub struct CartPole {
        coordinates: [x, theta],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
    }
}

/// The time the free pole takes from rest at `theta0` to horizontal, from conservation laws alone.
///
/// Nothing pushes the cart, so the horizontal momentum (mc + mp) ẋ + mp l cos θ θ̇ stays 0; eliminating ẋ from the
/// energy gives a(θ) θ̇²/2 = mp g l (cos θ₀ − cos θ) with a(θ) = mp l² (1 − mp cos²θ / (mc + mp)), hence
/// t = ∫ √(a / (2 mp g l (cos θ₀ − cos θ))) dθ from θ₀ to π/2. The substitution θ = θ₀ + s² removes the 1/√
/// singularity at θ₀, and Simpson's rule does the rest.
fn fall_time(p: &CartPole, theta0: f64) -> f64 {
    let integrand = |s: f64| {
        let theta = theta0 + s * s;
        let a = p.mp * p.l * p.l * (1.0 - p.mp * theta.cos().powi(2) / (p.mc + p.mp));
        // (cos θ₀ − cos θ) / s² = 2 sin(θ₀ + s²/2) sin(s²/2) / s², written to stay accurate as s → 0.
        let half = if s == 0.0 { 0.5 } else { (s * s / 2.0).sin() / (s * s) };
        let ratio = 2.0 * (theta0 + s * s / 2.0).sin() * half;
        2.0 * (a / (2.0 * p.mp * p.g * p.l * ratio)).sqrt()
    };
    let (n, end) = (2000, (std::f64::consts::FRAC_PI_2 - theta0).sqrt());
    let h = end / f64::from(n);
    let interior: f64 = (1..n).map(|i| integrand(f64::from(i) * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    h / 3.0 * (integrand(0.0) + interior + integrand(end))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p: CartPole = CartPole::default();

    // At θ = 0.3 rad, θ̇ = 2 rad/s the hand-derived forms are M = [[mc + mp, mp l cos θ], [mp l cos θ, mp l²]],
    // C = [[0, −mp l sin θ θ̇], [0, 0]] and g = [0, −mp g l sin θ] (gravity pushes the pole away from upright).
    let (q, qd) = (Vector2::new(0.0, 0.3_f64), Vector2::new(0.0, 2.0));
    let (s, c) = q[1].sin_cos();
    println!("at x = 0, theta = 0.3, dot x = 0, dot theta = 2:");
    println!("  M = {:?}", p.mass_matrix(&q).as_slice());
    println!("      expected [{}, {}, {}, {}]", p.mc + p.mp, p.mp * p.l * c, p.mp * p.l * c, p.mp * p.l * p.l);
    println!("  C = {:?}", p.coriolis_matrix(&q, &qd).as_slice());
    println!("      expected [0, 0, {}, 0] (column by column)", -p.mp * p.l * s * qd[1]);
    println!("  g = {:?}", p.gravity(&q).as_slice());
    println!("      expected [0, {}]", -p.mp * p.g * p.l * s);

    // The upright pole is unstable: released at rest from 0.1 rad it falls, and the free cart recoils.
    let theta0 = 0.1;
    let x0 = CartPole::state(Vector2::new(0.0, theta0), Vector2::zeros());
    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    // Dense output on a 0.1 ms grid locates the crossing of π/2 without making the steps themselves smaller.
    let t_eval: Vec<f64> = (0..=30_000).map(|i| f64::from(i) * 1e-4).collect();
    let traj = dp.integrate_dense(&p, (0.0, 3.0), x0, ZeroInput, &t_eval)?;
    let crossing = traj.iter().find(|(_, x)| x[1].abs() > std::f64::consts::FRAC_PI_2);
    println!("\nreleased at rest from theta = {theta0} rad, 3 s with Dormand-Prince (rtol = atol = 1e-10):");
    match crossing {
        Some((t, x)) => {
            println!("  |theta| first exceeds pi/2 in t = ({:.4}, {t:.4}] s (cart at x = {:.4} m)", t - 1e-4, x[0]);
        }
        None => println!("  |theta| never exceeds pi/2"),
    }
    println!("  energy-integral quadrature:     t = {:.6} s", fall_time(&p, theta0));

    // No input and no dissipation: T + V must stay at its initial value, and so must the horizontal momentum.
    // Checked at the accepted steps, so that the error of the dense output does not count.
    let steps = dp.integrate_free(&p, (0.0, 3.0), x0)?;
    let energy = |x: &Vector4<f64>| {
        let (q, qd) = CartPole::split_state(x);
        p.total_energy(&q, &qd)
    };
    let momentum = |x: &Vector4<f64>| (p.mc + p.mp) * x[2] + p.mp * p.l * x[1].cos() * x[3];
    let e0 = energy(&x0);
    let drift = steps.states.iter().map(|x| (energy(x) - e0).abs()).fold(0.0, f64::max);
    let px = steps.states.iter().map(|x| momentum(x).abs()).fold(0.0, f64::max);
    println!("  T + V = {e0:.12} at t = 0; max |E(t) - E(0)| / E(0) = {:.2e}", drift / e0.abs());
    println!("  max |horizontal momentum| = {px:.2e} (exactly 0 in theory)");
    println!("  {} accepted steps, {} rhs evals", steps.stats.accepted_steps, steps.stats.rhs_evaluations);
    Ok(())
}
