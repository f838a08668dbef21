//! Events: record or stop the integration where a function of the state crosses zero, located by root finding on
//! a continuous extension of each step.
//!
//! An [`Event`] is a function g(t, x), the direction of the crossings it reacts to, and whether it is terminal.
//! [`EventIntegrator::integrate_with_events`] integrates like [`Integrator::integrate`] and, after every step,
//! compares the sign of each g at the step's end with its sign at the step's start. When the sign changed (or g
//! is exactly zero at the end), the crossing time is located by Brent's method on t ↦ g(t, x̃(t)), where x̃ is a
//! continuous extension of the step, to a few ulps of t:
//!
//! - **Dormand-Prince**: x̃ is the step's fourth-order dense output ([`Dopri5Interpolant`](super::Dopri5Interpolant)),
//!   which costs no evaluation of the dynamics, so an event is as accurate as the solution itself.
//! - **RK4 and Euler**: x̃ is the cubic Hermite interpolant of the step's end points and their derivatives
//!   f(t₀, x₀) (the step's first stage) and f(t₁, x₁), which costs one extra evaluation of the dynamics, only for a
//!   step in which some event changed sign. Its error is O(h⁴), below RK4's own global error, so the located time
//!   keeps the method's order: O(h⁴) for RK4 and O(h) for Euler.
//! - **Radau IIA**: x̃ is the collocation polynomial of the step (`RADAU5`'s `CONTR5`, see
//!   [`Radau5::integrate_dense`]), of order 3 between the step's ends, which costs no evaluation.
//!
//! The located state is x̃(t*), so g(t*, x*) = 0 to rounding: "capture when the distance falls to r" stops with the
//! distance r, not at the first step past it. A terminal event ends the trajectory at (t*, x*).
//!
//! Crossings are detected from the signs at the steps' ends only: a function that changes sign twice within one
//! step (a grazing crossing) is not seen, as in every step-based event locator; limit the step (`max_step`, a
//! smaller fixed step) when that matters. A sign is taken in the order the integration visits the points, so
//! [`Direction::Rising`] means from negative to positive along the integration, also backwards in time. A function
//! that is already zero at the start counts no crossing there; one that becomes exactly zero at a step's end
//! counts one crossing there, in the direction it was heading. NaN values count no crossing.

use core::ops::ControlFlow;

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::IntegrationFailure;
use crate::integrate::failure::finish;
use crate::integrate::fixed_step;
use crate::integrate::jacobian::{FiniteDifferences, JacobianSource};
use crate::integrate::observer::{Ends, Observer, Step};
use crate::integrate::tableau::{ButcherTableau, CLASSICAL_RK4, EXPLICIT_EULER};
use crate::integrate::{DormandPrince, Euler, Integrator, Radau5, Rk4, Stats, Trajectory, direction};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant};

/// The most iterations of Brent's method for one crossing; bisection alone needs about 60 for `f64`.
const MAX_ROOT_ITERATIONS: usize = 200;

/// Which sign changes of an event function count, in the order the integration visits the points.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Direction {
    /// From negative to positive (or to zero).
    Rising,
    /// From positive to negative (or to zero).
    Falling,
    /// Both.
    #[default]
    Either,
}

impl Direction {
    /// Whether a crossing that rises (`rising`) or falls counts.
    #[must_use]
    pub fn admits(self, rising: bool) -> bool {
        match self {
            Direction::Rising => rising,
            Direction::Falling => !rising,
            Direction::Either => true,
        }
    }
}

/// The function g(t, x) of an event.
type EventFunction<'a, T, const NX: usize> = dyn Fn(T, &SVector<T, NX>) -> T + 'a;

