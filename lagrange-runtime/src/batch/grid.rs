//! The common output grid of a batch: the times at which every member's state is sampled.

use crate::batch::error::BatchError;
use crate::scalar::{Real, constant};

/// The times at which a batch samples every member, strictly increasing or strictly decreasing, all finite.
///
/// The first time is the initial time of every member and the last the end of the span. Each member is integrated
/// from one grid time to the next, so every sample is a point the integrator computed, not an interpolation, for
/// fixed-step and adaptive methods alike; an adaptive method restarts its step-size selection at each grid time,
/// so a grid of few samples ([`endpoints`](Self::endpoints)) costs least.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputGrid<T> {
    times: Vec<T>,
}

impl<T: Real> OutputGrid<T> {
    /// The grid of the given times.
    ///
    /// # Errors
    /// [`BatchError::InvalidArgument`] when there are no times, one is not finite, or they are not strictly
    /// monotone.
    pub fn new(times: Vec<T>) -> Result<Self, BatchError> {
        let Some(first) = times.first() else {
            return Err(BatchError::InvalidArgument { reason: "the output grid has no times" });
        };
        if !times.iter().all(|t| t.is_finite()) {
            return Err(BatchError::InvalidArgument { reason: "the output grid's times must be finite" });
        }
        let increasing = times.get(1).is_none_or(|second| second > first);
        let monotone = times.windows(2).all(|w| if increasing { w[1] > w[0] } else { w[1] < w[0] });
        if !monotone {
            return Err(BatchError::InvalidArgument { reason: "the output grid's times must be strictly monotone" });
        }
        Ok(Self { times })
    }

    /// `intervals + 1` equally spaced times from `t0` to exactly `t1`, each t₀ + k·(t₁ − t₀)/intervals.
    ///
    /// # Errors
    /// [`BatchError::InvalidArgument`] when `intervals` is zero, an end is not finite, the ends are equal, or the
    /// spacing rounds two times to one.
    pub fn uniform(t0: T, t1: T, intervals: usize) -> Result<Self, BatchError> {
        if intervals == 0 {
            return Err(BatchError::InvalidArgument { reason: "a uniform output grid needs at least one interval" });
        }
        let spacing = (t1 - t0) / constant::<T>(intervals as f64);
        let times =
            (0..=intervals).map(|k| if k == intervals { t1 } else { t0 + spacing * constant::<T>(k as f64) }).collect();
        Self::new(times)
    }

    /// The two times `t0` and `t1`: only the final states are kept, and each member is one integration.
    ///
    /// # Errors
    /// As [`new`](Self::new): the ends must be finite and different.
    pub fn endpoints(t0: T, t1: T) -> Result<Self, BatchError> {
        Self::new(vec![t0, t1])
    }

    /// The sample times.
    #[must_use]
    pub fn times(&self) -> &[T] {
        &self.times
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn uniform_grids_end_exactly_and_run_either_way() {
        let grid = OutputGrid::uniform(0.0, 1.0, 10).unwrap();
        assert_eq!(grid.times().len(), 11);
        assert_eq!(grid.times()[3], 3.0 * 0.1);
        assert_eq!(*grid.times().last().unwrap(), 1.0);
        let backwards = OutputGrid::uniform(2.0, -1.0, 3).unwrap();
        assert_eq!(backwards.times(), [2.0, 1.0, 0.0, -1.0]);
        assert_eq!(OutputGrid::new(vec![5.0]).unwrap().times(), [5.0]);
    }

    #[test]
    fn bad_grids_are_errors() {
        let invalid = |r: Result<OutputGrid<f64>, BatchError>| matches!(r, Err(BatchError::InvalidArgument { .. }));
        assert!(invalid(OutputGrid::new(vec![])));
        assert!(invalid(OutputGrid::new(vec![0.0, 1.0, 1.0])));
        assert!(invalid(OutputGrid::new(vec![0.0, 1.0, 0.5])));
        assert!(invalid(OutputGrid::new(vec![0.0, f64::NAN])));
        assert!(invalid(OutputGrid::uniform(0.0, 1.0, 0)));
        assert!(invalid(OutputGrid::uniform(0.0, 0.0, 4)));
        assert!(invalid(OutputGrid::uniform(0.0, f64::INFINITY, 4)));
        assert!(invalid(OutputGrid::endpoints(1.0, 1.0)));
    }
}
