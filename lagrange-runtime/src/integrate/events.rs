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
//! Crossings are detected from the signs of g at the points of each step that the event checks, in order: by
//! default the step's end alone, so a function that changes sign twice within one step (a grazing crossing, a ball
//! that bounces up and back down within one step) is not seen. Two options close that gap:
//!
//! - [`Event::sampled`]`(n)` checks the sign also at the n − 1 evenly spaced interior points t₀ + k h/n of the
//!   step's continuous extension. **Guarantee**: a crossing is found whenever g has left its sign at one of these
//!   points; so every excursion to the other side that lasts at least h/n of the extension is found (limit the
//!   step, `max_step`, to turn this into a bound in time).
//! - [`Event::rate_bound`]`(L)` declares |d/dt g(t, x̃(t))| ≤ L along every step. Between two checked points a and b
//!   of the same sign, g cannot vanish when |g(a)| + |g(b)| > L |b − a|; otherwise the interval is bisected, until
//!   every part is excluded, or a sign change is found and located. **Guarantee**, when the bound holds: every
//!   excursion of the extension to the other side deeper than L δ / 2 is found, where δ = 64 ε max(|t|, 1) is the
//!   resolution of the time (an excursion of depth d lasts at least 2d/L). Consecutive checked points whose
//!   values change faster than L are an [`IntegrationError::InvalidEvent`] (the bound is false; a bound that is
//!   false only between checked points cannot be seen, and voids the guarantee); a step that needs
//!   more than [`MAX_CERTIFY_EVALUATIONS`] evaluations of one function to decide is an
//!   [`IntegrationError::EventUnresolved`]. Neither is ever passed over silently.
//!
//! Both check the continuous extension, whose error is the method's: they find every crossing of the computed
//! solution, not of the exact one. For RK4 and Euler an event with interior points builds the extension in every
//! step, which costs one evaluation of the dynamics per step.
//!
//! A [`unilateral`](Event::unilateral) event is a gap that must stay admissible: g ≥ −tolerance at the start and
//! at every checked point of every accepted step (up to the point where a terminal event stops the integration),
//! or the integration fails with [`IntegrationError::GapViolated`], the time and the gap. A crossing that every
//! check missed still shows as a violation at the next checked point beyond the tolerance.
//!
//! A sign is taken in the order the integration visits the points, so [`Direction::Rising`] means from negative
//! to positive along the integration, also backwards in time. A function that is already zero at the start counts
//! no crossing there; one that becomes exactly zero at a checked point counts one crossing there, in the direction
//! it was heading. NaN values count no crossing.

use core::ops::ControlFlow;

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::IntegrationFailure;
use crate::integrate::failure::finish;
use crate::integrate::jacobian::JacobianSource;
use crate::integrate::observer::{Ends, Observer, Step, StepLoop};
use crate::integrate::{Integrator, Radau5, Stats, Trajectory, direction};
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, constant, to_f64};

/// The most iterations of Brent's method for one crossing; bisection alone needs about 60 for `f64`.
const MAX_ROOT_ITERATIONS: usize = 200;

/// The most evaluations of one event function that deciding one step with a rate bound may spend (each an
/// interpolation and one evaluation of g, no evaluation of the dynamics). A function whose minimum over the step
/// is d above zero, with curvature c, needs about L/√(c d) of them: 10⁴ for a dip of depth 10⁻⁸ at L = 6, c = 10.
pub const MAX_CERTIFY_EVALUATIONS: usize = 1 << 16;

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
/// use lagrange_runtime::integrate::Event;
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
    /// The points of each step at which the sign is checked: the step's end and `samples − 1` evenly spaced
    /// interior points of its continuous extension; at least 1, default 1 (see the module documentation of `integrate/events.rs`).
    pub samples: usize,
    /// A bound L on |d/dt g(t, x̃(t))| along every step, with which no crossing deeper than L δ / 2 is missed;
    /// `None` by default.
    pub rate_bound: Option<T>,
    /// For a unilateral gap, the tolerance τ of g ≥ −τ, checked at every checked point; `None` by default.
    pub unilateral: Option<T>,
    /// Why the event cannot be used, reported by the integration before it starts.
    defect: Option<String>,
    /// Whether the initial state lies on the event's surface, put there by a located crossing (a hybrid arc
    /// entered through this guard): see [`Event::on_surface`].
    surface: bool,
}

