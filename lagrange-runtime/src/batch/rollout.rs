//! The bare fixed-step rollout: semi-implicit Euler or RK4 on a mechanical system's forward dynamics, written
//! straight into the batch's buffer, for throughput (MuJoCo's `rollout`).

use nalgebra::SVector;

use crate::batch::dispatch::Level;
use crate::batch::ensemble::Ensemble;
use crate::batch::error::BatchError;
use crate::batch::schedule::{self, Block, Progress, Schedule};
use crate::error::{DynamicsError, IntegrationError};
use crate::integrate::Stats;
use crate::mechanics::actuated::Actuated;
use crate::mechanics::system::Lagrangian;
use crate::scalar::{Real, constant, to_f64};

/// The fixed-step method of a [`Rollout`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// Semi-implicit (symplectic) Euler, MuJoCo's default `Euler`: q̈ = M(q)⁻¹(τ − b(q, q̇)), then
    /// q̇ ← q̇ + h q̈ and q ← q + h q̇ with the new velocity. One evaluation of the forward dynamics per step,
    /// first order, and for a system without dissipation its energy error stays bounded over long runs.
    SemiImplicitEuler,
    /// The classical fourth-order Runge-Kutta method on x = (q, q̇), MuJoCo's `RK4`: four evaluations of the
    /// forward dynamics per step, the input held over the step.
    Rk4,
}

/// Many episodes of a mechanical system with a fixed step, each from its own initial state, over every core.
///
/// This is the fast path of a batch: no [`Trajectory`](crate::integrate::Trajectory) and no controller, only the forward
/// dynamics of [`Lagrangian`] in a loop of `steps` steps of size `step`, under zero input or an open-loop input
/// sequence held over each step (zero-order hold): generalized forces τ ([`run`](Rollout::run)), or inputs u
/// through the system's generalized force, its declared forces included
/// ([`run_actuated`](Rollout::run_actuated)); every `record_every`-th state stored into the [`Ensemble`]. The
/// state layout is the phase space x = (q, q̇) of the generated systems, so `NX = 2N`.
///
/// [`run_lanes`](Rollout::run_lanes) steps four members per call of a generated system's lane forward dynamics
/// (`lagrange_runtime::lanes`), with the same results bit for bit; both choose at run time between code compiled for
/// the build's target and for AVX2.
///
/// A member stops at the first step whose forward dynamics fail
/// ([`IntegrationError::Dynamics`], at the time of the failed stage) or whose new state is not finite
/// ([`IntegrationError::NonFiniteState`]); the others go on.
///
/// ```
/// use lagrange_runtime::batch::Rollout;
/// # use lagrange_runtime::{Lagrangian, linalg};
/// # use nalgebra::{SMatrix, SVector, Vector1, Vector2};
/// # /// A unit mass on a unit spring: M = 1, b = q.
/// # struct Spring;
/// # impl Lagrangian<1> for Spring {
/// #     type Scalar = f64;
/// #     const COORDINATES: [&'static str; 1] = ["q"];
/// #     fn mass_matrix(&self, _q: &Vector1<f64>) -> SMatrix<f64, 1, 1> { SMatrix::identity() }
/// #     fn coriolis_matrix(&self, _q: &Vector1<f64>, _qd: &Vector1<f64>) -> SMatrix<f64, 1, 1> { SMatrix::zeros() }
/// #     fn coriolis_vector(&self, _q: &Vector1<f64>, _qd: &Vector1<f64>) -> Vector1<f64> { Vector1::zeros() }
/// #     fn gravity(&self, q: &Vector1<f64>) -> Vector1<f64> { *q }
/// #     fn dissipation_function(&self, _q: &Vector1<f64>, _qd: &Vector1<f64>) -> f64 { 0.0 }
/// #     fn dissipation_force(&self, _q: &Vector1<f64>, _qd: &Vector1<f64>) -> Vector1<f64> { Vector1::zeros() }
/// #     fn kinetic_energy(&self, _q: &Vector1<f64>, qd: &Vector1<f64>) -> f64 { 0.5 * qd[0] * qd[0] }
/// #     fn potential_energy(&self, q: &Vector1<f64>) -> f64 { 0.5 * q[0] * q[0] }
/// #     fn energy_function(&self, q: &Vector1<f64>, qd: &Vector1<f64>) -> f64 { self.total_energy(q, qd) }
/// #     fn mass_matrix_and_bias(&self, q: &Vector1<f64>, _qd: &Vector1<f64>) -> (SMatrix<f64, 1, 1>, Vector1<f64>) {
/// #         (SMatrix::identity(), *q)
/// #     }
/// # }
///
/// // 1000 steps of 2 ms from 64 initial states, every state kept.
/// let initial: Vec<SVector<f64, 2>> = (0..64).map(|i| Vector2::new(f64::from(i) / 64.0, 0.0)).collect();
/// let ensemble = Rollout::rk4(2e-3, 1000).run(&Spring, &initial, None)?;
/// assert_eq!((ensemble.members(), ensemble.samples()), (64, 1001));
/// assert!((ensemble.final_state(32).unwrap()[0] - 0.5 * 2.0_f64.cos()).abs() < 1e-10);
/// # Ok::<(), lagrange_runtime::batch::BatchError>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rollout<T> {
    pub(crate) method: Method,
    pub(crate) step: T,
    pub(crate) steps: usize,
    pub(crate) t0: T,
    pub(crate) record_every: usize,
    pub(crate) schedule: Schedule,
}

