//! The hybrid automaton: modes with their flows, transitions with a guard and a reset, and the integration through
//! any number of jumps on the integrators' event location.

use nalgebra::SVector;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::hybrid::reset::ResetMap;
use crate::hybrid::trajectory::{HybridFailure, HybridTrajectory, Jump, Observation, Segment};
use crate::hybrid::zeno::ZenoDetection;
use crate::integrate::{Event, EventIntegrator};
use crate::linalg::check_output;
use crate::mechanics::system::FirstOrderSystem;
use crate::scalar::{Real, to_f64};

/// The default limit on the jumps of one hybrid integration.
pub const DEFAULT_MAX_JUMPS: usize = 10_000;

/// The fewest points of each step at which a hybrid integration checks the sign of a guard (see
/// [`Event::sampled`]), unless [`HybridSystem::guard_samples`] says otherwise: a guard crossed twice within one
/// step, the ball up and back through a moving paddle, is found when it stays on the other side for an eighth of
/// the step.
pub const DEFAULT_GUARD_SAMPLES: usize = 8;

/// What to do when the jumps out of a mode accumulate: enter another mode, through a reset, at the latest jump.
struct Completion<'a, T: Real, const NX: usize> {
    from: usize,
    to: usize,
    reset: Box<dyn ResetMap<T, NX> + 'a>,
}

/// A transition of a hybrid automaton: in mode `from`, when the guard crosses zero in its direction, the state
/// jumps to x⁺ = Δ(t, x⁻) and the flow continues in mode `to`.
pub struct Transition<'a, T: Real, const NX: usize> {
    /// The mode in which the guard is watched.
    pub from: usize,
    /// The mode entered by the jump.
    pub to: usize,
    /// The guard g(t, x), located like any event; its direction filters the crossings that fire (a falling guard
    /// for a contact φ(q) ≥ 0). Whether it is terminal does not matter: a guard always stops the arc.
    pub guard: Event<'a, T, NX>,
    reset: Box<dyn ResetMap<T, NX> + 'a>,
}

impl<'a, T: Real, const NX: usize> Transition<'a, T, NX> {
    /// A transition from mode `from` to mode `to` on `guard`, with the reset map `reset`.
    pub fn new(from: usize, to: usize, guard: Event<'a, T, NX>, reset: impl ResetMap<T, NX> + 'a) -> Self {
        Self { from, to, guard, reset: Box::new(reset) }
    }

    /// The reset map applied at time `t` to the state `x` on the guard.
    ///
    /// # Errors
    /// As the reset map.
    pub fn reset(&self, t: T, x: &SVector<T, NX>) -> Result<SVector<T, NX>, crate::error::DynamicsError> {
        self.reset.reset(t, x)
    }
}

impl<T: Real, const NX: usize> core::fmt::Debug for Transition<'_, T, NX> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Transition")
            .field("from", &self.from)
            .field("to", &self.to)
            .field("guard", &self.guard)
            .finish_non_exhaustive()
    }
}

/// A hybrid automaton: one flow per mode, transitions between them, and events observed along the way.
///
/// Every mode's flow is a value of the same type `S`: the same generated system with other parameters, a system
/// with a mode field, or an `enum` of generated systems whose [`FirstOrderSystem`] implementation dispatches on the
/// variant. Modes are the indices into [`new`](Self::new)'s list.
///
/// [`integrate`](Self::integrate) integrates the flow of the current mode with an [`EventIntegrator`], its guards
/// as terminal events; when one fires, it applies the reset at the located crossing and continues in the new mode,
/// until the end of the span. Zeno behaviour ([`ZenoDetection`]) and more than [`max_jumps`](Self::max_jumps)
/// jumps are errors, so the integration always ends.
pub struct HybridSystem<'a, S, T: Real, const NX: usize> {
    modes: Vec<S>,
    transitions: Vec<Transition<'a, T, NX>>,
    observed: Vec<Event<'a, T, NX>>,
    completions: Vec<Completion<'a, T, NX>>,
    zeno: ZenoDetection<T>,
    max_jumps: usize,
    guard_samples: usize,
}

impl<S, T: Real, const NX: usize> core::fmt::Debug for HybridSystem<'_, S, T, NX> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("HybridSystem")
            .field("modes", &self.modes.len())
            .field("transitions", &self.transitions)
            .field("observed", &self.observed)
            .field("completions", &self.completions.iter().map(|c| (c.from, c.to)).collect::<Vec<_>>())
            .field("zeno", &self.zeno)
            .field("max_jumps", &self.max_jumps)
            .field("guard_samples", &self.guard_samples)
            .finish()
    }
}

