//! The quadrotor in 3D with the thrust and three body torques as inputs, in z-y-x angles and in unit quaternions,
//! against Newton-Euler written out directly (m p̈ = T R e_z − m g e_z, I ω̇ + ω × I ω = τ): the hover equilibrium
//! and its linearisation in closed form, an LQR that tracks a step in position and yaw, and both forms of the same
//! closed loop agreeing to integration tolerance.
//!
//! The quaternion form is written as a user would, with no remedy: ½ ωᵀ I ω with ω from `body_angular_velocity`
//! gives no inertia to the radial direction q̇ ∥ q, so M is singular on the whole constraint |q|² = 1, and the
//! saddle-point solve still has its unique solution because that direction is the one the constraint fixes.
//! `the_old_remedy_changes_nothing` checks the same motion against the form with the classical fix ½ k (q·q̇)²
//! added to T.

use crate::common;
use lagrange::constrained::Constrained;
use lagrange::linearize::Linearize;

use crate::rigid_body_models as rigid_bodies;

use common::{Rng, assert_close};
use lagrange::controller::ConstantInput;
use lagrange::linearize::{discrete_lqr, discretize, eigenvalues};
use lagrange::prelude::*;
use nalgebra::{Matrix3, SMatrix, SVector, Vector3, Vector4};
use rigid_bodies::{QuadrotorEuler, QuadrotorModel};

lagrangian! {
    /// The quadrotor of `QuadrotorEuler` with its attitude as a unit quaternion (`qw`, `qx`, `qy`, `qz`), held on
    /// |q| = 1 by a multiplier, written with nothing added to T.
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

lagrangian! {
    /// The same quadrotor with the classical fix ½ k (q·q̇)² added to T: it vanishes with its Euler-Lagrange terms on
    /// the constraint's tangent space, and makes M itself positive definite.
    pub struct QuadrotorRegularised {
        coordinates: [x, y, z, qw, qx, qy, qz],
        inputs: [thrust, tx, ty, tz],
        parameters: [m = 1.2, ixx = 0.012, iyy = 0.014, izz = 0.022, g = 9.81, k = 0.05],
        let r = quaternion_rotation(qw, qx, qy, qz);
        let p = [x, y, z];
        let w = body_angular_velocity(r);
        bodies: [Body { mass: m, position: p, rotation: r, inertia: diag(ixx, iyy, izz) }],
        gravity: [0.0, 0.0, -g],
        kinetic: k / 2.0 * (qw * dot(qw) + qx * dot(qx) + qy * dot(qy) + qz * dot(qz)).powi(2),
        potential: 0.0,
        power: thrust * (r * [0.0, 0.0, 1.0]).dot(dot(p)) + tx * w.x + ty * w.y + tz * w.z,
        constraints: [qw.powi(2) + qx.powi(2) + qy.powi(2) + qz.powi(2) - 1.0],
    }
}

type Euler12 = SVector<f64, 12>;
type Quat14 = SVector<f64, 14>;

/// q ⊗ (0, ω): the quaternion rate is half of it.
fn times_pure(q: &Vector4<f64>, w: &Vector3<f64>) -> Vector4<f64> {
    let v = Vector3::new(q[1], q[2], q[3]);
    let vec = w * q[0] + v.cross(w);
    Vector4::new(-v.dot(w), vec[0], vec[1], vec[2])
}

/// The rotation of a unit quaternion, from nalgebra.
fn rotation(q: &Vector4<f64>) -> Matrix3<f64> {
    let unit = nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]));
    *unit.to_rotation_matrix().matrix()
}

/// The quaternion state of a pose: position, unit quaternion, velocity and body rates.
fn quaternion_state(p: Vector3<f64>, q: Vector4<f64>, v: Vector3<f64>, w: Vector3<f64>) -> Quat14 {
    let qd = times_pure(&q, &w) * 0.5;
    let mut x = Quat14::zeros();
    x.fixed_rows_mut::<3>(0).copy_from(&p);
    x.fixed_rows_mut::<4>(3).copy_from(&q);
    x.fixed_rows_mut::<3>(7).copy_from(&v);
    x.fixed_rows_mut::<4>(10).copy_from(&qd);
    x
}

