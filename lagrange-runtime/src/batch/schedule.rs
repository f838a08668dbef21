//! How a batch runs its members: over rayon's threads, each member into its own block of one buffer, a panic caught
//! per member, with an optional progress bar.
//!
//! Determinism follows from the layout: member `m` is computed by one thread alone from its own inputs, into the
//! block `m` of the buffer, and nothing is reduced across members, so the number of threads and the order in which
//! they take members change no bit of the result.

use std::io::IsTerminal;
use std::panic::{AssertUnwindSafe, catch_unwind};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

use crate::batch::ensemble::Ensemble;
use crate::batch::error::{BatchError, MemberError};
use crate::error::IntegrationError;
use crate::integrate::Stats;
use crate::scalar::{Real, constant};

/// Whether a batch draws a progress bar.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Progress {
    /// A bar on stderr, counting finished members, when stderr is a terminal; nothing when it is a file or a pipe
    /// (a test harness, a log, CI). The default.
    #[default]
    Auto,
    /// No bar.
    Hidden,
}

/// The threads and the progress bar of a batch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub(crate) struct Schedule {
    /// The number of threads of a pool built for the batch; `None` runs in the current rayon pool (the global
    /// one, with a thread per core, unless the caller installed another).
    pub(crate) threads: Option<usize>,
    pub(crate) progress: Progress,
}

/// What a member's work has done so far: the samples it wrote and the work it counted. The work function updates
/// it as it goes, so that after a panic the samples written before it are still known.
#[derive(Default)]
pub(crate) struct Progressed {
    pub(crate) completed: usize,
    pub(crate) stats: Stats,
}

/// The block of one member in the output buffer, `samples · NX` values, written one sample at a time.
pub(crate) struct Block<'a, T, const NX: usize> {
    values: &'a mut [T],
    progressed: &'a mut Progressed,
}

impl<T: Real, const NX: usize> Block<'_, T, NX> {
    /// Writes the next sample, whose parts are given in order (the coordinates, then the velocities), and counts
    /// it. A part beyond the block is dropped, which the callers' sample counts rule out.
    pub(crate) fn push(&mut self, parts: &[&[T]]) {
        let mut at = self.progressed.completed * NX;
        for part in parts {
            if let Some(slot) = self.values.get_mut(at..at + part.len()) {
                slot.copy_from_slice(part);
            }
            at += part.len();
        }
        self.progressed.completed += 1;
    }

    /// Adds the work of one integration to the member's statistics.
    pub(crate) fn count(&mut self, stats: Stats) {
        self.progressed.stats = self.progressed.stats + stats;
    }
}

