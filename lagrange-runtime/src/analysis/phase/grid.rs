//! The sampled rectangle of the phase plane that every picture of one degree of freedom is computed on.

use thiserror::Error;

/// Why a phase-plane computation was refused.
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[non_exhaustive]
pub enum PhaseError {
    /// The grid cannot be sampled: a range is not finite or not increasing, or an axis has fewer than two points.
    #[error("invalid phase grid: {reason}")]
    InvalidGrid {
        /// What was wrong, for example `the q range must be finite and increasing`.
        reason: &'static str,
    },
}

/// A rectangle of the phase plane (q, q̇) sampled on a regular grid of `q_points` × `qd_points` nodes.
///
/// Node (i, j) is at q = [`q`](Self::q)`(i)`, q̇ = [`qd`](Self::qd)`(j)`; the first and the last node of each axis
/// lie on the ends of its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PhaseGrid {
    /// The range of the coordinate q, `(min, max)`.
    pub q_range: (f64, f64),
    /// The range of the velocity q̇, `(min, max)`.
    pub qd_range: (f64, f64),
    /// The number of nodes along q, at least 2.
    pub q_points: usize,
    /// The number of nodes along q̇, at least 2.
    pub qd_points: usize,
}

impl PhaseGrid {
    /// The grid of `q_points` × `qd_points` nodes over `q_range` × `qd_range`.
    #[must_use]
    pub const fn new(q_range: (f64, f64), qd_range: (f64, f64), q_points: usize, qd_points: usize) -> Self {
        Self { q_range, qd_range, q_points, qd_points }
    }

    /// Checks that both ranges are finite and increasing and that both axes have at least two nodes.
    ///
    /// # Errors
    /// [`PhaseError::InvalidGrid`] naming the first problem found.
    pub fn validate(&self) -> Result<(), PhaseError> {
        let increasing = |(lo, hi): (f64, f64)| lo.is_finite() && hi.is_finite() && lo < hi;
        if !increasing(self.q_range) {
            return Err(PhaseError::InvalidGrid { reason: "the q range must be finite and increasing" });
        }
        if !increasing(self.qd_range) {
            return Err(PhaseError::InvalidGrid { reason: "the q̇ range must be finite and increasing" });
        }
        if self.q_points < 2 || self.qd_points < 2 {
            return Err(PhaseError::InvalidGrid { reason: "each axis needs at least two points" });
        }
        Ok(())
    }

    /// The coordinate of the nodes in column `i`; the ends are exact.
    #[must_use]
    pub fn q(&self, i: usize) -> f64 {
        lerp(self.q_range, i, self.q_points)
    }

    /// The velocity of the nodes in row `j`; the ends are exact.
    #[must_use]
    pub fn qd(&self, j: usize) -> f64 {
        lerp(self.qd_range, j, self.qd_points)
    }

    /// The spacing of the nodes along q.
    #[must_use]
    pub fn q_step(&self) -> f64 {
        (self.q_range.1 - self.q_range.0) / (self.q_points.max(2) - 1) as f64
    }

    /// The spacing of the nodes along q̇.
    #[must_use]
    pub fn qd_step(&self) -> f64 {
        (self.qd_range.1 - self.qd_range.0) / (self.qd_points.max(2) - 1) as f64
    }

    /// Whether the point (q, q̇) lies in the rectangle, its border included.
    #[must_use]
    pub fn contains(&self, q: f64, qd: f64) -> bool {
        (self.q_range.0..=self.q_range.1).contains(&q) && (self.qd_range.0..=self.qd_range.1).contains(&qd)
    }
}

/// The `i`-th of `n` evenly spaced values from `range.0` to `range.1`, both ends exact.
pub(super) fn lerp(range: (f64, f64), i: usize, n: usize) -> f64 {
    if n < 2 || i == 0 {
        return range.0;
    }
    if i + 1 >= n {
        return range.1;
    }
    let t = i as f64 / (n - 1) as f64;
    range.0 + t * (range.1 - range.0)
}

/// `n` evenly spaced times from `span.0` to `span.1`, both ends exact; at least the two ends.
pub(super) fn linspace(span: (f64, f64), n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n).map(|i| lerp(span, i, n)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_nodes_hit_the_ends_exactly() {
        let g = PhaseGrid::new((0.1, 0.7), (-0.3, 0.9), 7, 4);
        assert_eq!((g.q(0), g.q(6), g.qd(0), g.qd(3)), (0.1, 0.7, -0.3, 0.9));
        assert!((g.q_step() - 0.1).abs() < 1e-15 && (g.qd_step() - 0.4).abs() < 1e-15);
        assert!(g.contains(0.7, 0.9) && !g.contains(0.71, 0.0));
    }
}
