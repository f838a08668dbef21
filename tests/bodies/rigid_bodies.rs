//! Rigid bodies in 3D, declared with `bodies:` and with rotations and angular velocities in `let`s, against the
//! closed forms of the textbooks: the heavy symmetric top (Goldstein §5.7) and the free asymmetric body, whose
//! oracle is Euler's equations I ω̇ + ω × I ω = 0 written out in this file.

use crate::common;

use common::{Rng, assert_close};
use lagrange::prelude::*;
use nalgebra::{Matrix3, SVector, Vector3};

lagrangian! {
    /// A heavy symmetric top on a fixed tip, in z-x-z Euler angles: precession `phi`, nutation `theta`, spin
    /// `psi`. The centre of mass is at distance `l` from the tip along the figure axis; `i1` and `i3` are the
    /// moments of inertia about the centre of mass.
    pub struct HeavyTop {
        coordinates: [phi, theta, psi],
        parameters: [m = 0.5, l = 0.1, g = 9.81, i1 = 0.002, i3 = 0.003],
        let r = rot_z(phi) * rot_x(theta) * rot_z(psi);
        bodies: [Body { mass: m, position: r * [0.0, 0.0, l], rotation: r, inertia: diag(i1, i1, i3) }],
        gravity: [0.0, 0.0, -g],
    }
}

lagrangian! {
    /// The same top with its energies written in one line each, ½ ωᵀ I ω of the body-frame angular velocity.
    pub struct HeavyTopByHand {
        coordinates: [phi, theta, psi],
        parameters: [m = 0.5, l = 0.1, g = 9.81, i1 = 0.002, i3 = 0.003],
        let r = rot_z(phi) * rot_x(theta) * rot_z(psi);
        let w = body_angular_velocity(r);
        let p = r * [0.0, 0.0, l];
        kinetic: 0.5 * w.dot(diag(i1, i1, i3) * w) + 0.5 * m * dot(p).norm_squared(),
        potential: m * g * p.z,
    }
}

/// Goldstein's Lagrangian of the top about its tip, I₁' = I₁ + m l²:
/// M = [[I₁' sin²θ + I₃ cos²θ, 0, I₃ cos θ], [0, I₁', 0], [I₃ cos θ, 0, I₃]], V = m g l cos θ.
fn top_mass(top: &HeavyTop, q: &Vector3<f64>) -> Matrix3<f64> {
    let (i1, i3) = (top.i1 + top.m * top.l * top.l, top.i3);
    let (s, c) = q[1].sin_cos();
    Matrix3::new(i1 * s * s + i3 * c * c, 0.0, i3 * c, 0.0, i1, 0.0, i3 * c, 0.0, i3)
}

#[test]
fn heavy_top_matches_goldstein() {
    let top = HeavyTop::new();
    let by_hand = HeavyTopByHand::new();
    let mut rng = Rng::new(13);
    for _ in 0..25 {
        let q: Vector3<f64> = rng.vector(-3.0, 3.0);
        let qd: Vector3<f64> = rng.vector(-5.0, 5.0);
        assert_close("M", &top.mass_matrix(&q), &top_mass(&top, &q), 1e-12);
        assert_close("M by hand", &by_hand.mass_matrix(&q), &top_mass(&top, &q), 1e-12);
        let g = Vector3::new(0.0, -top.m * top.g * top.l * q[1].sin(), 0.0);
        assert_close("g", &top.gravity(&q), &g, 1e-12);
        assert_close("C q̇ by hand", &top.coriolis_vector(&q, &qd), &by_hand.coriolis_vector(&q, &qd), 1e-12);
        // C q̇ against the Christoffel symbols of the closed-form M, by central differences of M.
        let h = 1e-6;
        let mut dm = [Matrix3::zeros(); 3];
        for k in 0..3 {
            let mut e = Vector3::zeros();
            e[k] = h;
            dm[k] = (top_mass(&top, &(q + e)) - top_mass(&top, &(q - e))) / (2.0 * h);
        }
        let mut cqd = Vector3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    cqd[i] += 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[j] * qd[k];
                }
            }
        }
        assert_close("C q̇", &top.coriolis_vector(&q, &qd), &cqd, 1e-7);
    }
}

