//! The Euler-Lagrange residual by finite differences of hand-written Lagrangians, along simulated trajectories.
//!
//! The oracle knows only the numeric value of L = T − V (written below from the Cartesian positions of the
//! masses, sharing no code with the compiler) and of R. At states of a trajectory driven by a random constant τ,
//! it forms d/dt(∂L/∂q̇) − ∂L/∂q + ∂R/∂q̇ − τ by central differences, with q̈ from the generated forward dynamics,
//! and requires it to vanish. That checks M, C, g and the solve together, including terms a closed form might miss.
//!
//! Tolerance: ∂/∂q̇ of a Lagrangian quadratic in q̇ is exact under a central difference, so its step is large
//! (δ_v = 1e-2) and its error is rounding, about ε·|L|/δ_v ≈ 1e-13. ∂/∂q uses δ_q = 1e-5: truncation
//! δ_q²·|L‴| ≈ 1e-10 and rounding ε·|L|/δ_q ≈ 1e-10. The total derivative along (q̇, q̈) uses h = 1e-4: truncation
//! h²·|d³p/dt³| ≈ 1e-8 and rounding 1e-13/h ≈ 1e-9. The residual must be below 1e-6 relative to the size of the
//! terms it balances, a margin of about 100 over these estimates, while an error in any derived term is O(1).

use crate::common;

use common::Rng;
use common::systems::DoublePendulumRelative;
use lagrange::prelude::*;
use nalgebra::SVector;

lagrangian! {
    /// A spring pendulum: a mass on a spring of rest length `r0` swinging in the plane, in polar coordinates.
    pub struct SpringPendulum {
        coordinates: [r, phi],
        parameters: [m = 0.8, k = 25.0, r0 = 1.0, g = 9.81],
        let x = r * sin(phi);
        let y = -r * cos(phi);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: k / 2.0 * (r - r0).powi(2) + m * g * y,
    }
}

lagrangian! {
    /// A bead on a hoop of radius `rh` spinning at the constant rate `w` about its vertical diameter.
    pub struct BeadOnHoop {
        coordinates: [theta],
        parameters: [m = 0.5, rh = 0.7, w = 6.0, g = 9.81],
        kinetic: m / 2.0 * rh.powi(2) * (dot(theta).powi(2) + w.powi(2) * sin(theta).powi(2)),
        potential: -m * g * rh * cos(theta),
    }
}

lagrangian! {
    /// A particle in a plane rotating at the rate `w`, in the rotating frame: Coriolis and centrifugal forces.
    pub struct RotatingFrame {
        coordinates: [x, y],
        parameters: [m = 1.2, w = 0.8, k = 2.0],
        kinetic: m / 2.0 * ((dot(x) - w * y).powi(2) + (dot(y) + w * x).powi(2)),
        potential: k / 2.0 * (x.powi(2) + y.powi(2)),
    }
}

/// Central differences of a scalar function along each coordinate.
fn gradient<const N: usize>(f: &dyn Fn(&SVector<f64, N>) -> f64, x: &SVector<f64, N>, step: f64) -> SVector<f64, N> {
    SVector::from_fn(|i, _| {
        let mut plus = *x;
        let mut minus = *x;
        plus[i] += step;
        minus[i] -= step;
        (f(&plus) - f(&minus)) / (2.0 * step)
    })
}

