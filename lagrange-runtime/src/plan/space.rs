//! The state and control spaces: bounds, angles that wrap, the weighted distance and uniform sampling.

use core::f64::consts::{PI, TAU};

use nalgebra::SVector;

use crate::plan::error::{PlanError, Which};
use crate::plan::rng::Xoshiro256;

/// The state space of a planning problem: a box of bounds, some components angles that wrap, and the weights of
/// its distance.
///
/// The distance between two states is the weighted Euclidean norm of their difference,
///
/// ```text
/// d(a, b) = √(Σᵢ (wᵢ Δᵢ)²),   Δᵢ = aᵢ − bᵢ, or for an angle the shorter way round, wrap(aᵢ − bᵢ) ∈ [−π, π)
/// ```
///
/// An angle component lives in [−π, π): its bounds are ignored, states are wrapped into that interval after every
/// propagation step, and the nearest-neighbour index finds neighbours across the seam (see the module
/// documentation of [`plan`](crate::plan)).
#[derive(Clone, Debug, PartialEq)]
pub struct StateSpace<const NX: usize> {
    /// The lower bound of each component (ignored for angles).
    pub lower: [f64; NX],
    /// The upper bound of each component (ignored for angles).
    pub upper: [f64; NX],
    /// The weight of each component in the distance; 1 by default, 0 leaves a component out of it.
    pub weights: [f64; NX],
    /// Which components are angles that wrap into [−π, π).
    pub angles: [bool; NX],
}

impl<const NX: usize> StateSpace<NX> {
    /// The box `lower` ≤ x ≤ `upper` with unit weights and no angle.
    #[must_use]
    pub fn new(lower: [f64; NX], upper: [f64; NX]) -> Self {
        Self { lower, upper, weights: [1.0; NX], angles: [false; NX] }
    }

    /// The space with component `index` an angle in [−π, π); an index past the state is ignored.
    #[must_use]
    pub fn with_angle(mut self, index: usize) -> Self {
        if let (Some(a), Some(lo), Some(hi)) =
            (self.angles.get_mut(index), self.lower.get_mut(index), self.upper.get_mut(index))
        {
            *a = true;
            (*lo, *hi) = (-PI, PI);
        }
        self
    }

    /// The space with the distance weights `weights`.
    #[must_use]
    pub fn with_weights(mut self, weights: [f64; NX]) -> Self {
        self.weights = weights;
        self
    }

    /// Checks the bounds and weights, naming the first bad component with `names`.
    pub(crate) fn check(&self, names: &[&'static str; NX]) -> Result<(), PlanError> {
        for i in 0..NX {
            let (lower, upper) = (self.lower[i], self.upper[i]);
            let valid = lower.is_finite() && upper.is_finite() && lower <= upper;
            if !self.angles[i] && !valid {
                return Err(PlanError::InvalidStateBounds { component: names[i], lower, upper });
            }
            let weight = self.weights[i];
            if !(weight.is_finite() && weight >= 0.0) {
                return Err(PlanError::InvalidWeight { component: names[i], weight });
            }
        }
        if NX > 0 && self.weights.iter().all(|&w| w == 0.0) {
            return Err(PlanError::InvalidWeight { component: names[0], weight: 0.0 });
        }
        Ok(())
    }

    /// Wraps the angle components of `x` into [−π, π).
    #[must_use]
    pub fn wrap(&self, mut x: SVector<f64, NX>) -> SVector<f64, NX> {
        for i in 0..NX {
            if self.angles[i] {
                x[i] = wrap_angle(x[i]);
            }
        }
        x
    }

    /// The first component of `x` outside the bounds (or not finite), if any; angles are only checked for
    /// finiteness.
    pub(crate) fn out_of_bounds(&self, x: &SVector<f64, NX>) -> Option<usize> {
        (0..NX).find(|&i| {
            let v = x[i];
            if self.angles[i] { !v.is_finite() } else { !(self.lower[i] <= v && v <= self.upper[i]) }
        })
    }

    /// Whether `x` lies within the bounds.
    #[must_use]
    pub fn contains(&self, x: &SVector<f64, NX>) -> bool {
        self.out_of_bounds(x).is_none()
    }

    /// Checks that the start or goal `x` lies within the bounds.
    pub(crate) fn check_inside(
        &self,
        which: Which,
        x: &SVector<f64, NX>,
        names: &[&'static str; NX],
    ) -> Result<(), PlanError> {
        match self.out_of_bounds(x) {
            Some(i) => Err(PlanError::OutOfBounds {
                which,
                component: names[i],
                value: x[i],
                lower: self.lower[i],
                upper: self.upper[i],
            }),
            None => Ok(()),
        }
    }

    /// The weighted distance between `a` and `b`, angles the shorter way round.
    #[must_use]
    pub fn distance(&self, a: &SVector<f64, NX>, b: &SVector<f64, NX>) -> f64 {
        (0..NX)
            .map(|i| {
                let d = if self.angles[i] { wrap_angle(a[i] - b[i]) } else { a[i] - b[i] };
                (self.weights[i] * d).powi(2)
            })
            .sum::<f64>()
            .sqrt()
    }

    /// A state drawn uniformly from the bounds.
    pub(crate) fn sample(&self, rng: &mut Xoshiro256) -> SVector<f64, NX> {
        SVector::from_fn(|i, _| rng.uniform(self.lower[i], self.upper[i]))
    }
}

/// The angle `a` wrapped into [−π, π).
#[must_use]
pub fn wrap_angle(a: f64) -> f64 {
    // An angle already in range is returned unchanged, so that wrapping loses no precision near zero.
    if (-PI..PI).contains(&a) {
        return a;
    }
    let w = (a + PI).rem_euclid(TAU) - PI;
    // `rem_euclid` can round up to exactly τ for a tiny negative argument, giving π.
    if w >= PI { -PI } else { w }
}

/// The control space: a box of bounds on the inputs, sampled uniformly.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlSpace<const NU: usize> {
    /// The lower bound of each input.
    pub lower: [f64; NU],
    /// The upper bound of each input.
    pub upper: [f64; NU],
}

impl<const NU: usize> ControlSpace<NU> {
    /// The box `lower` ≤ u ≤ `upper`.
    #[must_use]
    pub fn new(lower: [f64; NU], upper: [f64; NU]) -> Self {
        Self { lower, upper }
    }

