//! Trajectories for pictures: integrated with Dormand-Prince and sampled evenly from its dense output, kept up to
//! a failure together with the reason.

use nalgebra::SVector;

use crate::analysis::phase::grid::linspace;
use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::{DormandPrince, Trajectory};
use crate::mechanics::system::FirstOrderSystem;

/// How to integrate and sample the trajectories of [`orbit`], [`orbits`] and [`divergence`](super::divergence()).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrajectoryOptions {
    /// The time span, `(t0, t1)`.
    pub span: (f64, f64),
    /// The number of evenly spaced samples from t0 to t1, both included (at least 2), from the method's dense
    /// output: the pictures get smooth curves however long the steps are.
    pub samples: usize,
    /// The integrator and its tolerances.
    pub method: DormandPrince<f64>,
}

impl Default for TrajectoryOptions {
    /// Ten seconds sampled at 1001 points, Dormand-Prince with rtol = atol = 1e-9.
    fn default() -> Self {
        Self { span: (0.0, 10.0), samples: 1001, method: DormandPrince::with_tolerances(1e-9, 1e-9) }
    }
}

impl TrajectoryOptions {
    /// The default options over `span` with `samples` samples.
    #[must_use]
    pub fn new(span: (f64, f64), samples: usize) -> Self {
        Self { span, samples, ..Self::default() }
    }
}

/// A trajectory from one initial state, complete or cut short by an integration error.
#[derive(Clone, Debug, PartialEq)]
pub struct Orbit<const NX: usize> {
    /// The initial state.
    pub start: SVector<f64, NX>,
    /// The samples, up to the end of the span or up to the failure.
    pub trajectory: Trajectory<f64, NX>,
    /// Why the integration stopped early, `None` when it reached the end of the span.
    pub error: Option<IntegrationError>,
}

impl<const NX: usize> Orbit<NX> {
    /// Whether the integration reached the end of the span.
    #[must_use]
    pub fn is_complete(&self) -> bool {
        self.error.is_none()
    }

    /// The projection of the samples onto the plane of state components `i` and `j`; empty when either is out of
    /// range.
    #[must_use]
    pub fn projection(&self, i: usize, j: usize) -> Vec<[f64; 2]> {
        if i >= NX || j >= NX {
            return Vec::new();
        }
        self.trajectory.states.iter().map(|x| [x[i], x[j]]).collect()
    }
}

impl Orbit<2> {
    /// The samples as points (q, q̇) of the phase plane.
    #[must_use]
    pub fn phase_points(&self) -> Vec<[f64; 2]> {
        self.projection(0, 1)
    }
}

/// Integrates `system` from `x0` with the input of `controller`, sampled as `options` says.
///
/// An integration error does not discard the work: the orbit keeps the samples computed before it, and the error.
pub fn orbit<S, C, const NX: usize, const NU: usize>(
    system: &S,
    x0: SVector<f64, NX>,
    options: &TrajectoryOptions,
    controller: C,
) -> Orbit<NX>
where
    S: FirstOrderSystem<NX, NU, Scalar = f64>,
    C: Controller<f64, NX, NU>,
{
    let times = linspace(options.span, options.samples);
    match options.method.integrate_dense(system, options.span, x0, controller, &times) {
        Ok(trajectory) => Orbit { start: x0, trajectory, error: None },
        Err(failure) => Orbit { start: x0, trajectory: failure.partial, error: Some(failure.error) },
    }
}

/// The orbits of a one-degree-of-freedom system from each of `starts` = (q₀, q̇₀), each as [`orbit`] computes it.
pub fn orbits<S, C, const NU: usize>(
    system: &S,
    starts: &[[f64; 2]],
    options: &TrajectoryOptions,
    controller: C,
) -> Vec<Orbit<2>>
where
    S: FirstOrderSystem<2, NU, Scalar = f64>,
    C: Controller<f64, 2, NU> + Clone,
{
    starts.iter().map(|&[q, qd]| orbit(system, SVector::<f64, 2>::new(q, qd), options, controller.clone())).collect()
}
