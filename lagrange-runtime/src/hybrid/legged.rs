//! Legged robots on flat ground: each point contact in flight or in stance, the set of stance contacts as the mode
//! of a hybrid simulation, touchdown as a plastic impact located in time, liftoff when a stance contact's normal
//! force would pull, and semi-implicit Euler steps on the Lie group with the contact-constrained dynamics.
//!
//! One step from (t, q, v) in the mode A (the stance contacts), with the torques τ = controller(t, q, v):
//!
//! 1. the contact-constrained accelerations v̇ and forces λ of A ([`PointContacts::contact_dynamics`]); a stance
//!    contact whose normal force is negative lifts off (it leaves A, an event) and the solve is repeated;
//! 2. the forces are checked against the friction cone: this simulation has no sliding mode, so a slipping contact
//!    is an [`IntegrationError::Contact`] with its numbers, never a foot silently sliding;
//! 3. v⁺ = v + h v̇, projected so that the stance contacts stay at rest (the plastic impulse of A, which removes the
//!    drift of the velocity constraint), and q⁺ = q ⊕ h v⁺;
//! 4. a flight contact that would end below the ground shortens the step to its touchdown, located by bisection to
//!    within the gap tolerance; at touchdown the contact joins A through the plastic impact of A with it, and a
//!    contact whose impulse would pull leaves A instead (an impulse only pushes).
//!
//! Each change of mode is also kept as a [`Jump`] (the state just before and just after, the modes as their bits),
//! so that [`LeggedTrajectory::hybrid`] gives the simulation as a [`HybridTrajectory`]: one arc per visit of a
//! stance set, which the hybrid runtime's tools (the mode sequence, the jump times, the viewer) read as they read
//! a [`HybridSystem`](super::HybridSystem)'s.
//!
//! Invariants checked along every accepted step: each stance contact is within the gap tolerance of the ground and
//! each flight contact above it less the tolerance ([`IntegrationError::GapViolated`] with the contact, the gap and
//! the mode's bits), the configuration is finite with unit quaternions.

use nalgebra::SVector;

use super::trajectory::{HybridTrajectory, Jump, Segment};
use crate::error::{ContactViolation, IntegrationError};
use crate::integrate::Trajectory;
use crate::mechanics::contacts::{ContactSet, PointContacts};
use crate::scalar::to_f64;

/// What happened to a contact.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactEventKind {
    /// It reached the ground and stopped (a plastic impact).
    Touchdown,
    /// Its normal force would have pulled, so it left the ground.
    Liftoff,
}

/// A change of mode.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactEvent {
    /// The time.
    pub t: f64,
    /// The contact's index.
    pub contact: usize,
    /// Touchdown or liftoff.
    pub kind: ContactEventKind,
}

/// A legged simulation's result: the states, the mode and the contact forces at every point, and the events.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LeggedTrajectory<const NX: usize, const K: usize> {
    /// The states x = (q, v).
    pub trajectory: Trajectory<f64, NX>,
    /// The stance contacts during the step that ends at each point (the initial mode at the first).
    pub modes: Vec<ContactSet>,
    /// The contact forces λ during the step that ends at each point (zero at the first and in flight).
    pub forces: Vec<SVector<f64, K>>,
    /// Every touchdown and liftoff, in order.
    pub events: Vec<ContactEvent>,
    /// Every change of mode, in order: at a touchdown the state before the impact and after it, at a liftoff the
    /// same state twice. `from` and `to` are the stance sets' bits ([`ContactSet`]'s `0`), and `transition` is the
    /// index in [`events`](Self::events) of the first event of the change (contacts that land together, or a
    /// landing contact whose impulse would pull, change the mode in one jump).
    pub jumps: Vec<Jump<f64, NX>>,
}

/// Appends (t, x) to `arc` unless it equals the arc's last point: a jump's state is often a recorded point too.
fn add<const NX: usize>(arc: &mut Trajectory<f64, NX>, t: f64, x: &SVector<f64, NX>) {
    if arc.last().is_none_or(|(last, y)| last != t || y != x) {
        arc.push(t, *x);
    }
}

