//! Batches through any [`Integrator`]: many initial states, parameter sets or controllers of one system, sampled on
//! a common output grid.

use nalgebra::SVector;

use crate::batch::ensemble::Ensemble;
use crate::batch::error::BatchError;
use crate::batch::grid::OutputGrid;
use crate::batch::schedule::{self, Block, Progress, Schedule};
use crate::controller::{Controller, ZeroInput};
use crate::error::{DynamicsError, IntegrationError};
use crate::integrate::Integrator;
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, to_f64};

/// What one member of a batch integrates: its system (its own parameters), its initial state and its controller.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Member<S, C, T: Real, const NX: usize> {
    /// The system, with this member's parameters.
    pub system: S,
    /// The initial state, at the first time of the output grid.
    pub x0: SVector<T, NX>,
    /// The controller u(t, x), evaluated at every stage as by [`Integrator::integrate`]; it keeps its own state
    /// from one grid interval to the next.
    pub controller: C,
}

impl<S, T: Real, const NX: usize> Member<S, ZeroInput, T, NX> {
    /// The unforced member: `system` from `x0` with u = 0.
    pub fn free(system: S, x0: SVector<T, NX>) -> Self {
        Self { system, x0, controller: ZeroInput }
    }
}

/// Integrates many members of one system with one integrator, over every core, onto one output grid.
///
/// Each member is integrated from each grid time to the next by [`Integrator::integrate`] and its state at the
/// grid times is written into its block of the [`Ensemble`]. The results are the same, bit for bit, whatever the
/// number of threads, and the same as integrating each member alone over the same grid intervals. A member that
/// fails or panics stops alone: the ensemble keeps its samples before the failure and its [`MemberError`](super::MemberError).
///
/// ```
/// use lagrange_runtime::batch::{Batch, OutputGrid};
/// use lagrange_runtime::integrate::Rk4;
/// # use lagrange_runtime::FirstOrderSystem;
/// # use lagrange_runtime::error::DynamicsError;
/// # use nalgebra::{SVector, Vector1, Vector2};
/// # /// ẍ = −x.
/// # struct Oscillator;
/// # impl FirstOrderSystem<2, 1> for Oscillator {
/// #     type Scalar = f64;
/// #     const STATES: [&'static str; 2] = ["x", "v"];
/// #     const INPUTS: [&'static str; 1] = ["u"];
/// #     fn rhs(&self, _t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, DynamicsError> {
/// #         Ok(Vector2::new(x[1], u[0] - x[0]))
/// #     }
/// # }
///
/// // Eleven samples of 100 initial states of a harmonic oscillator, RK4 with 1 ms steps.
/// let initial: Vec<SVector<f64, 2>> = (0..100).map(|i| Vector2::new(f64::from(i) / 100.0, 0.0)).collect();
/// let batch = Batch::new(Rk4::new(1e-3), OutputGrid::uniform(0.0, 1.0, 10)?);
/// let ensemble = batch.initial_states(&Oscillator, &initial)?;
/// assert!(ensemble.all_succeeded());
/// let x = ensemble.final_state(50).unwrap();
/// assert!((x[0] - 0.5 * 1.0_f64.cos()).abs() < 1e-12);
/// # Ok::<(), lagrange_runtime::batch::BatchError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Batch<I, T> {
    integrator: I,
    grid: OutputGrid<T>,
    schedule: Schedule,
}

impl<T: Real, I: Integrator<T> + Sync> Batch<I, T> {
    /// A batch that integrates with `integrator` and samples on `grid`, in the current rayon pool (one thread per
    /// core unless the caller installed another), with a progress bar when stderr is a terminal.
    pub fn new(integrator: I, grid: OutputGrid<T>) -> Self {
        Self { integrator, grid, schedule: Schedule::default() }
    }

    /// The same batch in a pool of its own of `threads` threads, built for each run; zero is rejected when the
    /// batch runs.
    #[must_use]
    pub fn with_threads(self, threads: usize) -> Self {
        Self { schedule: Schedule { threads: Some(threads), ..self.schedule }, ..self }
    }