impl<T: Real> Rollout<T> {
    /// `steps` steps of size `step` by `method` from t = 0, every state kept, in the current rayon pool, with a
    /// progress bar when stderr is a terminal.
    pub fn new(method: Method, step: T, steps: usize) -> Self {
        Self { method, step, steps, t0: T::zero(), record_every: 1, schedule: Schedule::default() }
    }

    /// `steps` semi-implicit Euler steps of size `step` ([`Method::SemiImplicitEuler`]).
    pub fn semi_implicit_euler(step: T, steps: usize) -> Self {
        Self::new(Method::SemiImplicitEuler, step, steps)
    }

    /// `steps` RK4 steps of size `step` ([`Method::Rk4`]).
    pub fn rk4(step: T, steps: usize) -> Self {
        Self::new(Method::Rk4, step, steps)
    }

    /// The same rollout starting at time `t0`: it labels the samples, and a generalized force that depends on time
    /// ([`run_actuated`](Self::run_actuated)) reads it; the Lagrangian itself is time-invariant.
    #[must_use]
    pub fn starting_at(self, t0: T) -> Self {
        Self { t0, ..self }
    }

    /// The same rollout keeping the initial state, every `every`-th state and the last one; zero is rejected when
    /// it runs.
    #[must_use]
    pub fn recording_every(self, every: usize) -> Self {
        Self { record_every: every, ..self }
    }

    /// The same rollout in a pool of its own of `threads` threads, built for each run; zero is rejected when it
    /// runs.
    #[must_use]
    pub fn with_threads(self, threads: usize) -> Self {
        Self { schedule: Schedule { threads: Some(threads), ..self.schedule }, ..self }
    }

    /// The same rollout with the progress bar shown or hidden.
    #[must_use]
    pub fn with_progress(self, progress: Progress) -> Self {
        Self { schedule: Schedule { progress, ..self.schedule }, ..self }
    }

    /// The number of samples per member: the initial state, every `record_every`-th state and the last one.
    #[must_use]
    pub fn samples(&self) -> usize {
        let every = self.record_every.max(1);
        self.steps / every + 1 + usize::from(!self.steps.is_multiple_of(every))
    }

