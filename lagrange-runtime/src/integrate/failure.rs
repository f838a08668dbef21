//! A failed integration: why it failed, and the trajectory computed up to the failure.

use thiserror::Error;

use crate::error::IntegrationError;
use crate::integrate::{Stats, Trajectory};
use crate::scalar::Real;

/// A failed integration: why it failed and the trajectory computed up to the failure.
///
/// `partial` holds every point accepted before the failure, starting with the initial point, and the statistics of
/// the work done. It is empty when the arguments were rejected or the initial state was not finite. Its
/// [`Display`](std::fmt::Display) names the progress made and the reason, [`error`](Self::error) with its own
/// cause, so that printing the failure alone says why; the reason is also the
/// [`source`](std::error::Error::source), for reporters that walk the chain.
#[derive(Clone, Debug, PartialEq, Error)]
#[error("integration failed after {} accepted steps: {error}", .partial.stats.accepted_steps)]
pub struct IntegrationFailure<T: Real, const NX: usize> {
    /// Why the integration failed.
    #[source]
    pub error: IntegrationError,
    /// The trajectory up to the failure.
    pub partial: Trajectory<T, NX>,
}

impl<T: Real, const NX: usize> From<IntegrationFailure<T, NX>> for IntegrationError {
    /// Drops the partial trajectory, keeping the reason, so that `?` works in functions returning
    /// `Result<_, IntegrationError>`.
    fn from(failure: IntegrationFailure<T, NX>) -> Self {
        failure.error
    }
}

/// Puts the statistics into the trajectory and pairs it with the error, if any.
pub(crate) fn finish<T: Real, const NX: usize>(
    mut trajectory: Trajectory<T, NX>,
    stats: Stats,
    result: Result<(), IntegrationError>,
) -> Result<Trajectory<T, NX>, IntegrationFailure<T, NX>> {
    trajectory.stats = stats;
    match result {
        Ok(()) => Ok(trajectory),
        Err(error) => Err(IntegrationFailure { error, partial: trajectory }),
    }
}
