//! A quadrotor from its URDF (Iris of the RotorS simulator) on a floating base, hovering under LQR: the hover is
//! linearised in the tangent space of its configuration (position and unit quaternion), the gain comes from the
//! discrete Riccati equation, and RK4 on the Lie group flies it back from a tilted, displaced start.
//!
//! ```text
//! cargo run --release --example quadrotor_hover
//! ```
//!
//! The four rotors are locked (their spin is not modelled); each pushes along the body's z axis with its thrust
//! fₖ at its joint's position and twists the body about z by ±c fₖ, so the inputs enter as a wrench on the base,
//! τ = (Σ fₖ e_z, Σ rₖ × fₖ e_z ± c fₖ e_z), the generalized force of the free flyer's velocities.

use lagrange::controller::Controller;
use lagrange::integrate::LieGroupRk4;
use lagrange::linearize::{Linearization, discrete_lqr, discretize};
use lagrange::multibody::{ConfigurationSpace, JointSpace, Multibody, tangent_jacobians};
use lagrange::nalgebra::{SMatrix, SVector, Vector3};
use lagrange::prelude::*;

robot! {
    /// Iris on a floating base, its rotors locked.
    pub struct Iris {
        urdf: "robots/iris/iris.urdf",
        base: floating,
        locked: [iris__rotor_0_joint, iris__rotor_1_joint, iris__rotor_2_joint, iris__rotor_3_joint],
    }
}

/// The rotors' positions in the body frame (their joints' origins in the file) and spin directions.
const ROTORS: [([f64; 3], f64); 4] = [
    ([0.13, -0.22, 0.023], 1.0),
    ([-0.13, 0.2, 0.023], 1.0),
    ([0.13, 0.22, 0.023], -1.0),
    ([-0.13, -0.2, 0.023], -1.0),
];

/// The ratio of a rotor's drag torque to its thrust, m (RotorS's `rotor_moment_constant` for Iris).
const DRAG: f64 = 0.016;

/// The body wrench of the four thrusts: the map from inputs to the free flyer's generalized force.
pub(crate) fn mixer() -> SMatrix<f64, 6, 4> {
    let mut m = SMatrix::<f64, 6, 4>::zeros();
    for (k, (r, spin)) in ROTORS.iter().enumerate() {
        let thrust = Vector3::z();
        let moment = Vector3::from(*r).cross(&thrust) + thrust * (spin * DRAG);
        m.fixed_view_mut::<3, 1>(0, k).copy_from(&thrust);
        m.fixed_view_mut::<3, 1>(3, k).copy_from(&moment);
    }
    m
}

/// Iris driven by its four thrusts: ẋ = (q̇, v̇) with v̇ the forward dynamics under the mixer's wrench.
pub(crate) struct Thrusted(pub(crate) Iris<f64>);

impl ConfigurationSpace<7, 6> for Thrusted {
    const JOINT_SPACES: &'static [JointSpace] = <Iris<f64> as ConfigurationSpace<7, 6>>::JOINT_SPACES;
}

