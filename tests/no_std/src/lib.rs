//! A controller's dynamics without std: a double pendulum declared by its energies, the Franka Emika Panda from its
//! URDF, Solo-12 on a floating base with point contacts, a pendulum held by a constraint, a rigid body with
//! parametric inertia and a planar chain, evaluated by functions a firmware would call every control period.
//!
//! Built for a target without std (`cargo build --target thumbv7em-none-eabihf` in this directory), so that the
//! build fails if the generated code or the runtime reaches for std or an allocator; `src/bin/firmware.rs` links
//! every function into a bare-metal program, so that no symbol is left unresolved either. On the host,
//! `cargo test --lib` checks the values these builds compute, with nalgebra's functions from libm, against closed
//! forms.
#![no_std]
#![forbid(unsafe_code)]

use lagrange::constrained::Constrained;
use lagrange::error::DynamicsError;
use lagrange::linearize::{Linearization, Linearize};
use lagrange::nalgebra::{SMatrix, SVector};
use lagrange::{FirstOrderSystem, Lagrangian, lagrangian, planar_chain, robot};

lagrangian! {
    /// The planar double pendulum with point masses, `th2` relative to the first link.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

robot! {
    /// The Franka Emika Panda arm, seven revolute joints.
    pub struct Panda { urdf: "../../robots/panda/panda.urdf" }
}

lagrangian! {
    /// A point mass at (x, y) held at distance `l` from the origin by a constraint, gravity along −y.
    pub struct CartesianPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        constraints: [x.powi(2) + y.powi(2) - l.powi(2)],
    }
}

lagrangian! {
    /// A free rigid body in z-y-x angles whose principal moments are parameters, checked by `validate()`.
    pub struct Racket {
        coordinates: [yaw, pitch, roll],
        parameters: [ixx = 1.0, iyy = 3.0, izz = 2.0],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        bodies: [Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: r, inertia: diag(ixx, iyy, izz) }],
        outputs: [omega = body_angular_velocity(r)],
    }
}

lagrangian! {
    /// A cart pushed by the force `f` on a rail with viscous friction `b`, with a pole `theta` from upright.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81, b = 0.2],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
        dissipation: b / 2.0 * dot(x).powi(2),
        forces: [f, 0.0],
    }
}

robot! {
    /// Solo-12 on a floating base with its feet as point contacts.
    pub struct Solo12 {
        urdf: "../../robots/solo12/solo12.urdf",
        base: floating,
        contacts: [FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT],
    }
}

planar_chain! {
    /// Point masses at the ends of three links in a vertical plane, absolute angles from the downward vertical.
    pub struct Chain3 { links: 3 }
}

/// The double pendulum's mass matrix at `q`, in `f32` as a microcontroller with a single-precision unit computes it.
#[must_use]
pub fn pendulum_mass_matrix(q: &SVector<f32, 2>) -> SMatrix<f32, 2, 2> {
    let pendulum = DoublePendulum::<f32> { m1: 1.0, m2: 1.0, l1: 1.0, l2: 1.0, g: 9.81 };
    pendulum.mass_matrix(q)
}

/// The double pendulum's accelerations under the joint torques `tau`, or `None` where the dynamics fail.
#[must_use]
pub fn pendulum_accelerations(
    q: &SVector<f64, 2>,
    qd: &SVector<f64, 2>,
    tau: &SVector<f64, 2>,
) -> Option<SVector<f64, 2>> {
    DoublePendulum::new().forward_dynamics(q, qd, tau).ok()
}

/// One explicit Euler step of the double pendulum's phase-space dynamics, `x + h f(x, 0)`, as a firmware loop takes
/// it without the runtime's integrators.
#[must_use]
pub fn pendulum_euler_step(x: &SVector<f64, 4>, h: f64) -> Option<SVector<f64, 4>> {
    let f = DoublePendulum::new().rhs(0.0, x, &SVector::zeros()).ok()?;
    Some(x + f * h)
}

/// The Panda's mass matrix at `q`.
#[must_use]
pub fn panda_mass_matrix(q: &SVector<f64, 7>) -> SMatrix<f64, 7, 7> {
    Panda::new().mass_matrix(q)
}

