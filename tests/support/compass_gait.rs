//! The compass-gait walker of Goswami, Thuilot and Espiau (1996), shared by `tests/hybrid/hybrid_compass_gait.rs` and
//! `examples/compass_gait.rs`: the stance phase, the heel strike derived from the free-hip model, the return map
//! and Newton's method on it.
//!
//! Conventions (the paper's): both angles are measured counterclockwise from the upward vertical to the leg's
//! foot-to-hip direction, the walker walks towards +x, the slope falls towards +x, and `th_s` is the stance leg.

use lagrange::controller::ZeroInput;
use lagrange::error::DynamicsError;
use lagrange::hybrid::{HybridSystem, ResetMap, Transition};
use lagrange::hybrid::{HybridTrajectory, impact_velocity};
use lagrange::integrate::Event;
use lagrange::nalgebra::{Matrix3, SVector, Vector2, Vector3, Vector4};
use lagrange::prelude::*;

lagrangian! {
    /// The stance phase: stance leg `th_s` pinned at its foot, swing leg `th_ns` hanging from the hip.
    pub(crate) struct CompassGait {
        coordinates: [th_ns, th_s],
        parameters: [m = 5.0, mh = 10.0, a = 0.5, b = 0.5, gamma = 0.05235987755982988, g = 9.81],
        let l = a + b;
        let hx = -l * sin(th_s);
        let hy = l * cos(th_s);
        let sx = -a * sin(th_s);
        let sy = a * cos(th_s);
        let wx = hx + b * sin(th_ns);
        let wy = hy - b * cos(th_ns);
        let fx = hx + l * sin(th_ns);
        let fy = hy - l * cos(th_ns);
        kinetic: m / 2.0 * (dot(sx).powi(2) + dot(sy).powi(2)) + mh / 2.0 * (dot(hx).powi(2) + dot(hy).powi(2))
            + m / 2.0 * (dot(wx).powi(2) + dot(wy).powi(2)),
        potential: g * (m * sy + mh * hy + m * wy),
        // The swing foot's height above the slope y = −x tan γ, measured along its normal.
        contacts: [fy * cos(gamma) + fx * sin(gamma)],
    }
}

lagrangian! {
    /// The walker in the air for the impact: the hip free at (`xh`, `yh`), legs `th1` (stance) and `th2` (swing).
    pub(crate) struct FreeWalker {
        coordinates: [xh, yh, th1, th2],
        parameters: [m = 5.0, mh = 10.0, a = 0.5, b = 0.5, g = 9.81],
        let l = a + b;
        let x1 = xh + b * sin(th1);
        let y1 = yh - b * cos(th1);
        let x2 = xh + b * sin(th2);
        let y2 = yh - b * cos(th2);
        kinetic: mh / 2.0 * (dot(xh).powi(2) + dot(yh).powi(2))
            + m / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2) + dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (mh * yh + m * (y1 + y2)),
        // The swing foot's position: a plastic impact without slip stops both its components.
        contacts: [xh + l * sin(th2), yh - l * cos(th2)],
    }
}

/// The paper's slope, 3°.
pub(crate) const GAMMA: f64 = 3.0 * std::f64::consts::PI / 180.0;

/// Heel strike: the plastic impact of the swing foot, derived on [`FreeWalker`], then the legs swap roles.
pub(crate) struct HeelStrike {
    /// The free-hip model whose mass matrix gives the impact.
    pub(crate) free: FreeWalker,
}

/// The heel strike seen by the free-hip model: its coordinates and its velocities just before and after.
#[derive(Clone, Copy, Debug)]
pub(crate) struct FreeImpact {
    /// The coordinates (x_h, y_h, θ₁, θ₂), the stance foot at the origin.
    pub(crate) q: Vector4<f64>,
    /// The velocities just before the impact.
    pub(crate) before: Vector4<f64>,
    /// The velocities just after it.
    pub(crate) after: Vector4<f64>,
}

impl HeelStrike {
    /// The free walker's velocities just before and after the impact at the stance state `x`, and its coordinates.
    pub(crate) fn impact(&self, x: &Vector4<f64>) -> Result<FreeImpact, DynamicsError> {
        let (th_ns, th_s, w_ns, w_s) = (x[0], x[1], x[2], x[3]);
        let l = self.free.a + self.free.b;
        // The stance foot at the origin: the hip at l (−sin θ_s, cos θ_s), moving with the stance leg.
        let q = Vector4::new(-l * th_s.sin(), l * th_s.cos(), th_s, th_ns);
        let before = Vector4::new(-l * th_s.cos() * w_s, -l * th_s.sin() * w_s, w_s, w_ns);
        let after = impact_velocity(&self.free, &self.free, 0.0, &q, &before)?.qd;
        Ok(FreeImpact { q, before, after })
    }
}

impl ResetMap<f64, 4> for HeelStrike {
    fn reset(&self, _t: f64, x: &Vector4<f64>) -> Result<Vector4<f64>, DynamicsError> {
        let after = self.impact(x)?.after;
        // The old swing leg (th2) is the new stance leg; the old stance leg (th1) swings.
        Ok(Vector4::new(x[1], x[0], after[2], after[3]))
    }
}