#[test]
fn heavy_top_steady_precession() {
    let top = HeavyTop::new();
    // Steady precession at nutation θ₀ with spin ω₃ = ψ̇ + φ̇ cos θ₀: I₁' Ω² cos θ₀ − I₃ ω₃ Ω + m g l = 0, the slow root.
    let (i1, i3) = (top.i1 + top.m * top.l * top.l, top.i3);
    let (theta0, omega3) = (0.6f64, 150.0);
    let (a, b, c) = (i1 * theta0.cos(), -i3 * omega3, top.m * top.g * top.l);
    let slow = (-b - (b * b - 4.0 * a * c).sqrt()) / (2.0 * a);
    let qd0 = Vector3::new(slow, 0.0, omega3 - slow * theta0.cos());
    let q0 = Vector3::new(0.0, theta0, 0.0);
    let x0 = HeavyTop::state(q0, qd0);
    let duration = 2.0;
    let trajectory = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&top, (0.0, duration), x0).unwrap();
    let (q, qd) = HeavyTop::split_state(trajectory.final_state().unwrap());
    assert!((q[1] - theta0).abs() < 1e-8, "nutation moved by {}", q[1] - theta0);
    assert!((qd[0] - slow).abs() < 1e-6 * slow.abs(), "precession rate {} against {slow}", qd[0]);
    assert!((q[0] - slow * duration).abs() < 1e-6, "precession angle {} against {}", q[0], slow * duration);
    // p_φ, p_ψ and the energy are conserved: φ and ψ are cyclic.
    let p0 = top.mass_matrix(&q0) * qd0;
    let p1 = top.mass_matrix(&q) * qd;
    assert!((p1[0] - p0[0]).abs() < 1e-9 && (p1[2] - p0[2]).abs() < 1e-9, "{p0} {p1}");
    let e = |q: &Vector3<f64>, qd: &Vector3<f64>| top.total_energy(q, qd);
    assert!((e(&q, &qd) - e(&q0, &qd0)).abs() < 1e-9);
}

lagrangian! {
    /// A free asymmetric rigid body in z-y-x (yaw, pitch, roll) angles, inertia diag(`a`, `b`, `c`).
    pub struct FreeBody {
        coordinates: [yaw, pitch, roll],
        parameters: [a = 1.0, b = 2.0, c = 3.0],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        bodies: [Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: r, inertia: diag(a, b, c) }],
        outputs: [omega = body_angular_velocity(r), attitude = r],
    }
}

/// Euler's equations I ω̇ = −ω × I ω for the principal moments (a, b, c).
fn euler_rate(i: Vector3<f64>, w: Vector3<f64>) -> Vector3<f64> {
    let iw = i.component_mul(&w);
    -w.cross(&iw).component_div(&i)
}

#[test]
fn free_body_follows_eulers_equations() {
    let body = FreeBody::new();
    let inertia = Vector3::new(body.a, body.b, body.c);
    let mut rng = Rng::new(7);
    for _ in 0..25 {
        let mut q: Vector3<f64> = rng.vector(-3.0, 3.0);
        q[1] = rng.uniform(-1.2, 1.2);
        let qd: Vector3<f64> = rng.vector(-2.0, 2.0);
        let qdd = body.forward_dynamics(&q, &qd, &SVector::zeros()).unwrap();
        // ω̇ = J q̈ + bias, compared with Euler's equations at ω = J q̇.
        let j = body.omega_jacobian(&q);
        let w = body.omega(&q, &qd);
        assert_close("ω = J q̇", &w, &(j * qd), 1e-12);
        let w_dot = j * qdd + body.omega_bias(&q, &qd);
        assert_close("ω̇", &w_dot, &euler_rate(inertia, w), 1e-10);
        // The space-frame angular momentum R I ω is the rate of nothing: R I ω̇ + R (ω × I ω) = 0.
        let r = body.attitude(&q);
        assert!((r.transpose() * r - Matrix3::identity()).norm() < 1e-12);
    }
}

#[test]
fn equations_print_in_textbook_form() {
    // The normal form holds cos(2θ); the printed T has sin(θ)² (or cos(θ)²) where that is shorter, as a textbook.
    let equations = HeavyTopByHand::equations().to_string();
    let kinetic = equations.lines().find(|l| l.trim_start().starts_with("T =")).unwrap();
    eprintln!("{kinetic}");
    assert!(!kinetic.contains("cos(2*theta)"), "{kinetic}");
    assert!(kinetic.contains("sin(theta)^2") || kinetic.contains("cos(theta)^2"), "{kinetic}");
}