/// The Panda's joint accelerations under the torques `tau`, or `None` where the dynamics fail.
#[must_use]
pub fn panda_forward_dynamics(
    q: &SVector<f64, 7>,
    qd: &SVector<f64, 7>,
    tau: &SVector<f64, 7>,
) -> Option<SVector<f64, 7>> {
    Panda::new().forward_dynamics(q, qd, tau).ok()
}

/// The gravity-compensation torques that hold the Panda at `q`.
#[must_use]
pub fn panda_gravity_compensation(q: &SVector<f64, 7>) -> SVector<f64, 7> {
    Panda::new().gravity(q)
}

/// The constrained pendulum's accelerations and its multiplier λ at the state (q, q̇).
///
/// # Errors
/// When the dynamics fail (a state off the constraint's domain, a value that is not finite).
pub fn cartesian_pendulum_accelerations(
    q: &SVector<f64, 2>,
    qd: &SVector<f64, 2>,
) -> Result<(SVector<f64, 2>, f64), DynamicsError> {
    let solved = CartesianPendulum::new().constrained_dynamics(0.0, q, qd, &SVector::zeros())?;
    Ok((solved.qdd, solved.lambda[0]))
}

/// Whether the rigid body with principal moments (`ixx`, `iyy`, `izz`) is physically valid.
///
/// # Errors
/// [`DynamicsError::InvalidBody`] when a moment is negative or the moments violate the triangle inequality.
pub fn racket_validate(ixx: f64, iyy: f64, izz: f64) -> Result<(), DynamicsError> {
    Racket { ixx, iyy, izz }.validate()
}

/// Solo-12's mass matrix at the configuration `q` (base position, base quaternion, joint angles).
#[must_use]
pub fn solo_mass_matrix(q: &SVector<f64, 19>) -> SMatrix<f64, 18, 18> {
    lagrange::multibody::Multibody::mass_matrix(&Solo12::new(), q)
}

/// The cart-pole's linearisation (A = ∂f/∂x, B = ∂f/∂u) at the state `x` under the force `f`, from the symbolic
/// Jacobians, as an on-board LQR or MPC would take it.
///
/// # Errors
/// When the dynamics fail at `x`.
pub fn cart_pole_linearization(x: &SVector<f64, 4>, f: f64) -> Result<Linearization<f64, 4, 1>, DynamicsError> {
    CartPole::new().linearize(0.0, x, &SVector::from([f]))
}

/// The gravity torques of the three-link chain at `q`.
#[must_use]
pub fn chain_gravity(q: &SVector<f64, 3>) -> SVector<f64, 3> {
    Chain3::new().gravity(q)
}

/// The values the no-std build computes, with nalgebra's functions from libm, against closed forms and recorded
/// Pinocchio data. Run on the host: `cargo test --lib`.
#[cfg(test)]
mod tests {
    extern crate std;

    use std::vec::Vec;

    use super::*;

