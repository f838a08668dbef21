//! The driver of the fixed-step methods: the time grid, the step loop and its checks.

use core::ops::ControlFlow;

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::IntegrationFailure;
use crate::integrate::explicit::{Coefficients, Evaluator, StageFailure, combine, first_non_finite, stages};
use crate::integrate::tableau::ButcherTableau;
use crate::integrate::{Stats, Trajectory, check_initial_state, check_span, direction};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, to_f64};

/// The default limit on the number of steps of a fixed-step method.
pub(crate) const DEFAULT_MAX_STEPS: usize = 1_000_000;

/// The largest number of points reserved up front, so that a huge step count does not reserve memory it may never
/// use.
const MAX_RESERVED_POINTS: usize = 1 << 16;

/// The time grid t₀ + k·h of a fixed-step integration, with its last point moved exactly onto t₁.
///
/// Times are computed as t₀ + k·h rather than by repeated addition, so rounding errors do not accumulate. When the
/// span is a whole number of steps up to rounding (the remainder is below 1e-12 of the span or 8 ulp of the largest
/// time, whichever is larger, and below 1% of a step), the remainder is merged into the last step instead of
/// becoming a tiny extra step.
struct Grid<T> {
    t0: T,
    t1: T,
    signed_step: T,
    steps: usize,
}

impl<T: Real> Grid<T> {
    fn new(t0: T, t1: T, step: T) -> Self {
        let dir = direction(t0, t1);
        let length = (t1 - t0).abs();
        let quotient = to_f64(length / step);
        // The rounding error of the grid times grows with their magnitude, not only with the span.
        let magnitude = to_f64(t0.abs().max(t1.abs()).max(length));
        let epsilon = to_f64(T::default_epsilon());
        let steps = if quotient.is_finite() {
            let whole = quotient.floor();
            let slack = (1e-12 * to_f64(length)).max(8.0 * epsilon * magnitude) / to_f64(step);
            let tolerance = slack.min(0.01);
            // `as` saturates, and the step loop stops at `max_steps` long before a saturated count matters.
            if whole >= 1.0 && quotient - whole < tolerance {
                whole as usize
            } else {
                (whole as usize).saturating_add(1)
            }
        } else {
            usize::MAX
        };
        Self { t0, t1, signed_step: dir * step, steps }
    }

    /// The time of grid point `k`, exactly t₁ for the last one.
    fn time(&self, k: usize) -> T {
        if k >= self.steps { self.t1 } else { self.t0 + self.signed_step * constant::<T>(k as f64) }
    }
}

/// One step of a fixed-step integration, as the step loop reports it to a [`StepObserver`].
pub(crate) struct GridStep<'a, T: Real, const NX: usize> {
    pub(crate) t0: T,
    pub(crate) x0: &'a SVector<T, NX>,
    /// The derivative f(t0, x0), the step's first stage.
    pub(crate) f0: &'a SVector<T, NX>,
    pub(crate) t1: T,
    pub(crate) x1: &'a SVector<T, NX>,
}

/// The counted right-hand side, for an observer that needs the derivative at the end of a step.
pub(crate) type Rhs<'r, T, const NX: usize> =
    dyn FnMut(T, &SVector<T, NX>) -> Result<SVector<T, NX>, IntegrationError> + 'r;

/// What the fixed-step loop reports every step to before recording it (locating events, [`super::events`]).
pub(crate) trait StepObserver<T: Real, const NX: usize> {
    /// A completed step. [`ControlFlow::Break`] with a point between its ends records that point instead of the
    /// step's end and ends the integration (a terminal event).
    ///
    /// # Errors
    /// A failed evaluation of `rhs`, which fails the integration.
    fn step(
        &mut self,
        step: &GridStep<'_, T, NX>,
        rhs: &mut Rhs<'_, T, NX>,
    ) -> Result<ControlFlow<(T, SVector<T, NX>)>, IntegrationError>;
}

/// The observer of a plain integration: it never stops early.
struct Unobserved;

impl<T: Real, const NX: usize> StepObserver<T, NX> for Unobserved {
    fn step(
        &mut self,
        _: &GridStep<'_, T, NX>,
        _: &mut Rhs<'_, T, NX>,
    ) -> Result<ControlFlow<(T, SVector<T, NX>)>, IntegrationError> {
        Ok(ControlFlow::Continue(()))
    }
}

/// Integrates with the explicit Runge-Kutta method `tableau` at fixed step `step`.
pub(crate) fn integrate<T, S, C, const NX: usize, const NU: usize, const ST: usize>(
    tableau: &ButcherTableau<ST>,
    step: T,
    max_steps: usize,
    system: &S,
    span: (T, T),
    x0: SVector<T, NX>,
    controller: C,
) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    run(tableau, step, max_steps, system, span, x0, controller, &mut Unobserved)
}