impl<'a, T: Real, const NX: usize> Event<'a, T, NX> {
    /// A recording event on g = `function`, counting crossings in either direction.
    pub fn new(function: impl Fn(T, &SVector<T, NX>) -> T + 'a) -> Self {
        Self {
            function: Box::new(function),
            direction: Direction::Either,
            terminal: false,
            name: String::new(),
            samples: 1,
            rate_bound: None,
            unilateral: None,
            defect: None,
            surface: false,
        }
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

    /// The event, its sign checked at `samples` evenly spaced points of every step (the end included) instead of
    /// the end alone: every excursion to the other side lasting h/`samples` of a step h is found.
    #[must_use]
    pub fn sampled(self, samples: usize) -> Self {
        Self { samples, ..self }
    }

    /// The event with the bound `bound` on |d/dt g(t, x̃(t))| along the solution: every step is bisected where the
    /// bound cannot exclude a zero, so that no crossing deeper than `bound` · δ / 2 is missed (δ the resolution of
    /// the time; see the module documentation of `integrate/events.rs`).
    #[must_use]
    pub fn rate_bound(self, bound: T) -> Self {
        Self { rate_bound: Some(bound), ..self }
    }

    /// The event as a unilateral gap: g ≥ −`tolerance` at the start and at every checked point of every accepted
    /// step, or the integration fails with [`IntegrationError::GapViolated`]. Usually falling as well.
    #[must_use]
    pub fn unilateral(self, tolerance: T) -> Self {
        Self { unilateral: Some(tolerance), ..self }
    }

    /// The event, marked as unusable for `reason`: an integration with it fails with
    /// [`IntegrationError::InvalidEvent`] before it starts.
    #[must_use]
    pub(crate) fn invalid(self, reason: String) -> Self {
        Self { defect: Some(reason), ..self }
    }

    /// The event, its initial state known to lie on its surface g = 0, where a located crossing put it, whatever
    /// the sign of the rounding in g there: the start counts as the side it was crossed from (positive for a
    /// falling event, negative for a rising one). A flow that comes back through the surface before any checked
    /// point is then still a crossing: the start of the first step is bisected towards t₀ for a point on that side,
    /// after which the crossing is located; when none is found down to the resolution of the time (the flow pushes
    /// straight through), the crossing is at t₀ itself. Without a direction the flag does nothing.
    #[must_use]
    pub(crate) fn on_surface(self) -> Self {
        Self { surface: true, ..self }
    }

    /// The value g(t, x).
    pub fn value(&self, t: T, x: &SVector<T, NX>) -> T {
        (self.function)(t, x)
    }

    /// Why the event cannot be used, or `None`: a defect it was built with, fewer than one sample, a rate bound
    /// that is not positive and finite, or a negative or non-finite tolerance.
    #[must_use]
    pub fn defect(&self) -> Option<String> {
        if let Some(defect) = &self.defect {
            return Some(defect.clone());
        }
        if self.samples == 0 {
            return Some("an event checks at least one point per step (`samples` is 0)".to_owned());
        }
        if let Some(bound) = self.rate_bound
            && !(bound > T::zero() && bound.is_finite())
        {
            return Some(format!("the rate bound must be positive and finite, not {}", to_f64(bound)));
        }
        if let Some(tolerance) = self.unilateral
            && !(tolerance >= T::zero() && tolerance.is_finite())
        {
            return Some(format!(
                "the tolerance of a unilateral event must be finite and non-negative, not {}",
                to_f64(tolerance)
            ));
        }
        None
    }
}

impl<T: Real, const NX: usize> core::fmt::Debug for Event<'_, T, NX> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Event")
            .field("name", &self.name)
            .field("direction", &self.direction)
            .field("terminal", &self.terminal)
            .field("samples", &self.samples)
            .field("rate_bound", &self.rate_bound)
            .field("unilateral", &self.unilateral)
            .field("defect", &self.defect)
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

/// An integrator that locates events (see the module documentation of `integrate/events.rs` for how, per method).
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

impl<T: Real> Radau5<T> {
    /// [`EventIntegrator::integrate_with_events`] with the Jacobian from `jacobian`, for example
    /// [`Linearized`](super::Linearized): the events are located by Brent's method on the collocation polynomial
    /// of each step (see [`Radau5::integrate_dense`]). `integrate_with_events` itself takes the Jacobian by
    /// [`FiniteDifferences`](super::FiniteDifferences).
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
        let mut observer = Events::new(events, span)?;
        let (stats, result) = self.observe(system, span, x0, controller, &mut jacobian, &mut observer);
        observer.into_solution(stats, result)
    }
}

