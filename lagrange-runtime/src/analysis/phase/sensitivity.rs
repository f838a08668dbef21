//! Sensitivity to initial conditions: two trajectories from nearby starts, the distance between them over time,
//! and the largest Lyapunov exponent estimated from its growth.

use nalgebra::SVector;

use crate::analysis::phase::time_series::{ExponentialFit, TimeSeries, exponential_fit};
use crate::analysis::phase::trajectories::{Orbit, TrajectoryOptions, orbit};
use crate::controller::Controller;
use crate::mechanics::system::FirstOrderSystem;

/// Two trajectories from nearby starts and the distance between them over time: sensitivity to initial conditions.
#[derive(Clone, Debug, PartialEq)]
pub struct Divergence<const NX: usize> {
    /// The trajectory from the reference start.
    pub reference: Orbit<NX>,
    /// The trajectory from the perturbed start.
    pub perturbed: Orbit<NX>,
    /// The sample times both trajectories reached.
    pub times: Vec<f64>,
    /// The Euclidean distance between the two states in phase space at each of `times`.
    pub distances: Vec<f64>,
}

impl<const NX: usize> Divergence<NX> {
    /// The distance as a time series labelled `label`.
    #[must_use]
    pub fn series(&self, label: impl Into<String>) -> TimeSeries {
        TimeSeries { label: label.into(), times: self.times.clone(), values: self.distances.clone() }
    }

    /// An estimate of the largest Lyapunov exponent: the exponential rate of the distance from the start until it
    /// first exceeds `saturation`, after which it no longer grows exponentially because it is as large as the
    /// region the motion fills. `None` when fewer than two samples lie before the saturation.
    #[must_use]
    pub fn lyapunov_fit(&self, saturation: f64) -> Option<ExponentialFit> {
        let end = self.distances.iter().position(|&d| d >= saturation || d.is_nan()).unwrap_or(self.distances.len());
        exponential_fit(&self.times[..end], &self.distances[..end], (f64::NEG_INFINITY, f64::INFINITY))
    }
}

/// Integrates `system` from `x0` and from `x0 + offset` with the same options and input, and measures the distance
/// between the two states at every common sample time.
///
/// Use tolerances well below |offset| so that the integration error does not pass for divergence.
pub fn divergence<S, C, const NX: usize, const NU: usize>(
    system: &S,
    x0: SVector<f64, NX>,
    offset: SVector<f64, NX>,
    options: &TrajectoryOptions,
    controller: C,
) -> Divergence<NX>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
    C: Controller<f64, NX, NU> + Clone,
{
    let reference = orbit(system, x0, options, controller.clone());
    let perturbed = orbit(system, x0 + offset, options, controller);
    let common = reference.trajectory.len().min(perturbed.trajectory.len());
    let times = reference.trajectory.times[..common].to_vec();
    let distances =
        (0..common).map(|k| (reference.trajectory.states[k] - perturbed.trajectory.states[k]).norm()).collect();
    Divergence { reference, perturbed, times, distances }
}
