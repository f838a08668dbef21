//! The result of a hybrid integration: continuous arcs, one per visit of a mode, the jumps between them, the
//! crossings of observed events, and the failure that keeps all of it.

use nalgebra::SVector;
use thiserror::Error;

use crate::error::IntegrationError;
use crate::integrate::{Crossing, Stats, Trajectory};
use crate::scalar::Real;

/// One continuous arc of a hybrid trajectory: the mode it flowed in and its trajectory.
#[derive(Clone, Debug, PartialEq)]
pub struct Segment<T: Real, const NX: usize> {
    /// The mode of the arc.
    pub mode: usize,
    /// The arc, from the state entering the mode to the state on the guard that left it (or the end of the span).
    pub trajectory: Trajectory<T, NX>,
}

/// One discrete jump: where a guard fired, and the states just before and after the reset.
#[derive(Clone, Debug, PartialEq)]
pub struct Jump<T: Real, const NX: usize> {
    /// The time of the jump, located on the guard.
    pub t: T,
    /// The index of the transition that fired, in the order of [`HybridSystem::transition`](super::HybridSystem).
    pub transition: usize,
    /// The mode left.
    pub from: usize,
    /// The mode entered.
    pub to: usize,
    /// The state x⁻ on the guard, just before the reset.
    pub before: SVector<T, NX>,
    /// The state x⁺ = Δ(x⁻) just after it.
    pub after: SVector<T, NX>,
}

/// A crossing of an observed (recording) event, with the mode it happened in.
#[derive(Clone, Debug, PartialEq)]
pub struct Observation<T: Real, const NX: usize> {
    /// The mode in which the event crossed zero.
    pub mode: usize,
    /// The located crossing; its `event` is the index of the observed event, in the order they were added.
    pub crossing: Crossing<T, NX>,
}

/// A solution of a hybrid system: arcs and jumps alternate, `segments[k]` ending where `jumps[k]` starts.
///
/// There is one more segment than jumps in a finished integration; the last segment ends at the end of the span.
#[derive(Clone, Debug, PartialEq)]
pub struct HybridTrajectory<T: Real, const NX: usize> {
    /// The continuous arcs, in order.
    pub segments: Vec<Segment<T, NX>>,
    /// The jumps, in order.
    pub jumps: Vec<Jump<T, NX>>,
    /// The crossings of the observed events, in order.
    pub observations: Vec<Observation<T, NX>>,
}

impl<T: Real, const NX: usize> Default for HybridTrajectory<T, NX> {
    fn default() -> Self {
        Self { segments: Vec::new(), jumps: Vec::new(), observations: Vec::new() }
    }
}

impl<T: Real, const NX: usize> HybridTrajectory<T, NX> {
    /// The modes visited, in order: the mode of each segment.
    #[must_use]
    pub fn mode_sequence(&self) -> Vec<usize> {
        self.segments.iter().map(|s| s.mode).collect()
    }

    /// The times of the jumps, in order.
    #[must_use]
    pub fn jump_times(&self) -> Vec<T> {
        self.jumps.iter().map(|j| j.t).collect()
    }

    /// The last point and its mode, `None` when no segment has a point.
    #[must_use]
    pub fn last(&self) -> Option<(T, usize, &SVector<T, NX>)> {
        let segment = self.segments.last()?;
        let (t, x) = segment.trajectory.last()?;
        Some((t, segment.mode, x))
    }

    /// The crossings of the observed event with index `event`, in order.
    pub fn observations_of(&self, event: usize) -> impl Iterator<Item = &Observation<T, NX>> {
        self.observations.iter().filter(move |o| o.crossing.event == event)
    }

    /// The work of all segments together.
    #[must_use]
    pub fn stats(&self) -> Stats {
        self.segments.iter().fold(Stats::default(), |sum, s| sum + s.trajectory.stats)
    }
}

/// A failed hybrid integration: why, in which mode, and the hybrid trajectory up to the failure.
///
/// For [`IntegrationError::Zeno`] and [`IntegrationError::TooManyJumps`] the partial trajectory holds every jump
/// made, the last one included; for a failure inside an arc its last segment is that arc's partial trajectory.
/// Its [`Display`](std::fmt::Display) ends with the reason and its cause; the reason is also the
/// [`source`](std::error::Error::source).
#[derive(Clone, Debug, PartialEq, Error)]
#[error("hybrid integration failed in mode {mode} after {} jumps: {error}", .partial.jumps.len())]
pub struct HybridFailure<T: Real, const NX: usize> {
    /// Why the integration failed.
    #[source]
    pub error: IntegrationError,
    /// The mode at the failure.
    pub mode: usize,
    /// The hybrid trajectory up to the failure.
    pub partial: HybridTrajectory<T, NX>,
}

impl<T: Real, const NX: usize> From<HybridFailure<T, NX>> for IntegrationError {
    /// Drops the partial trajectory, keeping the reason.
    fn from(failure: HybridFailure<T, NX>) -> Self {
        failure.error
    }
}