/// The one body of [`EventIntegrator::integrate_with_events`] for every method with a [`StepLoop`].
pub(crate) fn integrate_with_events<M, S, C, T, const NX: usize, const NU: usize>(
    method: &M,
    system: &S,
    span: (T, T),
    x0: SVector<T, NX>,
    controller: C,
    events: &[Event<'_, T, NX>],
) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>>
where
    M: StepLoop<T>,
    T: Real,
    S: FirstOrderSystem<NX, NU, Scalar = T>,
    C: Controller<T, NX, NU>,
{
    let mut observer = Events::new(events, span)?;
    let (stats, result) = method.observe_steps(system, span, x0, controller, &mut observer);
    observer.into_solution(stats, result)
}

/// Locates events on the continuous extension of every step and records the trajectory up to a terminal one.
struct Events<'e, 'a, T: Real, const NX: usize> {
    locator: Locator<'e, 'a, T, NX>,
    trajectory: Trajectory<T, NX>,
}

impl<'e, 'a, T: Real, const NX: usize> Events<'e, 'a, T, NX> {
    /// The observer of `events` over `span`, or the failure naming the first event that cannot be used.
    fn new(events: &'e [Event<'a, T, NX>], span: (T, T)) -> Result<Self, IntegrationFailure<T, NX>> {
        if let Some((event, reason)) = events.iter().enumerate().find_map(|(i, e)| e.defect().map(|d| (i, d))) {
            let error = IntegrationError::InvalidEvent { event, reason };
            return Err(IntegrationFailure { error, partial: Trajectory::default() });
        }
        Ok(Self { locator: Locator::new(events, direction(span.0, span.1)), trajectory: Trajectory::default() })
    }

    /// The solution of a finished integration, or its failure with the trajectory up to it.
    fn into_solution(
        self,
        stats: Stats,
        result: Result<(), IntegrationError>,
    ) -> Result<EventSolution<T, NX>, IntegrationFailure<T, NX>> {
        // A gap violated at the initial point fails an integration that took no step, too.
        let result = result.and_then(|()| self.locator.pending.map_or(Ok(()), Err));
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
    /// A unilateral gap violated at the initial point, reported by the first step.
    pending: Option<IntegrationError>,
    /// Whether the first step is still to come, for the events that start on their surface.
    first: bool,
}

/// A checked point of an event function in a step: its time and value.
type Point<T> = (T, T);

impl<'e, 'a, T: Real, const NX: usize> Locator<'e, 'a, T, NX> {
    fn new(events: &'e [Event<'a, T, NX>], dir: T) -> Self {
        let values = Vec::with_capacity(events.len());
        Self { events, dir, values, crossings: Vec::new(), stopped_by: None, pending: None, first: true }
    }

    /// Evaluates every function at the initial point, and checks the unilateral gaps there.
    fn start(&mut self, t: T, x: &SVector<T, NX>) {
        self.values = self.events.iter().map(|e| e.value(t, x)).collect();
        self.pending = self
            .events
            .iter()
            .zip(&self.values)
            .enumerate()
            .find_map(|(i, (e, &g))| violation(e, g).then(|| gap_violated(e, i, t, g)));
    }

    /// Looks for crossings in `step` at every point each event checks, building the step's continuous extension
    /// only when some event checks interior points or some function changed sign. Returns the crossing of a
    /// terminal event, where the integration stops.
    fn step(&mut self, step: &mut impl Step<T, NX>) -> Result<Option<(T, SVector<T, NX>)>, IntegrationError> {
        if let Some(error) = self.pending.take() {
            return Err(error);
        }
        // The end state is copied, so that the step is free to build its extension below.
        let Ends { t0, t1, x1 } = step.ends();
        let x1 = &{ *x1 };
        let next: Vec<T> = self.events.iter().map(|e| e.value(t1, x1)).collect();
        let interior = self.events.iter().any(|e| e.samples > 1 || e.rate_bound.is_some());
        let changed = (0..self.events.len()).any(|i| {
            let (before, after) = (sign(self.values[i]), sign(next[i]));
            before != 0 && after != before && !is_nan(next[i]) && self.events[i].direction.admits(before < 0)
        });
        let extension = if interior || changed { Some(step.extension()?) } else { None };
        let x_of = |t: T| if t == t1 { *x1 } else { extension.as_ref().map_or(*x1, |x_of| x_of(t)) };
        let tolerance = T::default_epsilon() * (t1 - t0).abs();
        let mut found = Vec::new();
        let mut checked = Vec::with_capacity(self.events.len());
        for (i, event) in self.events.iter().enumerate() {
            let g = |t: T| event.value(t, &x_of(t));
            let mut points = self.points(i, (t0, self.values[i]), (t1, next[i]), &g)?;
            if self.first && event.surface {
                from_surface(event, &mut points, &g);
            }
            found.extend(crossings(event, &points, tolerance, &g).into_iter().map(|(t, rising)| Crossing {
                event: i,
                t,
                x: x_of(t),
                rising,
            }));
            checked.push(points);
        }
        // Crossings in the order the integration reaches them; ties in the order of the events.
        let dir = self.dir;
        let along = |t: T| (t - t0) * dir;
        found.sort_by(|a, b| along(a.t).partial_cmp(&along(b.t)).unwrap_or(core::cmp::Ordering::Equal));
        let mut stop = None;
        let mut recorded = Vec::with_capacity(found.len());
        for crossing in found {
            if let Some((t_stop, _)) = stop
                && crossing.t != t_stop
            {
                break;
            }
            if stop.is_none() && self.events[crossing.event].terminal {
                stop = Some((crossing.t, crossing.x));
                self.stopped_by = Some(crossing.event);
            }
            recorded.push(crossing);
        }
        // Every unilateral gap must be admissible at every checked point of the accepted part of the step.
        let end = stop.map_or(t1, |(t, _)| t);
        let worst = checked
            .iter()
            .enumerate()
            .flat_map(|(i, points)| points.iter().skip(1).map(move |&(t, g)| (i, t, g)))
            .filter(|&(i, t, g)| along(t) <= along(end) && violation(&self.events[i], g))
            .min_by(|a, b| along(a.1).partial_cmp(&along(b.1)).unwrap_or(core::cmp::Ordering::Equal));
        if let Some((i, t, g)) = worst {
            return Err(gap_violated(&self.events[i], i, t, g));
        }
        self.crossings.extend(recorded);
        self.first = false;
        for (value, v) in self.values.iter_mut().zip(next) {
            if !is_nan(v) {
                *value = v;
            }
        }
        Ok(stop)
    }

    /// The points event `i` checks in the step from `start` to `end`, in order, `start` first: the ends, the
    /// interior samples, and with a rate bound every bisection point needed to decide the sign between them.
    fn points(
        &self,
        i: usize,
        start: Point<T>,
        end: Point<T>,
        g: &impl Fn(T) -> T,
    ) -> Result<Vec<Point<T>>, IntegrationError> {
        let event = &self.events[i];
        let (t0, t1) = (start.0, end.0);
        let samples = event.samples.max(1);
        let mut points = Vec::with_capacity(samples + 1);
        points.push(start);
        let n = constant::<T>(samples as f64);
        points.extend((1..samples).map(|k| {
            let t = t0 + (t1 - t0) * constant::<T>(k as f64) / n;
            (t, g(t))
        }));
        points.push(end);
        let Some(bound) = event.rate_bound else { return Ok(points) };
        // The points are decided from left to right; an interval the bound cannot decide is split in two.
        let resolution = constant::<T>(64.0) * T::default_epsilon() * t0.abs().max(t1.abs()).max(T::one());
        let mut decided = Vec::with_capacity(points.len());
        let mut pending: Vec<Point<T>> = points.drain(1..).rev().collect();
        let mut left = points[0];
        decided.push(left);
        let mut evaluations = samples;
        while let Some(right) = pending.pop() {
            let (width, change) = ((right.0 - left.0).abs(), (right.1 - left.1).abs());
            // Rounding of the two values is allowed for, so that a function that meets its bound exactly passes.
            let slack = constant::<T>(4.0) * T::default_epsilon() * (left.1.abs() + right.1.abs());
            if change > bound * width * constant::<T>(1.0 + 1e-9) + slack {
                let reason = format!(
                    "its rate bound {} is exceeded between t = {} and t = {}: g changes by {}",
                    to_f64(bound),
                    to_f64(left.0),
                    to_f64(right.0),
                    to_f64(change)
                );
                return Err(IntegrationError::InvalidEvent { event: i, reason });
            }
            let same = sign(left.1) != 0 && sign(left.1) == sign(right.1);
            if same && left.1.abs() + right.1.abs() <= bound * width && width > resolution {
                evaluations += 1;
                if evaluations > MAX_CERTIFY_EVALUATIONS {
                    return Err(IntegrationError::EventUnresolved { t: to_f64(t0), event: i, evaluations });
                }
                let t = (left.0 + right.0) * constant::<T>(0.5);
                pending.push(right);
                pending.push((t, g(t)));
            } else {
                decided.push(right);
                left = right;
            }
        }
        Ok(decided)
    }
}