    /// The same batch with the progress bar shown or hidden.
    #[must_use]
    pub fn with_progress(self, progress: Progress) -> Self {
        Self { schedule: Schedule { progress, ..self.schedule }, ..self }
    }

    /// The output grid.
    #[must_use]
    pub fn grid(&self) -> &OutputGrid<T> {
        &self.grid
    }

    /// Integrates the members `member(0)`, …, `member(members − 1)`, each built on the thread that integrates it.
    ///
    /// `member` may give each one its own parameters, initial state and controller; building a generated system
    /// is a few stores, so a closure that builds a new one per member costs nothing next to its integration.
    ///
    /// # Errors
    /// A [`BatchError`] when the whole batch is rejected (no state components, a buffer too large, a bad thread
    /// count); a member's own failure is in the ensemble's [`failures`](Ensemble::failures) instead.
    pub fn run<S, C, F, const NX: usize, const NU: usize>(
        &self,
        members: usize,
        member: F,
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        F: Fn(usize) -> Member<S, C, T, NX> + Sync,
    {
        let times = self.grid.times();
        schedule::run(self.schedule, times.to_vec(), members, |m, block: &mut Block<'_, T, NX>| {
            let Member { system, x0, mut controller } = member(m);
            integrate_member(&self.integrator, &system, times, x0, &mut controller, block)
        })
    }

    /// Integrates the unforced `system` from each of the `initial` states.
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn initial_states<S, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        initial: &[SVector<T, NX>],
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T> + Sync,
    {
        self.run(initial.len(), |m| Member::free(Shared(system), initial[m]))
    }

    /// Integrates each of the unforced `systems` (one parameter set each) from the same initial state `x0`.
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn parameter_sets<S, const NX: usize, const NU: usize>(
        &self,
        systems: &[S],
        x0: SVector<T, NX>,
    ) -> Result<Ensemble<T, NX>, BatchError>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T> + Sync,
    {
        self.run(systems.len(), |m| Member::free(Shared(&systems[m]), x0))
    }
}

/// One member over the grid: the initial state, then one integration per grid interval.
fn integrate_member<T, I, S, C, const NX: usize, const NU: usize>(
    integrator: &I,
    system: &S,
    times: &[T],
    x0: SVector<T, NX>,
    controller: &mut C,
    block: &mut Block<'_, T, NX>,
) -> Result<(), IntegrationError>
where
    T: Real,
    I: Integrator<T>,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    let Some(&t0) = times.first() else { return Ok(()) };
    // The integrators check the initial state too, but a grid of one time calls none.
    if let Some((index, value)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(IntegrationError::NonFiniteState { t: to_f64(t0), index, value: to_f64(*value) });
    }
    block.push(&[x0.as_slice()]);
    let mut x = x0;
    for interval in times.windows(2) {
        match integrator.integrate(system, (interval[0], interval[1]), x, Borrowed(&mut *controller)) {
            Ok(trajectory) => {
                block.count(trajectory.stats);
                x = *trajectory.final_state().ok_or(IntegrationError::InvalidArgument {
                    reason: "the integrator returned an empty trajectory",
                })?;
                block.push(&[x.as_slice()]);
            }
            Err(failure) => {
                block.count(failure.partial.stats);
                return Err(failure.error);
            }
        }
    }
    Ok(())
}

/// A system shared by every member, borrowed.
struct Shared<'a, S>(&'a S);

impl<S, const NX: usize, const NU: usize> FirstOrderSystem<NX, NU> for Shared<'_, S>
where
    S: FirstOrderSystem<NX, NU>,
{
    type Scalar = S::Scalar;
    const STATES: [&'static str; NX] = S::STATES;
    const INPUTS: [&'static str; NU] = S::INPUTS;

    #[inline]
    fn rhs(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<SVector<Self::Scalar, NX>, DynamicsError> {
        self.0.rhs(t, x, u)
    }
}

/// A member's controller lent to the integration of one grid interval, so that it keeps its state to the next.
struct Borrowed<'a, C>(&'a mut C);

impl<T: Real, C: Controller<T, NX, NU>, const NX: usize, const NU: usize> Controller<T, NX, NU> for Borrowed<'_, C> {
    #[inline]
    fn input(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, NU> {
        self.0.input(t, x)
    }
}
