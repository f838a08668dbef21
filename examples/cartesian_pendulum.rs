//! A pendulum in Cartesian coordinates (x, y) held by the holonomic constraint x² + y² = l²: the multiplier gives
//! the rod tension, which matches the textbook m(l θ̇² + g cos θ); the motion matches the angle formulation; and
//! Baumgarte stabilisation keeps the constraint drift of a coarse fixed-step integration bounded over 100 s.

use lagrange::constrained::Constrained;
use lagrange::controller::ZeroInput;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector1, Vector2};

lagrangian! {
    /// A point mass at (x, y) on a rod of length `l` from the origin, gravity along −y; `w` is the Baumgarte rate.
    pub struct CartesianPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0, g = 9.81, w = 0.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        constraints: [x.powi(2) + y.powi(2) - l.powi(2)],
        baumgarte: w,
    }
}

lagrangian! {
    /// The same pendulum in its angle from the downward vertical.
    pub struct AnglePendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
    }
}

fn cartesian(l: f64, theta: f64, rate: f64) -> SVector<f64, 4> {
    let (s, c) = theta.sin_cos();
    CartesianPendulum::state(Vector2::new(l * s, -l * c), Vector2::new(l * c * rate, l * s * rate))
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let cart = CartesianPendulum::new();
    let angle = AnglePendulum::new();
    println!(
        "constraint: {} (holonomic: {})",
        CartesianPendulum::<f64>::CONSTRAINTS[0],
        CartesianPendulum::<f64>::HOLONOMIC
    );
    let (theta0, rate0) = (2.0, 0.0);
    let dp = DormandPrince::with_tolerances(1e-11, 1e-11);
    let times: Vec<f64> = (0..=10).map(f64::from).collect();
    let a = dp.integrate_dense(
        &angle,
        (0.0, 10.0),
        AnglePendulum::state(Vector1::new(theta0), Vector1::new(rate0)),
        ZeroInput,
        &times,
    )?;
    let c = dp.integrate_dense(&cart, (0.0, 10.0), cartesian(cart.l, theta0, rate0), ZeroInput, &times)?;
    println!("\nreleased at rest from 2 rad; angle form vs Cartesian form with a multiplier:");
    println!("  t [s]    theta      |Δ position|   tension: λ (2x, 2y)   m(l θ̇² + g cos θ)");
    for ((t, xa), (_, xc)) in a.iter().zip(c.iter()) {
        let (q, qd) = CartesianPendulum::split_state(xc);
        let want = cartesian(cart.l, xa[0], xa[1]);
        let force = cart.constraint_force(t, &q, &qd, &Vector2::zeros())?;
        // The rod pulls toward the pivot: the force is −T (x, y)/l.
        let tension = -force.dot(&q) / cart.l;
        let textbook = cart.m * (cart.l * xa[1] * xa[1] + cart.g * xa[0].cos());
        println!("  {t:5.1}  {:8.4}  {:12.2e}  {tension:20.10}  {textbook:18.10}", xa[0], (xc - want).amax());
    }

    println!("\nconstraint drift |x² + y² − l²| with fixed-step RK4, h = 20 ms, from 2 rad:");
    println!("  Baumgarte ω     t ≤ 10 s     90 s ≤ t ≤ 100 s");
    for w in [0.0, 2.0, 10.0, 30.0] {
        let p = CartesianPendulum { w, ..CartesianPendulum::new() };
        let traj = Rk4::new(0.02).integrate_free(&p, (0.0, 100.0), cartesian(p.l, theta0, rate0))?;
        let phi = |x: &SVector<f64, 4>| (x[0] * x[0] + x[1] * x[1] - p.l * p.l).abs();
        let n = traj.len();
        let early = traj.states[..n / 10].iter().map(phi).fold(0.0, f64::max);
        let late = traj.states[n * 9 / 10..].iter().map(phi).fold(0.0, f64::max);
        println!("  {w:11.1}   {early:10.2e}   {late:14.2e}");
    }
    Ok(())
}
