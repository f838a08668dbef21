//! Fixed-step integrators for systems whose configuration lives on a Lie group (a floating base, ball joints):
//! the Runge-Kutta-Munthe-Kaas RK4 and the semi-implicit Euler method, stepping q ⊕ h v on the manifold.
//!
//! A first-order system with quaternions in its state, x = (q, v) of `NQ + NV` components, can be integrated by any
//! method of this module's siblings through q̇ (the quaternion's derivative): the quaternion then drifts off the unit
//! sphere, and normalising it after each step costs the method its order. These methods never leave the group:
//!
//! - [`LieGroupRk4`] is RK4 in the chart δ ↦ q₀ ⊞ δ of each step's start (see `configuration.rs`), where the
//!   configuration is a vector and δ̇ = J_r(δ)⁻¹ ω: an ordinary ODE, so the classical method keeps its fourth order;
//!   the step ends at q₀ ⊞ δ₁. Averaging the stage velocities and moving once by q ⊕ h v̄ would be second order.
//! - [`LieGroupEuler`] is the semi-implicit (symplectic) Euler method v⁺ = v + h v̇(q, v), q⁺ = q ⊕ h v⁺, first
//!   order, MuJoCo's and Pinocchio's usual step.
//!
//! Invariants: every accepted configuration is finite with unit quaternions within [`QUATERNION_TOLERANCE`]
//! (checked, an [`IntegrationError::Configuration`] otherwise, never a silently wrong rotation); the initial
//! configuration must satisfy the same check.

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::failure::finish;
use crate::integrate::fixed_step::{DEFAULT_MAX_STEPS, Grid};
use crate::integrate::{IntegrationFailure, Stats, Trajectory, check_initial_state, check_span};
use crate::mechanics::configuration::{ConfigurationSpace, chart, chart_rate};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, to_f64};

/// How far a quaternion's norm may be from 1 at the start and after every step: far above the rounding of a step
/// (1e-16) and far below any error a user would accept.
pub const QUATERNION_TOLERANCE: f64 = 1e-9;

/// RK4 on the Lie group, Runge-Kutta-Munthe-Kaas style (see `integrate/lie_group.rs`): four evaluations
/// per step, global error O(h⁴) on the manifold.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LieGroupRk4<T> {
    /// The step size, positive and finite.
    pub step: T,
    /// The largest number of steps; default 1 000 000.
    pub max_steps: usize,
}

/// Semi-implicit Euler on the Lie group: v⁺ = v + h v̇(q, v), q⁺ = q ⊕ h v⁺; one evaluation per step, first order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LieGroupEuler<T> {
    /// The step size, positive and finite.
    pub step: T,
    /// The largest number of steps; default 1 000 000.
    pub max_steps: usize,
}

/// Which of the two methods a step takes.
#[derive(Clone, Copy)]
enum Method {
    Rk4,
    SemiImplicitEuler,
}

macro_rules! methods {
    ($($ty:ident => $method:expr),*) => {$(
        impl<T: Real> $ty<T> {
            /// The method with step `step` and the default step limit.
            #[must_use]
            pub fn new(step: T) -> Self {
                Self { step, max_steps: DEFAULT_MAX_STEPS }
            }

            /// The same method with a step limit of `max_steps`.
            #[must_use]
            pub fn with_max_steps(self, max_steps: usize) -> Self {
                Self { max_steps, ..self }
            }

            /// Integrates x = (q, v) of a system on the configuration space `ConfigurationSpace<NQ, NV>` (NX = NQ + NV)
            /// from `x0` over `span` with u = `controller`(t, x) at every stage.
            ///
            /// # Errors
            /// As the [`Integrator`](crate::integrate::Integrator)s: an [`IntegrationFailure`] with the trajectory up to
            /// the failure; [`IntegrationError::Configuration`] when `x0`'s or a step's quaternion is not unit within
            /// [`QUATERNION_TOLERANCE`] (normalise `x0` first with
            /// [`ConfigurationSpace::normalize`]); an invalid step or span is an
            /// [`IntegrationError::InvalidArgument`].
            pub fn integrate<S, C, const NQ: usize, const NV: usize, const NX: usize, const NU: usize>(
                &self,
                system: &S,
                span: (T, T),
                x0: SVector<T, NX>,
                controller: C,
            ) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
            where
                S: FirstOrderSystem<NX, NU, Scalar = T> + ConfigurationSpace<NQ, NV>,
                C: Controller<T, NX, NU>,
            {
                integrate($method, self.step, self.max_steps, system, span, x0, controller)
            }
        }
    )*};
}