    /// The largest |a − b| over the entries, relative to the largest |b| (or 1 when smaller).
    fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
        (a - b).amax() / b.amax().max(1.0)
    }

    /// The textbook's mass matrix of the double pendulum with unit masses and lengths, `th2` relative.
    fn pendulum_mass_closed_form(th2: f64) -> SMatrix<f64, 2, 2> {
        let c = th2.cos();
        SMatrix::<f64, 2, 2>::new(3.0 + 2.0 * c, 1.0 + c, 1.0 + c, 1.0)
    }

    #[test]
    fn the_double_pendulum_matches_its_closed_form_in_f32_and_f64() {
        let g = 9.81;
        for (th1, th2) in [(0.0_f64, 0.0_f64), (0.3, -0.2), (2.5, 1.9), (-1.2, 3.0)] {
            let m = pendulum_mass_closed_form(th2);
            let m32 = pendulum_mass_matrix(&SVector::<f32, 2>::new(th1 as f32, th2 as f32)).map(f64::from);
            assert!(rel(&m32, &m) < 1e-6, "f32 mass matrix {m32} against {m}");
            // At rest without torques, M q̈ = −g(q) with g = ((m1 + m2) g l1 sin θ1 + m2 g l2 sin(θ1 + θ2), m2 g l2
            // sin(θ1 + θ2)), solved by Cramer's rule.
            let (s1, s12) = (th1.sin(), (th1 + th2).sin());
            let rhs = SVector::<f64, 2>::new(-(2.0 * g * s1 + g * s12), -g * s12);
            let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
            let expected = SVector::<f64, 2>::new(
                (rhs[0] * m[(1, 1)] - m[(0, 1)] * rhs[1]) / det,
                (m[(0, 0)] * rhs[1] - m[(1, 0)] * rhs[0]) / det,
            );
            let zero = SVector::zeros();
            let qdd =
                pendulum_accelerations(&SVector::<f64, 2>::new(th1, th2), &zero, &zero).expect("regular dynamics");
            assert!(rel(&qdd, &expected) < 1e-12, "accelerations {qdd} against {expected}");
            let x = SVector::<f64, 4>::new(th1, th2, 0.0, 0.0);
            let step = pendulum_euler_step(&x, 1e-3).expect("regular dynamics");
            let expected_step = SVector::<f64, 4>::new(th1, th2, 1e-3 * expected[0], 1e-3 * expected[1]);
            assert!(rel(&step, &expected_step) < 1e-12, "Euler step {step} against {expected_step}");
        }
    }

    #[test]
    fn the_panda_matches_pinocchio() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../data/pinocchio/panda.json");
        let text = std::fs::read_to_string(path).expect("the recorded Pinocchio data");
        let data: serde_json::Value = serde_json::from_str(&text).expect("valid JSON");
        let numbers = |v: &serde_json::Value| -> Vec<f64> {
            let flat = |x: &serde_json::Value| x.as_f64().expect("a number");
            match v.as_array().expect("an array").first() {
                Some(serde_json::Value::Array(_)) => {
                    v.as_array().unwrap().iter().flat_map(|row| row.as_array().unwrap().iter().map(flat)).collect()
                }
                _ => v.as_array().unwrap().iter().map(flat).collect(),
            }
        };
        let states = data["states"].as_array().expect("states");
        assert!(states.len() >= 5, "the reference has {} states", states.len());
        for state in states {
            let q = SVector::<f64, 7>::from_column_slice(&numbers(&state["q"]));
            // Rows first in the file; M is symmetric, so reading it by columns is the same matrix.
            let m = SMatrix::<f64, 7, 7>::from_row_slice(&numbers(&state["M"]));
            let g = SVector::<f64, 7>::from_column_slice(&numbers(&state["g"]));
            let mass = panda_mass_matrix(&q);
            assert!(rel(&mass, &m) < 1e-12, "mass matrix differs from Pinocchio's by {:e}", rel(&mass, &m));
            let gravity = panda_gravity_compensation(&q);
            assert!(rel(&gravity, &g) < 1e-12, "gravity differs from Pinocchio's by {:e}", rel(&gravity, &g));
            // Holding the pose with the gravity torques leaves it at rest.
            let qdd = panda_forward_dynamics(&q, &SVector::zeros(), &g).expect("regular dynamics");
            assert!(qdd.amax() < 1e-9, "the gravity torques accelerate the arm by {qdd}");
        }
    }

    #[test]
    fn the_floating_base_carries_the_whole_mass() {
        // With the base's twist in its own frame, the block of M over the base's linear velocity is the total mass
        // times the identity at every configuration; the total is summed from the URDF's text here.
        let urdf = include_str!("../../../robots/solo12/solo12.urdf");
        let total: f64 = urdf
            .split("<mass value=\"")
            .skip(1)
            .map(|rest| rest.split('"').next().expect("a quoted mass").parse::<f64>().expect("a number"))
            .sum();
        assert!(total > 1.0, "the URDF's masses sum to {total}");
        let (x, y, z, w) = (0.2_f64, -0.5, 0.3, 0.9);
        let norm = (x * x + y * y + z * z + w * w).sqrt();
        let mut q = SVector::<f64, 19>::zeros();
        q.fixed_rows_mut::<7>(0).copy_from_slice(&[0.1, -0.2, 0.3, x / norm, y / norm, z / norm, w / norm]);
        for k in 0..12 {
            q[7 + k] = 0.3 * (k as f64) - 1.5;
        }
        let m = solo_mass_matrix(&q);
        let linear = m.fixed_view::<3, 3>(0, 0).into_owned();
        let expected = SMatrix::<f64, 3, 3>::identity() * total;
        assert!(rel(&linear, &expected) < 1e-12, "linear block {linear} against {total} I");
        assert!(rel(&m, &m.transpose()) < 1e-12, "M is symmetric");
    }

    #[test]
    fn the_cart_poles_linearization_is_the_textbooks_at_the_upright() {
        // Upright at rest: with total mass M = mc + mp and the pole's point mass at l, the textbook's
        // ẍ = (f − b ẋ − mp g θ)/mc and θ̈ = ((M g θ − f + b ẋ)/(mc l)) to first order.
        let (mc, mp, l, g, b) = (1.0, 0.1, 0.5, 9.81, 0.2);
        let lin = cart_pole_linearization(&SVector::zeros(), 0.0).expect("regular dynamics");
        let mut a = SMatrix::<f64, 4, 4>::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        a[(2, 1)] = -mp * g / mc;
        a[(2, 2)] = -b / mc;
        a[(3, 1)] = (mc + mp) * g / (mc * l);
        a[(3, 2)] = b / (mc * l);
        let bu = SMatrix::<f64, 4, 1>::new(0.0, 0.0, 1.0 / mc, -1.0 / (mc * l));
        assert!(rel(&lin.a, &a) < 1e-12, "A = {} against {a}", lin.a);
        assert!(rel(&lin.b, &bu) < 1e-12, "B = {} against {bu}", lin.b);
    }

    #[test]
    fn the_constrained_pendulum_swings_like_the_textbooks() {
        // A unit mass on a unit rod at angle θ from the downward vertical with rate ω: the tangential acceleration
        // is −g sin θ, the centripetal ω² towards the pivot, and the rod pulls with m (g cos θ + ω²) = −2 λ l.
        let (g, theta, omega) = (9.81, 0.7_f64, 1.3);
        let (s, c) = theta.sin_cos();
        let q = SVector::<f64, 2>::new(s, -c);
        let qd = SVector::<f64, 2>::new(c * omega, s * omega);
        let (qdd, lambda) = cartesian_pendulum_accelerations(&q, &qd).expect("regular dynamics");
        let tangential = SVector::<f64, 2>::new(c, s) * (-g * s);
        let centripetal = -q * omega * omega;
        let expected = tangential + centripetal;
        assert!(rel(&qdd, &expected) < 1e-12, "accelerations {qdd} against {expected}");
        let tension = g * c + omega * omega;
        assert!((2.0 * lambda.abs() - tension).abs() < 1e-12 * tension, "λ = {lambda}, tension {tension}");
    }

    #[test]
    fn the_rigid_body_is_validated_without_an_allocator() {
        assert_eq!(racket_validate(1.0, 3.0, 2.0), Ok(()));
        // 1 + 2 < 4: no mass distribution has these moments.
        let err = racket_validate(1.0, 4.0, 2.0).expect_err("the triangle inequality fails");
        assert!(matches!(
            err,
            DynamicsError::InvalidBody { check: lagrange::error::BodyCheck::TriangleInequality, .. }
        ));
        let err = racket_validate(-1.0, 3.0, 2.0).expect_err("a negative moment");
        assert!(matches!(err, DynamicsError::InvalidBody { .. }), "{err}");
    }

    #[test]
    fn the_chains_gravity_is_the_sum_of_the_links_moments() {
        // Unit point masses at the link ends, absolute angles: V = −Σ_j m_j g y_j with y_j = −Σ_{k≤j} l_k cos q_k,
        // so ∂V/∂q_k = g l_k sin q_k Σ_{j≥k} m_j, which is g sin q_k times the number of masses from link k on.
        let q = SVector::<f64, 3>::new(0.4, -0.9, 2.1);
        let g = chain_gravity(&q);
        let expected =
            SVector::<f64, 3>::new(9.81 * q[0].sin() * 3.0, 9.81 * q[1].sin() * 2.0, 9.81 * q[2].sin() * 1.0);
        assert!(rel(&g, &expected) < 1e-12, "gravity {g} against {expected}");
    }
}
