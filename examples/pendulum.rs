//! A damped pendulum driven by a constant torque: derived quantities, settling to θ* = asin(τ/(m g l)), and the
//! monotone decay of the energy when the torque is off.

use lagrange::prelude::*;
use nalgebra::{SVector, Vector1};

lagrangian! {
    /// A point mass `m` on a massless rod of length `l`, with viscous damping `b` at the pivot.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 1.0],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * (1.0 - cos(theta)),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p: Pendulum = Pendulum::default();
    // Half the largest torque gravity can hold, so that θ* = asin(1/2) = π/6 exactly.
    let tau = 0.5 * p.m * p.g * p.l;

    // The derived equations at one state, next to the hand-derived m l² θ̈ + b θ̇ + m g l sin θ = τ.
    let (q, qd) = (Vector1::new(0.5_f64), Vector1::new(1.0));
    let (s, mgl, ml2) = (q[0].sin(), p.m * p.g * p.l, p.m * p.l * p.l);
    println!("at theta = {}, theta_dot = {}, tau = {tau}:", q[0], qd[0]);
    println!("  M        = {:<22} (m l^2       = {ml2})", p.mass_matrix(&q)[(0, 0)]);
    println!("  C        = {:<22} (one coordinate: no Coriolis term)", p.coriolis_matrix(&q, &qd)[(0, 0)]);
    println!("  g        = {:<22} (m g l sin θ = {})", p.gravity(&q)[0], mgl * s);
    println!("  -dR/dqd  = {:<22} (-b θ̇        = {})", p.dissipation_force(&q, &qd)[0], -p.b * qd[0]);
    let qdd = p.forward_dynamics(&q, &qd, &Vector1::new(tau))?;
    println!("  qdd      = {:<22} ((τ - b θ̇ - m g l sin θ)/(m l^2) = {})", qdd[0], (tau - p.b * qd[0] - mgl * s) / ml2);
    println!("  inverse dynamics of that qdd gives tau = {}", p.inverse_dynamics(&q, &qd, &qdd)[0]);

    // Constant torque: the controller ignores t and x. The damping makes every motion decay, so from rest at the
    // bottom it must settle at the stable equilibrium m g l sin θ* = τ.
    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    let x0 = Pendulum::state(Vector1::new(0.0), Vector1::new(0.0));
    let forced = dp.integrate(&p, (0.0, 20.0), x0, |_t: f64, _x: &SVector<f64, 2>| Vector1::new(tau))?;
    let xf = forced.final_state().ok_or("empty trajectory")?;
    let theta_star = (tau / mgl).asin();
    // The oscillation about θ* decays like e^(−b t / (2 m l²)), so the residual after 20 s is about θ*·e^(−10).
    let envelope = theta_star * (-p.b * 20.0 / (2.0 * ml2)).exp();
    println!(
        "\nconstant torque, 20 s with Dormand-Prince (rtol = atol = 1e-10), {} steps:",
        forced.stats.accepted_steps
    );
    println!("  final theta      = {:.10}", xf[0]);
    println!("  asin(τ/(m g l))  = {theta_star:.10}");
    println!("  difference       = {:.2e} (decay envelope θ*·e^(-b t/(2 m l^2)) = {envelope:.2e})", xf[0] - theta_star);
    println!("  final theta_dot  = {:.2e}", xf[1]);

    // Without torque dE/dt = −b θ̇² ≤ 0, so E may never increase from one accepted step to the next.
    let free = dp.integrate_free(&p, (0.0, 20.0), Pendulum::state(Vector1::new(1.0), Vector1::new(0.0)))?;
    let energies: Vec<f64> = free
        .states
        .iter()
        .map(|x| {
            let (q, qd) = Pendulum::split_state(x);
            p.total_energy(&q, &qd)
        })
        .collect();
    let increases = energies.windows(2).filter(|w| w[1] > w[0]).count();
    let (e0, e1) = (energies[0], energies[energies.len() - 1]);
    println!("\ntau = 0, from theta = 1 at rest, 20 s:");
    println!("  energy {e0:.6} -> {e1:.3e} over {} samples; increases: {increases} (must be 0)", energies.len());
    Ok(())
}