/// [`integrate`], reporting every step to `observer`, which may end the integration inside a step.
#[allow(clippy::too_many_arguments)]
pub(crate) fn run<T, S, C, O, const NX: usize, const NU: usize, const ST: usize>(
    tableau: &ButcherTableau<ST>,
    step: T,
    max_steps: usize,
    system: &S,
    span: (T, T),
    x0: SVector<T, NX>,
    controller: C,
    observer: &mut O,
) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
    O: StepObserver<T, NX>,
{
    let fail = |error, partial| Err(IntegrationFailure { error, partial });
    let (t0, t1) = span;
    if let Err(error) = check_span(span) {
        return fail(error, Trajectory::default());
    }
    if !(step > T::zero() && step.is_finite()) {
        let error = IntegrationError::InvalidArgument { reason: "the step must be positive and finite" };
        return fail(error, Trajectory::default());
    }
    if let Err(error) = check_initial_state(t0, &x0) {
        return fail(error, Trajectory::default());
    }
    let grid = Grid::new(t0, t1, step);
    let mut trajectory = Trajectory::with_capacity(grid.steps.min(max_steps).min(MAX_RESERVED_POINTS) + 1);
    trajectory.push(t0, x0);
    if t0 == t1 {
        return Ok(trajectory);
    }

    let coefficients = Coefficients::new(tableau);
    let mut rhs = Evaluator::new(system, controller);
    let mut k = [SVector::<T, NX>::zeros(); ST];
    let (mut t, mut x) = (t0, x0);
    let mut accepted = 0;
    let result = loop {
        if accepted == grid.steps {
            break Ok(());
        }
        if accepted >= max_steps {
            break Err(IntegrationError::TooManySteps { t: to_f64(t), steps: max_steps });
        }
        let t_next = grid.time(accepted + 1);
        let h = t_next - t;
        // Far from t = 0 a step below the spacing of the floating-point times rounds to no step at all, which
        // would repeat a time; there is no smaller step to take, so the step underflows.
        let advances = if grid.signed_step > T::zero() { t_next > t } else { t_next < t };
        if !advances {
            break Err(IntegrationError::StepSizeUnderflow { t: to_f64(t), step: to_f64(step) });
        }
        k[0] = match rhs.eval(t, &x) {
            Ok(k0) => k0,
            Err(error) => break Err(error),
        };
        // A non-finite stage state is reported as a non-finite state at the stage time: with a fixed step there
        // is no smaller step to retry.
        if let Err(failure) = stages(&coefficients, &mut rhs, t, &x, h, &mut k) {
            break Err(match failure {
                StageFailure::NonFinite { t, index, value } => IntegrationError::NonFiniteState { t, index, value },
                StageFailure::Failed(error) => error,
            });
        }
        let x_next = combine(&x, h, &coefficients.b, &k);
        if let Some((index, value)) = first_non_finite(&x_next) {
            break Err(IntegrationError::NonFiniteState { t: to_f64(t_next), index, value });
        }
        let grid_step = GridStep { t0: t, x0: &x, f0: &k[0], t1: t_next, x1: &x_next };
        let flow = observer.step(&grid_step, &mut |t, x| rhs.eval(t, x));
        match flow {
            Ok(ControlFlow::Continue(())) => {}
            Ok(ControlFlow::Break((t_stop, x_stop))) => {
                trajectory.push(t_stop, x_stop);
                accepted += 1;
                break Ok(());
            }
            Err(error) => break Err(error),
        }
        (t, x) = (t_next, x_next);
        trajectory.push(t, x);
        accepted += 1;
    };
    trajectory.stats = Stats { rhs_evaluations: rhs.evaluations, accepted_steps: accepted, rejected_steps: 0 };
    match result {
        Ok(()) => Ok(trajectory),
        Err(error) => fail(error, trajectory),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_ends_exactly_on_t1_without_a_tiny_step() {
        for (t0, t1, step, steps) in [
            (0.0, 1.0, 0.1, 10),
            (0.0, 0.3, 0.1, 3),
            (0.0, 0.7, 0.1, 7),
            (0.0, 1.0, 0.3, 4),
            (0.0, 1.0, 1.0 / 3.0, 3),
            (0.0, 1e-20, 0.1, 1),
            (2.0, 0.0, 0.5, 4),
            (0.0, 1.0, 0.1 + 1e-14, 10),
            (0.0, 1.0, 0.1 - 1e-14, 10),
        ] {
            let grid = Grid::new(t0, t1, step);
            assert_eq!(grid.steps, steps, "({t0}, {t1}) by {step}");
            assert_eq!(grid.time(steps), t1);
        }
        // Every multiple of a step that does not divide exactly in binary still gives whole steps.
        for n in 1..1000 {
            let t1 = n as f64 * 0.01;
            assert_eq!(Grid::new(0.0, t1, 0.01).steps, n, "t1 = {t1}");
        }
        assert_eq!(Grid::new(0.0, 1e300, 1e-300).steps, usize::MAX);
        // Far from t = 0 the times are coarser than the span suggests; no step may come out tiny or negative.
        for t0 in [1e6, -1e6, 1e9] {
            for n in 1..200 {
                let t1 = t0 + n as f64 * 0.01;
                let grid = Grid::new(t0, t1, 0.01);
                assert_eq!(grid.steps, n, "t0 = {t0}, t1 = {t1}");
                for k in 0..n {
                    let h = grid.time(k + 1) - grid.time(k);
                    assert!((h - 0.01).abs() < 1e-4, "t0 = {t0}, n = {n}, step {k} is {h}");
                }
            }
        }
    }
}
