//! The driver of the fixed-step methods: the time grid, the step loop and its checks.

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::explicit::{Coefficients, Evaluator, StageFailure, combine, first_non_finite, stages};
use crate::integrate::failure::finish;
use crate::integrate::observer::{Ends, Observer, Recorder, Step};
use crate::integrate::tableau::ButcherTableau;
use crate::integrate::{IntegrationFailure, Stats, Trajectory, check_initial_state, check_span, direction};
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
pub(crate) struct Grid<T> {
    t0: T,
    t1: T,
    signed_step: T,
    /// The number of steps.
    pub(crate) steps: usize,
}

impl<T: Real> Grid<T> {
    /// The grid of steps of size `step` from `t0` to `t1`.
    pub(crate) fn new(t0: T, t1: T, step: T) -> Self {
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
    pub(crate) fn time(&self, k: usize) -> T {
        if k >= self.steps { self.t1 } else { self.t0 + self.signed_step * constant::<T>(k as f64) }
    }

    /// The number of points an integration on this grid of at most `max_steps` steps records, at most
    /// [`MAX_RESERVED_POINTS`]: what to reserve up front.
    pub(crate) fn reserved_points(&self, max_steps: usize) -> usize {
        self.steps.min(max_steps).min(MAX_RESERVED_POINTS) + 1
    }
}

/// One step of a fixed-step integration, as the step loop reports it to its [`Observer`].
pub(crate) struct GridStep<'a, T: Real, const NX: usize> {
    t0: T,
    x0: &'a SVector<T, NX>,
    /// The derivative f(t0, x0), the step's first stage.
    f0: &'a SVector<T, NX>,
    t1: T,
    x1: &'a SVector<T, NX>,
    /// The counted right-hand side, for the derivative at the end of the step that the extension needs.
    rhs: &'a mut Rhs<'a, T, NX>,
}

/// The counted right-hand side f(t, x) of a step loop.
type Rhs<'r, T, const NX: usize> = dyn FnMut(T, &SVector<T, NX>) -> Result<SVector<T, NX>, IntegrationError> + 'r;

impl<'a, T: Real, const NX: usize> Step<T, NX> for GridStep<'a, T, NX> {
    fn ends(&self) -> Ends<'_, T, NX> {
        Ends { t0: self.t0, t1: self.t1, x1: self.x1 }
    }

    /// The cubic Hermite interpolant of the step's ends and their derivatives, f(t₀, x₀) (the first stage) and
    /// f(t₁, x₁), which costs this one evaluation. Its error is O(h⁴), below RK4's own global error.
    fn extension(&mut self) -> Result<impl Fn(T) -> SVector<T, NX> + use<'a, T, NX>, IntegrationError> {
        let f1 = (self.rhs)(self.t1, self.x1)?;
        let (t0, h, x0, x1, f0) = (self.t0, self.t1 - self.t0, *self.x0, *self.x1, *self.f0);
        Ok(move |t| hermite(t0, h, &x0, &f0, &x1, &f1, t))
    }
}

/// The cubic Hermite interpolant at `t` of the step of signed size `h` from (t0, x0) to x1 with derivatives f0
/// and f1 at its ends.
fn hermite<T: Real, const NX: usize>(
    t0: T,
    h: T,
    x0: &SVector<T, NX>,
    f0: &SVector<T, NX>,
    x1: &SVector<T, NX>,
    f1: &SVector<T, NX>,
    t: T,
) -> SVector<T, NX> {
    let s = (t - t0) / h;
    let (one, two, three) = (T::one(), constant::<T>(2.0), constant::<T>(3.0));
    let r = one - s;
    let h00 = (one + two * s) * r * r;
    let h10 = s * r * r * h;
    let h01 = s * s * (three - two * s);
    let h11 = -(s * s * r) * h;
    x0 * h00 + f0 * h10 + x1 * h01 + f1 * h11
}

/// The checks every fixed-step method starts with, a finite span, a positive finite step and a finite initial
/// state, then the time grid of the span.
pub(crate) fn start<T: Real, const NX: usize>(
    span: (T, T),
    step: T,
    x0: &SVector<T, NX>,
) -> Result<Grid<T>, IntegrationError> {
    check_span(span)?;
    if !(step > T::zero() && step.is_finite()) {
        return Err(IntegrationError::InvalidArgument { reason: "the step must be positive and finite" });
    }
    check_initial_state(span.0, x0)?;
    Ok(Grid::new(span.0, span.1, step))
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
    // Zero for arguments the integration rejects.
    let points = start(span, step, &x0).map_or(0, |grid| grid.reserved_points(max_steps));
    let mut recorder = Recorder::with_capacity(points);
    let (stats, result) = run(tableau, step, max_steps, system, span, x0, controller, &mut recorder);
    finish(recorder.trajectory, stats, result)
}