/// An event: a function g(t, x) whose zero crossings are located, the direction that counts, and whether the
/// integration stops at the first one.
///
/// The function should be continuous in t along the solution and cheap: root finding evaluates it about ten times
/// per crossing, on interpolated states. Build it with [`Event::new`] and the builder methods.
///
/// ```
/// use lagrange_runtime::integrate::events::Event;
/// use nalgebra::Vector2;
///
/// // Stop when the distance to the origin falls to 0.1.
/// let capture = Event::new(|_t, x: &Vector2<f64>| x.norm() - 0.1).falling().terminal().named("capture");
/// assert_eq!(capture.value(0.0, &Vector2::new(1.0, 0.0)), 0.9);
/// ```
pub struct Event<'a, T: Real, const NX: usize> {
    function: Box<EventFunction<'a, T, NX>>,
    /// The crossings that count.
    pub direction: Direction,
    /// Whether the integration stops at the first crossing that counts.
    pub terminal: bool,
    /// A name for reports; empty unless set.
    pub name: String,
}

impl<'a, T: Real, const NX: usize> Event<'a, T, NX> {
    /// A recording event on g = `function`, counting crossings in either direction.
    pub fn new(function: impl Fn(T, &SVector<T, NX>) -> T + 'a) -> Self {
        Self { function: Box::new(function), direction: Direction::Either, terminal: false, name: String::new() }
    }

    /// The event, stopping the integration at its first crossing.
    #[must_use]
    pub fn terminal(self) -> Self {
        Self { terminal: true, ..self }
    }

    /// The event, counting only crossings from negative to positive.
    #[must_use]
    pub fn rising(self) -> Self {
        Self { direction: Direction::Rising, ..self }
    }

    /// The event, counting only crossings from positive to negative.
    #[must_use]
    pub fn falling(self) -> Self {
        Self { direction: Direction::Falling, ..self }
    }

    /// The event with a name for reports.
    #[must_use]
    pub fn named(self, name: impl Into<String>) -> Self {
        Self { name: name.into(), ..self }
    }

    /// The value g(t, x).
    pub fn value(&self, t: T, x: &SVector<T, NX>) -> T {
        (self.function)(t, x)
    }
}

impl<T: Real, const NX: usize> core::fmt::Debug for Event<'_, T, NX> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Event")
            .field("name", &self.name)
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .finish_non_exhaustive()
    }
}

/// A located zero crossing of one event.
#[derive(Clone, Debug, PartialEq)]
pub struct Crossing<T: Real, const NX: usize> {
    /// The index of the event in the slice passed to the integration.
    pub event: usize,
    /// The time of the crossing.
    pub t: T,
    /// The (interpolated) state at that time.
    pub x: SVector<T, NX>,
    /// Whether the event function rose through zero (from negative), rather than fell.
    pub rising: bool,
}

/// The result of an integration with events: the trajectory and the located crossings.
#[derive(Clone, Debug, PartialEq)]
pub struct EventSolution<T: Real, const NX: usize> {
    /// The trajectory: the initial point and one point per step, ending at the end of the span or, when a terminal
    /// event stopped the integration, at that event's crossing.
    pub trajectory: Trajectory<T, NX>,
    /// Every crossing that counted, in the order the integration reached them.
    pub crossings: Vec<Crossing<T, NX>>,
    /// The index of the terminal event that stopped the integration, if one did.
    pub stopped_by: Option<usize>,
}

impl<T: Real, const NX: usize> EventSolution<T, NX> {
    /// The crossing of the terminal event that stopped the integration, if one did.
    #[must_use]
    pub fn terminal_crossing(&self) -> Option<&Crossing<T, NX>> {
        let event = self.stopped_by?;
        self.crossings.iter().rev().find(|c| c.event == event)
    }

    /// The crossings of the event with index `event`, in order.
    pub fn crossings_of(&self, event: usize) -> impl Iterator<Item = &Crossing<T, NX>> {
        self.crossings.iter().filter(move |c| c.event == event)
    }

    /// The first crossing of the event with index `event`.
    #[must_use]
    pub fn first(&self, event: usize) -> Option<&Crossing<T, NX>> {
        self.crossings_of(event).next()
    }
}