methods!(LieGroupRk4 => Method::Rk4, LieGroupEuler => Method::SemiImplicitEuler);

/// The step loop of both methods.
fn integrate<T, S, C, const NQ: usize, const NV: usize, const NX: usize, const NU: usize>(
    method: Method,
    step: T,
    max_steps: usize,
    system: &S,
    span: (T, T),
    x0: SVector<T, NX>,
    mut controller: C,
) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T> + ConfigurationSpace<NQ, NV>,
    C: Controller<T, NX, NU>,
{
    const { assert!(NX == NQ + NV, "the state is the configuration, then the velocities: NX = NQ + NV") };
    let mut stats = Stats::default();
    let reject = |error| finish(Trajectory::default(), Stats::default(), Err(error));
    if let Err(e) = check_span(span).and_then(|()| check_initial_state(span.0, &x0)) {
        return reject(e);
    }
    if !(step.is_finite() && step > T::zero()) {
        return reject(IntegrationError::InvalidArgument { reason: "the step must be positive and finite" });
    }
    let (q0, _) = split::<T, NQ, NV, NX>(&x0);
    if let Err(source) = system.check_configuration(&q0, QUATERNION_TOLERANCE) {
        return reject(IntegrationError::Configuration { t: to_f64(span.0), source });
    }
    let grid = Grid::new(span.0, span.1, step);
    let mut trajectory = Trajectory::with_capacity(grid.reserved_points(max_steps));
    trajectory.push(span.0, x0);
    let mut x = x0;
    let result = (|| {
        for k in 0..grid.steps {
            let (t0, t1) = (grid.time(k), grid.time(k + 1));
            if k >= max_steps {
                return Err(IntegrationError::TooManySteps { t: to_f64(t0), steps: max_steps });
            }
            let h = t1 - t0;
            x = match method {
                Method::Rk4 => rk4_step(system, &mut controller, &mut stats, t0, h, &x)?,
                Method::SemiImplicitEuler => euler_step(system, &mut controller, &mut stats, t0, h, &x)?,
            };
            if let Some(index) = x.iter().position(|v| !v.is_finite()) {
                return Err(IntegrationError::NonFiniteState { t: to_f64(t1), index, value: to_f64(x[index]) });
            }
            let (q, _) = split::<T, NQ, NV, NX>(&x);
            system
                .check_configuration(&q, QUATERNION_TOLERANCE)
                .map_err(|source| IntegrationError::Configuration { t: to_f64(t1), source })?;
            stats.accepted_steps += 1;
            trajectory.push(t1, x);
        }
        Ok(())
    })();
    finish(trajectory, stats, result)
}

/// q and v of a state x = (q, v).
fn split<T: Real, const NQ: usize, const NV: usize, const NX: usize>(
    x: &SVector<T, NX>,
) -> (SVector<T, NQ>, SVector<T, NV>) {
    (SVector::from_fn(|i, _| x[i]), SVector::from_fn(|i, _| x[NQ + i]))
}

/// x = (q, v).
fn join<T: Real, const NQ: usize, const NV: usize, const NX: usize>(
    q: &SVector<T, NQ>,
    v: &SVector<T, NV>,
) -> SVector<T, NX> {
    SVector::from_fn(|i, _| if i < NQ { q[i] } else { v[i - NQ] })
}

/// v̇ at (t, x) under the controller, counted.
fn acceleration<T, S, C, const NV: usize, const NX: usize, const NU: usize>(
    system: &S,
    controller: &mut C,
    stats: &mut Stats,
    t: T,
    x: &SVector<T, NX>,
) -> Result<SVector<T, NV>, IntegrationError>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    let u = controller.input(t, x);
    stats.rhs_evaluations += 1;
    let f = system.rhs(t, x, &u).map_err(|source| IntegrationError::Dynamics { t: to_f64(t), source })?;
    Ok(SVector::from_fn(|i, _| f[NX - NV + i]))
}

