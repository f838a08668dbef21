//! A quadrotor in 3D, its thrust and three body torques as inputs, declared twice: in z-y-x Euler angles and in
//! unit quaternions. Both are linearised at hover, balanced by one LQR designed on the Euler-angle model, and flown
//! through the same step (1 m forward, 0.5 m right, 0.3 m up, 0.4 rad of yaw); the two forms agree to integration
//! tolerance because they are one physical system in two sets of coordinates.
//!
//! The quaternion form is written with nothing added: its mass matrix is singular along q̇ ∥ q (½ ωᵀ I ω gives
//! the quaternion's norm no inertia), and the constrained solve is still unique, because the constraint |q|² = 1
//! fixes exactly that direction (the runtime's `saddle_point_solve` says how).
//!
//! Run with `cargo run --release --example quadrotor`.

use lagrange::constrained::Constrained;
use lagrange::controller::ConstantInput;
use lagrange::linearize::Linearize;
use lagrange::linearize::{discrete_lqr, discretize, eigenvalues};
use lagrange::prelude::*;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector4};

lagrangian! {
    /// The quadrotor in z-y-x angles (yaw, pitch, roll); power F·ṗ + τ·ω with the thrust along the body z axis.
    pub struct QuadrotorEuler {
        coordinates: [x, y, z, yaw, pitch, roll],
        inputs: [thrust, tx, ty, tz],
        parameters: [m = 1.2, ixx = 0.012, iyy = 0.014, izz = 0.022, g = 9.81],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        let p = [x, y, z];
        let w = body_angular_velocity(r);
        bodies: [Body { mass: m, position: p, rotation: r, inertia: diag(ixx, iyy, izz) }],
        gravity: [0.0, 0.0, -g],
        power: thrust * (r * [0.0, 0.0, 1.0]).dot(dot(p)) + tx * w.x + ty * w.y + tz * w.z,
        outputs: [attitude = r],
    }
}

lagrangian! {
    /// The same quadrotor with its attitude as the unit quaternion (`qw`, `qx`, `qy`, `qz`), held on |q| = 1 by a
    /// multiplier.
    pub struct QuadrotorQuaternion {
        coordinates: [x, y, z, qw, qx, qy, qz],
        inputs: [thrust, tx, ty, tz],
        parameters: [m = 1.2, ixx = 0.012, iyy = 0.014, izz = 0.022, g = 9.81],
        let r = quaternion_rotation(qw, qx, qy, qz);
        let p = [x, y, z];
        let w = body_angular_velocity(r);
        bodies: [Body { mass: m, position: p, rotation: r, inertia: diag(ixx, iyy, izz) }],
        gravity: [0.0, 0.0, -g],
        power: thrust * (r * [0.0, 0.0, 1.0]).dot(dot(p)) + tx * w.x + ty * w.y + tz * w.z,
        constraints: [qw.powi(2) + qx.powi(2) + qy.powi(2) + qz.powi(2) - 1.0],
        outputs: [omega = w, attitude = r],
    }
}

type Euler12 = SVector<f64, 12>;