impl<'a, S, T: Real, const NX: usize> HybridSystem<'a, S, T, NX> {
    /// An automaton with the flows `modes` (mode `i` is the `i`-th) and no transitions yet.
    pub fn new(modes: impl IntoIterator<Item = S>) -> Self {
        Self {
            modes: modes.into_iter().collect(),
            transitions: Vec::new(),
            observed: Vec::new(),
            completions: Vec::new(),
            zeno: ZenoDetection::default(),
            max_jumps: DEFAULT_MAX_JUMPS,
            guard_samples: DEFAULT_GUARD_SAMPLES,
        }
    }

    /// The automaton with one more transition; transitions are numbered in the order they are added.
    #[must_use]
    pub fn transition(mut self, transition: Transition<'a, T, NX>) -> Self {
        self.transitions.push(transition);
        self
    }

    /// The automaton with one more observed event, recorded in every mode and never stopping the integration;
    /// observed events are numbered in the order they are added.
    #[must_use]
    pub fn observe(mut self, mut event: Event<'a, T, NX>) -> Self {
        event.terminal = false;
        self.observed.push(event);
        self
    }

    /// The automaton with other options of Zeno detection.
    #[must_use]
    pub fn zeno(self, zeno: ZenoDetection<T>) -> Self {
        Self { zeno, ..self }
    }

    /// The automaton with another limit on the jumps of one integration (default [`DEFAULT_MAX_JUMPS`]).
    #[must_use]
    pub fn max_jumps(self, max_jumps: usize) -> Self {
        Self { max_jumps, ..self }
    }

    /// The automaton checking every guard at no fewer than `samples` points of every step (default
    /// [`DEFAULT_GUARD_SAMPLES`]; a guard's own [`Event::sampled`] may ask for more). 1 checks the steps' ends
    /// alone, which misses a guard crossed twice within one step.
    #[must_use]
    pub fn guard_samples(self, samples: usize) -> Self {
        Self { guard_samples: samples, ..self }
    }

    /// The automaton completed past Zeno accumulations in mode `from`: when the jumps accumulate there (as
    /// [`ZenoDetection`] decides), the state just after the latest jump is mapped by `reset` and the integration
    /// continues in mode `to`, instead of failing with [`IntegrationError::Zeno`].
    ///
    /// This is the completion of a Zeno hybrid system (Ames, Zheng, Gregg and Sastry, "Is there life after
    /// Zeno?", CDC 2006): a ball whose bounces accumulate has come to rest on its support, so the limit of its
    /// motion is a mode that holds the contact (`to`, with a reset that puts the state on it, such as the
    /// support's position and velocity), left again by a transition when the contact force would pull. The
    /// completion's jump is recorded like any other, with the transition index `transitions().len() + k` for the
    /// `k`-th completion; the Zeno history starts afresh after it.
    #[must_use]
    pub fn complete_zeno(mut self, from: usize, to: usize, reset: impl ResetMap<T, NX> + 'a) -> Self {
        self.completions.push(Completion { from, to, reset: Box::new(reset) });
        self
    }

    /// The flows, by mode.
    #[must_use]
    pub fn modes(&self) -> &[S] {
        &self.modes
    }

    /// The transitions, in order.
    #[must_use]
    pub fn transitions(&self) -> &[Transition<'a, T, NX>] {
        &self.transitions
    }