impl<const NX: usize, const K: usize> LeggedTrajectory<NX, K> {
    /// The simulation as a hybrid trajectory: an arc per visit of a stance set, its mode the set's bits, ending
    /// at the state just before the jump that leaves it, and the [`jumps`](Self::jumps) between the arcs. The
    /// arcs keep the points of the simulation; the observed crossings are none.
    #[must_use]
    pub fn hybrid(&self) -> HybridTrajectory<f64, NX> {
        let mut out = HybridTrajectory::default();
        let Some(&first) = self.modes.first() else { return out };
        let mut arc = Trajectory::<f64, NX>::default();
        let mut mode = first.0 as usize;
        // Ends the arc at the state before `jump` and starts the next at the state after it.
        let mut cross = |out: &mut HybridTrajectory<f64, NX>, arc: &mut Trajectory<f64, NX>, jump: &Jump<f64, NX>| {
            add(arc, jump.t, &jump.before);
            out.segments.push(Segment { mode, trajectory: core::mem::take(arc) });
            out.jumps.push(jump.clone());
            mode = jump.to;
            add(arc, jump.t, &jump.after);
        };
        let mut jumps = self.jumps.iter().peekable();
        for (&t, x) in self.trajectory.times.iter().zip(&self.trajectory.states) {
            // A jump at a point's time comes before that point (a touchdown's point is the state after the impact)
            // or after it (a liftoff is decided at the start of the next step); either way the point equals one
            // of the jump's states, so it is kept once.
            while let Some(jump) = jumps.next_if(|j| j.t <= t && !arc.is_empty()) {
                cross(&mut out, &mut arc, jump);
            }
            add(&mut arc, t, x);
        }
        // Jumps at the last point's time (a liftoff decided as a failed simulation ended) close the arcs too.
        for jump in jumps {
            cross(&mut out, &mut arc, jump);
        }
        out.segments.push(Segment { mode, trajectory: arc });
        out
    }
}

/// A failed legged simulation: why, and the simulation up to the failure.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("the legged simulation failed after {} points: {error}", .partial.trajectory.len())]
pub struct LeggedFailure<const NX: usize, const K: usize> {
    /// Why it failed.
    #[source]
    pub error: IntegrationError,
    /// The simulation up to the failure.
    pub partial: LeggedTrajectory<NX, K>,
}

/// A flat ground z = `height` with friction coefficient `mu`, and the step of the simulation on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GroundContact {
    /// The step size, positive.
    pub step: f64,
    /// The ground's height.
    pub height: f64,
    /// The friction coefficient μ of the friction cone |f_t| ≤ μ f_n.
    pub mu: f64,
    /// How far a stance contact may be from the ground, and a flight contact below it; also the accuracy of the
    /// located touchdowns. Default 1e-4 m.
    pub gap_tolerance: f64,
    /// The largest number of steps (touchdowns shorten steps, and count); default 1 000 000.
    pub max_steps: usize,
}

impl GroundContact {
    /// Ground at z = 0 with friction `mu`, steps of `step`.
    #[must_use]
    pub fn new(step: f64, mu: f64) -> GroundContact {
        GroundContact { step, height: 0.0, mu, gap_tolerance: 1e-4, max_steps: 1_000_000 }
    }

