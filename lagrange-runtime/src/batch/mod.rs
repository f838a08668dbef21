//! Batch simulation (feature `batch`): many initial states or parameter sets of one system integrated over every
//! core, into one contiguous buffer, with the same results whatever the number of threads.
//!
//! Two ways in:
//!
//! - [`Batch`] integrates members with any [`Integrator`](crate::integrate::Integrator), fixed-step or adaptive, each with
//!   its own system, initial state and controller ([`Member`]), sampled on a common [`OutputGrid`];
//! - [`Rollout`] is the bare fixed-step fast path for throughput, semi-implicit Euler or RK4 on a mechanical
//!   system's forward dynamics with zero or open-loop inputs, as MuJoCo's `rollout`: no trajectory and no
//!   allocation per step; open-loop generalized forces τ ([`Rollout::run`]) or inputs u through the system's
//!   generalized force, its declared forces included ([`Rollout::run_actuated`]); [`Rollout::run_lanes`] steps
//!   four members per call of the forward dynamics, on the lanes of [`F64x4`](crate::lanes::F64x4), with the same
//!   results bit for bit.
//!
//! Both return an [`Ensemble`]: the states of member `m` at sample `k`, member-major in one `Vec`.
//!
//! # Invariants
//!
//! - **Deterministic**: member `m` is computed by one thread from its own inputs into its own block, and nothing
//!   is reduced across members, so the results are the same, bit for bit, with one thread or many.
//! - **Failures stay with their member**: a member whose integration fails or whose user code panics (the
//!   closure that builds it, its controller, its system's dynamics) keeps its samples before the failure, NaN after
//!   them, and its [`MemberError`] with its index and, for an integration error, the time; the other members are
//!   computed as if it were not there. A panic is caught with [`std::panic::catch_unwind`], so it needs the default
//!   `panic = "unwind"`; the panic hook still prints its message.
//! - **Progress**: a bar on stderr counts the finished members when stderr is a terminal ([`Progress`]).
//!
//! The threads are rayon's: the current pool (the global one has a thread per core), or a pool of the batch's own
//! with `with_threads`.

mod dispatch;
mod ensemble;
mod error;
mod grid;
mod lanes;
mod rollout;
mod schedule;
mod simulate;

pub use ensemble::Ensemble;
pub use error::{BatchError, MemberError};
pub use grid::OutputGrid;
pub use rollout::{Method, Rollout};
pub use schedule::Progress;
pub use simulate::{Batch, Member};