/// Takes the start of `points` as the side of the surface the event was crossed from, and when the first point
/// that is not NaN lies on the other side, or on the surface, inserts a point of the departure between them,
/// found by bisection towards the start, or moves the start there when there is none (the flow pushes through).
fn from_surface<T: Real, const NX: usize>(event: &Event<'_, T, NX>, points: &mut Vec<Point<T>>, g: &impl Fn(T) -> T) {
    let side = match event.direction {
        Direction::Falling => T::one(),
        Direction::Rising => -T::one(),
        Direction::Either => return,
    };
    let (t0, g0) = points[0];
    if g0 * side > T::zero() {
        return;
    }
    points[0].1 = side;
    let Some(&(t_first, g_first)) = points[1..].iter().find(|p| !is_nan(p.1)) else { return };
    if g_first * side > T::zero() {
        return;
    }
    let resolution = constant::<T>(64.0) * T::default_epsilon() * t0.abs().max(t_first.abs()).max(T::one());
    let mut t = t_first;
    loop {
        t = t0 + (t - t0) * constant::<T>(0.5);
        if (t - t0).abs() <= resolution {
            // No departure: the crossing is at the start, where the value is on (or through) the surface.
            points.insert(1, (t0, T::zero()));
            return;
        }
        let value = g(t);
        if value * side > T::zero() {
            points.insert(1, (t, value));
            return;
        }
    }
}