impl FirstOrderSystem<13, 4> for Thrusted {
    type Scalar = f64;
    const STATES: [&'static str; 13] = Iris::STATES;
    const INPUTS: [&'static str; 4] = ["f0", "f1", "f2", "f3"];
    fn rhs(
        &self,
        _: f64,
        x: &SVector<f64, 13>,
        u: &SVector<f64, 4>,
    ) -> Result<SVector<f64, 13>, lagrange::error::DynamicsError> {
        let (q, v) = Iris::split_state(x);
        let a = self.0.forward_dynamics(&q, &v, &(mixer() * u))?;
        let rate = self.0.configuration_rate(&q, &v);
        Ok(SVector::from_fn(|i, _| if i < 7 { rate[i] } else { a[i - 7] }))
    }
}

/// The outcome of one flight.
pub(crate) struct Flight {
    /// The position error at the end, m.
    pub(crate) position_error: f64,
    /// The attitude error at the end, rad.
    pub(crate) attitude_error: f64,
    /// The spectral radius of the closed loop's discrete linearisation.
    pub(crate) closed_loop_radius: f64,
    /// The hover thrust of each rotor, N.
    pub(crate) hover_thrust: f64,
}

/// Flies Iris for `duration` seconds from a start rolled by `roll` and displaced by `offset`, back to hovering at
/// the origin.
///
/// # Errors
/// A failed linearisation, Riccati iteration or integration.
pub(crate) fn fly(roll: f64, offset: [f64; 3], duration: f64) -> Result<Flight, Box<dyn std::error::Error>> {
    let iris = Iris::<f64>::new();
    let hover: SVector<f64, 7> = iris.neutral();
    let mass = iris.centroidal_momentum_matrix(&hover).column(0).norm();
    let hover_thrust = mass * 9.81 / 4.0;
    let u0 = SVector::<f64, 4>::repeat(hover_thrust);
    let tau0 = mixer() * u0;
    // The tangent-space linearisation of the hover: δ = (δp, δθ) in the chart of the hover, then v.
    let jacobians = tangent_jacobians(&iris, &hover, &SVector::zeros(), &tau0)?;
    let mut a = SMatrix::<f64, 12, 12>::zeros();
    a.fixed_view_mut::<6, 6>(0, 0).copy_from(&jacobians.rate_position);
    a.fixed_view_mut::<6, 6>(0, 6).copy_from(&jacobians.rate_velocity);
    a.fixed_view_mut::<6, 6>(6, 0).copy_from(&jacobians.acceleration_position);
    a.fixed_view_mut::<6, 6>(6, 6).copy_from(&jacobians.acceleration_velocity);
    let mut b = SMatrix::<f64, 12, 4>::zeros();
    b.fixed_view_mut::<6, 4>(6, 0).copy_from(&(jacobians.acceleration_force * mixer()));
    let dt = 0.01;
    let (ad, bd) = discretize(&Linearization { a, b }, dt);
    let weights =
        SVector::<f64, 12>::from_column_slice(&[10.0, 10.0, 10.0, 5.0, 5.0, 5.0, 1.0, 1.0, 1.0, 0.5, 0.5, 0.5]);
    let lqr = discrete_lqr(&ad, &bd, &SMatrix::from_diagonal(&weights), &SMatrix::identity(), 10_000)?;
    let gain = lqr.gain;
    let closed = ad - bd * gain;
    let closed_loop_radius = closed.complex_eigenvalues().iter().map(|e| e.norm()).fold(0.0, f64::max);
    // The state error in the hover's chart: the position difference in the world, the attitude's rotation vector.
    let error = move |x: &SVector<f64, 13>| {
        let (q, v) = Iris::split_state(x);
        let turn = Iris::<f64>::new().difference(&hover, &q);
        SVector::<f64, 12>::from_fn(|i, _| match i {
            0..3 => q[i] - hover[i],
            3..6 => turn[i],
            _ => v[i - 6],
        })
    };
    struct Lqr<E>(SMatrix<f64, 4, 12>, SVector<f64, 4>, E);
    impl<E: Fn(&SVector<f64, 13>) -> SVector<f64, 12>> Controller<f64, 13, 4> for Lqr<E> {
        fn input(&mut self, _: f64, x: &SVector<f64, 13>) -> SVector<f64, 4> {
            self.1 - self.0 * (self.2)(x)
        }
    }
    let mut start = hover;
    let (s, c) = (0.5 * roll).sin_cos();
    start.as_mut_slice()[..7].copy_from_slice(&[offset[0], offset[1], offset[2], s, 0.0, 0.0, c]);
    let x0 = Iris::state(start, SVector::zeros());
    let system = Thrusted(iris);
    let flight = LieGroupRk4::new(1e-3).integrate(&system, (0.0, duration), x0, Lqr(gain, u0, error))?;
    let last = error(flight.final_state().ok_or("an empty flight")?);
    Ok(Flight {
        position_error: last.fixed_rows::<3>(0).norm(),
        attitude_error: last.fixed_rows::<3>(3).norm(),
        closed_loop_radius,
        hover_thrust,
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let flight = fly(0.3, [0.5, -0.3, -0.2], 8.0)?;
    println!(
        "hover thrust {:.4} N per rotor; closed-loop spectral radius {:.4}",
        flight.hover_thrust, flight.closed_loop_radius
    );
    println!(
        "after 8 s from a 0.3 rad roll and 0.6 m away: position error {:.2e} m, attitude error {:.2e} rad",
        flight.position_error, flight.attitude_error
    );
    Ok(())
}