    /// Rolls `system` out from each of the `initial` states.
    ///
    /// `controls`, when given, holds the generalized forces τ of every member at every step, member-major:
    /// `controls[(m · steps + k) · N + i]` is τᵢ of member `m` over step `k` (MuJoCo's layout), so
    /// `initial.len() · steps · N` values; `None` is τ = 0.
    ///
    /// # Errors
    /// A [`BatchError`] when the step is not positive and finite, `t0` is not finite, `record_every` or the thread
    /// count is zero, `controls` has the wrong length, or the buffer would be too large; a member's own failure is in
    /// the ensemble's [`failures`](Ensemble::failures).
    pub fn run<S, const N: usize, const NX: usize>(
        &self,
        system: &S,
        initial: &[SVector<T, NX>],
        controls: Option<&[T]>,
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: Lagrangian<N, Scalar = T> + Sync,
    {
        self.roll(initial.len(), |_| system, initial, controls)
    }

    /// Rolls out one system per member, `systems[m]` (its own parameters) from `initial[m]`; `controls` as in
    /// [`run`](Self::run).
    ///
    /// # Errors
    /// As [`run`](Self::run), and [`BatchError::LengthMismatch`] when `systems` and `initial` differ in length.
    pub fn run_each<S, const N: usize, const NX: usize>(
        &self,
        systems: &[S],
        initial: &[SVector<T, NX>],
        controls: Option<&[T]>,
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: Lagrangian<N, Scalar = T> + Sync,
    {
        if systems.len() != initial.len() {
            return Err(BatchError::LengthMismatch {
                argument: "systems",
                expected: initial.len(),
                found: systems.len(),
            });
        }
        self.roll(initial.len(), |m| &systems[m], initial, controls)
    }

    /// The checks, then every member's episode.
    fn roll<'s, S, const N: usize, const NX: usize>(
        &self,
        members: usize,
        system_of: impl Fn(usize) -> &'s S + Sync,
        initial: &[SVector<T, NX>],
        controls: Option<&[T]>,
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: Lagrangian<N, Scalar = T> + Sync + 's,
    {
        let per_member = self.check::<N, NX>(members, controls)?;
        let level = Level::detect();
        schedule::run(self.schedule, self.times(), members, |m, block: &mut Block<'_, T, NX>| {
            run_episode(level, &self.episode(system_of(m), controls, per_member, m), &initial[m], block)
        })
    }

    /// Rolls `system` out from each of the `initial` states under its inputs u, through its generalized force
    /// Q(t, q, q̇, u) ([`Actuated::generalized_force`]: the declaration's `forces`, its input map, its
    /// dissipation): at every stage q̈ = M⁻¹ (Q − b), the input held over each step (zero-order hold) and the
    /// stage's time passed to Q.
    ///
    /// This is the rollout of a system declared with `inputs` or `forces` (a cart pushed by its force, Coulomb
    /// friction, a saturated spring), where [`run`](Self::run) takes the generalized forces τ themselves and so
    /// leaves the declared forces out. `inputs`, when given, holds u of every member at every step,
    /// member-major: `inputs[(m · steps + k) · NU + i]` is uᵢ of member `m` over step `k`; `None` is u = 0, the
    /// forces still acting.
    ///
    /// # Errors
    /// As [`run`](Self::run), with `inputs` in place of `controls`.
    pub fn run_actuated<S, const N: usize, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        initial: &[SVector<T, NX>],
        inputs: Option<&[T]>,
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: Lagrangian<N, Scalar = T> + Actuated<N, NX, NU, Scalar = T> + Sync,
    {
        let members = initial.len();
        let per_member = self.check_width::<N, NX>(members, inputs, NU)?;
        let level = Level::detect();
        schedule::run(self.schedule, self.times(), members, |m, block: &mut Block<'_, T, NX>| {
            let drive =
                Forced::<T, S, NX, NU> { system, inputs: inputs.map(|u| &u[m * per_member..(m + 1) * per_member]) };
            run_episode(level, &Episode { rollout: self, drive }, &initial[m], block)
        })
    }

    /// The checks of every rollout: the step, the initial time, `record_every` and the length of `controls` (whose
    /// values per member it returns).
    pub(crate) fn check<const N: usize, const NX: usize>(
        &self,
        members: usize,
        controls: Option<&[T]>,
    ) -> Result<usize, BatchError> {
        self.check_width::<N, NX>(members, controls, N)
    }