/// The crossings of `event` among its checked `points`, located by Brent's method on `g` between the
/// two points where the sign changed: their times and whether they rose. A terminal event's first one alone.
fn crossings<T: Real, const NX: usize>(
    event: &Event<'_, T, NX>,
    points: &[Point<T>],
    tolerance: T,
    g: &impl Fn(T) -> T,
) -> Vec<(T, bool)> {
    let mut found = Vec::new();
    let mut previous = points[0];
    for &point in &points[1..] {
        // NaN values count no crossing and are skipped.
        if is_nan(point.1) {
            continue;
        }
        let (before, after) = (sign(previous.1), sign(point.1));
        if before != 0 && after != before && event.direction.admits(before < 0) {
            let t = if point.1 == T::zero() { point.0 } else { brent(g, previous, point, tolerance) };
            found.push((t, before < 0));
            if event.terminal {
                break;
            }
        }
        previous = point;
    }
    found
}

/// Whether the value `g` of a unilateral event is below its tolerance (never for another event, nor for NaN).
fn violation<T: Real, const NX: usize>(event: &Event<'_, T, NX>, g: T) -> bool {
    event.unilateral.is_some_and(|tolerance| g < -tolerance)
}

/// The violation of unilateral event `event` (index `i`) with the gap `g` at `t`.
fn gap_violated<T: Real, const NX: usize>(event: &Event<'_, T, NX>, i: usize, t: T, g: T) -> IntegrationError {
    let tolerance = event.unilateral.map_or(0.0, to_f64);
    IntegrationError::GapViolated { t: to_f64(t), event: i, gap: to_f64(g), tolerance, mode: None }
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
