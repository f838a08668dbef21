//! The free asymmetric rigid body declared with `bodies:` in z-y-x angles, against oracles that share none of its
//! code: the z-y-x kinematics ω = W(η) η̇ written by hand, Euler's equations I ω̇ + ω × I ω = 0 integrated here with
//! an RK4 of their own, the conserved energy and space-frame angular momentum, and the intermediate-axis
//! (tennis-racket) flips, whose period is the closed form 4K(k)/λ of Landau and Lifshitz (Mechanics §37).
//!
//! The moments are chosen so that the angles never reach gimbal lock: x has the smallest moment, y the largest and z
//! the intermediate one, the spin starts about z along the space z axis, and the body x axis then stays at least
//! 60° from the angular momentum, so |pitch| stays below about 30°.

use crate::common;

use common::assert_close;
use lagrange::prelude::*;
use nalgebra::{Matrix3, SVector, Vector3};

lagrangian! {
    /// A free rigid body in z-y-x (yaw, pitch, roll) angles with principal moments `ixx` < `izz` < `iyy`.
    pub struct Racket {
        coordinates: [yaw, pitch, roll],
        parameters: [ixx = 1.0, iyy = 3.0, izz = 2.0],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        bodies: [Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: r, inertia: diag(ixx, iyy, izz) }],
        outputs: [omega = body_angular_velocity(r), attitude = r],
    }
}

/// The z-y-x kinematics by hand: ω_body = W(η) η̇ for η = (yaw ψ, pitch θ, roll φ).
fn kinematics(q: &Vector3<f64>) -> Matrix3<f64> {
    let ((st, ct), (sf, cf)) = (q[1].sin_cos(), q[2].sin_cos());
    Matrix3::new(-st, 0.0, 1.0, sf * ct, cf, 0.0, cf * ct, -sf, 0.0)
}

/// The rotation R = R_z(ψ) R_y(θ) R_x(φ) from nalgebra's own rotations.
fn rotation(q: &Vector3<f64>) -> Matrix3<f64> {
    let axis = |a: nalgebra::Unit<Vector3<f64>>, angle: f64| *nalgebra::Rotation3::from_axis_angle(&a, angle).matrix();
    axis(Vector3::z_axis(), q[0]) * axis(Vector3::y_axis(), q[1]) * axis(Vector3::x_axis(), q[2])
}

fn moments(body: &Racket) -> Vector3<f64> {
    Vector3::new(body.ixx, body.iyy, body.izz)
}

/// Euler's equations ω̇ = −I⁻¹ (ω × I ω) for principal moments `i`.
fn euler_rate(i: &Vector3<f64>, w: &Vector3<f64>) -> Vector3<f64> {
    -w.cross(&i.component_mul(w)).component_div(i)
}

/// One classical RK4 step of Euler's equations, independent of the runtime's integrators.
fn euler_rk4(i: &Vector3<f64>, w: &Vector3<f64>, h: f64) -> Vector3<f64> {
    let k1 = euler_rate(i, w);
    let k2 = euler_rate(i, &(w + k1 * (h / 2.0)));
    let k3 = euler_rate(i, &(w + k2 * (h / 2.0)));
    let k4 = euler_rate(i, &(w + k3 * h));
    w + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0)
}

/// The initial state: attitude R = I and body rates `w` (at η = 0, W maps (ψ̇, θ̇, φ̇) to (φ̇, θ̇, ψ̇)).
fn start(w: Vector3<f64>) -> SVector<f64, 6> {
    Racket::state(Vector3::zeros(), Vector3::new(w[2], w[1], w[0]))
}

/// A spin of 5 rad/s about the intermediate axis z, perturbed by 0.01 rad/s about the largest axis y.
const SPIN: [f64; 3] = [0.0, 0.01, 5.0];