/// Runs the fixed-step integration with the explicit Runge-Kutta method `tableau`, reporting the initial point and
/// every step to `observer`, until the end of the span or until the observer asks to stop.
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
) -> (Stats, Result<(), IntegrationError>)
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
    O: for<'s> Observer<T, NX, GridStep<'s, T, NX>>,
{
    let mut rhs = Evaluator::new(system, controller);
    let mut accepted = 0;
    let result = step_loop(tableau, step, max_steps, &mut rhs, span, x0, observer, &mut accepted);
    let stats =
        Stats { rhs_evaluations: rhs.evaluations, accepted_steps: accepted, rejected_steps: 0, ..Stats::default() };
    (stats, result)
}

/// The body of [`run`]: validation, then the steps of the time grid, counting the accepted ones in `accepted`.
#[allow(clippy::too_many_arguments)]
fn step_loop<T, S, C, O, const NX: usize, const NU: usize, const ST: usize>(
    tableau: &ButcherTableau<ST>,
    step: T,
    max_steps: usize,
    rhs: &mut Evaluator<'_, S, C, NU>,
    (t0, t1): (T, T),
    x0: SVector<T, NX>,
    observer: &mut O,
    accepted: &mut usize,
) -> Result<(), IntegrationError>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
    O: for<'s> Observer<T, NX, GridStep<'s, T, NX>>,
{
    let grid = start((t0, t1), step, &x0)?;
    observer.start(t0, &x0);
    if t0 == t1 {
        return Ok(());
    }

    let coefficients = Coefficients::new(tableau);
    let mut k = [SVector::<T, NX>::zeros(); ST];
    let (mut t, mut x) = (t0, x0);
    while *accepted < grid.steps {
        if *accepted >= max_steps {
            return Err(IntegrationError::TooManySteps { t: to_f64(t), steps: max_steps });
        }
        let t_next = grid.time(*accepted + 1);
        let h = t_next - t;
        // Far from t = 0 a step below the spacing of the floating-point times rounds to no step at all, which
        // would repeat a time; there is no smaller step to take, so the step underflows.
        let advances = if grid.signed_step > T::zero() { t_next > t } else { t_next < t };
        if !advances {
            return Err(IntegrationError::StepSizeUnderflow { t: to_f64(t), step: to_f64(step) });
        }
        k[0] = rhs.eval(t, &x)?;
        // A non-finite stage state is reported as a non-finite state at the stage time: with a fixed step there
        // is no smaller step to retry.
        if let Err(failure) = stages(&coefficients, rhs, t, &x, h, &mut k) {
            return Err(match failure {
                StageFailure::NonFinite { t, index, value } => IntegrationError::NonFiniteState { t, index, value },
                StageFailure::Failed(error) => error,
            });
        }
        let x_next = combine(&x, h, &coefficients.b, &k);
        if let Some((index, value)) = first_non_finite(&x_next) {
            return Err(IntegrationError::NonFiniteState { t: to_f64(t_next), index, value });
        }
        let mut eval = |t, x: &SVector<T, NX>| rhs.eval(t, x);
        let flow =
            observer.step(&mut GridStep { t0: t, x0: &x, f0: &k[0], t1: t_next, x1: &x_next, rhs: &mut eval })?;
        *accepted += 1;
        if flow.is_break() {
            return Ok(());
        }
        (t, x) = (t_next, x_next);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hermite_reproduces_a_cubic_and_the_ends() {
        // x = t³ on [1, 3]: a cubic is reproduced exactly by its Hermite interpolant.
        let x = |t: f64| SVector::<f64, 1>::new(t * t * t);
        let f = |t: f64| SVector::<f64, 1>::new(3.0 * t * t);
        for t in [1.0, 1.5, 2.25, 3.0] {
            let y = hermite(1.0, 2.0, &x(1.0), &f(1.0), &x(3.0), &f(3.0), t);
            assert!((y - x(t)).norm() < 1e-13, "t = {t}");
        }
        // Backwards, with a negative step.
        let y = hermite(3.0, -2.0, &x(3.0), &f(3.0), &x(1.0), &f(1.0), 2.0);
        assert!((y - x(2.0)).norm() < 1e-13);
    }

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
