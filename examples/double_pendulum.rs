//! The textbook's double pendulum: declared by its energies, derived at compile time, integrated for 5 s with
//! Dormand-Prince and RK4, with the energy drift of each and a cross-check between two choices of coordinates.
//!
//! Run with `cargo run --release --example double_pendulum`.

use lagrange::integrate::Trajectory;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2, Vector4};

lagrangian! {
    /// Planar double pendulum with point masses; `th2` is measured relative to link 1, as in the textbook's derivation.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

lagrangian! {
    /// The same pendulum with absolute angles, both from the downward vertical, as in the textbook's python code.
    pub struct DoublePendulumAbsolute {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th2);
        let y2 = y1 - l2 * cos(th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

/// The span of the run, in seconds.
const T_END: f64 = 5.0;

/// Converts a state between absolute and relative angles: θ2_rel = θ2_abs − θ1 (`sign` = −1) or back (`sign` = 1).
fn convert(x: &Vector4<f64>, sign: f64) -> Vector4<f64> {
    Vector4::new(x[0], x[1] + sign * x[0], x[2], x[3] + sign * x[2])
}

/// The total energy T + V at each end of a trajectory and the relative drift between them.
fn energy_drift<S: Lagrangian<2, Scalar = f64>>(system: &S, traj: &Trajectory<f64, 4>) -> (f64, f64, f64) {
    let energy = |x: &Vector4<f64>| {
        let (q, qd) = (Vector2::new(x[0], x[1]), Vector2::new(x[2], x[3]));
        system.total_energy(&q, &qd)
    };
    let (e0, e1) = (energy(&traj.states[0]), energy(&traj.states[traj.len() - 1]));
    (e0, e1, (e1 - e0).abs() / e0.abs())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let absolute: DoublePendulumAbsolute = DoublePendulumAbsolute::default();
    let relative: DoublePendulum = DoublePendulum::default();

    // The textbook's python code starts at (θ1, θ̇1, θ2, θ̇2) = (3.0, 0, 0.5, 0) in ABSOLUTE angles; our state is
    // stacked as (q, q̇), so it is (3.0, 0.5, 0, 0) for the absolute system. The relative system gets the same
    // physical configuration, θ2_rel = 0.5 − 3.0.
    let x0 = DoublePendulumAbsolute::state(Vector2::new(3.0, 0.5), Vector2::zeros());
    let x0_rel = convert(&x0, -1.0);
    println!("printed run: the ABSOLUTE-angle system, x0 = (th1, th2, dot th1, dot th2) = {:?}", x0.as_slice());

    let (q, qd) = DoublePendulumAbsolute::split_state(&x0);
    let (q_rel, qd_rel) = DoublePendulum::split_state(&x0_rel);
    println!("\nat the initial state (absolute angles):");
    println!("  M = {:?}", absolute.mass_matrix(&q).as_slice());
    // C(q, q̇) is linear in q̇, so it vanishes at rest; it is printed to show it does.
    println!("  C = {:?}", absolute.coriolis_matrix(&q, &qd).as_slice());
    println!("  g = {:?}", absolute.gravity(&q).as_slice());
    println!("at the same configuration in relative angles, q = {:?}:", q_rel.as_slice());
    println!("  M = {:?}", relative.mass_matrix(&q_rel).as_slice());
    println!("  C = {:?}", relative.coriolis_matrix(&q_rel, &qd_rel).as_slice());
    println!("  g = {:?}", relative.gravity(&q_rel).as_slice());
    println!(
        "  (matrices column by column; the physics is the same, so T + V must agree: {} vs {})",
        absolute.total_energy(&q, &qd),
        relative.total_energy(&q_rel, &qd_rel)
    );

    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    let rk4 = Rk4::new(1e-3);
    let traj_dp = dp.integrate_free(&absolute, (0.0, T_END), x0)?;
    let traj_rk = rk4.integrate_free(&absolute, (0.0, T_END), x0)?;
    let xf_dp = *traj_dp.final_state().ok_or("empty trajectory")?;
    let xf_rk = *traj_rk.final_state().ok_or("empty trajectory")?;

    println!("\nfinal state at t = {T_END} (th1, th2, dot th1, dot th2):");
    let show = |x: &SVector<f64, 4>| x.iter().map(|v| format!("{v:>16.10}")).collect::<Vec<_>>().join(" ");
    let show_diff = |x: &SVector<f64, 4>| x.iter().map(|v| format!("{v:>16.3e}")).collect::<Vec<_>>().join(" ");
    println!("  Dormand-Prince (1e-10) {}", show(&xf_dp));
    println!("  RK4 (h = 1e-3)         {}", show(&xf_rk));
    println!("  difference             {}", show_diff(&(xf_dp - xf_rk)));
    // The motion is chaotic, so errors grow fast; a much tighter run says which of the two is further off.
    let reference = DormandPrince::with_tolerances(1e-13, 1e-13).integrate_free(&absolute, (0.0, T_END), x0)?;
    let xf_ref = *reference.final_state().ok_or("empty trajectory")?;
    println!("  reference (DP 1e-13)   {}", show(&xf_ref));
    println!("  DP error vs reference  {}", show_diff(&(xf_dp - xf_ref)));
    println!("  RK4 error vs reference {}", show_diff(&(xf_rk - xf_ref)));

    // Without forces or damping T + V is conserved; its drift measures the integrator's error.
    println!("\n{:<24} {:>18} {:>18} {:>12} {:>10}", "", "E(0)", "E(5)", "rel. drift", "rhs evals");
    for (name, traj) in [("Dormand-Prince (1e-10)", &traj_dp), ("RK4 (h = 1e-3)", &traj_rk)] {
        let (e0, e1, drift) = energy_drift(&absolute, traj);
        println!("  {name:<22} {e0:>18.12} {e1:>18.12} {drift:>12.2e} {:>10}", traj.stats.rhs_evaluations);
    }

    // Cross-check: the relative-angle system from the same physical state must reach the same physical state.
    let traj_rel = dp.integrate_free(&relative, (0.0, T_END), x0_rel)?;
    let xf_rel = convert(traj_rel.final_state().ok_or("empty trajectory")?, 1.0);
    let (_, _, drift_rel) = energy_drift(&relative, &traj_rel);
    println!("\nrelative-angle system, Dormand-Prince (1e-10), converted back to absolute angles:");
    println!("  final state            {}", show(&xf_rel));
    println!("  minus reference        {}", show_diff(&(xf_rel - xf_ref)));
    println!("  energy drift {drift_rel:.2e}, {} rhs evals", traj_rel.stats.rhs_evaluations);

    let path = std::env::temp_dir().join("lagrange_double_pendulum.csv");
    traj_dp.write_csv(&path, &<DoublePendulumAbsolute as FirstOrderSystem<4, 2>>::STATES)?;
    println!("\nDormand-Prince trajectory ({} points) written to {}", traj_dp.len(), path.display());
    Ok(())
}
