//! The constrained variational integrator (RATTLE) on systems declared with `constraints: [...]`, against oracles
//! that share no code with it: the closed-form geometry of the constraints (|φ| and |J q̇| at round-off at every one
//! of 10⁴ steps), energy conservation (bounded where RK4 and Dormand-Prince on the same constrained system drift),
//! the exact period of the pendulum (elliptic integral by the arithmetic-geometric mean) with order 2 in h, the
//! unconstrained angle pendulum integrated by the existing variational integrator (the same discrete map in polar
//! coordinates, a different one in Cartesian coordinates), the double pendulum in angles, a free dumbbell's exact
//! momentum, angular momentum and uniform rotation, the canonical force against finite differences of the
//! generated energies, and errors that carry the time and the residual.

use lagrange::constrained::Constrained;
use lagrange::controller::ZeroInput;
use lagrange::error::IntegrationError;
use lagrange::integrate::NewtonOptions;
use lagrange::integrate::canonical_force;
use lagrange::integrate::{Rattle, Stats};
use lagrange::prelude::*;
use nalgebra::{SVector, Vector1, Vector2, Vector3, Vector4};

lagrangian! {
    /// A point mass at (x, y) held at distance `l` from the origin, gravity along −y.
    pub struct CartesianPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        constraints: [x.powi(2) + y.powi(2) - l.powi(2)],
    }
}

lagrangian! {
    /// The same pendulum in polar coordinates (r, θ from the downward vertical), its length held by r − l = 0: the
    /// mass matrix diag(m, m r²) depends on r.
    pub struct PolarPendulum {
        coordinates: [r, theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(r).powi(2) + r.powi(2) * dot(theta).powi(2)),
        potential: -m * g * r * cos(theta),
        constraints: [r - l],
    }
}

lagrangian! {
    /// The same pendulum in its angle alone, without constraints.
    pub struct AnglePendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
    }
}