/// The heel-strike guard: θ_ns + θ_s + 2γ falling through zero with the swing leg in front (θ_ns > θ_s), the
/// inter-leg condition of the swing foot on the slope. Behind the stance leg the guard is held at 1: the other
/// zeros of the foot's height there (its start on the ground, its scuffing before mid-stance) are ignored, and the
/// legs pass each other with the sum above −2γ, so the switch of branches is no crossing.
pub(crate) fn heel_strike_guard<'a>(gamma: f64) -> Event<'a, f64, 4> {
    Event::new(move |_t, x: &SVector<f64, 4>| if x[0] > x[1] { x[0] + x[1] + 2.0 * gamma } else { 1.0 })
        .falling()
        .named("heel strike")
}

/// The modes of one step: walking, and halted after the first heel strike (so the return map is one jump).
#[derive(Clone, Copy, Debug)]
pub(crate) enum Phase {
    Stance(CompassGait),
    Halted,
}

impl FirstOrderSystem<4, 2> for Phase {
    type Scalar = f64;
    const STATES: [&'static str; 4] = <CompassGait as FirstOrderSystem<4, 2>>::STATES;
    const INPUTS: [&'static str; 2] = <CompassGait as FirstOrderSystem<4, 2>>::INPUTS;

    fn rhs(&self, t: f64, x: &Vector4<f64>, u: &Vector2<f64>) -> Result<Vector4<f64>, DynamicsError> {
        match self {
            Self::Stance(walker) => walker.rhs(t, x, u),
            Self::Halted => Ok(Vector4::zeros()),
        }
    }
}

pub(crate) fn tight() -> DormandPrince<f64> {
    DormandPrince::with_tolerances(1e-13, 1e-13)
}

/// The state just after heel strike from the reduced coordinates z = (θ_s, θ̇_ns, θ̇_s): θ_ns = −2γ − θ_s.
pub(crate) fn on_guard(z: &Vector3<f64>) -> Vector4<f64> {
    Vector4::new(-2.0 * GAMMA - z[0], z[0], z[1], z[2])
}

/// One step from the stance state `x`: its arc and the heel strike that ends it (then the halted mode).
///
/// # Errors
/// When the integration fails or no heel strike comes within 3 s (the walker fell).
pub(crate) fn one_step(walker: &CompassGait, x: &Vector4<f64>) -> Result<HybridTrajectory<f64, 4>, String> {
    let strike = HeelStrike { free: free_walker(walker) };
    let step = HybridSystem::new([Phase::Stance(*walker), Phase::Halted]).transition(Transition::new(
        0,
        1,
        heel_strike_guard(GAMMA),
        strike,
    ));
    let solution = step.integrate(&tight(), (0.0, 3.0), 0, *x, ZeroInput).map_err(|e| e.to_string())?;
    if solution.jumps.is_empty() {
        return Err(format!("no heel strike within 3 s from {x}: the walker fell"));
    }
    Ok(solution)
}

/// The Poincaré return map: from just after one heel strike to just after the next, with the step's duration.
///
/// # Errors
/// As [`one_step`].
pub(crate) fn return_map(walker: &CompassGait, z: &Vector3<f64>) -> Result<(Vector3<f64>, f64), String> {
    let jump = &one_step(walker, &on_guard(z))?.jumps[0];
    Ok((Vector3::new(jump.after[1], jump.after[2], jump.after[3]), jump.t))
}

/// The free-hip model with the walker's parameters.
pub(crate) fn free_walker(w: &CompassGait) -> FreeWalker {
    FreeWalker { m: w.m, mh: w.mh, a: w.a, b: w.b, g: w.g }
}

/// The Jacobian of the return map by central differences, steps of 1e-6.
///
/// # Errors
/// As [`one_step`].
pub(crate) fn return_jacobian(walker: &CompassGait, z: &Vector3<f64>) -> Result<Matrix3<f64>, String> {
    let h = 1e-6;
    let mut jac = Matrix3::zeros();
    for k in 0..3 {
        let mut dz = Vector3::zeros();
        dz[k] = h;
        let (plus, minus) = (return_map(walker, &(z + dz))?.0, return_map(walker, &(z - dz))?.0);
        jac.set_column(k, &((plus - minus) / (2.0 * h)));
    }
    Ok(jac)
}

/// Newton's method on P(z) − z = 0 from `z`, to a residual below 1e-11 (rad, rad/s); the fixed point and its
/// residual.
///
/// # Errors
/// As [`one_step`], a singular Newton matrix, or no convergence in 20 iterations.
pub(crate) fn periodic_gait(walker: &CompassGait, mut z: Vector3<f64>) -> Result<(Vector3<f64>, f64), String> {
    for _ in 0..20 {
        let residual = return_map(walker, &z)?.0 - z;
        if residual.amax() < 1e-11 {
            return Ok((z, residual.amax()));
        }
        let jac = return_jacobian(walker, &z)? - Matrix3::identity();
        z -= jac.lu().solve(&residual).ok_or("the Newton matrix P′ − I is singular")?;
    }
    Err(format!("Newton's method did not converge, the last iterate {z}"))
}

/// The fixed point just after heel strike quoted for this walker and slope in the compass-gait literature
/// (Goswami, Thuilot and Espiau, IJRR 17, 1998; Goswami, Espiau and Keramane, Autonomous Robots 4, 1997; cited
/// from memory, not re-read here): (θ_ns, θ_s, θ̇_ns, θ̇_s) = (−0.3234, 0.2187, −0.3772, −1.0918), 4 digits. Our
/// gait matches all four to their rounding with g = 9.8 m/s², which suggests the value of g used there.
pub(crate) const PUBLISHED: [f64; 4] = [-0.3234, 0.2187, -0.3772, -1.0918];
