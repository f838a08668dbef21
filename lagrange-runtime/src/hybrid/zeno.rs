//! Zeno detection: jumps whose intervals shrink geometrically towards an accumulation time within the span, or
//! jumps denser than the integration can mean.
//!
//! After every jump the detector looks at the latest `window + 1` intervals Δᵢ between jumps. When each ratio
//! rᵢ = Δᵢ/Δᵢ₋₁ is at most `max_ratio`, the jumps behave like a geometric series, whose remaining intervals sum to
//! Δᵢ rᵢ/(1 − rᵢ): the accumulation time is estimated as t∞ ≈ tᵢ + Δᵢ rᵢ/(1 − rᵢ) from each ratio of the window.
//! When these estimates agree (their spread is at most `agreement` times the time from the window's first jump to
//! t∞) and t∞ lies within the span, the motion is Zeno: integrating on would need unboundedly many jumps. The
//! estimate is exact for an exactly geometric sequence, such as the bounces of a ball with restitution e (ratio e).
//!
//! Accumulations whose intervals do not shrink geometrically (a ball settling on a moving paddle, whose effective
//! gravity changes from bounce to bounce, so that the ratios wander above and below any bound) are caught by their
//! density instead: when the latest `burst` jumps all lie within `burst_window` times the length of the span, the
//! motion is Zeno with the estimate t∞ = t, the latest jump. No assumption on the intervals is made; the rule only
//! says that so many jumps in so short a time are not a motion the integration resolves.
//!
//! Both tests are heuristics on finitely many jumps; two cheaper rules back them, so that no integration hangs: an
//! interval below the resolution of the time (64ε·max(|t|, 1)), after at least two jumps, is Zeno at once with the
//! estimate t∞ = t, and the hybrid integration's jump limit ends any other run of jumps.

use core::cmp::Ordering;

use crate::scalar::{Real, constant, epsilon};

/// The options of Zeno detection; [`Default`] detects the geometric accumulation of a bouncing ball after six
/// bounces, and any 32 jumps within a millionth of the span.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZenoDetection<T> {
    /// How many consecutive interval ratios must indicate accumulation; at least 1, default 4.
    pub window: usize,
    /// The largest ratio Δᵢ/Δᵢ₋₁ counted as shrinking, in (0, 1); default 0.99.
    pub max_ratio: T,
    /// How closely the window's estimates of t∞ must agree, relative to the time from the window's first jump to
    /// t∞; default 1e-3.
    pub agreement: T,
    /// How many latest jumps the density rule looks at; at least 2, default 32.
    pub burst: usize,
    /// The longest time, relative to the length of the span, within which `burst` jumps are Zeno; at least 0 (0
    /// turns the rule off), default 1e-6.
    pub burst_window: T,
}

impl<T: Real> Default for ZenoDetection<T> {
    fn default() -> Self {
        Self {
            window: 4,
            max_ratio: constant(0.99),
            agreement: constant(1e-3),
            burst: 32,
            burst_window: constant(1e-6),
        }
    }
}

impl<T: Real> ZenoDetection<T> {
    /// Whether the options are usable: a window of at least 1, a ratio in (0, 1), a finite positive agreement, a
    /// burst of at least 2 and a finite non-negative burst window.
    pub(super) fn is_valid(&self) -> bool {
        self.window >= 1
            && self.max_ratio > T::zero()
            && self.max_ratio < T::one()
            && self.agreement > T::zero()
            && self.agreement.is_finite()
            && self.burst >= 2
            && self.burst_window >= T::zero()
            && self.burst_window.is_finite()
    }

    /// The estimated accumulation time when the jump times `times` (in the order of the integration over `span`)
    /// accumulate before its end, or `None`.
    pub(super) fn accumulation(&self, times: &[T], span: (T, T)) -> Option<T> {
        let (dir, end) = (if span.1 < span.0 { -T::one() } else { T::one() }, span.1);
        let n = times.len();
        if n < 2 {
            return None;
        }
        let (t, last) = (times[n - 1], (times[n - 1] - times[n - 2]).abs());
        if last <= constant::<T>(64.0) * epsilon::<T>() * t.abs().max(T::one()) {
            return Some(t);
        }
        if n >= self.burst && (t - times[n - self.burst]).abs() <= self.burst_window * (span.1 - span.0).abs() {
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
        assert_eq!(detection.accumulation(&geometric(0.5, 5), (0.0, 10.0)), None, "the window is not full yet");
        let t = detection.accumulation(&geometric(0.5, 6), (0.0, 10.0)).unwrap();
        assert!((t - 2.0).abs() < 1e-14, "{t}");
        assert_eq!(detection.accumulation(&geometric(0.5, 6), (0.0, 1.5)), None, "beyond the span");
    }

    #[test]
    fn equal_or_irregular_intervals_are_not_zeno() {
        let detection = ZenoDetection::<f64>::default();
        let periodic: Vec<f64> = (0..20).map(f64::from).collect();
        assert_eq!(detection.accumulation(&periodic, (0.0, 100.0)), None);
        let irregular = [0.0, 1.0, 1.5, 1.6, 1.9, 1.95, 2.1, 2.12];
        assert_eq!(detection.accumulation(&irregular, (0.0, 100.0)), None);
    }

    #[test]
    fn repeated_jumps_at_one_instant_are_zeno_at_that_instant() {
        let detection = ZenoDetection::<f64>::default();
        assert_eq!(detection.accumulation(&[0.0, 3.0, 3.0], (0.0, 100.0)), Some(3.0));
        assert!(ZenoDetection::<f64>::default().is_valid());
        assert!(!ZenoDetection { max_ratio: 1.0, ..ZenoDetection::<f64>::default() }.is_valid());
        assert!(!ZenoDetection { burst: 1, ..ZenoDetection::<f64>::default() }.is_valid());
        assert!(!ZenoDetection { burst_window: f64::NAN, ..ZenoDetection::<f64>::default() }.is_valid());
    }

    /// Intervals 1/k², summable but with ratios k²/(k + 1)² → 1 above any `max_ratio`, accumulate at
    /// 1 + π²/6 − 1 (from t = 1): only the density rule sees it, once 32 jumps fall within 1e-6 of the span.
    #[test]
    fn an_algebraic_accumulation_is_zeno_by_its_density() {
        let detection = ZenoDetection::<f64>::default();
        let times: Vec<f64> =
            (1..20_000u32).scan(1.0, |t, k| Some(std::mem::replace(t, *t + 1.0 / f64::from(k).powi(2)))).collect();
        let span = (0.0, 10.0);
        let first = (2..times.len()).find(|&n| detection.accumulation(&times[..n], span).is_some()).unwrap();
        // The first n at which the latest 32 intervals, about 32/k² at k ≈ n, sum to at most 1e-5.
        let k = first as f64;
        assert!((32.0 / (k * k) - 1e-5).abs() < 2e-6, "fired at {first} jumps");
        let without = ZenoDetection { burst_window: 0.0, ..detection };
        assert!(
            (2..times.len()).all(|n| without.accumulation(&times[..n], span).is_none()),
            "the geometric rule alone"
        );
        // Evenly spaced jumps never are, however many.
        let even: Vec<f64> = (0..20_000).map(|k| f64::from(k) * 1e-3).collect();
        assert!((2..even.len()).step_by(97).all(|n| detection.accumulation(&even[..n], (0.0, 100.0)).is_none()));
    }
}