#[test]
fn euler_form_matches_newton_euler() {
    let quad = QuadrotorEuler::new();
    let model = QuadrotorModel::of(&quad);
    let mut rng = Rng::new(21);
    for _ in 0..50 {
        let mut x: Euler12 = rng.vector(-2.0, 2.0);
        x[4] = rng.uniform(-1.2, 1.2);
        let u: SVector<f64, 4> = rng.vector(-3.0, 3.0);
        assert_close("ẋ", &quad.rhs(0.0, &x, &u).unwrap(), &model.rhs(&x, &u), 1e-12);
    }
}

#[test]
fn quaternion_form_matches_newton_euler() {
    let quad = QuadrotorQuaternion::new();
    let inertia = Vector3::new(quad.ixx, quad.iyy, quad.izz);
    let mut rng = Rng::new(22);
    for _ in 0..50 {
        let q = rng.vector::<4>(-1.0, 1.0).normalize();
        let (w, v, p) = (rng.vector::<3>(-3.0, 3.0), rng.vector::<3>(-2.0, 2.0), rng.vector::<3>(-2.0, 2.0));
        let u: SVector<f64, 4> = rng.vector(-3.0, 3.0);
        let x = quaternion_state(p, q, v, w);
        let (qq, qqd) = QuadrotorQuaternion::split_state(&x);
        assert_close("R", &quad.attitude(&qq), &rotation(&q), 1e-12);
        assert_close("ω", &quad.omega(&qq, &qqd), &w, 1e-12);
        let qdd = quad.constrained_dynamics(0.0, &qq, &qqd, &u).unwrap().qdd;
        // Translation: p̈ = (T/m) R e_z − g e_z.
        let accel = rotation(&q) * Vector3::new(0.0, 0.0, u[0] / quad.m) - Vector3::new(0.0, 0.0, quad.g);
        assert_close("p̈", &qdd.fixed_rows::<3>(0).into_owned(), &accel, 1e-12);
        // Rotation: ω̇ = J q̈ + J̇ q̇ against Euler's equations.
        let w_dot = quad.omega_jacobian(&qq) * qdd + quad.omega_bias(&qq, &qqd);
        let torque = Vector3::new(u[1], u[2], u[3]);
        let euler = (torque - w.cross(&inertia.component_mul(&w))).component_div(&inertia);
        assert_close("ω̇", &w_dot, &euler, 1e-11);
        // The acceleration keeps |q| = 1 to second order: q·q̈ = −|q̇|².
        let (quat, quat_d, quat_dd) = (qq.fixed_rows::<4>(3), qqd.fixed_rows::<4>(3), qdd.fixed_rows::<4>(3));
        assert!((quat.dot(&quat_dd) + quat_d.norm_squared()).abs() < 1e-12);
    }
}

#[test]
fn the_old_remedy_changes_nothing() {
    let (bare, fixed) = (QuadrotorQuaternion::new(), QuadrotorRegularised::new());
    let identity = SVector::<f64, 7>::from_column_slice(&[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0]);
    let hover = SVector::<f64, 4>::new(bare.m * bare.g, 0.0, 0.0, 0.0);
    // M q̇ = 0 for the radial q̇ = q at the identity: ω = 0 there, and nothing else moves.
    let mut radial = SVector::<f64, 7>::zeros();
    radial[3] = 1.0;
    assert!((bare.inertia(0.0, &identity) * radial).norm() < 1e-15);
    // Hover is a rest point all the same.
    let rest = bare.constrained_dynamics(0.0, &identity, &SVector::zeros(), &hover).unwrap();
    assert!(rest.qdd.norm() < 1e-15, "hover accelerates: {}", rest.qdd);
    // The fix gives the radial direction inertia k and the same accelerations and multipliers at every state.
    assert!(((fixed.inertia(0.0, &identity) * radial)[3] - fixed.k).abs() < 1e-15);
    let mut rng = Rng::new(23);
    for _ in 0..50 {
        let q = rng.vector::<4>(-1.0, 1.0).normalize();
        let (w, v, p) = (rng.vector::<3>(-3.0, 3.0), rng.vector::<3>(-2.0, 2.0), rng.vector::<3>(-2.0, 2.0));
        let u: SVector<f64, 4> = rng.vector(-3.0, 3.0);
        let (qq, qqd) = QuadrotorQuaternion::split_state(&quaternion_state(p, q, v, w));
        let (a, b) = (
            bare.constrained_dynamics(0.0, &qq, &qqd, &u).unwrap(),
            fixed.constrained_dynamics(0.0, &qq, &qqd, &u).unwrap(),
        );
        assert_close("q̈", &a.qdd, &b.qdd, 1e-12);
        assert_close("λ", &a.lambda, &b.lambda, 1e-11);
    }
}

