//! The results of a batch in one contiguous buffer: every member's states on the common time grid, member-major.

use nalgebra::SVector;

use crate::batch::error::MemberError;
use crate::integrate::Stats;
use crate::scalar::Real;

/// The states of every member of a batch at the common sample times, in one flat buffer.
///
/// The layout is member-major: the value of component `i` of member `m` at sample `k` is
/// `as_slice()[(m · samples + k) · NX + i]`, so each member's trajectory is one contiguous block of
/// `samples · NX` values ([`member`](Self::member)), as in MuJoCo's `rollout` and NumPy's C order for an array of
/// shape (members, samples, NX). Sample 0 is the initial state.
///
/// A member that failed keeps the samples before its failure, and the rest of its block is NaN;
/// [`failures`](Self::failures) lists those members, in the order of their indices, and
/// [`completed`](Self::completed) says how many samples each has.
#[derive(Clone, Debug, PartialEq)]
pub struct Ensemble<T: Real, const NX: usize> {
    pub(crate) times: Vec<T>,
    pub(crate) states: Vec<T>,
    pub(crate) members: usize,
    pub(crate) completed: Vec<usize>,
    pub(crate) stats: Vec<Stats>,
    pub(crate) failures: Vec<MemberError>,
}

impl<T: Real, const NX: usize> Ensemble<T, NX> {
    /// The number of members.
    #[must_use]
    pub fn members(&self) -> usize {
        self.members
    }

    /// The number of samples per member, the initial state included.
    #[must_use]
    pub fn samples(&self) -> usize {
        self.times.len()
    }

    /// The sample times, common to every member.
    #[must_use]
    pub fn times(&self) -> &[T] {
        &self.times
    }

    /// Every value, member-major (see the type's documentation).
    #[must_use]
    pub fn as_slice(&self) -> &[T] {
        &self.states
    }

    /// The buffer of every value, member-major, giving up the rest.
    #[must_use]
    pub fn into_vec(self) -> Vec<T> {
        self.states
    }

    /// The trajectory of member `m`: `samples · NX` values, sample after sample; `None` beyond the last member.
    #[must_use]
    pub fn member(&self, m: usize) -> Option<&[T]> {
        let block = self.samples() * NX;
        self.states.get(m.checked_mul(block)?..m.checked_add(1)?.checked_mul(block)?)
    }

    /// The state of member `m` at sample `k`; `None` when either index is out of range.
    #[must_use]
    pub fn state(&self, m: usize, k: usize) -> Option<SVector<T, NX>> {
        if k >= self.samples() {
            return None;
        }
        let member = self.member(m)?;
        Some(SVector::from_column_slice(&member[k * NX..(k + 1) * NX]))
    }

    /// The state of member `m` at the last sample time (NaN when it failed before); `None` beyond the last member.
    #[must_use]
    pub fn final_state(&self, m: usize) -> Option<SVector<T, NX>> {
        self.state(m, self.samples().checked_sub(1)?)
    }

    /// The states of every member at sample `k`, in the order of the members; empty when `k` is out of range.
    pub fn at_sample(&self, k: usize) -> impl Iterator<Item = SVector<T, NX>> + '_ {
        let members = if k < self.samples() { self.members } else { 0 };
        (0..members).filter_map(move |m| self.state(m, k))
    }

    /// The number of samples member `m` completed, the initial state included: every sample unless it failed, and
    /// zero beyond the last member.
    #[must_use]
    pub fn completed(&self, m: usize) -> usize {
        self.completed.get(m).copied().unwrap_or(0)
    }

    /// The work of member `m`'s integration (the rollout counts its evaluations of the forward dynamics and its
    /// steps); `None` beyond the last member.
    #[must_use]
    pub fn stats(&self, m: usize) -> Option<Stats> {
        self.stats.get(m).copied()
    }

    /// The work of every member together.
    #[must_use]
    pub fn total_stats(&self) -> Stats {
        self.stats.iter().fold(Stats::default(), |sum, s| sum + *s)
    }

    /// The members that failed, in the order of their indices.
    #[must_use]
    pub fn failures(&self) -> &[MemberError] {
        &self.failures
    }

    /// Whether every member reached the last sample.
    #[must_use]
    pub fn all_succeeded(&self) -> bool {
        self.failures.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two members of three samples of two values, numbered by their position in the buffer.
    fn numbered() -> Ensemble<f64, 2> {
        Ensemble {
            times: vec![0.0, 0.5, 1.0],
            states: (0..12).map(f64::from).collect(),
            members: 2,
            completed: vec![3, 3],
            stats: vec![Stats::default(); 2],
            failures: Vec::new(),
        }
    }

    #[test]
    fn accessors_follow_the_member_major_layout() {
        let e = numbered();
        assert_eq!((e.members(), e.samples()), (2, 3));
        assert_eq!(e.member(1), Some(&[6.0, 7.0, 8.0, 9.0, 10.0, 11.0][..]));
        assert_eq!(e.state(1, 2), Some(SVector::from([10.0, 11.0])));
        assert_eq!(e.state(0, 1), Some(SVector::from([2.0, 3.0])));
        assert_eq!(e.final_state(0), Some(SVector::from([4.0, 5.0])));
        let at_one: Vec<_> = e.at_sample(1).collect();
        assert_eq!(at_one, [SVector::from([2.0, 3.0]), SVector::from([8.0, 9.0])]);
        assert!(e.all_succeeded() && e.completed(1) == 3);
    }

    #[test]
    fn out_of_range_indices_are_none_not_panics() {
        let e = numbered();
        assert_eq!(e.member(2), None);
        assert_eq!(e.member(usize::MAX), None);
        assert_eq!(e.state(0, 3), None);
        assert_eq!(e.state(2, 0), None);
        assert_eq!(e.at_sample(3).count(), 0);
        assert_eq!((e.completed(5), e.stats(5)), (0, None));
    }
}