    /// Integrates from `x0` in mode `mode` at `span.0` to `span.1` with `method`, through every jump, with the
    /// input u = `controller`(t, x) in every mode.
    ///
    /// Each arc is one [`EventIntegrator::integrate_with_events`] call on the current mode's flow, with the guards
    /// of the transitions leaving that mode (terminal, in their directions) and the observed events. At the first
    /// guard crossing, located on the method's continuous extension, the reset is applied to the located state and
    /// the next arc starts there, at the same time. When the reset keeps the value of the guard that fired (a
    /// velocity reset on a guard of the configuration), the next arc starts on that guard's surface: it counts as
    /// the side it was crossed from, whatever the sign of the rounding there, so the state leaving the surface does
    /// not fire it again, and coming back through it, even before the first checked point of the arc's first step,
    /// does. A guard that fires in either direction may still fire again as the state leaves it, which is why
    /// guards usually have a direction.
    ///
    /// Every guard is checked at [`guard_samples`](Self::guard_samples) points of every step at least, with its own
    /// rate bound and unilateral tolerance (see [`Event`](crate::integrate::Event)): a unilateral guard found
    /// below its tolerance is [`IntegrationError::GapViolated`] with the time, the gap, the transition and the mode,
    /// so a missed crossing never passes silently through an obstacle.
    ///
    /// A reset that leaves the state on its guard with the flow pushing into it (a plastic impact of a ball at
    /// rest on the ground) is a contact that persists, not a jump: the guard fires again at the same instant, and
    /// the repeated jumps are Zeno at once (or an adaptive method's first step from the state at rounding level
    /// underflows first); never a pass through the guard. Give it a transition to a mode that holds the contact as
    /// a constraint, or a [completion](Self::complete_zeno) into such a mode.
    ///
    /// # Errors
    /// A [`HybridFailure`] with the hybrid trajectory up to the failure: [`IntegrationError::Zeno`] when the jumps
    /// accumulate within the span in a mode without a [completion](Self::complete_zeno),
    /// [`IntegrationError::TooManyJumps`] beyond the jump limit, [`IntegrationError::Reset`] when a reset fails or
    /// returns a non-finite state, [`IntegrationError::GapViolated`] for a unilateral guard below its tolerance,
    /// any error of the method in an arc (its event indices those of the transitions, observed events numbered
    /// after them), [`IntegrationError::MissingMode`] for an initial mode, a transition or a completion naming a
    /// mode that does not exist, [`IntegrationError::InvalidEvent`] for a guard that cannot be used, and
    /// [`IntegrationError::InvalidArgument`] for invalid Zeno options.
    pub fn integrate<I, C, const NU: usize>(
        &self,
        method: &I,
        span: (T, T),
        mode: usize,
        x0: SVector<T, NX>,
        mut controller: C,
    ) -> Result<HybridTrajectory<T, NX>, HybridFailure<T, NX>>
    where
        I: EventIntegrator<T>,
        S: FirstOrderSystem<NX, NU, Scalar = T>,
        C: Controller<T, NX, NU>,
    {
        let mut trajectory = HybridTrajectory::default();
        if let Err(error) = self.check(mode) {
            return Err(HybridFailure { error, mode, partial: trajectory });
        }
        let (mut t, mut x, mut mode) = (span.0, x0, mode);
        let mut jump_times = Vec::new();
        // The transition whose located crossing the arc starts on, when the reset left the state on its guard.
        let mut surface = None;
        loop {
            let leaving: Vec<usize> =
                (0..self.transitions.len()).filter(|&i| self.transitions[i].from == mode).collect();
            let events: Vec<Event<'_, T, NX>> = leaving
                .iter()
                .map(|&i| {
                    let guard = proxy(&self.transitions[i].guard, true, self.guard_samples);
                    if surface == Some(i) { guard.on_surface() } else { guard }
                })
                .chain(self.observed.iter().map(|e| proxy(e, false, 1)))
                .collect();
            let input = |t: T, x: &SVector<T, NX>| controller.input(t, x);
            let solution = match method.integrate_with_events(&self.modes[mode], (t, span.1), x, input, &events) {
                Ok(solution) => solution,
                Err(failure) => {
                    trajectory.segments.push(Segment { mode, trajectory: failure.partial });
                    let error = self.renumber(failure.error, &leaving, mode);
                    return Err(HybridFailure { error, mode, partial: trajectory });
                }
            };
            let observations = solution.crossings.iter().filter(|c| c.event >= leaving.len()).map(|c| Observation {
                mode,
                crossing: crate::integrate::Crossing { event: c.event - leaving.len(), ..c.clone() },
            });
            trajectory.observations.extend(observations);
            let fired = solution.stopped_by.map(|k| (leaving[k], solution.terminal_crossing().cloned()));
            trajectory.segments.push(Segment { mode, trajectory: solution.trajectory });
            let Some((index, Some(crossing))) = fired else { return Ok(trajectory) };
            let transition = &self.transitions[index];
            let after = match transition.reset(crossing.t, &crossing.x).and_then(|x| check_output(&x).map(|()| x)) {
                Ok(after) => after,
                Err(source) => {
                    let error = IntegrationError::Reset { t: to_f64(crossing.t), mode, transition: index, source };
                    return Err(HybridFailure { error, mode, partial: trajectory });
                }
            };
            trajectory.jumps.push(Jump {
                t: crossing.t,
                transition: index,
                from: mode,
                to: transition.to,
                before: crossing.x,
                after,
            });
            // A reset that keeps the guard's value (a velocity reset on a guard of the configuration) leaves the
            // state on the surface just crossed, where the rounding of the guard's value has either sign.
            let (on, off) =
                (transition.guard.value(crossing.t, &crossing.x), transition.guard.value(crossing.t, &after));
            surface = (off.abs() <= on.abs()).then_some(index);
            (t, x, mode) = (crossing.t, after, transition.to);
            jump_times.push(t);
            let jumps = jump_times.len();
            if jumps > self.max_jumps {
                let error = IntegrationError::TooManyJumps { t: to_f64(t), mode, jumps: self.max_jumps };
                return Err(HybridFailure { error, mode, partial: trajectory });
            }
            let Some(accumulation) = self.zeno.accumulation(&jump_times, span) else { continue };
            let Some(k) = self.completions.iter().position(|c| c.from == mode) else {
                let error = IntegrationError::Zeno { t: to_f64(t), mode, jumps, accumulation: to_f64(accumulation) };
                return Err(HybridFailure { error, mode, partial: trajectory });
            };
            // The accumulation is completed: the state after the latest jump enters the completion's mode.
            let completion = &self.completions[k];
            let index = self.transitions.len() + k;
            let after = match completion.reset.reset(t, &x).and_then(|after| check_output(&after).map(|()| after)) {
                Ok(after) => after,
                Err(source) => {
                    let error = IntegrationError::Reset { t: to_f64(t), mode, transition: index, source };
                    return Err(HybridFailure { error, mode, partial: trajectory });
                }
            };
            // An empty arc keeps segments and jumps alternating.
            let mut at_jump = crate::integrate::Trajectory::default();
            at_jump.push(t, x);
            trajectory.segments.push(Segment { mode, trajectory: at_jump });
            trajectory.jumps.push(Jump { t, transition: index, from: mode, to: completion.to, before: x, after });
            (x, mode) = (after, completion.to);
            jump_times.clear();
            surface = None;
            if trajectory.jumps.len() > self.max_jumps {
                let error = IntegrationError::TooManyJumps { t: to_f64(t), mode, jumps: self.max_jumps };
                return Err(HybridFailure { error, mode, partial: trajectory });
            }
        }
    }