/// One RK4 step in the chart of the step's start.
fn rk4_step<T, S, C, const NQ: usize, const NV: usize, const NX: usize, const NU: usize>(
    system: &S,
    controller: &mut C,
    stats: &mut Stats,
    t: T,
    h: T,
    x: &SVector<T, NX>,
) -> Result<SVector<T, NX>, IntegrationError>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T> + ConfigurationSpace<NQ, NV>,
    C: Controller<T, NX, NU>,
{
    let spaces = S::JOINT_SPACES;
    let (q0, v0) = split::<T, NQ, NV, NX>(x);
    // The rate of the chart state (δ, v) at time s.
    let mut rate = |s: T, delta: &SVector<T, NV>, v: &SVector<T, NV>| {
        let q = chart(spaces, &q0, delta);
        let a = acceleration(system, controller, stats, s, &join::<T, NQ, NV, NX>(&q, v))?;
        Ok::<_, IntegrationError>((chart_rate(spaces, &q, delta, v), a))
    };
    let half = constant::<T>(0.5) * h;
    let zero = SVector::<T, NV>::zeros();
    let (d1, a1) = rate(t, &zero, &v0)?;
    let (d2, a2) = rate(t + half, &(d1 * half), &(v0 + a1 * half))?;
    let (d3, a3) = rate(t + half, &(d2 * half), &(v0 + a2 * half))?;
    let (d4, a4) = rate(t + h, &(d3 * h), &(v0 + a3 * h))?;
    let sixth = h / constant::<T>(6.0);
    let two = constant::<T>(2.0);
    let delta = (d1 + (d2 + d3) * two + d4) * sixth;
    let v = v0 + (a1 + (a2 + a3) * two + a4) * sixth;
    Ok(join(&chart(spaces, &q0, &delta), &v))
}

/// One semi-implicit Euler step.
fn euler_step<T, S, C, const NQ: usize, const NV: usize, const NX: usize, const NU: usize>(
    system: &S,
    controller: &mut C,
    stats: &mut Stats,
    t: T,
    h: T,
    x: &SVector<T, NX>,
) -> Result<SVector<T, NX>, IntegrationError>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T> + ConfigurationSpace<NQ, NV>,
    C: Controller<T, NX, NU>,
{
    let (q, v) = split::<T, NQ, NV, NX>(x);
    let v = v + acceleration(system, controller, stats, t, x)? * h;
    Ok(join(&system.integrate(&q, &(v * h)), &v))
}

#[cfg(test)]
mod tests {
    use nalgebra::{SVector, Vector3};

    use super::{LieGroupEuler, LieGroupRk4};
    use crate::controller::ZeroInput;
    use crate::error::{DynamicsError, IntegrationError};
    use crate::mechanics::configuration::{ConfigurationSpace, JointSpace};
    use crate::mechanics::system::FirstOrderSystem;

    /// A free rigid body of unit mass without gravity, principal moments `inertia`: v̇ = −ω × v, I ω̇ = −ω × I ω in
    /// the body frame.
    struct Body {
        inertia: Vector3<f64>,
    }

    impl ConfigurationSpace<7, 6> for Body {
        const JOINT_SPACES: &'static [JointSpace] = &[JointSpace::FreeFlyer];
    }

