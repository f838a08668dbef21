//! A controller's dynamics without std: a double pendulum declared by its energies and the Franka Emika Panda from
//! its URDF, evaluated by functions a firmware would call every control period.
//!
//! Built for a target without std (`cargo build --target thumbv7em-none-eabihf` in this directory), so that the
//! build fails if the generated code or the runtime reaches for std or an allocator.
#![no_std]

use lagrange::nalgebra::{SMatrix, SVector};
use lagrange::{FirstOrderSystem, Lagrangian, lagrangian, robot};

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