    /// The error of an arc in `mode` whose events were the guards of the transitions `leaving` followed by the
    /// observed events, with its event indices turned into transition indices (observed events after them) and
    /// a gap violation given its mode.
    fn renumber(&self, error: IntegrationError, leaving: &[usize], mode: usize) -> IntegrationError {
        let global = |k: usize| leaving.get(k).copied().unwrap_or(self.transitions.len() + k - leaving.len());
        match error {
            IntegrationError::GapViolated { t, event, gap, tolerance, .. } => {
                IntegrationError::GapViolated { t, event: global(event), gap, tolerance, mode: Some(mode) }
            }
            IntegrationError::EventUnresolved { t, event, evaluations } => {
                IntegrationError::EventUnresolved { t, event: global(event), evaluations }
            }
            IntegrationError::InvalidEvent { event, reason } => {
                IntegrationError::InvalidEvent { event: global(event), reason }
            }
            other => other,
        }
    }

    /// Rejects an initial mode, a transition or a completion that names a mode that does not exist, and bad Zeno
    /// options.
    fn check(&self, mode: usize) -> Result<(), IntegrationError> {
        let modes = self.modes.len();
        if mode >= modes {
            return Err(IntegrationError::MissingMode { mode, modes, transition: None });
        }
        let named =
            self.transitions.iter().map(|t| (t.from, t.to)).chain(self.completions.iter().map(|c| (c.from, c.to)));
        for (k, (from, to)) in named.enumerate() {
            if let Some(mode) = [from, to].into_iter().find(|&m| m >= modes) {
                return Err(IntegrationError::MissingMode { mode, modes, transition: Some(k) });
            }
        }
        if !self.zeno.is_valid() {
            return Err(IntegrationError::InvalidArgument {
                reason: "Zeno detection needs a window of at least 1, a ratio in (0, 1), a positive agreement, a \
                         burst of at least 2 and a non-negative burst window",
            });
        }
        Ok(())
    }
}

/// An event that evaluates `event`, in its direction, terminal or not as asked, with its options and at least
/// `samples` checked points per step.
fn proxy<'e, T: Real, const NX: usize>(
    event: &'e Event<'_, T, NX>,
    terminal: bool,
    samples: usize,
) -> Event<'e, T, NX> {
    let mut proxy = Event::new(move |t, x: &SVector<T, NX>| event.value(t, x));
    proxy.direction = event.direction;
    proxy.terminal = terminal;
    proxy.name.clone_from(&event.name);
    proxy.samples = event.samples.max(samples);
    proxy.rate_bound = event.rate_bound;
    proxy.unilateral = event.unilateral;
    match event.defect() {
        Some(defect) => proxy.invalid(defect),
        None => proxy,
    }
}
