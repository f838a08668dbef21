//! Quantities sampled over time and the exponential rates read off them: least-squares fits of ln(value), the
//! peaks of an oscillation and the decay rate of their envelope.

use nalgebra::SVector;

use crate::integrate::Trajectory;

/// One named quantity sampled over time, for a time-series picture.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TimeSeries {
    /// The quantity's name, for a legend.
    pub label: String,
    /// The sample times.
    pub times: Vec<f64>,
    /// The value at each sample time.
    pub values: Vec<f64>,
}

impl TimeSeries {
    /// The quantity `f(t, x)` along `trajectory`, for example the energy.
    pub fn from_fn<const NX: usize>(
        trajectory: &Trajectory<f64, NX>,
        label: impl Into<String>,
        mut f: impl FnMut(f64, &SVector<f64, NX>) -> f64,
    ) -> Self {
        let values = trajectory.iter().map(|(t, x)| f(t, x)).collect();
        Self { label: label.into(), times: trajectory.times.clone(), values }
    }

    /// One series per state component of `trajectory`, labelled with `names` (usually the system's `STATES`); a
    /// missing name is `x{i}`.
    #[must_use]
    pub fn components<const NX: usize>(trajectory: &Trajectory<f64, NX>, names: &[&str]) -> Vec<Self> {
        (0..NX)
            .map(|i| {
                let label = names.get(i).map_or_else(|| format!("x{i}"), |name| (*name).to_owned());
                Self::from_fn(trajectory, label, |_, x| x[i])
            })
            .collect()
    }

    /// The samples as points (t, value).
    #[must_use]
    pub fn points(&self) -> Vec<[f64; 2]> {
        self.times.iter().zip(&self.values).map(|(&t, &v)| [t, v]).collect()
    }
}

/// A straight line fitted by least squares to ln(value) against time: value ≈ exp(intercept + rate · t).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExponentialFit {
    /// The exponential rate, the slope of ln(value) per unit time: negative for a decay.
    pub rate: f64,
    /// ln(value) at t = 0 on the fitted line.
    pub intercept: f64,
    /// The first and the last time of the points used.
    pub window: (f64, f64),
    /// The number of points used.
    pub points: usize,
}

impl ExponentialFit {
    /// The fitted value exp(intercept + rate · t).
    #[must_use]
    pub fn value_at(&self, t: f64) -> f64 {
        (self.intercept + self.rate * t).exp()
    }
}

/// Fits ln(value) = intercept + rate · t by least squares to the samples with t in `window` (inclusive) and a
/// positive, finite value; `None` when fewer than two such samples with distinct times exist.
#[must_use]
pub fn exponential_fit(times: &[f64], values: &[f64], window: (f64, f64)) -> Option<ExponentialFit> {
    let used: Vec<(f64, f64)> = times
        .iter()
        .zip(values)
        .filter(|&(&t, &v)| t >= window.0 && t <= window.1 && v > 0.0 && v.is_finite())
        .map(|(&t, &v)| (t, v.ln()))
        .collect();
    if used.len() < 2 {
        return None;
    }
    let n = used.len() as f64;
    let (mean_t, mean_y) = used.iter().fold((0.0, 0.0), |(a, b), &(t, y)| (a + t / n, b + y / n));
    let (stt, sty) = used
        .iter()
        .fold((0.0, 0.0), |(a, b), &(t, y)| (a + (t - mean_t) * (t - mean_t), b + (t - mean_t) * (y - mean_y)));
    if stt <= 0.0 {
        return None;
    }
    let rate = sty / stt;
    let window = (used[0].0, used[used.len() - 1].0);
    Some(ExponentialFit { rate, intercept: mean_y - rate * mean_t, window, points: used.len() })
}

/// The local maxima of a sampled signal, each refined by the parabola through it and its two neighbours.
///
/// A sample is a maximum when it is larger than the sample before it and not smaller than the one after it, so a
/// flat top counts once.
#[must_use]
pub fn peaks(times: &[f64], values: &[f64]) -> Vec<(f64, f64)> {
    let n = times.len().min(values.len());
    let mut found = Vec::new();
    for k in 1..n.saturating_sub(1) {
        let (a, b, c) = (values[k - 1], values[k], values[k + 1]);
        if !(a.is_finite() && b.is_finite() && c.is_finite()) || b <= a || b < c {
            continue;
        }
        // The vertex of the parabola through three evenly spaced samples, offset d ∈ [−½, ½] steps from the middle.
        let curvature = a - 2.0 * b + c;
        let d = if curvature < 0.0 { (0.5 * (a - c) / curvature).clamp(-0.5, 0.5) } else { 0.0 };
        let step = if d >= 0.0 { times[k + 1] - times[k] } else { times[k] - times[k - 1] };
        found.push((times[k] + d * step, b - 0.25 * (a - c) * d));
    }
    found
}

/// The rate λ of the envelope e^(λ t) of a decaying oscillation, fitted to the logarithm of its [`peaks`] above
/// `floor`.
///
/// For a damped oscillator m ẍ + b ẋ + k x = 0 the maxima of x(t) lie on e^(−b t / (2 m)), so λ = −b / (2m). Set
/// `floor` above the integration error, so that peaks of noise do not count. `None` when fewer than two maxima are
/// above it.
#[must_use]
pub fn peak_decay_rate(times: &[f64], values: &[f64], floor: f64) -> Option<ExponentialFit> {
    let (t, v): (Vec<f64>, Vec<f64>) = peaks(times, values).into_iter().filter(|&(_, v)| v > floor).unzip();
    exponential_fit(&t, &v, (f64::NEG_INFINITY, f64::INFINITY))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exponential_fit_recovers_the_rate() {
        let t: Vec<f64> = (0..50).map(|k| k as f64 * 0.1).collect();
        let v: Vec<f64> = t.iter().map(|t| 3.0 * (-0.7 * t).exp()).collect();
        let fit = exponential_fit(&t, &v, (1.0, 4.0)).unwrap();
        assert!((fit.rate + 0.7).abs() < 1e-12 && (fit.value_at(0.0) - 3.0).abs() < 1e-9);
        assert_eq!(fit.points, 31);
        assert!(exponential_fit(&t, &v, (10.0, 20.0)).is_none());
    }

    #[test]
    fn peaks_are_refined_between_samples() {
        let t: Vec<f64> = (0..2000).map(|k| k as f64 * 0.01).collect();
        let v: Vec<f64> = t.iter().map(|t| (-0.1 * t).exp() * (2.0 * t).cos()).collect();
        let fit = peak_decay_rate(&t, &v, 1e-6).unwrap();
        assert!((fit.rate + 0.1).abs() < 1e-3, "{fit:?}");
    }
}