/// The hover input (T, τ) = (m g, 0).
fn hover(quad: &QuadrotorEuler) -> SVector<f64, 4> {
    SVector::<f64, 4>::new(quad.m * quad.g, 0.0, 0.0, 0.0)
}

#[test]
fn hover_linearisation_in_closed_form() {
    let quad = QuadrotorEuler::new();
    let guess = SVector::<f64, 6>::from_column_slice(&[0.3, -0.2, 1.0, 0.5, 0.02, -0.03]);
    let eq = quad.find_equilibrium(0.0, &guess, &hover(&quad)).unwrap();
    assert!(eq.q[4].abs() < 1e-12 && eq.q[5].abs() < 1e-12, "hover tilted: {}", eq.q);
    // At hover, ẍ = g θ, ÿ = −g φ, z̈ = δT/m, and (ψ̈, θ̈, φ̈) = (τz/Izz, τy/Iyy, τx/Ixx) about any yaw ψ₀,
    // rotated by ψ₀ in the horizontal plane.
    let (s, c) = eq.q[3].sin_cos();
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    let mut b = SMatrix::<f64, 12, 4>::zeros();
    for i in 0..6 {
        a[(i, 6 + i)] = 1.0;
    }
    a[(6, 4)] = quad.g * c;
    a[(6, 5)] = quad.g * s;
    a[(7, 4)] = quad.g * s;
    a[(7, 5)] = -quad.g * c;
    b[(8, 0)] = 1.0 / quad.m;
    b[(9, 3)] = 1.0 / quad.izz;
    b[(10, 2)] = 1.0 / quad.iyy;
    b[(11, 1)] = 1.0 / quad.ixx;
    assert_close("A", &eq.linearization.a, &a, 1e-12);
    assert_close("B", &eq.linearization.b, &b, 1e-12);
}

/// The z-y-x angles and their rates of an attitude R and body rates ω: the state the LQR was designed in.
fn euler_coordinates(r: &Matrix3<f64>, w: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let (yaw, pitch, roll) = (r[(1, 0)].atan2(r[(0, 0)]), -r[(2, 0)].asin(), r[(2, 1)].atan2(r[(2, 2)]));
    let ((sth, cth), (sphi, cphi)) = (pitch.sin_cos(), roll.sin_cos());
    let yaw_d = (sphi * w[1] + cphi * w[2]) / cth;
    (Vector3::new(yaw, pitch, roll), Vector3::new(yaw_d, cphi * w[1] - sphi * w[2], w[0] + sth * yaw_d))
}

/// The Euler-angle state of the quaternion system's state.
fn from_quaternion(quad: &QuadrotorQuaternion, x: &Quat14) -> Euler12 {
    let (q, qd) = QuadrotorQuaternion::split_state(x);
    let (eta, eta_d) = euler_coordinates(&quad.attitude(&q), &quad.omega(&q, &qd));
    let mut s = Euler12::zeros();
    s.fixed_rows_mut::<3>(0).copy_from(&x.fixed_rows::<3>(0));
    s.fixed_rows_mut::<3>(3).copy_from(&eta);
    s.fixed_rows_mut::<3>(6).copy_from(&x.fixed_rows::<3>(7));
    s.fixed_rows_mut::<3>(9).copy_from(&eta_d);
    s
}