    /// Simulates the robot from `x0` = (q, v) in the mode `stance` over `span`, with the generalized forces
    /// `controller(t, q, v)` (zero on a floating base's velocities for an unactuated base).
    ///
    /// # Errors
    /// A [`LeggedFailure`] with the simulation up to the failure: the dynamics failing, a contact slipping, a gap
    /// violated, a configuration off its manifold, the step limit; an invalid step or tolerance is
    /// [`IntegrationError::InvalidArgument`] with an empty simulation.
    #[allow(clippy::too_many_lines)]
    pub fn simulate<S, C, const NQ: usize, const NV: usize, const K: usize, const NX: usize>(
        &self,
        system: &S,
        span: (f64, f64),
        x0: SVector<f64, NX>,
        stance: ContactSet,
        mut controller: C,
    ) -> Result<LeggedTrajectory<NX, K>, LeggedFailure<NX, K>>
    where
        S: PointContacts<NQ, NV, K, Scalar = f64>,
        C: FnMut(f64, &SVector<f64, NQ>, &SVector<f64, NV>) -> SVector<f64, NV>,
    {
        const { assert!(NX == NQ + NV, "the state is the configuration, then the velocities: NX = NQ + NV") };
        let mut out = LeggedTrajectory::<NX, K>::default();
        let fail = |error, partial| Err(LeggedFailure { error, partial });
        let valid = self.step.is_finite()
            && self.step > 0.0
            && self.gap_tolerance.is_finite()
            && self.gap_tolerance > 0.0
            && self.mu >= 0.0
            && span.0.is_finite()
            && span.1 >= span.0;
        if !valid {
            let reason = "the step and the gap tolerance must be positive, μ non-negative and the span forwards";
            return fail(IntegrationError::InvalidArgument { reason }, out);
        }
        let contacts = K / 3;
        let mut q: SVector<f64, NQ> = SVector::from_fn(|i, _| x0[i]);
        let mut v: SVector<f64, NV> = SVector::from_fn(|i, _| x0[NQ + i]);
        let mut mode = stance;
        let mut t = span.0;
        out.trajectory.push(t, x0);
        out.modes.push(mode);
        out.forces.push(SVector::zeros());
        let heights = |q: &SVector<f64, NQ>| -> Vec<f64> {
            let p = system.contact_positions(q);
            (0..contacts).map(|c| p[3 * c + 2] - self.height).collect()
        };
        let up = nalgebra::Vector3::z();
        let mut steps = 0;
        let state = |q: &SVector<f64, NQ>, v: &SVector<f64, NV>| {
            SVector::<f64, NX>::from_fn(|i, _| if i < NQ { q[i] } else { v[i - NQ] })
        };
        while t < span.1 {
            if steps >= self.max_steps {
                return fail(IntegrationError::TooManySteps { t, steps }, out);
            }
            steps += 1;
            let h = self.step.min(span.1 - t);
            let tau = controller(t, &q, &v);
            // 1. The mode's dynamics, stance contacts that pull lifting off.
            let (entered, first_event) = (mode, out.events.len());
            let solved = loop {
                let solved = match system.contact_dynamics(&q, &v, &tau, mode) {
                    Ok(s) => s,
                    Err(source) => return fail(IntegrationError::Dynamics { t, source }, out),
                };
                match system.check_contact_forces(&solved.forces, mode, up, f64::INFINITY, 0.0) {
                    Err(ContactViolation::Pulling { contact, .. }) => {
                        mode = mode.without(contact);
                        out.events.push(ContactEvent { t, contact, kind: ContactEventKind::Liftoff });
                    }
                    _ => break solved,
                }
            };
            if mode != entered {
                let x = state(&q, &v);
                out.jumps.push(Jump {
                    t,
                    transition: first_event,
                    from: entered.0 as usize,
                    to: mode.0 as usize,
                    before: x,
                    after: x,
                });
            }
            // 2. No sliding mode: a force outside the cone is an error.
            let scale = solved.forces.amax().max(1.0);
            if let Err(violation) = system.check_contact_forces(&solved.forces, mode, up, self.mu, 1e-9 * scale) {
                return fail(IntegrationError::Contact { t, violation }, out);
            }
            // 3. The step, the stance contacts held at rest.
            let advance = |h: f64| -> Result<(SVector<f64, NQ>, SVector<f64, NV>), IntegrationError> {
                let mut next = v + solved.acceleration * h;
                if !mode.is_empty() {
                    next = system
                        .contact_impulse(&q, &next, mode)
                        .map_err(|source| IntegrationError::Dynamics { t, source })?
                        .velocity;
                }
                Ok((system.integrate(&q, &(next * h)), next))
            };
            let (mut step, mut end) = match advance(h) {
                Ok(end) => (h, end),
                Err(e) => return fail(e, out),
            };
            // 4. A flight contact below the ground: shorten the step to its touchdown.
            let below = |q: &SVector<f64, NQ>| -> Option<(usize, f64)> {
                heights(q)
                    .into_iter()
                    .enumerate()
                    .filter(|(c, _)| !mode.contains(*c))
                    .filter(|&(_, z)| z < -self.gap_tolerance)
                    .min_by(|a, b| a.1.total_cmp(&b.1))
            };
            let mut touchdown = None;
            if below(&end.0).is_some() {
                let (mut lo, mut hi) = (0.0, step);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    let trial = match advance(mid) {
                        Ok(trial) => trial,
                        Err(e) => return fail(e, out),
                    };
                    if below(&trial.0).is_some() {
                        hi = mid;
                    } else {
                        (lo, step, end) = (mid, mid, trial);
                        if hi - lo < 1e-12 * h {
                            break;
                        }
                    }
                    if hi - lo < 1e-9 * h {
                        break;
                    }
                }
                // The contacts that have reached the ground touch down together.
                let reached: Vec<usize> = heights(&end.0)
                    .into_iter()
                    .enumerate()
                    .filter(|&(c, z)| !mode.contains(c) && z < self.gap_tolerance)
                    .map(|(c, _)| c)
                    .collect();
                touchdown = Some(reached);
            }
            (q, v) = end;
            t += step;
            if let Some(reached) = touchdown {
                let (entered, first_event, before) = (mode, out.events.len(), state(&q, &v));
                for &contact in &reached {
                    mode = mode.with(contact);
                    out.events.push(ContactEvent { t, contact, kind: ContactEventKind::Touchdown });
                }
                // The impact of the new mode; a contact whose impulse would pull leaves the ground instead (an
                // impulse only pushes), and the impact is solved again without it.
                while !reached.is_empty() {
                    // Each pass removes a contact from the mode or ends: the loop ends.
                    let impact = match system.contact_impulse(&q, &v, mode) {
                        Ok(impact) => impact,
                        Err(source) => return fail(IntegrationError::Dynamics { t, source }, out),
                    };
                    let scale = impact.impulses.amax().max(f64::MIN_POSITIVE);
                    match system.check_contact_forces(&impact.impulses, mode, up, f64::INFINITY, 1e-12 * scale) {
                        Err(ContactViolation::Pulling { contact, .. }) => {
                            mode = mode.without(contact);
                            out.events.push(ContactEvent { t, contact, kind: ContactEventKind::Liftoff });
                        }
                        _ => {
                            v = impact.velocity;
                            break;
                        }
                    }
                }
                if mode != entered || out.events.len() > first_event {
                    out.jumps.push(Jump {
                        t,
                        transition: first_event,
                        from: entered.0 as usize,
                        to: mode.0 as usize,
                        before,
                        after: state(&q, &v),
                    });
                }
            }
            // The invariants of the accepted step.
            if let Some((index, value)) = q.iter().chain(v.iter()).enumerate().find(|(_, x)| !x.is_finite()) {
                return fail(IntegrationError::NonFiniteState { t, index, value: *value }, out);
            }
            if let Err(source) = system.check_configuration(&q, 1e-9) {
                return fail(IntegrationError::Configuration { t, source }, out);
            }
            for (event, gap) in heights(&q).into_iter().enumerate() {
                let bad = if mode.contains(event) { gap.abs() > self.gap_tolerance } else { gap < -self.gap_tolerance };
                if bad {
                    let mode = Some(mode.0 as usize);
                    return fail(
                        IntegrationError::GapViolated { t, event, gap, tolerance: self.gap_tolerance, mode },
                        out,
                    );
                }
            }
            out.trajectory.push(t, state(&q, &v));
            out.modes.push(mode);
            out.forces.push(solved.forces.map(|f| if mode.is_empty() { 0.0 } else { to_f64(f) }));
            out.trajectory.stats.accepted_steps += 1;
        }
        Ok(out)
    }
}