#[test]
fn mass_matrix_and_angular_velocity_match_the_hand_written_kinematics() {
    let body = Racket::new();
    let mut rng = common::Rng::new(3);
    for _ in 0..25 {
        let mut q: Vector3<f64> = rng.vector(-3.0, 3.0);
        q[1] = rng.uniform(-1.3, 1.3);
        let qd: Vector3<f64> = rng.vector(-2.0, 2.0);
        let w = kinematics(&q);
        assert_close(
            "M = Wᵀ I W",
            &body.mass_matrix(&q),
            &(w.transpose() * Matrix3::from_diagonal(&moments(&body)) * w),
            1e-12,
        );
        assert_close("ω = W η̇", &body.omega(&q, &qd), &(w * qd), 1e-12);
        assert_close("R", &body.attitude(&q), &rotation(&q), 1e-12);
        // ω̇ = J q̈ + J̇ q̇ against Euler's equations at ω = W η̇.
        let qdd = body.forward_dynamics(&q, &qd, &Vector3::zeros()).unwrap();
        let w_dot = body.omega_jacobian(&q) * qdd + body.omega_bias(&q, &qd);
        assert_close("ω̇", &w_dot, &euler_rate(&moments(&body), &(w * qd)), 1e-11);
    }
}

#[test]
fn energy_and_space_frame_angular_momentum_are_conserved_over_a_long_run() {
    let body = Racket::new();
    let i = Matrix3::from_diagonal(&moments(&body));
    let x0 = start(Vector3::from(SPIN));
    let momentum = |x: &SVector<f64, 6>| {
        let (q, qd) = Racket::split_state(x);
        body.attitude(&q) * i * body.omega(&q, &qd)
    };
    let energy = |x: &SVector<f64, 6>| {
        let (q, qd) = Racket::split_state(x);
        body.total_energy(&q, &qd)
    };
    let (l0, e0) = (momentum(&x0), energy(&x0));
    // 200 s is about 25 flips.
    let trajectory = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&body, (0.0, 200.0), x0).unwrap();
    let (mut dl, mut de, mut pitch) = (0.0_f64, 0.0_f64, 0.0_f64);
    for x in &trajectory.states {
        dl = dl.max((momentum(x) - l0).norm() / l0.norm());
        de = de.max((energy(x) - e0).abs() / e0);
        pitch = pitch.max(x[1].abs());
    }
    println!("over 200 s: |ΔL|/|L| ≤ {dl:e}, |ΔE|/E ≤ {de:e}, |pitch| ≤ {pitch:.3} rad");
    assert!(dl < 1e-9, "space-frame angular momentum drifts by {dl:e} (relative)");
    assert!(de < 1e-9, "energy drifts by {de:e} (relative)");
    assert!(pitch < 0.6, "the pitch reaches {pitch} rad: the angles near gimbal lock");
}

#[test]
fn body_rates_follow_eulers_equations_integrated_independently() {
    let body = Racket::new();
    let i = moments(&body);
    // The generated dynamics by Dormand-Prince at 1e-14 in segments of 50 ms; Euler's equations by RK4 with steps of
    // 0.125 ms. Near the unstable spin every error is amplified several hundredfold before each flip, so the two
    // agree to a few 1e-9 (measured 2.8e-9; at 1e-13 the Dormand-Prince error alone gives 2e-8).
    let (segment, substeps) = (0.05, 400);
    let h = segment / f64::from(substeps);
    let mut w = Vector3::from(SPIN);
    let mut x = start(w);
    let dp = DormandPrince::with_tolerances(1e-14, 1e-14);
    let mut worst = 0.0_f64;
    // 20 s holds two flips.
    for n in 0..400 {
        let t = f64::from(n) * segment;
        x = *dp.integrate_free(&body, (t, t + segment), x).unwrap().final_state().unwrap();
        for _ in 0..substeps {
            w = euler_rk4(&i, &w, h);
        }
        let (q, qd) = Racket::split_state(&x);
        worst = worst.max((body.omega(&q, &qd) - w).norm() / w.norm());
    }
    assert!(worst < 1e-8, "ω from the generated dynamics departs from Euler's equations by {worst:e}");
}

