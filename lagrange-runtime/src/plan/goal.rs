//! The goal of a query: a ball about a state in the space's distance, or a user's predicate with a centre.

use nalgebra::SVector;

use crate::plan::obstacle::StateCheck;
use crate::plan::space::StateSpace;

/// Where a plan must end.
///
/// Both kinds have a centre: the state that goal-biased sampling draws, and from which the distance of the closest
/// state is reported when the budget runs out.
#[derive(Clone)]
pub enum Goal<const NX: usize> {
    /// The states within `radius` of `centre` in the distance of the state space.
    Region {
        /// The centre.
        centre: SVector<f64, NX>,
        /// The radius, positive.
        radius: f64,
    },
    /// The states that `test` accepts.
    Predicate {
        /// A state in or near the goal, for sampling and for reporting distances.
        centre: SVector<f64, NX>,
        /// True for a state in the goal.
        test: StateCheck<NX>,
    },
}

impl<const NX: usize> core::fmt::Debug for Goal<NX> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Region { centre, radius } => {
                f.debug_struct("Region").field("centre", &centre.as_slice()).field("radius", radius).finish()
            }
            Self::Predicate { centre, .. } => {
                f.debug_struct("Predicate").field("centre", &centre.as_slice()).finish_non_exhaustive()
            }
        }
    }
}

impl<const NX: usize> Goal<NX> {
    /// The ball of `radius` about `centre`.
    #[must_use]
    pub fn region(centre: SVector<f64, NX>, radius: f64) -> Self {
        Self::Region { centre, radius }
    }

    /// The states that `test` accepts, with `centre` the state to sample and measure distances from.
    #[must_use]
    pub fn predicate(
        centre: SVector<f64, NX>,
        test: impl Fn(&SVector<f64, NX>) -> bool + Send + Sync + 'static,
    ) -> Self {
        Self::Predicate { centre, test: std::sync::Arc::new(test) }
    }

    /// The goal's centre.
    #[must_use]
    pub fn centre(&self) -> &SVector<f64, NX> {
        match self {
            Self::Region { centre, .. } | Self::Predicate { centre, .. } => centre,
        }
    }

    /// Whether `x` is in the goal.
    #[must_use]
    pub fn contains(&self, space: &StateSpace<NX>, x: &SVector<f64, NX>) -> bool {
        match self {
            Self::Region { centre, radius } => space.distance(x, centre) <= *radius,
            Self::Predicate { test, .. } => test(x),
        }
    }
}