/// An integrator that locates events (see the [module documentation](self) for how, per method).
pub trait EventIntegrator<T: Real>: Integrator<T> {
    /// Integrates like [`Integrator::integrate`], locating the crossings of `events` and stopping at the first
    /// crossing of a terminal one.
    ///
    /// # Errors
    /// As [`Integrator::integrate`]; the partial trajectory is the one up to the failure, and the crossings located
    /// before it are not returned. For RK4 and Euler, a failure of the extra evaluation at the end of a step with a
    /// sign change fails the integration there.
    fn integrate_with_events<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        events: &[Event<'_, T, NX>],
    ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>;
}

impl<T: Real> EventIntegrator<T> for DormandPrince<T> {
    fn integrate_with_events<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        events: &[Event<'_, T, NX>],
    ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        let mut observer = Events::new(events, span);
        let (stats, result) = self.run(system, span, x0, controller, &mut observer);
        observer.into_solution(stats, result)
    }
}

impl<T: Real> EventIntegrator<T> for Radau5<T> {
    /// Locates the events on the collocation polynomial of each step (see
    /// [`Radau5::integrate_dense`]), with the Jacobian by finite differences;
    /// [`Radau5::integrate_with_events_using`] takes another source.
    fn integrate_with_events<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        events: &[Event<'_, T, NX>],
    ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        self.integrate_with_events_using(system, span, x0, controller, FiniteDifferences, events)
    }
}

impl<T: Real> Radau5<T> {
    /// [`EventIntegrator::integrate_with_events`] with the Jacobian from `jacobian`, for example
    /// [`Linearized`](super::Linearized): the events are located by Brent's method on the collocation polynomial
    /// of each step.
    ///
    /// # Errors
    /// As [`EventIntegrator::integrate_with_events`].
    pub fn integrate_with_events_using<S, C, J, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (T, T),
        x0: SVector<T, NX>,
        controller: C,
        mut jacobian: J,
        events: &[Event<'_, T, NX>],
    ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
        J: JacobianSource<S, NX, NU>,
    {
        let mut observer = Events::new(events, span);
        let (stats, result) = self.observe(system, span, x0, controller, &mut jacobian, &mut observer);
        observer.into_solution(stats, result)
    }
}

/// Implements [`EventIntegrator`] for a fixed-step method with the given tableau.
macro_rules! fixed_step_event_integrator {
    ($method:ident, $tableau:expr) => {
        impl<T: Real> EventIntegrator<T> for $method<T> {
            fn integrate_with_events<S, C, const NX: usize, const NU: usize>(
                &self,
                system: &S,
                span: (T, T),
                x0: SVector<T, NX>,
                controller: C,
                events: &[Event<'_, T, NX>],
            ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
            where
                S: FirstOrderSystem<NX, NU, Scalar = T>,
                C: Controller<T, NX, NU>,
            {
                fixed_step_events(&$tableau, self.step, self.max_steps, system, span, x0, controller, events)
            }
        }
    };
}

fixed_step_event_integrator!(Rk4, CLASSICAL_RK4);
fixed_step_event_integrator!(Euler, EXPLICIT_EULER);

/// Integrates with a fixed-step method, locating events on the cubic Hermite interpolant of each step.
#[allow(clippy::too_many_arguments)]
fn fixed_step_events<T, S, C, const NX: usize, const NU: usize, const ST: usize>(
    tableau: &ButcherTableau<ST>,
    step: T,
    max_steps: usize,
    system: &S,
    span: (T, T),
    x0: SVector<T, NX>,
    controller: C,
    events: &[Event<'_, T, NX>],
) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
where
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    let mut observer = Events::new(events, span);
    let (stats, result) = fixed_step::run(tableau, step, max_steps, system, span, x0, controller, &mut observer);
    observer.into_solution(stats, result)
}

/// Locates events on the continuous extension of every step and records the trajectory up to a terminal one.
struct Events<'e, 'a, T: Real, const NX: usize> {
    locator: Locator<'e, 'a, T, NX>,
    trajectory: Trajectory<T, NX>,
}

impl<'e, 'a, T: Real, const NX: usize> Events<'e, 'a, T, NX> {
    fn new(events: &'e [Event<'a, T, NX>], span: (T, T)) -> Self {
        Self { locator: Locator::new(events, direction(span.0, span.1)), trajectory: Trajectory::default() }
    }

    /// The solution of a finished integration, or its failure with the trajectory up to it.
    fn into_solution(
        self,
        stats: Stats,
        result: Result<(), IntegrationError>,
    ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>> {
        let trajectory = finish(self.trajectory, stats, result)?;
        Ok(EventSolution { trajectory, crossings: self.locator.crossings, stopped_by: self.locator.stopped_by })
    }
}

impl<T: Real, const NX: usize, S: Step<T, NX>> Observer<T, NX, S> for Events<'_, '_, T, NX> {
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        self.trajectory.push(t, *x);
        self.locator.start(t, x);
    }

    fn step(&mut self, step: &mut S) -> Result<ControlFlow<()>, IntegrationError> {
        Ok(match self.locator.step(step)? {
            Some((t, x)) => {
                self.trajectory.push(t, x);
                ControlFlow::Break(())
            }
            None => {
                let Ends { t1, x1, .. } = step.ends();
                self.trajectory.push(t1, *x1);
                ControlFlow::Continue(())
            }
        })
    }
}

/// The sign of a value: 1, −1, or 0 for zero and NaN.
fn sign<T: Real>(v: T) -> i8 {
    if v > T::zero() {
        1
    } else if v < T::zero() {
        -1
    } else {
        0
    }
}

/// Whether a value is NaN (the only value unordered against zero).
fn is_nan<T: Real>(v: T) -> bool {
    v.partial_cmp(&T::zero()).is_none()
}

/// The state of the event functions along an integration and the crossings found so far.
struct Locator<'e, 'a, T: Real, const NX: usize> {
    events: &'e [Event<'a, T, NX>],
    /// The integration's direction, 1 or −1, to order crossings within a step.
    dir: T,
    /// Each function's value at the last accepted point (the last value that was not NaN).
    values: Vec<T>,
    crossings: Vec<Crossing<T, NX>>,
    stopped_by: Option<usize>,
}

impl<'e, 'a, T: Real, const NX: usize> Locator<'e, 'a, T, NX> {
    fn new(events: &'e [Event<'a, T, NX>], dir: T) -> Self {
        Self { events, dir, values: Vec::with_capacity(events.len()), crossings: Vec::new(), stopped_by: None }
    }