/// The LQR gain at hover for the sampling time `dt`.
fn gain(quad: &QuadrotorEuler, dt: f64) -> SMatrix<f64, 4, 12> {
    let eq = quad.find_equilibrium(0.0, &SVector::zeros(), &hover(quad)).unwrap();
    let (ad, bd) = discretize(&eq.linearization, dt);
    let q = SMatrix::<f64, 12, 12>::from_diagonal(&SVector::<f64, 12>::from_column_slice(&[
        10.0, 10.0, 10.0, 2.0, 5.0, 5.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1,
    ]));
    let r = SMatrix::<f64, 4, 4>::from_diagonal(&Vector4::new(0.1, 10.0, 10.0, 10.0));
    let lqr = discrete_lqr(&ad, &bd, &q, &r, 1_000_000).unwrap();
    let radius = eigenvalues(&(ad - bd * lqr.gain)).iter().map(|z| z.norm()).fold(0.0, f64::max);
    assert!(radius < 1.0, "the closed loop is unstable: spectral radius {radius}");
    lqr.gain
}

/// The target: 1 m forward, 0.5 m to the right, 0.3 m up, yawed by 0.4 rad, at rest.
fn target() -> Euler12 {
    Euler12::from_column_slice(&[1.0, -0.5, 0.3, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
}

#[test]
fn lqr_step_in_both_forms_agrees() {
    let (euler, quaternion) = (QuadrotorEuler::new(), QuadrotorQuaternion::new());
    let dt = 0.01;
    let k = gain(&euler, dt);
    let control = |s: &Euler12| hover(&euler) - k * (s - target());
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let mut xe = Euler12::zeros();
    let mut xq =
        quaternion_state(Vector3::zeros(), Vector4::new(1.0, 0.0, 0.0, 0.0), Vector3::zeros(), Vector3::zeros());
    let (mut position_gap, mut attitude_gap, mut tilt) = (0.0_f64, 0.0_f64, 0.0_f64);
    // Eight seconds of sampled feedback, each form integrated over the same samples with the input it computes.
    for step in 0..800 {
        let t = f64::from(step) * dt;
        let (ue, uq) = (control(&xe), control(&from_quaternion(&quaternion, &xq)));
        xe = *dp.integrate(&euler, (t, t + dt), xe, ConstantInput(ue)).unwrap().final_state().unwrap();
        xq = *dp.integrate(&quaternion, (t, t + dt), xq, ConstantInput(uq)).unwrap().final_state().unwrap();
        let (qe, _) = QuadrotorEuler::split_state(&xe);
        let (qq, _) = QuadrotorQuaternion::split_state(&xq);
        position_gap = position_gap.max((qe.fixed_rows::<3>(0) - qq.fixed_rows::<3>(0)).norm());
        attitude_gap = attitude_gap.max((euler.attitude(&qe) - quaternion.attitude(&qq)).norm());
        tilt = tilt.max(qe[4].abs().max(qe[5].abs()));
    }
    let settled = (xe - target()).norm();
    let norm = xq.fixed_rows::<4>(3).norm();
    println!(
        "after 8 s: |x − x_ref| = {settled:.2e}; Euler and quaternion forms apart by ≤ {position_gap:.2e} m and \
         {attitude_gap:.2e} in R; largest tilt {tilt:.3} rad; |q| − 1 = {:.1e}",
        norm - 1.0
    );
    assert!(settled < 1e-3, "the step is not tracked: |x − x_ref| = {settled:e} after 8 s");
    assert!(tilt < 0.8, "the manoeuvre tilts to {tilt} rad, too near gimbal lock");
    assert!(position_gap < 1e-8 && attitude_gap < 1e-8, "the forms disagree: {position_gap:e} m, {attitude_gap:e}");
    assert!((norm - 1.0).abs() < 1e-9, "the quaternion left the unit sphere: |q| = {norm}");
}

/// The quaternion model's dynamics in the 12 reduced coordinates s = (p, φ, v, ω) about hover, φ the rotation
/// vector of the attitude: (ṗ, φ̇, v̇, ω̇) with φ̇ = ω, exact to first order at φ = 0, ω = 0.
fn reduced_rhs(quad: &QuadrotorQuaternion, s: &Euler12, u: &SVector<f64, 4>) -> Euler12 {
    let attitude = nalgebra::UnitQuaternion::from_scaled_axis(Vector3::new(s[3], s[4], s[5]));
    let q = Vector4::new(attitude.w, attitude.i, attitude.j, attitude.k);
    let w = Vector3::new(s[9], s[10], s[11]);
    let x = quaternion_state(s.fixed_rows::<3>(0).into_owned(), q, s.fixed_rows::<3>(6).into_owned(), w);
    let (qq, qqd) = QuadrotorQuaternion::split_state(&x);
    let qdd = quad.constrained_dynamics(0.0, &qq, &qqd, u).unwrap().qdd;
    let w_dot = quad.omega_jacobian(&qq) * qdd + quad.omega_bias(&qq, &qqd);
    let mut f = Euler12::zeros();
    f.fixed_rows_mut::<3>(0).copy_from(&s.fixed_rows::<3>(6));
    f.fixed_rows_mut::<3>(3).copy_from(&w);
    f.fixed_rows_mut::<3>(6).copy_from(&qdd.fixed_rows::<3>(0));
    f.fixed_rows_mut::<3>(9).copy_from(&w_dot);
    f
}

#[test]
fn quaternion_linearisation_and_lqr_at_hover_match_the_euler_form() {
    let (euler, quaternion) = (QuadrotorEuler::new(), QuadrotorQuaternion::new());
    let u0 = hover(&euler);
    // A and B of the quaternion form by central differences of its constrained dynamics in reduced coordinates.
    let h = 1e-6;
    let (mut a, mut b) = (SMatrix::<f64, 12, 12>::zeros(), SMatrix::<f64, 12, 4>::zeros());
    for j in 0..12 {
        let e = Euler12::ith(j, h);
        let column = (reduced_rhs(&quaternion, &e, &u0) - reduced_rhs(&quaternion, &(-e), &u0)) / (2.0 * h);
        a.set_column(j, &column);
    }
    for j in 0..4 {
        let e = SVector::<f64, 4>::ith(j, h);
        let column = (reduced_rhs(&quaternion, &Euler12::zeros(), &(u0 + e))
            - reduced_rhs(&quaternion, &Euler12::zeros(), &(u0 - e)))
            / (2.0 * h);
        b.set_column(j, &column);
    }
    // At hover the rotation vector (φx, φy, φz) is (roll, pitch, yaw) and ω is (φ̇, θ̇, ψ̇): the Euler state
    // (p, ψ, θ, φ, ṗ, ψ̇, θ̇, φ̇) is a permutation of s.
    let order = [0, 1, 2, 5, 4, 3, 6, 7, 8, 11, 10, 9];
    let p = SMatrix::<f64, 12, 12>::from_fn(|i, j| if order[i] == j { 1.0 } else { 0.0 });
    let eq = euler.find_equilibrium(0.0, &SVector::zeros(), &u0).unwrap();
    assert_close("A", &(p * a * p.transpose()), &eq.linearization.a, 1e-8);
    assert_close("B", &(p * b), &eq.linearization.b, 1e-8);
    // The LQR gains agree through the same permutation.
    let dt = 0.01;
    let quaternion_lin = lagrange::linearize::Linearization { a: p * a * p.transpose(), b: p * b };
    let (ad, bd) = discretize(&quaternion_lin, dt);
    let weights = SMatrix::<f64, 12, 12>::from_diagonal(&SVector::<f64, 12>::from_column_slice(&[
        10.0, 10.0, 10.0, 2.0, 5.0, 5.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1,
    ]));
    let r = SMatrix::<f64, 4, 4>::from_diagonal(&Vector4::new(0.1, 10.0, 10.0, 10.0));
    let k = discrete_lqr(&ad, &bd, &weights, &r, 1_000_000).unwrap().gain;
    assert_close("K", &k, &gain(&euler, dt), 1e-6);
}
