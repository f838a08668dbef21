//! The errors of a batch: a whole batch rejected before it starts, and one member that failed while the others ran.

use thiserror::Error;

use crate::error::IntegrationError;

/// Why a whole batch was rejected before any member ran.
///
/// A member that fails does not fail the batch: its [`MemberError`] is kept in the
/// [`Ensemble`](super::Ensemble) beside the other members' results.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum BatchError {
    /// An argument or option was rejected, for example an output grid that is not strictly monotone.
    #[error("invalid argument: {reason}")]
    InvalidArgument {
        /// What was wrong.
        reason: &'static str,
    },
    /// A per-member input does not have one entry per member (initial states, systems) or per member and step
    /// (open-loop controls).
    #[error("`{argument}` has {found} entries where the batch needs {expected}")]
    LengthMismatch {
        /// The argument's name, such as `initial` or `controls`.
        argument: &'static str,
        /// The number of entries the batch needs.
        expected: usize,
        /// The number of entries given.
        found: usize,
    },
    /// The results of `members` members of `samples` samples of `width` values each do not fit in memory's
    /// address space.
    #[error("{members} members of {samples} samples of {width} values do not fit in one buffer")]
    TooLarge {
        /// The number of members.
        members: usize,
        /// The number of samples per member.
        samples: usize,
        /// The number of values per sample.
        width: usize,
    },
    /// The thread pool of the requested size could not be built.
    #[error("could not build a pool of {threads} threads: {message}")]
    ThreadPool {
        /// The requested number of threads.
        threads: usize,
        /// rayon's reason.
        message: String,
    },
}

/// Why one member of a batch stopped before the end of the output grid; the other members are not affected.
///
/// The samples before the failure are kept in the [`Ensemble`](super::Ensemble); `samples` says how many.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum MemberError {
    /// The member's integration failed (see [`IntegrationError`], whose time is [`time`](Self::time)).
    #[error("member {member} failed after {samples} samples")]
    Integration {
        /// The index of the member in the batch.
        member: usize,
        /// The number of output samples computed before the failure, the initial state included.
        samples: usize,
        /// Why the integration failed, with the time at which it did.
        #[source]
        source: IntegrationError,
    },
    /// User code run for this member panicked: the closure that builds the member, its controller or its system's
    /// dynamics. The panic was caught, so the process and the other members went on.
    #[error("member {member} panicked after {samples} samples: {message}")]
    Panic {
        /// The index of the member in the batch.
        member: usize,
        /// The number of output samples computed before the panic.
        samples: usize,
        /// The panic's message, or a placeholder when its payload is not a string.
        message: String,
    },
}

impl MemberError {
    /// The index of the member in the batch.
    #[must_use]
    pub fn member(&self) -> usize {
        match *self {
            Self::Integration { member, .. } | Self::Panic { member, .. } => member,
        }
    }

    /// The number of output samples the member has before its failure, the initial state included.
    #[must_use]
    pub fn samples(&self) -> usize {
        match *self {
            Self::Integration { samples, .. } | Self::Panic { samples, .. } => samples,
        }
    }

    /// The time at which the member failed: that of its [`IntegrationError`], `None` when the integration rejected
    /// an argument before it started or the member panicked (its last good sample is then the time bound).
    #[must_use]
    pub fn time(&self) -> Option<f64> {
        match self {
            Self::Integration { source, .. } => source.time(),
            Self::Panic { .. } => None,
        }
    }
}