    /// [`check`](Self::check) for inputs of `width` values per step.
    fn check_width<const N: usize, const NX: usize>(
        &self,
        members: usize,
        controls: Option<&[T]>,
        width: usize,
    ) -> Result<usize, BatchError> {
        const { assert!(NX == 2 * N, "a rollout's state is x = (q, q̇): NX must be twice the coordinates N") };
        if !(self.step > T::zero() && self.step.is_finite()) {
            return Err(BatchError::InvalidArgument { reason: "the step must be positive and finite" });
        }
        if !self.t0.is_finite() {
            return Err(BatchError::InvalidArgument { reason: "the initial time must be finite" });
        }
        if self.record_every == 0 {
            return Err(BatchError::InvalidArgument { reason: "`record_every` must be at least 1" });
        }
        let per_member =
            self.steps.checked_mul(width).ok_or(BatchError::TooLarge { members, samples: self.steps, width })?;
        if let Some(controls) = controls {
            let expected =
                per_member.checked_mul(members).ok_or(BatchError::TooLarge { members, samples: self.steps, width })?;
            if controls.len() != expected {
                return Err(BatchError::LengthMismatch { argument: "controls", expected, found: controls.len() });
            }
        }
        Ok(per_member)
    }

    /// The sample times.
    pub(crate) fn times(&self) -> Vec<T> {
        (0..self.samples()).map(|j| self.t0 + self.step * constant::<T>(self.sample_step(j) as f64)).collect()
    }

    /// Member `m`'s episode of `system` under its part of `controls`, `per_member` values each.
    pub(crate) fn episode<'a, S>(
        &'a self,
        system: &'a S,
        controls: Option<&'a [T]>,
        per_member: usize,
        m: usize,
    ) -> Episode<'a, T, Torques<'a, T, S>> {
        Episode {
            rollout: self,
            drive: Torques { system, inputs: controls.map(|c| &c[m * per_member..(m + 1) * per_member]) },
        }
    }

    /// The step index of sample `j`.
    fn sample_step(&self, j: usize) -> usize {
        (j * self.record_every).min(self.steps)
    }
}

/// One member's episode: the rollout's options, and its system with its inputs.
pub(crate) struct Episode<'a, T, D> {
    pub(crate) rollout: &'a Rollout<T>,
    pub(crate) drive: D,
}

/// How a member's q̈ follows from its state and its input over a step: the generalized forces τ themselves
/// ([`Torques`]), or inputs u through the system's generalized force ([`Forced`]).
pub(crate) trait Drive<T: Real, const N: usize> {
    /// The input held over one step.
    type Input;

    /// The input over step `k`.
    fn input(&self, k: usize) -> Self::Input;

    /// q̈ at (q, q̇) and the stage time `t` under `input`, by the forward dynamics compiled for `level`.
    ///
    /// # Errors
    /// The forward dynamics' error.
    fn acceleration(
        &self,
        level: Level,
        t: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        input: &Self::Input,
    ) -> Result<SVector<T, N>, DynamicsError>;
}

/// A member driven by generalized forces τ, `steps · N` values, or none for τ = 0.
pub(crate) struct Torques<'a, T, S> {
    pub(crate) system: &'a S,
    pub(crate) inputs: Option<&'a [T]>,
}

impl<T: Real, S: Lagrangian<N, Scalar = T>, const N: usize> Drive<T, N> for Torques<'_, T, S> {
    type Input = SVector<T, N>;

    #[inline(always)]
    fn input(&self, k: usize) -> SVector<T, N> {
        step_input(self.inputs, k)
    }

    #[inline(always)]
    fn acceleration(
        &self,
        level: Level,
        _t: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        tau: &SVector<T, N>,
    ) -> Result<SVector<T, N>, DynamicsError> {
        forward_dynamics_at(level, self.system, q, qd, tau)
    }
}

/// A member driven by inputs u through its generalized force Q(t, q, q̇, u), `steps · NU` values, or none for
/// u = 0.
pub(crate) struct Forced<'a, T, S, const NX: usize, const NU: usize> {
    pub(crate) system: &'a S,
    pub(crate) inputs: Option<&'a [T]>,
}