    /// Checks that every interval is finite and not empty, naming the first bad input with `names`.
    pub(crate) fn check(&self, names: &[&'static str; NU]) -> Result<(), PlanError> {
        for i in 0..NU {
            let (lower, upper) = (self.lower[i], self.upper[i]);
            if !(lower.is_finite() && upper.is_finite() && lower <= upper) {
                return Err(PlanError::EmptyControlBounds { component: names[i], lower, upper });
            }
        }
        Ok(())
    }

    /// Whether `u` lies within the bounds.
    #[must_use]
    pub fn contains(&self, u: &SVector<f64, NU>) -> bool {
        (0..NU).all(|i| self.lower[i] <= u[i] && u[i] <= self.upper[i])
    }

    /// A control drawn uniformly from the bounds.
    pub(crate) fn sample(&self, rng: &mut Xoshiro256) -> SVector<f64, NU> {
        SVector::from_fn(|i, _| rng.uniform(self.lower[i], self.upper[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector3;

    #[test]
    fn angles_wrap_into_the_half_open_interval() {
        for (a, w) in [(0.0, 0.0), (PI, -PI), (-PI, -PI), (3.0 * PI, -PI), (TAU + 0.5, 0.5), (-TAU - 0.5, -0.5)] {
            assert!((wrap_angle(a) - w).abs() < 1e-12, "{a} wraps to {}, not {w}", wrap_angle(a));
        }
        assert_eq!(wrap_angle(-1e-300), -1e-300);
        assert_eq!(wrap_angle(-1e-17), -1e-17);
    }

    #[test]
    fn the_distance_goes_the_short_way_round_with_weights() {
        let space = StateSpace::new([0.0; 3], [10.0; 3]).with_angle(2).with_weights([1.0, 2.0, 0.5]);
        let a = Vector3::new(1.0, 1.0, 3.0);
        let b = Vector3::new(4.0, 3.0, -3.0);
        // Δθ = 6 the long way, 2π − 6 the short way.
        let expected = (9.0_f64 + 16.0 + (0.5 * (TAU - 6.0)).powi(2)).sqrt();
        assert!((space.distance(&a, &b) - expected).abs() < 1e-12);
        assert!((space.distance(&b, &a) - expected).abs() < 1e-12);
    }

    #[test]
    fn bad_bounds_are_named() {
        let names = ["x", "y"];
        let inverted = StateSpace::new([0.0, 1.0], [1.0, 0.0]);
        assert!(matches!(inverted.check(&names), Err(PlanError::InvalidStateBounds { component: "y", .. })));
        let controls = ControlSpace::new([0.0, f64::NAN], [1.0, 1.0]);
        assert!(matches!(controls.check(&names), Err(PlanError::EmptyControlBounds { component: "y", .. })));
        let zero = StateSpace::new([0.0, 0.0], [1.0, 1.0]).with_weights([0.0, 0.0]);
        assert!(matches!(zero.check(&names), Err(PlanError::InvalidWeight { .. })));
    }
}
