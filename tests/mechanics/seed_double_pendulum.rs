//! The textbook's hand-written double pendulum (`double_pendulum_rhs` in ../shared/seed, chapter 7), verified
//! independently before it is used as a reference.
//!
//! Findings, each asserted below:
//! 1. Although the chapter's text measures θ2 relative to link 1, its code uses absolute angles: the mass matrix
//!    `M12 = m2 L1 L2 cos(θ2 − θ1)` is that of the absolute-angle formulation.
//! 2. Its Coriolis terms have the wrong sign: `rhs1 = −m2 L1 L2 ω2² sin(θ2 − θ1) − …` should be
//!    `+m2 L1 L2 ω2² sin(θ2 − θ1) − …`, and likewise for `rhs2`. Energy is then not conserved: from the textbook's
//!    initial state the seed's energy drifts by order one within 5 s, while the corrected function conserves it to
//!    the integrator's tolerance.
//! 3. With the two signs corrected, it agrees with the generated absolute-angle system to 1e-12.

use lagrange::error::DynamicsError;
use lagrange::prelude::*;
use nalgebra::{Matrix2, SVector, Vector2, Vector4};

lagrangian! {
    /// The double pendulum with absolute angles, as the seed's code (not its text) uses.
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

/// The seed's `double_pendulum_rhs`, transcribed line by line, with `coriolis_sign = -1.0` as printed and `+1.0`
/// corrected. The state is the seed's `[θ1, ω1, θ2, ω2]`.
fn seed_rhs(y: &Vector4<f64>, (m1, m2, l1, l2, g): (f64, f64, f64, f64, f64), coriolis_sign: f64) -> Vector4<f64> {
    let (th1, w1, th2, w2) = (y[0], y[1], y[2], y[3]);
    let d = th2 - th1;
    let (cos_d, sin_d) = (d.cos(), d.sin());
    let m11 = (m1 + m2) * l1.powi(2);
    let m12 = m2 * l1 * l2 * cos_d;
    let m22 = m2 * l2.powi(2);
    let rhs1 = coriolis_sign * m2 * l1 * l2 * w2.powi(2) * sin_d - (m1 + m2) * g * l1 * th1.sin();
    let rhs2 = -coriolis_sign * m2 * l1 * l2 * w1.powi(2) * sin_d - m2 * g * l2 * th2.sin();
    let alpha = Matrix2::new(m11, m12, m12, m22).lu().solve(&Vector2::new(rhs1, rhs2)).expect("M is regular");
    Vector4::new(w1, alpha[0], w2, alpha[1])
}

/// The seed's system as a first-order system in its own state ordering.
struct Seed {
    coriolis_sign: f64,
}

impl FirstOrderSystem<4, 0> for Seed {
    type Scalar = f64;
    const STATES: [&'static str; 4] = ["theta1", "omega1", "theta2", "omega2"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector4<f64>, _u: &SVector<f64, 0>) -> Result<Vector4<f64>, DynamicsError> {
        Ok(seed_rhs(x, (1.0, 1.0, 1.0, 1.0, 9.81), self.coriolis_sign))
    }
}

/// Total energy of the absolute-angle double pendulum with unit masses and lengths, in the seed's ordering.
fn energy(y: &Vector4<f64>) -> f64 {
    let system = DoublePendulumAbsolute::new();
    system.total_energy(&Vector2::new(y[0], y[2]), &Vector2::new(y[1], y[3]))
}

#[test]
fn the_seed_uses_absolute_angles_and_its_corrected_form_matches_ours() {
    let system = DoublePendulumAbsolute::new();
    let params = (system.m1, system.m2, system.l1, system.l2, system.g);
    for (i, y) in [[3.0, 0.0, 0.5, 0.0], [0.3, -1.2, 2.0, 0.7], [-1.0, 2.5, 0.1, -3.0]].iter().enumerate() {
        let y = Vector4::from(*y);
        let ours =
            system.forward_dynamics(&Vector2::new(y[0], y[2]), &Vector2::new(y[1], y[3]), &Vector2::zeros()).unwrap();
        let corrected = seed_rhs(&y, params, 1.0);
        assert!((corrected[1] - ours[0]).abs() < 1e-12 && (corrected[3] - ours[1]).abs() < 1e-12, "state {i}");
        let as_printed = seed_rhs(&y, params, -1.0);
        if y[1] != 0.0 || y[3] != 0.0 {
            assert!((as_printed[1] - ours[0]).abs() > 1e-3, "the printed signs differ from the physics at state {i}");
        }
    }
}

#[test]
fn the_printed_seed_does_not_conserve_energy_and_the_corrected_one_does() {
    let y0 = Vector4::new(3.0, 0.0, 0.5, 0.0);
    let drift = |coriolis_sign: f64| {
        let run = DormandPrince::with_tolerances(1e-10, 1e-10)
            .integrate_free(&Seed { coriolis_sign }, (0.0, 5.0), y0)
            .unwrap();
        run.states.iter().map(|y| (energy(y) - energy(&y0)).abs()).fold(0.0, f64::max) / energy(&y0).abs()
    };
    let (printed, corrected) = (drift(-1.0), drift(1.0));
    assert!(printed > 0.1, "the seed as printed drifts by {printed:e}");
    assert!(corrected < 1e-8, "the corrected seed drifts by {corrected:e}");
}