/// Runs `work` for each of `members` members into one buffer of `times.len()` samples of `NX` values per member.
///
/// `work(m, block)` writes member `m`'s samples into its block, the initial state first, and returns the error that
/// stopped it, if any. A panic inside it is caught and becomes that member's [`MemberError::Panic`]; every value
/// after the last completed sample is NaN.
pub(crate) fn run<T, W, const NX: usize>(
    schedule: Schedule,
    times: Vec<T>,
    members: usize,
    work: W,
) -> Result<Ensemble<T, NX>, BatchError>
where
    T: Real,
    W: Fn(usize, &mut Block<'_, T, NX>) -> Result<(), IntegrationError> + Sync,
{
    run_groups(schedule, times, members, 1, |m, blocks: &mut [Block<'_, T, NX>]| {
        blocks.iter_mut().enumerate().map(|(k, block)| work(m + k, block)).collect()
    })
}

/// [`run`] by groups of `group` consecutive members, the last group holding the rest: `work(first, blocks)` computes
/// the members from `first` on, one block each, and returns their outcomes in order. A panic inside it is every
/// member of its group's [`MemberError::Panic`], each keeping the samples it completed before it.
pub(crate) fn run_groups<T, W, const NX: usize>(
    schedule: Schedule,
    times: Vec<T>,
    members: usize,
    group: usize,
    work: W,
) -> Result<Ensemble<T, NX>, BatchError>
where
    T: Real,
    W: Fn(usize, &mut [Block<'_, T, NX>]) -> Vec<Result<(), IntegrationError>> + Sync,
{
    let samples = times.len();
    let block = samples.checked_mul(NX).filter(|&b| b > 0).ok_or(if NX == 0 {
        BatchError::InvalidArgument { reason: "a batch needs at least one state component" }
    } else {
        BatchError::TooLarge { members, samples, width: NX }
    })?;
    let total = block.checked_mul(members).ok_or(BatchError::TooLarge { members, samples, width: NX })?;
    let chunk = block.checked_mul(group.max(1)).ok_or(BatchError::TooLarge { members, samples, width: NX })?;
    let nan = constant::<T>(f64::NAN);
    let mut states = vec![nan; total];
    let bar = progress_bar(schedule.progress, members);

    let each = |(g, values): (usize, &mut [T])| {
        let first = g * group.max(1);
        let count = values.len() / block;
        let mut progressed: Vec<Progressed> = (0..count).map(|_| Progressed::default()).collect();
        let caught = catch_unwind(AssertUnwindSafe(|| {
            let mut blocks: Vec<Block<'_, T, NX>> = values
                .chunks_mut(block)
                .zip(progressed.iter_mut())
                .map(|(values, progressed)| Block { values, progressed })
                .collect();
            work(first, &mut blocks)
        }));
        let outcomes: Vec<(Progressed, Option<MemberError>)> = match caught {
            Ok(results) => progressed
                .into_iter()
                .zip(results)
                .enumerate()
                .map(|(k, (progressed, result))| {
                    let (member, samples) = (first + k, progressed.completed);
                    let error = result.err().map(|source| MemberError::Integration { member, samples, source });
                    (progressed, error)
                })
                .collect(),
            Err(payload) => {
                let message = panic_message(payload.as_ref());
                progressed
                    .into_iter()
                    .zip(values.chunks_mut(block))
                    .enumerate()
                    .map(|(k, (progressed, values))| {
                        let samples = progressed.completed;
                        // A sample the panic interrupted may be half written: what follows the completed ones is
                        // reset.
                        values.iter_mut().skip(samples * NX).for_each(|v| *v = nan);
                        let error = MemberError::Panic { member: first + k, samples, message: message.clone() };
                        (progressed, Some(error))
                    })
                    .collect()
            }
        };
        if let Some(bar) = &bar {
            bar.inc(count as u64);
        }
        outcomes
    };
    let mut outcomes = Vec::with_capacity(members.div_ceil(group.max(1)));
    let mut spread = || states.par_chunks_mut(chunk).enumerate().map(&each).collect_into_vec(&mut outcomes);
    match schedule.threads {
        None => spread(),
        Some(threads) => {
            if threads == 0 {
                return Err(BatchError::InvalidArgument { reason: "a batch needs at least one thread" });
            }
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| BatchError::ThreadPool { threads, message: e.to_string() })?;
            pool.install(spread);
        }
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }

    let mut ensemble = Ensemble {
        times,
        states,
        members,
        completed: Vec::with_capacity(members),
        stats: Vec::with_capacity(members),
        failures: Vec::new(),
    };
    for (progressed, error) in outcomes.into_iter().flatten() {
        ensemble.completed.push(progressed.completed);
        ensemble.stats.push(progressed.stats);
        ensemble.failures.extend(error);
    }
    Ok(ensemble)
}

/// The bar of a batch of `members` members, `None` when it is not to be drawn.
fn progress_bar(progress: Progress, members: usize) -> Option<ProgressBar> {
    if progress == Progress::Hidden || members < 2 || !std::io::stderr().is_terminal() {
        return None;
    }
    let style = ProgressStyle::with_template("{bar:40} {pos}/{len} members, {elapsed} elapsed, about {eta} left")
        .unwrap_or_else(|_| ProgressStyle::default_bar());
    Some(ProgressBar::with_draw_target(Some(members as u64), ProgressDrawTarget::stderr()).with_style(style))
}

/// The message of a caught panic: its payload when that is a string, as `panic!` with a message makes it.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    if let Some(message) = payload.downcast_ref::<&str>() {
        (*message).to_owned()
    } else if let Some(message) = payload.downcast_ref::<String>() {
        message.clone()
    } else {
        "a panic whose payload is not a string".to_owned()
    }
}