    /// Evaluates every function at the initial point.
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        self.values = self.events.iter().map(|e| e.value(t, x)).collect();
    }

    /// Looks for crossings in `step`, building its continuous extension only when some function changed sign.
    /// Returns the crossing of a terminal event, where the integration stops.
    fn step(&mut self, step: &mut impl Step<T, NX>) -> Result<Option<(T, SVector<T, NX>)>, IntegrationError> {
        // The end state is copied, so that the step is free to build its extension below.
        let Ends { t0, t1, x1 } = step.ends();
        let x1 = &{ *x1 };
        let next: Vec<T> = self.events.iter().map(|e| e.value(t1, x1)).collect();
        // An event crosses when its function was non-zero and is now zero or of the other sign.
        let candidates: Vec<(usize, bool)> = (0..self.events.len())
            .filter_map(|i| {
                let (before, after) = (sign(self.values[i]), sign(next[i]));
                let crossed = before != 0 && after != before && !is_nan(next[i]);
                let rising = before < 0;
                (crossed && self.events[i].direction.admits(rising)).then_some((i, rising))
            })
            .collect();
        let mut stop = None;
        if !candidates.is_empty() {
            let x_of = step.extension()?;
            let tolerance = T::default_epsilon() * (t1 - t0).abs();
            let mut found: Vec<Crossing<T, NX>> = candidates
                .into_iter()
                .map(|(i, rising)| {
                    let event = &self.events[i];
                    let (t, x) = if next[i] == T::zero() {
                        (t1, *x1)
                    } else {
                        let g = |t: T| event.value(t, &x_of(t));
                        let t = brent(g, (t0, self.values[i]), (t1, next[i]), tolerance);
                        (t, if t == t1 { *x1 } else { x_of(t) })
                    };
                    Crossing { event: i, t, x, rising }
                })
                .collect();
            // Crossings in the order the integration reaches them; ties in the order of the events.
            let dir = self.dir;
            found.sort_by(|a, b| {
                ((a.t - t0) * dir).partial_cmp(&((b.t - t0) * dir)).unwrap_or(core::cmp::Ordering::Equal)
            });
            for crossing in found {
                if let Some((t_stop, _)) = stop
                    && crossing.t != t_stop
                {
                    break;
                }
                if stop.is_none() && self.events[crossing.event].terminal {
                    self.stopped_by = Some(crossing.event);
                    stop = Some((crossing.t, crossing.x));
                }
                self.crossings.push(crossing);
            }
        }
        for (value, v) in self.values.iter_mut().zip(next) {
            if !is_nan(v) {
                *value = v;
            }
        }
        Ok(stop)
    }
}