/// The complete elliptic integral of the first kind K(k) = π / (2 AGM(1, √(1 − k²))).
fn elliptic_k(k2: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (1.0 - k2).sqrt());
    for _ in 0..60 {
        let next = ((a + b) / 2.0, (a * b).sqrt());
        (a, b) = next;
    }
    std::f64::consts::PI / (2.0 * a)
}

/// The time between flips, 2K(k)/λ, for L² > 2E I₂ with I₁ < I₂ < I₃ (Landau and Lifshitz, Mechanics §37):
/// λ² = (I₃ − I₂)(L² − 2E I₁)/(I₁ I₂ I₃) and k² = (I₂ − I₁)(2E I₃ − L²)/((I₃ − I₂)(L² − 2E I₁)).
fn flip_time(i: &Vector3<f64>, w: &Vector3<f64>) -> f64 {
    // Sorted moments: I₁ = ixx, I₂ = izz (intermediate), I₃ = iyy.
    let (i1, i2, i3) = (i[0], i[2], i[1]);
    let e2 = w.dot(&i.component_mul(w));
    let l2 = i.component_mul(w).norm_squared();
    assert!(l2 > e2 * i2, "the closed form below is the branch L² > 2E I₂");
    let lambda = ((i3 - i2) * (l2 - e2 * i1) / (i1 * i2 * i3)).sqrt();
    let k2 = (i2 - i1) * (e2 * i3 - l2) / ((i3 - i2) * (l2 - e2 * i1));
    2.0 * elliptic_k(k2) / lambda
}

/// The times at which the intermediate-axis rate ω_z changes sign, each refined by a secant iteration on one RK4
/// step of the generated dynamics from the last sample before it.
fn flips(body: &Racket, x0: SVector<f64, 6>, h: f64, duration: f64) -> Vec<f64> {
    let omega_z = |x: &SVector<f64, 6>| {
        let (q, qd) = Racket::split_state(x);
        body.omega(&q, &qd)[2]
    };
    let step = |t: f64, x: SVector<f64, 6>, s: f64| {
        *Rk4::new(s).integrate_free(body, (t, t + s), x).unwrap().final_state().unwrap()
    };
    let (mut x, mut times) = (x0, Vec::new());
    let steps = (duration / h).round() as u32;
    for n in 0..steps {
        let t = f64::from(n) * h;
        let next = step(t, x, h);
        let (a, b) = (omega_z(&x), omega_z(&next));
        if a * b < 0.0 {
            // The Illinois variant of regula falsi keeps the root bracketed in [lo, hi].
            let (mut lo, mut f_lo, mut hi, mut f_hi) = (0.0, a, h, b);
            let mut root = h / 2.0;
            for _ in 0..60 {
                root = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
                let f = omega_z(&step(t, x, root));
                if f == 0.0 || hi - lo < 1e-15 {
                    break;
                }
                if f * f_hi < 0.0 {
                    (lo, f_lo) = (hi, f_hi);
                } else {
                    f_lo /= 2.0;
                }
                (hi, f_hi) = (root, f);
            }
            times.push(t + root);
        }
        x = next;
    }
    times
}

#[test]
fn intermediate_axis_flips_with_the_elliptic_period() {
    let body = Racket::new();
    let w0 = Vector3::from(SPIN);
    let expected = flip_time(&moments(&body), &w0);
    let times = flips(&body, start(w0), 1e-3, 40.0);
    assert!(times.len() >= 4, "only {} flips in 40 s (closed-form flip time {expected} s)", times.len());
    for pair in times.windows(2) {
        let measured = pair[1] - pair[0];
        let error = (measured - expected).abs() / expected;
        println!("flip time {measured:.12} s, closed form {expected:.12} s, relative {error:.1e}");
        assert!(error < 1e-9, "flip time {measured} s against the closed form {expected} s: relative {error:e}");
    }
}