/// The Euler-Lagrange residual at (q, q̇) under τ, relative to the size of the balanced terms.
fn residual<S: Lagrangian<N, Scalar = f64>, const N: usize>(
    system: &S,
    lagrangian: &dyn Fn(&SVector<f64, N>, &SVector<f64, N>) -> f64,
    rayleigh: &dyn Fn(&SVector<f64, N>) -> f64,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> f64 {
    let qdd = system.forward_dynamics(q, qd, tau).expect("M is positive definite along the trajectory");
    let momentum = |q: &SVector<f64, N>, qd: &SVector<f64, N>| gradient(&|v| lagrangian(q, v), qd, 1e-2);
    let h = 1e-4;
    let transport = (momentum(&(q + qd * h), &(qd + qdd * h)) - momentum(&(q - qd * h), &(qd - qdd * h))) / (2.0 * h);
    let force = gradient(&|x| lagrangian(x, qd), q, 1e-5);
    let damping = gradient(rayleigh, qd, 1e-2);
    let r = transport - force + damping - tau;
    let scale = transport.amax().max(force.amax()).max(tau.amax()).max(1.0);
    r.amax() / scale
}

/// Checks the residual at every state of a trajectory under a random constant input.
fn along_trajectory<S, const N: usize, const NX: usize>(
    name: &str,
    system: &S,
    lagrangian: &dyn Fn(&SVector<f64, N>, &SVector<f64, N>) -> f64,
    rayleigh: &dyn Fn(&SVector<f64, N>) -> f64,
    center: SVector<f64, NX>,
    seed: u64,
) where
    S: Lagrangian<N, Scalar = f64> + FirstOrderSystem<NX, N, Scalar = f64>,
{
    let mut rng = Rng::new(seed);
    for _ in 0..4 {
        let tau = rng.vector::<N>(-0.5, 0.5);
        let x0 = center + rng.vector::<NX>(-1.0, 1.0) * 0.8;
        let trajectory = DormandPrince::with_tolerances(1e-8, 1e-8)
            .integrate(system, (0.0, 2.0), x0, move |_t: f64, _x: &SVector<f64, NX>| tau)
            .expect("the trajectory integrates");
        assert!(trajectory.len() > 10, "{name}: too few states");
        for x in &trajectory.states {
            let q = SVector::<f64, N>::from_fn(|i, _| x[i]);
            let qd = SVector::<f64, N>::from_fn(|i, _| x[N + i]);
            let r = residual(system, lagrangian, rayleigh, &q, &qd, &tau);
            assert!(r < 1e-6, "{name}: Euler-Lagrange residual {r:e} at q = {q:?}, q̇ = {qd:?}");
        }
    }
}

#[test]
fn double_pendulum() {
    let s = DoublePendulumRelative { m1: 1.3, m2: 0.7, l1: 1.1, l2: 0.9, g: 9.81, b: 0.05 };
    let lagrangian = move |q: &SVector<f64, 2>, qd: &SVector<f64, 2>| {
        // Positions of the two masses and their velocities by the chain rule, written out by hand.
        let (a, b) = (q[0], q[0] + q[1]);
        let (ad, bd) = (qd[0], qd[0] + qd[1]);
        let (v1x, v1y) = (s.l1 * a.cos() * ad, s.l1 * a.sin() * ad);
        let (v2x, v2y) = (v1x + s.l2 * b.cos() * bd, v1y + s.l2 * b.sin() * bd);
        let t = 0.5 * s.m1 * (v1x * v1x + v1y * v1y) + 0.5 * s.m2 * (v2x * v2x + v2y * v2y);
        let (y1, y2) = (-s.l1 * a.cos(), -s.l1 * a.cos() - s.l2 * b.cos());
        t - s.g * (s.m1 * y1 + s.m2 * y2)
    };
    let rayleigh = |qd: &SVector<f64, 2>| 0.025 * qd.norm_squared();
    along_trajectory("double pendulum", &s, &lagrangian, &rayleigh, SVector::zeros(), 11);
}

#[test]
fn spring_pendulum() {
    let s = SpringPendulum::new();
    let lagrangian = move |q: &SVector<f64, 2>, qd: &SVector<f64, 2>| {
        let (r, phi, rd, phid) = (q[0], q[1], qd[0], qd[1]);
        // In polar coordinates the squared speed is ṙ² + r²φ̇².
        let t = 0.5 * s.m * (rd * rd + r * r * phid * phid);
        t - (0.5 * s.k * (r - s.r0).powi(2) - s.m * s.g * r * phi.cos())
    };
    along_trajectory("spring pendulum", &s, &lagrangian, &|_| 0.0, SVector::from([1.0, 0.0, 0.0, 0.0]), 12);
}

#[test]
fn bead_on_a_rotating_hoop() {
    // T has a part of degree 0 in θ̇ (the centrifugal potential); the residual checks how it enters g.
    let s = BeadOnHoop::new();
    let lagrangian = move |q: &SVector<f64, 1>, qd: &SVector<f64, 1>| {
        let (th, thd) = (q[0], qd[0]);
        // The bead's velocity has a tangential part R θ̇ and an azimuthal part R Ω sin θ.
        let t = 0.5 * s.m * (s.rh * thd).powi(2) + 0.5 * s.m * (s.rh * s.w * th.sin()).powi(2);
        t + s.m * s.g * s.rh * th.cos()
    };
    along_trajectory("bead on a hoop", &s, &lagrangian, &|_| 0.0, SVector::zeros(), 13);
}

#[test]
fn particle_in_a_rotating_frame() {
    // T has a part of degree 1 in q̇ (the Coriolis force) and of degree 0 (the centrifugal force).
    let s = RotatingFrame::new();
    let lagrangian = move |q: &SVector<f64, 2>, qd: &SVector<f64, 2>| {
        // The inertial velocity is the relative velocity plus ω × r.
        let (vx, vy) = (qd[0] - s.w * q[1], qd[1] + s.w * q[0]);
        0.5 * s.m * (vx * vx + vy * vy) - 0.5 * s.k * q.norm_squared()
    };
    along_trajectory("rotating frame", &s, &lagrangian, &|_| 0.0, SVector::zeros(), 14);
}
