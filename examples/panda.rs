//! The Franka Emika Panda from its URDF (`robots/panda/panda.urdf`, derived at compile time by `robot!`): gravity
//! compensation holding a pose, then computed-torque tracking of a joint-space trajectory, with the tracking error
//! and the energy balance printed.
//!
//! `cargo run --release --example panda`; with `--features plot` it also draws the joint trajectories into
//! `target/pictures/panda_tracking.png`.

use lagrange::controller::{ConstantInput, feedback};
use lagrange::integrate::Tolerances;
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! {
    /// The Franka Emika Panda arm, seven revolute joints, from example-robot-data's URDF.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

type V7 = SVector<f64, 7>;

/// The desired joint trajectory: each joint swings about the ready pose with its own frequency.
fn desired(t: f64) -> (V7, V7, V7) {
    let ready = V7::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    let (mut q, mut qd, mut qdd) = (ready, V7::zeros(), V7::zeros());
    for k in 0..7 {
        let (a, w) = (0.3, 1.0 + 0.25 * k as f64);
        q[k] += a * (w * t).sin();
        qd[k] = a * w * (w * t).cos();
        qdd[k] = -a * w * w * (w * t).sin();
    }
    (q, qd, qdd)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let panda = Panda::new();
    println!("Panda: {} joints {:?}", Panda::DOF, Panda::COORDINATES);
    let forward = Panda::OPERATION_COUNTS.iter().find(|c| c.function == "forward_dynamics").ok_or("no count")?;
    println!(
        "forward dynamics: {} additions, {} multiplications, {} divisions, {} sin_cos calls, in one straight-line body",
        forward.additions, forward.multiplications, forward.divisions, forward.calls
    );

    // 1. Gravity compensation: τ = g(q) (plus the joints' damping, which is zero at rest) holds any pose.
    let (q0, _, _) = desired(0.0);
    let x0 = Panda::state(q0, V7::zeros());
    let hold = feedback(|_t: f64, x: &SVector<f64, 14>| {
        let (q, _) = Panda::split_state(x);
        panda.gravity(&q)
    });
    let held = DormandPrince::with_tolerances(1e-10, 1e-10).integrate(&panda, (0.0, 2.0), x0, hold)?;
    let drift = held.iter().map(|(_, x)| (Panda::split_state(x).0 - q0).amax()).fold(0.0, f64::max);
    // The generated g is the same program inside the forward dynamics, so the acceleration is zero to the last bit.
    println!("\ngravity compensation: the pose drifts by at most {drift:.2e} rad over 2 s");
    let fall =
        DormandPrince::with_tolerances(1e-8, 1e-8).integrate(&panda, (0.0, 0.5), x0, ConstantInput(V7::zeros()))?;
    let dropped = (Panda::split_state(fall.final_state().ok_or("no step")?).0 - q0).amax();
    println!("without it, the arm falls by {dropped:.3} rad in 0.5 s");

    // 2. Computed torque: τ = M(q)(q̈_d + K_d ė + K_p e) + C(q, q̇) q̇ + g(q) + D q̇, from the generated inverse
    //    dynamics, starting 0.1 rad off the trajectory.
    let (kp, kd) = (100.0, 20.0);
    let control = |t: f64, x: &SVector<f64, 14>| {
        let (q, qd) = Panda::split_state(x);
        let (q_d, qd_d, qdd_d) = desired(t);
        let reference = qdd_d + (qd_d - qd) * kd + (q_d - q) * kp;
        panda.inverse_dynamics(&q, &qd, &reference)
    };
    let start = Panda::state(q0 + V7::repeat(0.1), desired(0.0).1);
    let duration = 5.0;
    // Steps of at most 1 ms, so that the trapezoid rule of the energy balance below is accurate to about 1e-5 J.
    let integrator = DormandPrince::from(Tolerances::new(1e-10, 1e-10).with_max_step(1e-3));
    let tracked = integrator.integrate(&panda, (0.0, duration), start, feedback(control))?;
    let error = |t: f64, x: &SVector<f64, 14>| (Panda::split_state(x).0 - desired(t).0).amax();
    let late = tracked.iter().filter(|(t, _)| *t > 1.0).map(|(t, x)| error(t, x)).fold(0.0, f64::max);
    // With exact dynamics each joint's error obeys ë + K_d ė + K_p e = 0: a critically damped pair at ω = 10 1/s,
    // e(t) = e₀ (1 + ω t) e^(−ω t) from e₀ = 0.1 rad at rest relative to the trajectory.
    let omega = kp.sqrt();
    let predicted = |t: f64| 0.1 * (1.0 + omega * t) * (-omega * t).exp();
    println!("\ncomputed torque, K_p = {kp}, K_d = {kd}, from 0.1 rad off:");
    let mut worst_gap: f64 = 0.0;
    for t in [0.0, 0.25, 0.5, 1.0, 2.0] {
        let (t, x) = tracked.iter().min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs())).ok_or("empty")?;
        println!("  t = {t:4.2} s: |e|∞ = {:.4e} rad, closed form {:.4e} rad", error(t, x), predicted(t));
        worst_gap = worst_gap.max((error(t, x) - predicted(t)).abs());
    }
    println!("  after 1 s the error stays below {late:.2e} rad ({} steps)", tracked.stats.accepted_steps);

    // 3. The energy balance along the tracked motion: E(t₁) − E(t₀) = ∫ q̇ᵀτ dt − ∫ q̇ᵀ D q̇ dt, by the trapezoid rule
    //    on the integrator's steps.
    let energy = |x: &SVector<f64, 14>| {
        let (q, qd) = Panda::split_state(x);
        panda.total_energy(&q, &qd)
    };
    let net_power = |t: f64, x: &SVector<f64, 14>| {
        let (q, qd) = Panda::split_state(x);
        qd.dot(&control(t, x)) - 2.0 * panda.dissipation_function(&q, &qd)
    };
    let points: Vec<(f64, SVector<f64, 14>)> = tracked.iter().map(|(t, x)| (t, *x)).collect();
    let work: f64 = points
        .windows(2)
        .map(|w| 0.5 * (w[1].0 - w[0].0) * (net_power(w[0].0, &w[0].1) + net_power(w[1].0, &w[1].1)))
        .sum();
    let (first, last) = (&points[0].1, &points[points.len() - 1].1);
    let change = energy(last) - energy(first);
    println!(
        "\nenergy balance: ΔE = {change:.6} J, ∫ (q̇ᵀτ − q̇ᵀDq̇) dt = {work:.6} J, mismatch {:.1e} J (the trapezoid rule's error)",
        (change - work).abs()
    );

    #[cfg(feature = "plot")]
    {
        use lagrange::phase::TimeSeries;
        use lagrange::plot::{Chart, save_panels};
        let dir = std::path::Path::new("target/pictures");
        std::fs::create_dir_all(dir)?;
        let series: Vec<TimeSeries> =
            (0..7).map(|k| TimeSeries::from_fn(&tracked, Panda::COORDINATES[k], move |_, x| x[k])).collect();
        let errors: Vec<TimeSeries> = (0..7)
            .map(|k| TimeSeries::from_fn(&tracked, Panda::COORDINATES[k], move |t, x| x[k] - desired(t).0[k]))
            .collect();
        let charts = [
            Chart::time_series("Panda: joint angles under computed torque", "t (s)", "q (rad)", &series),
            Chart::time_series("Tracking error", "t (s)", "q − q_d (rad)", &errors),
        ];
        let path = dir.join("panda_tracking.png");
        save_panels(&charts, &path, (1800, 650))?;
        println!("\n  {}", path.display());
    }
    #[cfg(not(feature = "plot"))]
    println!("\nno pictures: run with `--features plot` to draw the joint trajectories");
    assert!(drift < 1e-9 && late < 1e-3 && worst_gap < 1e-7 && (change - work).abs() < 1e-4 * work.abs().max(1.0));
    Ok(())
}