impl<T: Real, S, const N: usize, const NX: usize, const NU: usize> Drive<T, N> for Forced<'_, T, S, NX, NU>
where
    S: Lagrangian<N, Scalar = T> + Actuated<N, NX, NU, Scalar = T>,
{
    type Input = SVector<T, NU>;

    #[inline(always)]
    fn input(&self, k: usize) -> SVector<T, NU> {
        step_input(self.inputs, k)
    }

    #[inline(always)]
    fn acceleration(
        &self,
        level: Level,
        t: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        u: &SVector<T, NU>,
    ) -> Result<SVector<T, N>, DynamicsError> {
        let tau = Actuated::generalized_force(self.system, t, q, qd, u);
        forward_dynamics_at(level, self.system, q, qd, &tau)
    }
}

/// The input over step `k` of a member's inputs, `W` values per step; zero without inputs.
#[inline(always)]
fn step_input<T: Real, const W: usize>(inputs: Option<&[T]>, k: usize) -> SVector<T, W> {
    match inputs {
        Some(inputs) => SVector::<T, W>::from_column_slice(&inputs[k * W..(k + 1) * W]),
        None => SVector::zeros(),
    }
}

/// `system`'s forward dynamics at `level`: at [`Level::Avx2`] its
/// [`forward_dynamics_inline`](Lagrangian::forward_dynamics_inline) compiled for AVX2 and FMA, so that a robot's
/// forward dynamics, too long for LLVM to inline into the loop, runs with the three-operand instructions in a
/// default build as well; the same arithmetic, so the same bits.
#[inline(always)]
fn forward_dynamics_at<T: Real, S: Lagrangian<N, Scalar = T>, const N: usize>(
    level: Level,
    system: &S,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
) -> Result<SVector<T, N>, DynamicsError> {
    match level {
        Level::Build => system.forward_dynamics(q, qd, tau),
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: `Level::Avx2` is made only by `Level::detect`, after `is_x86_feature_detected!` found AVX2 and
        // FMA on this CPU, which is all that `forward_dynamics_avx2` requires of its caller.
        Level::Avx2 => unsafe { crate::mechanics::features::forward_dynamics_avx2(system, q, qd, tau) },
    }
}

impl<T: Real, D> Episode<'_, T, D> {
    /// Runs the episode from `x0` with the forward dynamics of `level`, writing every recorded state into `block`;
    /// inlined into the two functions of [`run_episode`], each compiled for its own target features.
    #[inline(always)]
    pub(crate) fn run<const N: usize, const NX: usize>(
        &self,
        level: Level,
        x0: &SVector<T, NX>,
        block: &mut Block<'_, T, NX>,
    ) -> Result<(), IntegrationError>
    where
        D: Drive<T, N>,
    {
        let Rollout { method, step: h, steps, t0, record_every, .. } = *self.rollout;
        if let Some((index, value)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(IntegrationError::NonFiniteState { t: to_f64(t0), index, value: to_f64(*value) });
        }
        let mut q: SVector<T, N> = x0.fixed_rows::<N>(0).into_owned();
        let mut qd: SVector<T, N> = x0.fixed_rows::<N>(N).into_owned();
        block.push(&[q.as_slice(), qd.as_slice()]);
        let evaluations = match method {
            Method::SemiImplicitEuler => 1,
            Method::Rk4 => 4,
        };
        let mut stats = Stats::default();
        let outcome = (|| {
            for k in 0..steps {
                let t = t0 + h * constant::<T>(k as f64);
                let input = self.drive.input(k);
                (q, qd) = match method {
                    Method::SemiImplicitEuler => self.euler_step(level, t, h, &q, &qd, &input)?,
                    Method::Rk4 => self.rk4_step(level, t, h, &q, &qd, &input)?,
                };
                stats.rhs_evaluations += evaluations;
                stats.accepted_steps += 1;
                let t_next = t0 + h * constant::<T>((k + 1) as f64);
                check_state(t_next, &q, &qd)?;
                if (k + 1) % record_every == 0 || k + 1 == steps {
                    block.push(&[q.as_slice(), qd.as_slice()]);
                }
            }
            Ok(())
        })();
        block.count(stats);
        outcome
    }

    /// q̈ at (q, q̇) under the step's input, by the forward dynamics of `level`, a failure reported at the stage
    /// time `t`.
    #[inline(always)]
    fn acceleration<const N: usize>(
        &self,
        level: Level,
        t: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        input: &D::Input,
    ) -> Result<SVector<T, N>, IntegrationError>
    where
        D: Drive<T, N>,
    {
        self.drive
            .acceleration(level, t, q, qd, input)
            .map_err(|source| IntegrationError::Dynamics { t: to_f64(t), source })
    }

    /// One semi-implicit Euler step: the velocity first, then the coordinates with the new velocity.
    #[inline(always)]
    fn euler_step<const N: usize>(
        &self,
        level: Level,
        t: T,
        h: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        input: &D::Input,
    ) -> Result<(SVector<T, N>, SVector<T, N>), IntegrationError>
    where
        D: Drive<T, N>,
    {
        let qdd = self.acceleration(level, t, q, qd, input)?;
        let qd_next = qd + qdd * h;
        Ok((q + qd_next * h, qd_next))
    }

    /// One classical RK4 step on x = (q, q̇), whose derivative is (q̇, q̈): the stages' coordinate slopes are their
    /// velocities, so only the accelerations are evaluated.
    #[inline(always)]
    fn rk4_step<const N: usize>(
        &self,
        level: Level,
        t: T,
        h: T,
        q: &SVector<T, N>,
        qd: &SVector<T, N>,
        input: &D::Input,
    ) -> Result<(SVector<T, N>, SVector<T, N>), IntegrationError>
    where
        D: Drive<T, N>,
    {
        let half = h * constant::<T>(0.5);
        let sixth = h / constant::<T>(6.0);
        let two = constant::<T>(2.0);
        let a1 = self.acceleration(level, t, q, qd, input)?;
        let (q2, v2) = (q + qd * half, qd + a1 * half);
        let a2 = self.acceleration(level, t + half, &q2, &v2, input)?;
        let (q3, v3) = (q + v2 * half, qd + a2 * half);
        let a3 = self.acceleration(level, t + half, &q3, &v3, input)?;
        let (q4, v4) = (q + v3 * h, qd + a3 * h);
        let a4 = self.acceleration(level, t + h, &q4, &v4, input)?;
        let q_next = q + (qd + (v2 + v3) * two + v4) * sixth;
        let qd_next = qd + (a1 + (a2 + a3) * two + a4) * sixth;
        Ok((q_next, qd_next))
    }
}