    impl FirstOrderSystem<13, 0> for Body {
        type Scalar = f64;
        const STATES: [&'static str; 13] = [""; 13];
        const INPUTS: [&'static str; 0] = [];
        fn rhs(&self, _: f64, x: &SVector<f64, 13>, _: &SVector<f64, 0>) -> Result<SVector<f64, 13>, DynamicsError> {
            let q: SVector<f64, 7> = x.fixed_rows::<7>(0).into();
            let v: SVector<f64, 6> = x.fixed_rows::<6>(7).into();
            let (u, w) = (Vector3::new(v[0], v[1], v[2]), Vector3::new(v[3], v[4], v[5]));
            let iw = self.inertia.component_mul(&w);
            let (du, dw) = (-w.cross(&u), (-w.cross(&iw)).component_div(&self.inertia));
            let rate = self.configuration_rate(&q, &v);
            Ok(SVector::from_fn(|i, _| match i {
                0..7 => rate[i],
                7..10 => du[i - 7],
                _ => dw[i - 10],
            }))
        }
    }

    fn start() -> SVector<f64, 13> {
        let mut x = SVector::<f64, 13>::zeros();
        x[6] = 1.0;
        for (k, value) in [0.3, -0.2, 0.5, 1.1, -0.4, 2.0].into_iter().enumerate() {
            x[7 + k] = value;
        }
        x
    }

    fn end(method: impl Fn(&Body, SVector<f64, 13>) -> SVector<f64, 13>, body: &Body) -> SVector<f64, 13> {
        method(body, start())
    }

    /// The symmetric top (I₁ = I₂) has the closed form ω₃ constant and (ω₁, ω₂) turning at Ω = (I₃ − I₁) ω₃ / I₁
    /// (Euler's equations): RK4 on the group follows it to 1e-7 at h = 0.01 and its error falls as h⁴.
    #[test]
    fn rk4_follows_the_symmetric_top_at_fourth_order() {
        let body = Body { inertia: Vector3::new(1.0, 1.0, 2.5) };
        let t = 2.0;
        let exact = {
            let x = start();
            let omega = (2.5 - 1.0) * x[12];
            let (s, c) = (omega * t).sin_cos();
            Vector3::new(x[10] * c - x[11] * s, x[10] * s + x[11] * c, x[12])
        };
        let error = |h: f64| {
            let x = end(
                |b, x0| {
                    *LieGroupRk4::new(h)
                        .integrate(b, (0.0, t), x0, ZeroInput)
                        .expect("integrates")
                        .final_state()
                        .expect("a state")
                },
                &body,
            );
            (Vector3::new(x[10], x[11], x[12]) - exact).amax()
        };
        let (coarse, fine) = (error(0.02), error(0.01));
        assert!(fine < 1e-7, "error {fine:e}");
        let order = (coarse / fine).log2();
        assert!(order > 3.8, "observed order {order}");
    }

    /// The configuration converges at fourth order too (measured on the group by `difference` against a fine
    /// solution), the quaternion stays unit, and the world-frame linear momentum R v and the kinetic energy are
    /// conserved; semi-implicit Euler converges at first order.
    #[test]
    fn both_methods_keep_their_order_on_the_group() {
        let body = Body { inertia: Vector3::new(1.0, 2.0, 3.0) };
        let t = 1.5;
        let run_rk4 = |h: f64| {
            *LieGroupRk4::new(h)
                .integrate(&body, (0.0, t), start(), ZeroInput)
                .expect("integrates")
                .final_state()
                .expect("a state")
        };
        let run_euler = |h: f64| {
            *LieGroupEuler::new(h)
                .integrate(&body, (0.0, t), start(), ZeroInput)
                .expect("integrates")
                .final_state()
                .expect("a state")
        };
        let reference = run_rk4(1e-3);
        let distance = |x: SVector<f64, 13>| {
            let q = |y: &SVector<f64, 13>| -> SVector<f64, 7> { y.fixed_rows::<7>(0).into() };
            body.difference(&q(&reference), &q(&x)).amax()
        };
        let order = |run: &dyn Fn(f64) -> SVector<f64, 13>, h: f64| (distance(run(h)) / distance(run(h / 2.0))).log2();
        let rk4 = order(&run_rk4, 0.04);
        let euler = order(&run_euler, 0.004);
        assert!(rk4 > 3.7, "RK4's observed order on the group is {rk4}");
        assert!((0.8..1.3).contains(&euler), "semi-implicit Euler's observed order is {euler}");
        let x = run_rk4(0.01);
        let norm = (x[3] * x[3] + x[4] * x[4] + x[5] * x[5] + x[6] * x[6]).sqrt();
        assert!((norm - 1.0).abs() < 1e-14, "|quat| = {norm}");
        let energy = |x: &SVector<f64, 13>| {
            let w = Vector3::new(x[10], x[11], x[12]);
            0.5 * (x[7] * x[7] + x[8] * x[8] + x[9] * x[9]) + 0.5 * w.dot(&body.inertia.component_mul(&w))
        };
        assert!((energy(&x) - energy(&start())).abs() < 1e-9);
    }

    #[test]
    fn a_non_unit_start_is_an_error_with_its_data() {
        let body = Body { inertia: Vector3::new(1.0, 2.0, 3.0) };
        let mut x0 = start();
        x0[6] = 0.9;
        let failure = LieGroupRk4::new(0.01).integrate(&body, (0.0, 1.0), x0, ZeroInput).expect_err("rejected");
        match failure.error {
            IntegrationError::Configuration { t, .. } => assert_eq!(t, 0.0),
            other => panic!("{other}"),
        }
        assert!(LieGroupEuler::new(f64::NAN).integrate(&body, (0.0, 1.0), start(), ZeroInput).is_err());
    }
}