/// A zero of `f` between the ends a = (a, f(a)) and b = (b, f(b)) of opposite signs, by Brent's method
/// (Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4): inverse quadratic interpolation and
/// secant steps safeguarded by bisection, to within `tolerance` plus 2ε|t|.
///
/// The result lies between the two ends; it is the end with the smaller |f| of the final bracket.
pub(crate) fn brent<T: Real>(f: impl Fn(T) -> T, (mut a, mut fa): (T, T), (mut b, mut fb): (T, T), tolerance: T) -> T {
    let (two, three, half) = (constant::<T>(2.0), constant::<T>(3.0), constant::<T>(0.5));
    let (mut c, mut fc) = (b, fb);
    let mut d = b - a;
    let mut e = d;
    for _ in 0..MAX_ROOT_ITERATIONS {
        if (fb > T::zero() && fc > T::zero()) || (fb < T::zero() && fc < T::zero()) {
            (c, fc) = (a, fa);
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            (a, fa) = (b, fb);
            (b, fb) = (c, fc);
            (c, fc) = (a, fa);
        }
        let tol = two * T::default_epsilon() * b.abs() + half * tolerance;
        let m = half * (c - b);
        if m.abs() <= tol || fb == T::zero() {
            return b;
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            // Interpolate: a secant step when only two points are distinct, inverse quadratic otherwise.
            let s = fb / fa;
            let (mut p, mut q) = if a == c {
                (two * m * s, T::one() - s)
            } else {
                let (q0, r) = (fa / fc, fb / fc);
                (
                    s * (two * m * q0 * (q0 - r) - (b - a) * (r - T::one())),
                    (q0 - T::one()) * (r - T::one()) * (s - T::one()),
                )
            };
            if p > T::zero() {
                q = -q;
            }
            p = p.abs();
            if two * p < (three * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = d;
            }
        } else {
            d = m;
            e = d;
        }
        (a, fa) = (b, fb);
        b += if d.abs() > tol {
            d
        } else if m > T::zero() {
            tol
        } else {
            -tol
        };
        fb = f(b);
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn brent_finds_simple_and_awkward_roots() {
        let root = brent(|t: f64| t * t - 2.0, (0.0, -2.0), (2.0, 2.0), 0.0);
        assert!((root - 2f64.sqrt()).abs() < 1e-15, "{root}");
        // A flat cubic root and a root at an end of a bracket given backwards.
        let root = brent(|t: f64| (t - 1.0).powi(3), (3.0, 8.0), (0.0, -1.0), 1e-16);
        assert!((root - 1.0).abs() < 1e-5, "{root}");
        let root = brent(|t: f64| t - 1.0, (0.0, -1.0), (1.0, 0.0), 1e-16);
        assert_eq!(root, 1.0);
    }

    #[test]
    fn directions_admit_their_crossings() {
        assert!(Direction::Rising.admits(true) && !Direction::Rising.admits(false));
        assert!(Direction::Falling.admits(false) && !Direction::Falling.admits(true));
        assert!(Direction::Either.admits(true) && Direction::Either.admits(false));
    }
}