/// The Euler-angle state (p, η, ṗ, η̇) of the quaternion model's state: η from R, η̇ = W(η)⁻¹ ω.
fn euler_state(quad: &QuadrotorQuaternion, x: &SVector<f64, 14>) -> Euler12 {
    let (q, qd) = QuadrotorQuaternion::split_state(x);
    let (r, w): (Matrix3<f64>, Vector3<f64>) = (quad.attitude(&q), quad.omega(&q, &qd));
    let (yaw, pitch, roll) = (r[(1, 0)].atan2(r[(0, 0)]), -r[(2, 0)].asin(), r[(2, 1)].atan2(r[(2, 2)]));
    let ((sth, cth), (sphi, cphi)) = (pitch.sin_cos(), roll.sin_cos());
    let yaw_d = (sphi * w[1] + cphi * w[2]) / cth;
    let mut s = Euler12::zeros();
    s.fixed_rows_mut::<3>(0).copy_from(&x.fixed_rows::<3>(0));
    s.fixed_rows_mut::<3>(3).copy_from(&Vector3::new(yaw, pitch, roll));
    s.fixed_rows_mut::<3>(6).copy_from(&x.fixed_rows::<3>(7));
    s.fixed_rows_mut::<3>(9).copy_from(&Vector3::new(yaw_d, cphi * w[1] - sphi * w[2], w[0] + sth * yaw_d));
    s
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (euler, quaternion) = (QuadrotorEuler::new(), QuadrotorQuaternion::new());
    let hover = SVector::<f64, 4>::new(euler.m * euler.g, 0.0, 0.0, 0.0);

    // Hover: any position and yaw, level, with the thrust m g.
    let eq = euler.find_equilibrium(0.0, &SVector::from_column_slice(&[0.0, 0.0, 0.0, 0.0, 0.02, -0.01]), &hover)?;
    println!("hover at q = {:?} ({:?}), thrust m g = {:.4} N", eq.q.as_slice(), eq.stability, hover[0]);
    println!(
        "  A: ẍ/θ = {:.4} (g), ÿ/φ = {:.4} (−g); B: z̈/T = {:.4} (1/m), φ̈/τx = {:.2} (1/Ixx)",
        eq.linearization.a[(6, 4)],
        eq.linearization.a[(7, 5)],
        eq.linearization.b[(8, 0)],
        eq.linearization.b[(11, 1)]
    );
    let identity = SVector::<f64, 7>::from_column_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let rest = quaternion.constrained_dynamics(0.0, &identity, &SVector::zeros(), &hover)?;
    println!("  quaternion form at hover: |q̈| = {:.1e}, multiplier λ = {:.1e}", rest.qdd.norm(), rest.lambda[0]);

    // LQR on the zero-order hold at 10 ms.
    let dt = 0.01;
    let (ad, bd) = discretize(&eq.linearization, dt);
    let weights = [10.0, 10.0, 10.0, 2.0, 5.0, 5.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1];
    let q = SMatrix::<f64, 12, 12>::from_diagonal(&Euler12::from_column_slice(&weights));
    let r = SMatrix::<f64, 4, 4>::from_diagonal(&Vector4::new(0.1, 10.0, 10.0, 10.0));
    let lqr = discrete_lqr(&ad, &bd, &q, &r, 1_000_000)?;
    let radius = eigenvalues(&(ad - bd * lqr.gain)).iter().map(|z| z.norm()).fold(0.0, f64::max);
    println!("LQR: {} Riccati iterations, closed-loop spectral radius {radius:.5}", lqr.iterations);

    // The step, flown by both forms under the same sampled feedback law of the physical state.
    let target = Euler12::from_column_slice(&[1.0, -0.5, 0.3, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    let control = |s: &Euler12| hover - lqr.gain * (s - target);
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let mut xe = Euler12::zeros();
    let mut xq = SVector::<f64, 14>::zeros();
    xq[3] = 1.0;
    let (mut gap, mut tilt) = (0.0_f64, 0.0_f64);
    println!("\n  t [s]     x [m]     y [m]     z [m]   yaw [rad]  pitch [rad]  thrust [N]   |p_euler − p_quat| [m]");
    for step in 0..=800 {
        let t = f64::from(step) * dt;
        let (ue, uq) = (control(&xe), control(&euler_state(&quaternion, &xq)));
        let apart = (xe.fixed_rows::<3>(0) - xq.fixed_rows::<3>(0)).norm();
        gap = gap.max(apart);
        tilt = tilt.max(xe[4].abs().max(xe[5].abs()));
        if step % 100 == 0 {
            println!(
                "  {t:4.1}  {:8.4}  {:8.4}  {:8.4}  {:9.4}  {:11.4}  {:10.4}   {apart:.2e}",
                xe[0], xe[1], xe[2], xe[3], xe[4], ue[0]
            );
        }
        xe = *dp.integrate(&euler, (t, t + dt), xe, ConstantInput(ue))?.final_state().expect("a step was taken");
        xq = *dp.integrate(&quaternion, (t, t + dt), xq, ConstantInput(uq))?.final_state().expect("a step was taken");
    }
    let (qe, _) = QuadrotorEuler::split_state(&xe);
    let (qq, _) = QuadrotorQuaternion::split_state(&xq);
    println!(
        "\nafter 8 s: |x − x_ref| = {:.2e}; the forms stay within {gap:.2e} m, attitudes within {:.2e}; largest tilt \
         {tilt:.3} rad; |q| − 1 = {:.1e}",
        (xe - target).norm(),
        (euler.attitude(&qe) - quaternion.attitude(&qq)).norm(),
        xq.fixed_rows::<4>(3).norm() - 1.0
    );
    Ok(())
}
