//! Zeno detection: jumps whose intervals shrink geometrically towards an accumulation time within the span.
//!
//! After every jump the detector looks at the latest `window + 1` intervals Δᵢ between jumps. When each ratio
//! rᵢ = Δᵢ/Δᵢ₋₁ is at most `max_ratio`, the jumps behave like a geometric series, whose remaining intervals sum to
//! Δᵢ rᵢ/(1 − rᵢ): the accumulation time is estimated as t∞ ≈ tᵢ + Δᵢ rᵢ/(1 − rᵢ) from each ratio of the window.
//! When these estimates agree (their spread is at most `agreement` times the time from the window's first jump to
//! t∞) and t∞ lies within the span, the motion is Zeno: integrating on would need unboundedly many jumps. The
//! estimate is exact for an exactly geometric sequence, such as the bounces of a ball with restitution e (ratio e).
//!
//! The test is a heuristic on finitely many jumps; two cheaper rules back it, so that no integration hangs: an
//! interval below the resolution of the time (64ε·max(|t|, 1)), after at least two jumps, is Zeno at once with the
//! estimate t∞ = t, and the hybrid integration's jump limit ends any other run of jumps.

use core::cmp::Ordering;

use crate::scalar::{Real, constant, epsilon};

/// The options of Zeno detection; [`Default`] detects the geometric accumulation of a bouncing ball after six
/// bounces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZenoDetection<T> {
    /// How many consecutive interval ratios must indicate accumulation; at least 1, default 4.
    pub window: usize,
    /// The largest ratio Δᵢ/Δᵢ₋₁ counted as shrinking, in (0, 1); default 0.99.
    pub max_ratio: T,
    /// How closely the window's estimates of t∞ must agree, relative to the time from the window's first jump to
    /// t∞; default 1e-3.
    pub agreement: T,
}

impl<T: Real> Default for ZenoDetection<T> {
    fn default() -> Self {
        Self { window: 4, max_ratio: constant(0.99), agreement: constant(1e-3) }
    }
}

impl<T: Real> ZenoDetection<T> {
    /// Whether the options are usable: a window of at least 1, a ratio in (0, 1), a finite positive agreement.
    pub(super) fn is_valid(&self) -> bool {
        self.window >= 1
            && self.max_ratio > T::zero()
            && self.max_ratio < T::one()
            && self.agreement > T::zero()
            && self.agreement.is_finite()
    }

    /// The estimated accumulation time when the jump times `times` (in the order of the integration, whose
    /// direction is `dir`) accumulate before `end`, or `None`.
    pub(super) fn accumulation(&self, times: &[T], dir: T, end: T) -> Option<T> {
        let n = times.len();
        if n < 2 {
            return None;
        }
        let (t, last) = (times[n - 1], (times[n - 1] - times[n - 2]).abs());
        if last <= constant::<T>(64.0) * epsilon::<T>() * t.abs().max(T::one()) {
            return Some(t);
        }
        if n < self.window + 2 {
            return None;
        }
        let first = n - self.window - 2;
        let mut estimates = Vec::with_capacity(self.window);
        for i in (first + 2)..n {
            let (previous, interval) = ((times[i - 1] - times[i - 2]).abs(), (times[i] - times[i - 1]).abs());
            let ratio = interval / previous;
            // NaN (0/0) is unordered and rejected with the ratios near or above 1.
            if !matches!(ratio.partial_cmp(&self.max_ratio), Some(Ordering::Less | Ordering::Equal)) {
                return None;
            }
            estimates.push(times[i] + dir * interval * ratio / (T::one() - ratio));
        }
        let estimate = *estimates.last()?;
        let (low, high) = estimates.iter().fold((estimate, estimate), |(lo, hi), &e| (lo.min(e), hi.max(e)));
        let horizon = (estimate - times[first]).abs();
        (high - low <= self.agreement * horizon && dir * (end - estimate) >= T::zero()).then_some(estimate)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Jump times 1, 1 + r, 1 + r + r², … accumulate at 1 + r/(1 − r).
    fn geometric(r: f64, jumps: usize) -> Vec<f64> {
        (0..jumps).scan(1.0, |t, k| Some(std::mem::replace(t, *t + r.powi(k as i32 + 1)))).collect()
    }

    #[test]
    fn estimates_a_geometric_accumulation() {
        let detection = ZenoDetection::<f64>::default();
        assert_eq!(detection.accumulation(&geometric(0.5, 5), 1.0, 10.0), None, "the window is not full yet");
        let t = detection.accumulation(&geometric(0.5, 6), 1.0, 10.0).unwrap();
        assert!((t - 2.0).abs() < 1e-14, "{t}");
        assert_eq!(detection.accumulation(&geometric(0.5, 6), 1.0, 1.5), None, "beyond the span");
    }

    #[test]
    fn equal_or_irregular_intervals_are_not_zeno() {
        let detection = ZenoDetection::<f64>::default();
        let periodic: Vec<f64> = (0..20).map(f64::from).collect();
        assert_eq!(detection.accumulation(&periodic, 1.0, 100.0), None);
        let irregular = [0.0, 1.0, 1.5, 1.6, 1.9, 1.95, 2.1, 2.12];
        assert_eq!(detection.accumulation(&irregular, 1.0, 100.0), None);
    }

    #[test]
    fn repeated_jumps_at_one_instant_are_zeno_at_that_instant() {
        let detection = ZenoDetection::<f64>::default();
        assert_eq!(detection.accumulation(&[0.0, 3.0, 3.0], 1.0, 100.0), Some(3.0));
        assert!(ZenoDetection::<f64>::default().is_valid());
        assert!(!ZenoDetection { max_ratio: 1.0, ..ZenoDetection::<f64>::default() }.is_valid());
    }
}