/// Rejects a state with NaN or an infinite component, numbered as in x = (q, q̇).
fn check_state<T: Real, const N: usize>(t: T, q: &SVector<T, N>, qd: &SVector<T, N>) -> Result<(), IntegrationError> {
    match q.iter().chain(qd.iter()).enumerate().find(|(_, v)| !v.is_finite()) {
        Some((index, value)) => Err(IntegrationError::NonFiniteState { t: to_f64(t), index, value: to_f64(*value) }),
        None => Ok(()),
    }
}

/// A scalar member's episode at `level`: the whole loop compiled again for AVX2 and FMA, calling the forward
/// dynamics compiled for them too, which LLVM inlines into the loop where it is short.
#[inline(always)]
pub(crate) fn run_episode<T: Real, D: Drive<T, N>, const N: usize, const NX: usize>(
    level: Level,
    episode: &Episode<'_, T, D>,
    x0: &SVector<T, NX>,
    block: &mut Block<'_, T, NX>,
) -> Result<(), IntegrationError> {
    match level {
        Level::Build => episode.run::<N, NX>(Level::Build, x0, block),
        #[cfg(target_arch = "x86_64")]
        #[allow(unsafe_code)]
        // SAFETY: `Level::Avx2` is made only by `Level::detect`, after `is_x86_feature_detected!` found AVX2 and FMA
        // on this CPU, which is all that `run_episode_avx2` requires of its caller.
        Level::Avx2 => unsafe { run_episode_avx2::<T, D, N, NX>(episode, x0, block) },
    }
}

/// A scalar episode compiled for AVX2 and FMA ([`run_episode`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
fn run_episode_avx2<T: Real, D: Drive<T, N>, const N: usize, const NX: usize>(
    episode: &Episode<'_, T, D>,
    x0: &SVector<T, NX>,
    block: &mut Block<'_, T, NX>,
) -> Result<(), IntegrationError> {
    episode.run::<N, NX>(Level::Avx2, x0, block)
}