lagrangian! {
    /// A double pendulum of point masses in Cartesian coordinates, its two rods held by two constraints.
    pub struct CartesianDoublePendulum {
        coordinates: [x1, y1, x2, y2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
        constraints: [x1.powi(2) + y1.powi(2) - l1.powi(2), (x2 - x1).powi(2) + (y2 - y1).powi(2) - l2.powi(2)],
    }
}

lagrangian! {
    /// The double pendulum in its absolute angles from the downward vertical.
    pub struct AngleDoublePendulum {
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

lagrangian! {
    /// Two point masses in the plane joined by a massless rigid rod of length `d`, free of any force.
    pub struct Dumbbell {
        coordinates: [x1, y1, x2, y2],
        parameters: [m1 = 1.0, m2 = 3.0, d = 0.5],
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: 0.0 * x1,
        constraints: [(x2 - x1).powi(2) + (y2 - y1).powi(2) - d.powi(2)],
    }
}

lagrangian! {
    /// A four-bar linkage of uniform rods (as in `tests/mechanics/holonomic.rs`), with a damper on the crank: three absolute
    /// angles, two loop-closure constraints, a mass matrix with cos(θ₁ − θ₂) terms.
    pub struct FourBar {
        coordinates: [th1, th2, th3],
        parameters: [a = 1.0, b = 3.0, c = 2.5, d = 3.0, m1 = 1.0, m2 = 2.0, m3 = 1.5, g = 9.81, damping = 0.0],
        let ax = a * cos(th1);
        let ay = a * sin(th1);
        let cx2 = ax + b / 2.0 * cos(th2);
        let cy2 = ay + b / 2.0 * sin(th2);
        kinetic: m1 * a.powi(2) / 6.0 * dot(th1).powi(2)
            + m2 / 2.0 * (dot(cx2).powi(2) + dot(cy2).powi(2)) + m2 * b.powi(2) / 24.0 * dot(th2).powi(2)
            + m3 * c.powi(2) / 6.0 * dot(th3).powi(2),
        potential: g * (m1 * ay / 2.0 + m2 * cy2 + m3 * c / 2.0 * sin(th3)),
        dissipation: damping / 2.0 * dot(th1).powi(2),
        constraints: [
            a * cos(th1) + b * cos(th2) - c * cos(th3) - d,
            a * sin(th1) + b * sin(th2) - c * sin(th3),
        ],
    }
}

lagrangian! {
    /// A bead of mass `m` on a straight wire through the origin turning at the rate `w`, free of gravity: the
    /// constraint −x sin ωt + y cos ωt = 0 moves, so J q̇ + ∂φ/∂t = 0 is the hidden constraint.
    pub struct BeadOnSpinningWire {
        coordinates: [x, y],
        parameters: [m = 1.0, w = 2.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: 0.0 * x,
        constraints: [-x * sin(w * t) + y * cos(w * t)],
    }
}

lagrangian! {
    /// The Cartesian pendulum with its constraint at the velocity level only, which RATTLE does not handle.
    pub struct PfaffianPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        velocity_constraints: [x * dot(x) + y * dot(y)],
    }
}

/// The Cartesian state of the pendulum at angle θ from the downward vertical with rate θ̇.
fn cartesian(l: f64, theta: f64, rate: f64) -> SVector<f64, 4> {
    let (s, c) = theta.sin_cos();
    CartesianPendulum::state(Vector2::new(l * s, -l * c), Vector2::new(l * c * rate, l * s * rate))
}

/// The largest value of `f` over a slice of states.
fn worst<const NX: usize>(states: &[SVector<f64, NX>], f: impl Fn(&SVector<f64, NX>) -> f64) -> f64 {
    states.iter().map(f).fold(0.0, f64::max)
}

/// The largest energy error over the first and the last tenth of a run: a bounded error keeps the two alike, a
/// drifting one grows from the first to the last.
fn energy_error_ends(errors: &[f64]) -> (f64, f64) {
    let tenth = errors.len() / 10;
    let early = errors[..tenth].iter().copied().fold(0.0, f64::max);
    let late = errors[errors.len() - tenth..].iter().copied().fold(0.0, f64::max);
    (early, late)
}

#[test]
fn cartesian_pendulum_stays_on_the_circle_and_keeps_its_energy_over_10_000_steps() {
    let p = CartesianPendulum::new();
    let x0 = cartesian(p.l, 2.0, 0.0);
    let energy = |x: &SVector<f64, 4>| {
        let (q, qd) = CartesianPendulum::split_state(x);
        p.total_energy(&q, &qd)
    };
    let e0 = energy(&x0);
    // 10⁴ steps, some 37 periods: the constraints are checked at every step, and a run with every step's momentum
    // scaled by 1 + 10⁻⁷ (a drift of 10⁻³ over the run) fails the energy bound below.
    let (h, span) = (0.01, (0.0, 100.0));
    let run = Rattle::new(h).integrate_free(&p, span, x0).unwrap();
    assert_eq!(run.len(), 10_001);
    assert_eq!(run.stats.accepted_steps, 10_000);
    // The constraints from their closed forms, not from the generated code: φ = x² + y² − l², J q̇ = 2(x ẋ + y ẏ).
    let phi = worst(&run.states, |x| (x[0] * x[0] + x[1] * x[1] - p.l * p.l).abs());
    let hidden = worst(&run.states, |x| (2.0 * (x[0] * x[2] + x[1] * x[3])).abs());
    let speed = worst(&run.states, |x| x[2].hypot(x[3]));
    println!("|φ| ≤ {phi:.1e}, |J q̇| ≤ {hidden:.1e} (speed up to {speed:.2} m/s)");
    // Round-off: φ sums terms of size l² (twice l² in Σ|J||q|, which the method polishes to 8ε of), so its
    // rounding level is some ulps of l²; the Newton tolerance alone would allow 512ε of 2l², 2.3·10⁻¹³.
    assert!(phi <= 32.0 * f64::EPSILON * p.l * p.l, "|φ| up to {phi:e}");
    assert!(hidden < 16.0 * f64::EPSILON * speed, "|J q̇| up to {hidden:e}");

    let errors: Vec<f64> = run.states.iter().map(|x| (energy(x) - e0).abs()).collect();
    let (early, late) = energy_error_ends(&errors);
    println!("RATTLE, h = {h}: energy error ≤ {early:.2e} in the first tenth, ≤ {late:.2e} in the last");
    // Bounded: the last tenth no worse than the first (the error oscillates with the motion at O(h²)).
    assert!(late < 1.2 * early && early < 1e-3 * p.m * p.g * p.l, "{early:e} → {late:e}");
    let newton = run.stats.newton_iterations as f64 / run.stats.accepted_steps as f64;
    println!("{:.2} Newton iterations and {} Newton matrices per 10⁴ steps", newton, run.stats.factorizations);
    assert!(newton < 4.0, "{:?}", run.stats);

    // The same constrained system as a first-order system (the index-1 saddle-point form), with RK4 at the same
    // step and with Dormand-Prince over the same 100 s: their energy error and their drift off the circle grow
    // with time, a hundredfold from the first tenth to the last, where RATTLE's stays put.
    let short = span;
    let rk4 = Rk4::new(h).integrate_free(&p, short, x0).unwrap();
    let rk4_errors: Vec<f64> = rk4.states.iter().map(|x| (energy(x) - e0).abs()).collect();
    let (rk4_early, rk4_late) = energy_error_ends(&rk4_errors);
    let rk4_phi = worst(&rk4.states, |x| (x[0] * x[0] + x[1] * x[1] - p.l * p.l).abs());
    println!(
        "RK4, h = {h}, 100 s: energy error ≤ {rk4_early:.2e} early, ≤ {rk4_late:.2e} late; |φ| up to {rk4_phi:.1e}"
    );
    assert!(rk4_late > 5.0 * rk4_early, "RK4: {rk4_early:e} → {rk4_late:e}");
    let dp = DormandPrince::with_tolerances(1e-6, 1e-6).integrate_free(&p, short, x0).unwrap();
    let dp_errors: Vec<f64> = dp.states.iter().map(|x| (energy(x) - e0).abs()).collect();
    let (dp_early, dp_late) = energy_error_ends(&dp_errors);
    let dp_phi = worst(&dp.states, |x| (x[0] * x[0] + x[1] * x[1] - p.l * p.l).abs());
    println!(
        "Dormand-Prince, tol 1e-6, 100 s ({} steps): energy error ≤ {dp_early:.2e} early, ≤ {dp_late:.2e} late; |φ| up to {dp_phi:.1e}",
        dp.stats.accepted_steps
    );
    assert!(dp_late > 5.0 * dp_early, "Dormand-Prince: {dp_early:e} → {dp_late:e}");
    assert!(rk4_phi > 1e6 * phi && dp_phi > 1e6 * phi, "{rk4_phi:e}, {dp_phi:e}");
}

/// The exact period of the pendulum of length `l` under `g` swinging to the amplitude `theta0`:
/// T = 2π √(l/g) / AGM(1, cos(θ₀/2)), the complete elliptic integral by the arithmetic-geometric mean.
fn exact_period(l: f64, g: f64, theta0: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (theta0 / 2.0).cos());
    while (a - b).abs() > 1e-16 * a {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    2.0 * core::f64::consts::PI * (l / g).sqrt() / a
}

/// The mean period of the Cartesian pendulum integrated by RATTLE with step `h`: the times where x crosses zero
/// upwards, located on the cubic Hermite interpolant of the step (x and ẋ at both ends, an O(h⁴) error).
fn measured_period(p: &CartesianPendulum, theta0: f64, h: f64, periods: usize) -> f64 {
    let span = (0.0, exact_period(p.l, p.g, theta0) * (periods as f64 + 0.9));
    // Released at the left turning point, the bob crosses x = 0 upwards (ẋ > 0) a quarter period later.
    let run = Rattle::new(h).integrate_free(p, span, cartesian(p.l, -theta0, 0.0)).unwrap();
    let mut crossings = Vec::new();
    for k in 0..run.len() - 1 {
        let (t0, a, t1, b) = (run.times[k], run.states[k], run.times[k + 1], run.states[k + 1]);
        if a[0] < 0.0 && b[0] >= 0.0 {
            let dt = t1 - t0;
            let hermite = |s: f64| {
                let (h00, h10, h01, h11) = (
                    2.0 * s.powi(3) - 3.0 * s * s + 1.0,
                    s.powi(3) - 2.0 * s * s + s,
                    -2.0 * s.powi(3) + 3.0 * s * s,
                    s.powi(3) - s * s,
                );
                h00 * a[0] + h10 * dt * a[2] + h01 * b[0] + h11 * dt * b[2]
            };
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if hermite(mid) < 0.0 { lo = mid } else { hi = mid }
            }
            crossings.push(t0 + dt * 0.5 * (lo + hi));
        }
    }
    assert_eq!(crossings.len(), periods + 1, "{crossings:?}");
    (crossings[periods] - crossings[0]) / periods as f64
}

#[test]
fn small_amplitude_period_converges_to_the_closed_form_at_order_two() {
    let p = CartesianPendulum { l: 0.8, ..CartesianPendulum::new() };
    let theta0 = 0.01;
    let linear = 2.0 * core::f64::consts::PI * (p.l / p.g).sqrt();
    let exact = exact_period(p.l, p.g, theta0);
    // The amplitude lengthens the period by θ₀²/16 = 6·10⁻⁶ relative, which the elliptic integral accounts for.
    assert!((exact / linear - 1.0 - theta0 * theta0 / 16.0).abs() < 1e-9);
    let steps = [0.04, 0.02, 0.01, 0.005];
    let periods: Vec<f64> = steps.iter().map(|&h| measured_period(&p, theta0, h, 20)).collect();
    let errors: Vec<f64> = periods.iter().map(|period| (period - exact).abs() / exact).collect();
    for ((h, e), period) in steps.iter().zip(&errors).zip(&periods) {
        println!(
            "h = {h}: period off the exact one by {e:.3e}, off 2π√(l/g) by {:.3e} (relative)",
            period / linear - 1.0
        );
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((1.95..2.05).contains(&order), "order {order:.3} from {errors:?}");
    }
    // The discrete period differs by C·(ωh)² with one constant C for every h (order 2 with no other term).
    let omega = 2.0 * core::f64::consts::PI / exact;
    let constants: Vec<f64> = steps.iter().zip(&errors).map(|(h, e)| e / (omega * h).powi(2)).collect();
    assert!((constants[3] / constants[2] - 1.0).abs() < 0.01, "{constants:?}");
    // Against the small-amplitude closed form 2π√(l/g) itself: at h = 5 ms within 2·10⁻⁵ relative, of which
    // θ₀²/16 = 6·10⁻⁶ is the amplitude's.
    assert!((periods[3] / linear - 1.0).abs() < 2e-5, "{}", periods[3] / linear - 1.0);
}

#[test]
fn polar_form_is_the_variational_integrator_of_the_angle_pendulum() {
    // With r − l = 0 the position step gives r̄ = l and the θ equation is the midpoint discrete Euler-Lagrange
    // equation of the angle pendulum: the same map as `Variational`, up to the Newton tolerance.
    let (m, l, g) = (1.3_f64, 0.7_f64, 9.81_f64);
    let polar = PolarPendulum { m, l, g };
    let angle = AnglePendulum { m, l, g };
    let (theta0, rate0, h) = (2.5, 0.4, 1e-3);
    let span = (0.0, 20.0);
    let x0 = PolarPendulum::state(Vector2::new(l, theta0), Vector2::new(0.0, rate0));
    let constrained = Rattle::new(h).integrate_free(&polar, span, x0).unwrap();
    let free = Variational::new(h)
        .integrate(&angle, span, AnglePendulum::state(Vector1::new(theta0), Vector1::new(rate0)), ZeroInput)
        .unwrap();
    assert_eq!(constrained.times, free.times);
    let mut diff = 0.0_f64;
    for (xc, xa) in constrained.states.iter().zip(&free.states) {
        assert!((xc[0] - l).abs() <= 2.0 * f64::EPSILON * l && xc[2].abs() < 1e-15, "{xc}");
        diff = diff.max((xc[1] - xa[0]).abs()).max((xc[3] - xa[1]).abs() / 10.0);
    }
    println!("polar RATTLE against Variational in θ over 20 000 steps: {diff:.1e}");
    assert!(diff < 1e-9, "{diff:e}");
}

#[test]
fn cartesian_form_agrees_with_the_angle_pendulum_at_order_two() {
    // In Cartesian coordinates the discrete map differs from the angle form's, but both are second order: their
    // difference at the end shrinks fourfold as h halves, and each against a tight reference in θ.
    let p = CartesianPendulum::new();
    let angle = AnglePendulum::new();
    let (theta0, rate0, span) = (1.5, 0.0, (0.0, 5.0));
    let reference = DormandPrince::with_tolerances(1e-13, 1e-13)
        .integrate_free(&angle, span, AnglePendulum::state(Vector1::new(theta0), Vector1::new(rate0)))
        .unwrap();
    let exact = *reference.final_state().unwrap();
    let want = cartesian(p.l, exact[0], exact[1]);
    let mut errors = Vec::new();
    for h in [4e-3, 2e-3, 1e-3] {
        let cart = Rattle::new(h).integrate_free(&p, span, cartesian(p.l, theta0, rate0)).unwrap();
        let variational = Variational::new(h)
            .integrate(&angle, span, AnglePendulum::state(Vector1::new(theta0), Vector1::new(rate0)), ZeroInput)
            .unwrap();
        let end = cart.final_state().unwrap();
        let in_angle = variational.final_state().unwrap();
        let error = (end - want).amax();
        let between = (end - cartesian(p.l, in_angle[0], in_angle[1])).amax();
        println!("h = {h}: Cartesian RATTLE off the reference by {error:.3e}, off Variational in θ by {between:.3e}");
        errors.push((error, between));
    }
    for pair in errors.windows(2) {
        for (a, b) in [(pair[0].0, pair[1].0), (pair[0].1, pair[1].1)] {
            let order = (a / b).log2();
            assert!((1.9..2.1).contains(&order), "order {order:.3} from {errors:?}");
        }
    }
    assert!(errors[2].0 < 1e-3);
}

/// The double pendulum's Cartesian state from its absolute angles and rates.
fn double_cartesian(p: &CartesianDoublePendulum, th: Vector2<f64>, rate: Vector2<f64>) -> SVector<f64, 8> {
    let (s1, c1) = th[0].sin_cos();
    let (s2, c2) = th[1].sin_cos();
    let q = Vector4::new(p.l1 * s1, -p.l1 * c1, p.l1 * s1 + p.l2 * s2, -p.l1 * c1 - p.l2 * c2);
    let qd = Vector4::new(
        p.l1 * c1 * rate[0],
        p.l1 * s1 * rate[0],
        p.l1 * c1 * rate[0] + p.l2 * c2 * rate[1],
        p.l1 * s1 * rate[0] + p.l2 * s2 * rate[1],
    );
    CartesianDoublePendulum::state(q, qd)
}

#[test]
fn cartesian_double_pendulum_keeps_its_rods_and_energy_and_follows_the_angle_form() {
    let p = CartesianDoublePendulum { m2: 0.5, l2: 0.7, ..CartesianDoublePendulum::new() };
    let x0 = double_cartesian(&p, Vector2::new(1.2, -0.6), Vector2::new(0.0, 1.0));
    let energy = |x: &SVector<f64, 8>| {
        let (q, qd) = CartesianDoublePendulum::split_state(x);
        p.total_energy(&q, &qd)
    };
    let e0 = energy(&x0);
    // 2·10⁴ steps: over 20 s the chaotic motion's energy error happens to peak late (1.9 times its first tenth's),
    // over 40 s the first tenth holds its peak as over longer runs.
    let run = Rattle::new(2e-3).integrate_free(&p, (0.0, 40.0), x0).unwrap();
    assert_eq!(run.stats.accepted_steps, 20_000);
    let rods = worst(&run.states, |x| {
        let first = x[0] * x[0] + x[1] * x[1] - p.l1 * p.l1;
        let second = (x[2] - x[0]).powi(2) + (x[3] - x[1]).powi(2) - p.l2 * p.l2;
        first.abs().max(second.abs())
    });
    let hidden = worst(&run.states, |x| {
        let first = x[0] * x[4] + x[1] * x[5];
        let second = (x[2] - x[0]) * (x[6] - x[4]) + (x[3] - x[1]) * (x[7] - x[5]);
        first.abs().max(second.abs())
    });
    let speed = worst(&run.states, |x| x.fixed_rows::<4>(4).amax());
    let errors: Vec<f64> = run.states.iter().map(|x| (energy(x) - e0).abs()).collect();
    let (early, late) = energy_error_ends(&errors);
    println!(
        "double pendulum: |φ| ≤ {rods:.1e}, |J q̇| ≤ {hidden:.1e}, energy error {early:.2e} early, {late:.2e} late"
    );
    assert!(rods <= 32.0 * f64::EPSILON * p.l1.max(p.l2).powi(2), "{rods:e}");
    assert!(hidden < 16.0 * f64::EPSILON * speed, "{hidden:e}");
    assert!(late < 2.0 * early && early < 1e-3 * e0.abs(), "{early:e} → {late:e}");

    // Over the first second (before chaos amplifies the differences) against the angle form by Dormand-Prince at
    // tight tolerances, at order 2.
    let angles = AngleDoublePendulum { m1: p.m1, m2: p.m2, l1: p.l1, l2: p.l2, g: p.g };
    let span = (0.0, 1.0);
    let reference = DormandPrince::with_tolerances(1e-13, 1e-13)
        .integrate_free(&angles, span, AngleDoublePendulum::state(Vector2::new(1.2, -0.6), Vector2::new(0.0, 1.0)))
        .unwrap();
    let r = reference.final_state().unwrap();
    let want = double_cartesian(&p, Vector2::new(r[0], r[1]), Vector2::new(r[2], r[3]));
    let errors: Vec<f64> = [4e-3, 2e-3, 1e-3]
        .iter()
        .map(|&h| (Rattle::new(h).integrate_free(&p, span, x0).unwrap().final_state().unwrap() - want).amax())
        .collect();
    println!("against the angle form at t = 1 s: {errors:?}");
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((1.9..2.1).contains(&order), "order {order:.3} from {errors:?}");
    }
}

#[test]
fn free_dumbbell_conserves_momenta_and_spins_uniformly() {
    let p = Dumbbell::new();
    let (m1, m2, d) = (p.m1, p.m2, p.d);
    // The centre of mass moves at (0.3, −0.2), the rod spins at ω = 4 rad/s about it, starting along the x axis.
    let (vc, omega) = (Vector2::new(0.3, -0.2), 4.0);
    let (r1, r2) = (-m2 / (m1 + m2) * d, m1 / (m1 + m2) * d);
    let x0 = Dumbbell::state(
        Vector4::new(r1, 0.0, r2, 0.0),
        Vector4::new(vc[0], vc[1] + omega * r1, vc[0], vc[1] + omega * r2),
    );
    let momentum = |x: &SVector<f64, 8>| Vector2::new(m1 * x[4] + m2 * x[6], m1 * x[5] + m2 * x[7]);
    let angular = |x: &SVector<f64, 8>| m1 * (x[0] * x[5] - x[1] * x[4]) + m2 * (x[2] * x[7] - x[3] * x[6]);
    let (p0, l0) = (momentum(&x0), angular(&x0));
    let h = 1e-3;
    let run = Rattle::new(h).integrate_free(&p, (0.0, 10.0), x0).unwrap();
    let dp = worst(&run.states, |x| (momentum(x) - p0).amax());
    let dl = worst(&run.states, |x| (angular(x) - l0).abs());
    println!("dumbbell over 10⁴ steps: momentum within {dp:.1e}, angular momentum within {dl:.1e}");
    assert!(dp < 1e-12 && dl < 1e-12, "{dp:e}, {dl:e}");
    // The rod turns at a constant rate and the centre of mass moves uniformly. In the relative coordinate the step
    // is v = ṙₖ + c·rₖ with |rₖ + h·v| = d, so the rod turns by exactly asin(ω h) per step, and the projection keeps
    // the speed ω d: the discrete rate is asin(ω h)/h = ω (1 + (ω h)²/6 + …).
    let angle = |x: &SVector<f64, 8>| (x[3] - x[1]).atan2(x[2] - x[0]);
    let mut turned = 0.0;
    let mut previous = angle(&x0);
    let mut worst_centre = 0.0_f64;
    let pi = core::f64::consts::PI;
    for (t, x) in run.iter() {
        let a = angle(x);
        turned += (a - previous + pi).rem_euclid(2.0 * pi) - pi;
        previous = a;
        let centre = (Vector2::new(x[0], x[1]) * m1 + Vector2::new(x[2], x[3]) * m2) / (m1 + m2);
        worst_centre = worst_centre.max((centre - vc * t).amax());
    }
    let rate = turned / 10.0;
    let discrete = (omega * h).asin() / h;
    println!("rotation rate {rate:.12} rad/s against asin(ωh)/h = {discrete:.12} (ω = {omega})");
    assert!(worst_centre < 1e-12, "{worst_centre:e}");
    assert!((rate - discrete).abs() < 1e-11, "{rate} against {discrete}");
}

#[test]
fn bead_on_a_spinning_wire_follows_the_closed_form() {
    // Along the wire the distance r obeys r̈ = ω² r, so from r₀ at rest relative to the wire
    // r(t) = r₀ cosh ωt, and the bead is at r(t)·(cos ωt, sin ωt).
    let bead = BeadOnSpinningWire::new();
    let (w, r0) = (bead.w, 0.3);
    let x0 = BeadOnSpinningWire::state(Vector2::new(r0, 0.0), Vector2::new(0.0, w * r0));
    let exact = |t: f64| {
        let r = r0 * (w * t).cosh();
        let rate = r0 * w * (w * t).sinh();
        let (s, c) = (w * t).sin_cos();
        Vector4::new(r * c, r * s, rate * c - r * w * s, rate * s + r * w * c)
    };
    let span = (0.0, 1.5);
    let mut errors = Vec::new();
    for h in [4e-3, 2e-3, 1e-3] {
        let run = Rattle::new(h).integrate_free(&bead, span, x0).unwrap();
        let mut on_wire = 0.0_f64;
        let mut hidden = 0.0_f64;
        for (t, x) in run.iter() {
            let (s, c) = (w * t).sin_cos();
            on_wire = on_wire.max((-x[0] * s + x[1] * c).abs() / x[0].hypot(x[1]));
            // d/dt(−x sin ωt + y cos ωt) = −ẋ sin ωt + ẏ cos ωt − ω (x cos ωt + y sin ωt).
            hidden = hidden.max((-x[2] * s + x[3] * c - w * (x[0] * c + x[1] * s)).abs() / x.fixed_rows::<2>(2).norm());
        }
        let error = (run.final_state().unwrap() - exact(span.1)).amax() / exact(span.1).amax();
        println!(
            "h = {h}: relative error at 1.5 s {error:.3e}; on the wire to {on_wire:.1e}, J q̇ + ∂φ/∂t to {hidden:.1e}"
        );
        assert!(on_wire < 1e-14 && hidden < 1e-14, "{on_wire:e}, {hidden:e}");
        errors.push(error);
    }
    for pair in errors.windows(2) {
        let order = (pair[0] / pair[1]).log2();
        assert!((1.9..2.1).contains(&order), "order {order:.3} from {errors:?}");
    }
}

#[test]
fn canonical_force_is_the_gradient_of_the_generated_lagrangian() {
    // ∂L/∂q − ∂R/∂q̇ by central differences of the generated energies, an oracle that never uses C or g.
    let linkage = FourBar { damping: 0.7, ..FourBar::new() };
    let (q, qd) = (Vector3::new(0.4, -0.3, 1.1), Vector3::new(1.5, -0.8, 2.0));
    let lagrangian = |q: &Vector3<f64>, qd: &Vector3<f64>| linkage.kinetic_energy(q, qd) - linkage.potential_energy(q);
    let mut want = Vector3::zeros();
    let delta = 1e-5;
    for i in 0..3 {
        let mut e = Vector3::zeros();
        e[i] = delta;
        let dl = (lagrangian(&(q + e), &qd) - lagrangian(&(q - e), &qd)) / (2.0 * delta);
        let dr =
            (linkage.dissipation_function(&q, &(qd + e)) - linkage.dissipation_function(&q, &(qd - e))) / (2.0 * delta);
        want[i] = dl - dr;
    }
    let got = canonical_force(&linkage, 0.0, &q, &qd, &Vector3::zeros());
    assert!((got - want).amax() < 1e-8 * want.amax(), "{got} against {want}");
    // The generalized force enters as Q = u for a declaration without inputs.
    let u = Vector3::new(0.5, -1.0, 2.0);
    assert!((canonical_force(&linkage, 0.0, &q, &qd, &u) - got - u).amax() < 1e-14);
}

#[test]
fn four_bar_keeps_its_loop_closed_and_its_energy_bounded_or_decaying() {
    // A linkage whose mass matrix depends on the angles: the canonical force's ∂T/∂q = Cᵀq̇ matters for the motion.
    let linkage = FourBar::new();
    let guess = Vector3::new(1.0, 0.5, 1.6);
    let q0 = linkage.project_position(0.0, &guess).unwrap();
    let qd0 = linkage.project_velocity(0.0, &q0, &Vector3::new(2.0, 0.0, 0.0)).unwrap();
    let x0 = FourBar::state(q0, qd0);
    let energy = |sys: &FourBar, x: &SVector<f64, 6>| {
        let (q, qd) = FourBar::split_state(x);
        sys.total_energy(&q, &qd)
    };
    let e0 = energy(&linkage, &x0);
    let closure = |x: &SVector<f64, 6>| {
        let (a, b, c, d) = (linkage.a, linkage.b, linkage.c, linkage.d);
        let ex = a * x[0].cos() + b * x[1].cos() - c * x[2].cos() - d;
        let ey = a * x[0].sin() + b * x[1].sin() - c * x[2].sin();
        ex.abs().max(ey.abs())
    };
    let run = Rattle::new(2e-3).integrate_free(&linkage, (0.0, 20.0), x0).unwrap();
    let gap = worst(&run.states, closure);
    // The crank turns round and round, so the angles grow, and with them the rounding error of cos θ and sin θ:
    // round-off is ε·(a|θ₁| + b|θ₂| + c|θ₃|).
    let rounding = worst(&run.states, |x| {
        f64::EPSILON * (linkage.a * x[0].abs() + linkage.b * x[1].abs() + linkage.c * x[2].abs() + linkage.d)
    });
    let errors: Vec<f64> = run.states.iter().map(|x| (energy(&linkage, x) - e0).abs()).collect();
    let (early, late) = energy_error_ends(&errors);
    println!(
        "four-bar over 10⁴ steps: loop closed to {gap:.1e} (round-off {rounding:.1e}), energy error {early:.2e} early, {late:.2e} late"
    );
    assert!(gap < 8.0 * rounding, "{gap:e} against round-off {rounding:e}");
    assert!(late < 2.0 * early && early < 1e-4 * e0.abs().max(1.0), "{early:e} → {late:e}");

    // With the damper the energy decays by exactly the dissipated power's integral, ∫ c θ̇₁² dt, to O(h²).
    let damped = FourBar { damping: 0.5, ..FourBar::new() };
    let run = Rattle::new(1e-3).integrate_free(&damped, (0.0, 5.0), x0).unwrap();
    let mut dissipated = 0.0;
    for k in 0..run.len() - 1 {
        let (a, b) = (run.states[k][3], run.states[k + 1][3]);
        dissipated += damped.damping * 0.5 * (a * a + b * b) * (run.times[k + 1] - run.times[k]);
    }
    let lost = e0 - energy(&damped, run.final_state().unwrap());
    println!("damped four-bar: energy lost {lost:.6} against ∫ c θ̇₁² dt = {dissipated:.6}");
    assert!(lost > 0.1 && (lost - dissipated).abs() < 1e-4 * lost, "{lost} against {dissipated}");
}

#[test]
fn newton_failures_and_bad_input_are_errors_with_data() {
    let p = CartesianPendulum::new();
    let x0 = cartesian(p.l, 2.5, 0.0);
    // One Newton correction per step cannot solve the position step of a large step to the tolerance.
    let strict =
        Rattle { newton: NewtonOptions { max_iterations: 1, ..NewtonOptions::default() }, ..Rattle::new(0.05) };
    let failure = strict.integrate_free(&p, (0.0, 1.0), x0).unwrap_err();
    match failure.error {
        IntegrationError::NewtonNotConverged { t, iterations, residual } => {
            assert_eq!(Some(&t), failure.partial.times.last(), "the failure is at the start of the failed step");
            assert_eq!(iterations, 1);
            assert!(residual > 0.0 && residual.is_finite(), "{residual}");
        }
        ref other => panic!("expected NewtonNotConverged, got {other:?}"),
    }
    assert_eq!(failure.partial.stats.accepted_steps + 1, failure.partial.len());

    // A dumbbell spinning at ω turns by asin(ω h) in a step: for ω h > 1 no position satisfies the constraint, and
    // Newton's method fails at the first step instead of returning a step off the rod.
    let dumbbell = Dumbbell { m1: 1.0_f64, m2: 1.0, d: 1.0 };
    let spinning = Dumbbell::state(Vector4::new(-0.5, 0.0, 0.5, 0.0), Vector4::new(0.0, -2.0, 0.0, 2.0));
    // The masses are 0.5 from the centre at speed 2: ω = 4 rad/s, so h = 0.3 makes ω h = 1.2.
    let failure = Rattle::new(0.3).integrate_free(&dumbbell, (0.0, 3.0), spinning).unwrap_err();
    match failure.error {
        IntegrationError::NewtonNotConverged { t, residual, .. } => {
            assert!(t == 0.0 && residual > 0.0, "{t}, {residual}")
        }
        IntegrationError::SingularNewtonMatrix { t, .. } => assert_eq!(t, 0.0),
        ref other => panic!("expected a Newton failure, got {other:?}"),
    }
    assert_eq!(failure.partial.len(), 1);
    // Below ω h = 1 the same step is solved, and turns the rod by asin(ω h) = asin(0.8).
    let run = Rattle::new(0.2).integrate_free(&dumbbell, (0.0, 0.2), spinning).unwrap();
    let x = run.final_state().unwrap();
    let turned = (x[3] - x[1]).atan2(x[2] - x[0]);
    assert!((turned - 0.8_f64.asin()).abs() < 1e-13, "{turned}");

    // A state off the circle, velocities across the rod, a bad step and Pfaffian constraints are rejected before
    // any step.
    let off = CartesianPendulum::state(Vector2::new(0.0, -1.1), Vector2::zeros());
    let across = CartesianPendulum::state(Vector2::new(0.0, -1.0), Vector2::new(0.0, 0.5));
    let pfaffian = PfaffianPendulum::new();
    let rejected = [
        Rattle::new(1e-3).integrate_free(&p, (0.0, 1.0), off).unwrap_err(),
        Rattle::new(1e-3).integrate_free(&p, (0.0, 1.0), across).unwrap_err(),
        Rattle::new(-1e-3).integrate_free(&p, (0.0, 1.0), x0).unwrap_err(),
        Rattle::new(f64::NAN).integrate_free(&p, (0.0, 1.0), x0).unwrap_err(),
    ];
    let pfaffian_failure = Rattle::new(1e-3)
        .integrate_free(&pfaffian, (0.0, 1.0), PfaffianPendulum::state(Vector2::new(0.0, -1.0), Vector2::zeros()))
        .unwrap_err();
    for failure in
        rejected.iter().map(|f| (&f.error, &f.partial)).chain([(&pfaffian_failure.error, &pfaffian_failure.partial)])
    {
        assert!(matches!(failure.0, IntegrationError::InvalidArgument { .. }), "{:?}", failure.0);
        assert!(failure.1.is_empty() && failure.1.stats == Stats::default());
    }
    // A state off by rounding errors only is accepted and projected: the first point is on the circle.
    let run = Rattle::new(1e-3).integrate_free(&p, (0.0, 0.01), cartesian(p.l, 0.3, 1.0)).unwrap();
    let first = run.states[0];
    assert!((first[0] * first[0] + first[1] * first[1] - 1.0).abs() < 4.0 * f64::EPSILON);
    // A reversed span steps backwards and returns close to the start (the method is symmetric).
    let forth = Rattle::new(1e-3).integrate_free(&p, (0.0, 1.0), x0).unwrap();
    let back = Rattle::new(1e-3).integrate_free(&p, (1.0, 0.0), *forth.final_state().unwrap()).unwrap();
    assert!((back.final_state().unwrap() - forth.states[0]).amax() < 1e-10);
}
