//! The numbers behind phase portraits and time-series pictures: vector fields, trajectories, level sets, equilibria.
//!
//! For a system with one degree of freedom, a [`FirstOrderSystem<2, NU>`] with state x = (q, q̇), this module
//! computes everything a phase portrait shows: the [`vector_field`] (q, q̇) → (q̇, q̈) on a [`PhaseGrid`], the
//! [`equilibria`] on the axis q̇ = 0 with their linear stability, [`orbits`] from a set of initial conditions, and
//! the [`level_sets`] of an energy function by marching squares, including the level through a chosen point
//! ([`level_through`]) such as the separatrix through the pendulum's saddle (π, 0). For systems of any size it
//! samples [`TimeSeries`] of the coordinates and the energy, and measures how fast two nearby starts separate
//! ([`divergence`]) or how fast oscillations decay ([`peak_decay_rate`]).
//!
//! Everything here is plain data with public fields, in `f64`, so that tests can check it and the `plot` module can
//! draw it. Pictures need the `plot` feature; this module does not.
//!
//! ```
//! use lagrange_runtime::phase::{PhaseGrid, level_through};
//!
//! // The undamped pendulum with m g l = 1: E = θ̇²/2 + 1 − cos θ, whose separatrix E = 2 passes through (π, 0).
//! let energy = |theta: f64, theta_dot: f64| theta_dot * theta_dot / 2.0 + 1.0 - theta.cos();
//! let grid = PhaseGrid::new((-4.0, 4.0), (-3.0, 3.0), 81, 61);
//! let separatrix = level_through(energy, &grid, [std::f64::consts::PI, 0.0])?;
//! assert_eq!(separatrix.level, 2.0);
//! assert!(!separatrix.curves.is_empty());
//! # Ok::<(), lagrange_runtime::phase::PhaseError>(())
//! ```

use nalgebra::{SVector, Vector1};
use thiserror::Error;

use crate::controller::Controller;
use crate::error::IntegrationError;
use crate::integrate::{DormandPrince, Trajectory};
use crate::system::{FirstOrderSystem, Lagrangian};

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
fn lerp(range: (f64, f64), i: usize, n: usize) -> f64 {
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
fn linspace(span: (f64, f64), n: usize) -> Vec<f64> {
    let n = n.max(2);
    (0..n).map(|i| lerp(span, i, n)).collect()
}

/// One arrow of a [`VectorField`]: the phase velocity at a node of the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Arrow {
    /// The node (q, q̇).
    pub at: [f64; 2],
    /// The phase velocity there, ẋ = (q̇, q̈).
    pub velocity: [f64; 2],
    /// The direction of the velocity measured in cells of the grid, (q̇ / Δq, q̈ / Δq̇) / `speed`: a unit vector,
    /// or zero at an equilibrium. On a picture whose cells are drawn square, arrows along it all have one length.
    pub direction: [f64; 2],
    /// The length of the velocity measured in cells of the grid per unit time, √((q̇ / Δq)² + (q̈ / Δq̇)²).
    pub speed: f64,
}

/// The phase velocity (q̇, q̈) of a one-degree-of-freedom system at every node of a grid.
#[derive(Clone, Debug, PartialEq)]
pub struct VectorField {
    /// The grid the arrows were computed on.
    pub grid: PhaseGrid,
    /// One arrow per node where the dynamics could be evaluated, row by row (q̇ outer, q inner).
    pub arrows: Vec<Arrow>,
    /// The number of nodes where the dynamics failed (for example a singular mass matrix); they have no arrow.
    pub failures: usize,
}

/// The vector field (q, q̇) → (q̇, q̈) of `system` on `grid`, with the input of `controller` at t = 0.
///
/// # Errors
/// [`PhaseError::InvalidGrid`] when the grid cannot be sampled.
pub fn vector_field<S, C, const NU: usize>(
    system: &S,
    grid: &PhaseGrid,
    mut controller: C,
) -> Result<VectorField, PhaseError>
where
    S: FirstOrderSystem<2, NU, Scalar = f64>,
    C: Controller<f64, 2, NU>,
{
    grid.validate()?;
    let (dq, dqd) = (grid.q_step(), grid.qd_step());
    let mut arrows = Vec::with_capacity(grid.q_points * grid.qd_points);
    let mut failures = 0;
    for j in 0..grid.qd_points {
        for i in 0..grid.q_points {
            let x = SVector::<f64, 2>::new(grid.q(i), grid.qd(j));
            let u = controller.input(0.0, &x);
            match system.rhs(0.0, &x, &u) {
                Ok(f) if f.iter().all(|v| v.is_finite()) => {
                    let scaled = [f[0] / dq, f[1] / dqd];
                    let speed = scaled[0].hypot(scaled[1]);
                    let direction = if speed > 0.0 { [scaled[0] / speed, scaled[1] / speed] } else { [0.0, 0.0] };
                    arrows.push(Arrow { at: [x[0], x[1]], velocity: [f[0], f[1]], direction, speed });
                }
                _ => failures += 1,
            }
        }
    }
    Ok(VectorField { grid: *grid, arrows, failures })
}

/// The linear type of an equilibrium of q̈ = a(q, q̇), from the Jacobian [[0, 1], [∂a/∂q, ∂a/∂q̇]].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EquilibriumKind {
    /// ∂a/∂q > 0: a saddle, one stable and one unstable direction (the inverted pendulum).
    Saddle,
    /// ∂a/∂q < 0 and ∂a/∂q̇ < 0: trajectories nearby spiral or creep into it (a damped oscillator at rest).
    Stable,
    /// ∂a/∂q < 0 and ∂a/∂q̇ > 0: trajectories nearby spiral out of it.
    Unstable,
    /// ∂a/∂q < 0 and ∂a/∂q̇ = 0: a linear centre, closed orbits around it (the undamped oscillator at rest).
    Center,
    /// ∂a/∂q = 0: the linearisation does not decide.
    Degenerate,
}

/// A rest point (q*, 0) of a one-degree-of-freedom system: q̈(q*, 0) = 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium {
    /// The coordinate q* of the rest point; its velocity is zero.
    pub q: f64,
    /// The linear stiffness ∂q̈/∂q at the rest point, by central differences.
    pub stiffness: f64,
    /// The linear damping ∂q̈/∂q̇ at the rest point, by central differences.
    pub damping: f64,
    /// The type of the rest point, from the signs of `stiffness` and `damping`.
    pub kind: EquilibriumKind,
}

/// The rest points (q*, 0) of `system` with q* in the grid's q range, with the input of `controller` at t = 0.
///
/// q̈(q, 0) is sampled at the grid's `q_points` nodes and every sign change is refined by bisection to the
/// resolution of `f64`; a node where |q̈| is below 10⁻¹² of the largest |q̈| sampled is taken as a rest point as it
/// is. So a rest point is found when q̈ changes sign around it (or vanishes on a node, such as an end of the range)
/// and the nodes are fine enough to separate it from its neighbours. Nodes where the dynamics fail are skipped.
///
/// # Errors
/// [`PhaseError::InvalidGrid`] when the grid cannot be sampled.
pub fn equilibria<S, C, const NU: usize>(
    system: &S,
    grid: &PhaseGrid,
    mut controller: C,
) -> Result<Vec<Equilibrium>, PhaseError>
where
    S: FirstOrderSystem<2, NU, Scalar = f64>,
    C: Controller<f64, 2, NU>,
{
    grid.validate()?;
    let mut acceleration = |q: f64, qd: f64| {
        let x = SVector::<f64, 2>::new(q, qd);
        let u = controller.input(0.0, &x);
        system.rhs(0.0, &x, &u).ok().map(|f| f[1]).filter(|a| a.is_finite())
    };
    let mut roots: Vec<f64> = Vec::new();
    let samples: Vec<(f64, Option<f64>)> =
        (0..grid.q_points).map(|i| (grid.q(i), acceleration(grid.q(i), 0.0))).collect();
    // A node where |q̈| is rounding noise next to the largest |q̈| sampled is a rest point: sin(2π) is 2.4e-16, not 0,
    // so a rest point on the end of the range has no sign change around it.
    let largest = samples.iter().filter_map(|s| s.1).fold(0.0_f64, |m, a| m.max(a.abs()));
    let negligible = |a: f64| a.abs() <= 1e-12 * largest;
    for (k, &(q, a)) in samples.iter().enumerate() {
        let Some(a) = a else { continue };
        if negligible(a) {
            roots.push(q);
            continue;
        }
        let Some(&(q_next, Some(a_next))) = samples.get(k + 1) else { continue };
        if !negligible(a_next) && a.signum() != a_next.signum() {
            let (mut lo, mut hi, mut a_lo) = (q, q_next, a);
            // Bisection halves the bracket; 200 halvings reach adjacent floats from any finite bracket.
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if mid <= lo || mid >= hi {
                    break;
                }
                match acceleration(mid, 0.0) {
                    Some(0.0) => {
                        (lo, hi) = (mid, mid);
                        break;
                    }
                    Some(a_mid) if a_mid.signum() == a_lo.signum() => (lo, a_lo) = (mid, a_mid),
                    Some(_) => hi = mid,
                    None => break,
                }
            }
            roots.push(0.5 * (lo + hi));
        }
    }
    let scale = grid.q_range.0.abs().max(grid.q_range.1.abs()).max(1.0);
    roots.dedup_by(|a, b| (*a - *b).abs() <= 1e-12 * scale);

    let mut found = Vec::with_capacity(roots.len());
    for q in roots {
        let h = 1e-6 * q.abs().max(1.0);
        let (Some(a_qp), Some(a_qm), Some(a_vp), Some(a_vm)) =
            (acceleration(q + h, 0.0), acceleration(q - h, 0.0), acceleration(q, h), acceleration(q, -h))
        else {
            continue;
        };
        let stiffness = (a_qp - a_qm) / (2.0 * h);
        let damping = (a_vp - a_vm) / (2.0 * h);
        // Central differences are accurate to about 1e-10 relative to the terms they difference, so smaller values
        // of the damping next to the natural frequency √|stiffness| count as zero.
        let tolerance = 1e-7 * (1.0 + stiffness.abs().sqrt());
        let kind = if stiffness.abs() <= 1e-9 * (1.0 + damping.abs()) {
            EquilibriumKind::Degenerate
        } else if stiffness > 0.0 {
            EquilibriumKind::Saddle
        } else if damping.abs() <= tolerance {
            EquilibriumKind::Center
        } else if damping < 0.0 {
            EquilibriumKind::Stable
        } else {
            EquilibriumKind::Unstable
        };
        found.push(Equilibrium { q, stiffness, damping, kind });
    }
    Ok(found)
}

/// How to integrate and sample the trajectories of [`orbit`], [`orbits`] and [`divergence`].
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

/// A polyline of the plane, for example one connected piece of a level set.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Polyline {
    /// The vertices in order. A closed polyline does not repeat its first vertex at the end.
    pub points: Vec<[f64; 2]>,
    /// Whether the last vertex connects back to the first.
    pub closed: bool,
}

/// The curves where a function of the phase plane takes one value.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LevelSet {
    /// The value.
    pub level: f64,
    /// The connected pieces of the curve within the grid: closed loops, and open curves that end on the grid's
    /// border or next to a node where the function is not finite.
    pub curves: Vec<Polyline>,
}

/// The energy function h(q, q̇) of a one-degree-of-freedom Lagrangian system, for [`level_sets`].
///
/// This is [`Lagrangian::energy_function`], the Jacobi integral T₂ − T₀ + V, which the unforced, undamped motion
/// conserves; it is T + V when T is quadratic in q̇.
pub fn phase_energy<L>(system: &L) -> impl Fn(f64, f64) -> f64 + '_
where
    L: Lagrangian<1, Scalar = f64>,
{
    move |q, qd| system.energy_function(&Vector1::new(q), &Vector1::new(qd))
}

/// The level sets of `f` at each of `levels` on `grid`, by marching squares.
///
/// `f` is evaluated once per node. Each cell whose corners straddle a level gets one or two segments between
/// points interpolated linearly on its edges; a saddle cell (two opposite corners above the level) is resolved by
/// the mean of its corners. The segments are joined into polylines. A corner exactly at the level counts as above
/// it, and a cell with a non-finite corner is skipped.
///
/// # Errors
/// [`PhaseError::InvalidGrid`] when the grid cannot be sampled.
pub fn level_sets<F>(f: F, grid: &PhaseGrid, levels: &[f64]) -> Result<Vec<LevelSet>, PhaseError>
where
    F: Fn(f64, f64) -> f64,
{
    grid.validate()?;
    let values = sample(&f, grid);
    Ok(levels.iter().map(|&level| march(grid, &values, level)).collect())
}

/// The level set of `f` through `point`: the curves where `f` equals `f(point)`, as [`level_sets`] computes them.
///
/// For the pendulum's energy and the saddle (π, 0) this is the separatrix, between oscillations and rotations.
///
/// # Errors
/// [`PhaseError::InvalidGrid`] when the grid cannot be sampled.
pub fn level_through<F>(f: F, grid: &PhaseGrid, point: [f64; 2]) -> Result<LevelSet, PhaseError>
where
    F: Fn(f64, f64) -> f64,
{
    let level = f(point[0], point[1]);
    let mut sets = level_sets(f, grid, &[level])?;
    Ok(sets.pop().unwrap_or(LevelSet { level, curves: Vec::new() }))
}

/// The values of `f` at the nodes, row by row (q̇ outer, q inner).
fn sample<F: Fn(f64, f64) -> f64>(f: &F, grid: &PhaseGrid) -> Vec<f64> {
    let mut values = Vec::with_capacity(grid.q_points * grid.qd_points);
    for j in 0..grid.qd_points {
        let qd = grid.qd(j);
        for i in 0..grid.q_points {
            values.push(f(grid.q(i), qd));
        }
    }
    values
}

/// An edge of the grid holding no segment end yet.
const NO_LINK: usize = usize::MAX;

/// Marching squares for one level over sampled `values`.
///
/// Every segment end lies on an edge of the grid, and an edge is shared by at most two cells, each of which puts at
/// most one segment end on it; so the edges are the nodes of a graph of degree at most two, whose paths and cycles
/// are the open and closed curves.
fn march(grid: &PhaseGrid, values: &[f64], level: f64) -> LevelSet {
    let (nq, nqd) = (grid.q_points, grid.qd_points);
    let value = |i: usize, j: usize| values[j * nq + i];
    let above = |v: f64| v >= level;
    // Horizontal edges (i, j)–(i + 1, j) come first, then vertical edges (i, j)–(i, j + 1).
    let horizontal = |i: usize, j: usize| j * (nq - 1) + i;
    let vertical = |i: usize, j: usize| (nq - 1) * nqd + j * nq + i;
    let edge_count = (nq - 1) * nqd + nq * (nqd - 1);
    let mut links = vec![[NO_LINK; 2]; edge_count];
    let mut points = vec![[f64::NAN; 2]; edge_count];
    let crossing = |(qa, qda, va): (f64, f64, f64), (qb, qdb, vb): (f64, f64, f64)| {
        let t = (level - va) / (vb - va);
        [qa + t * (qb - qa), qda + t * (qdb - qda)]
    };
    let link = |links: &mut Vec<[usize; 2]>, a: usize, b: usize| {
        for (from, to) in [(a, b), (b, a)] {
            let slot = &mut links[from];
            if slot[0] == NO_LINK {
                slot[0] = to;
            } else {
                slot[1] = to;
            }
        }
    };

    for j in 0..nqd - 1 {
        for i in 0..nq - 1 {
            // Corners counter-clockwise from the bottom left: (i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1).
            let corners = [(i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1)];
            let v = corners.map(|(a, b)| value(a, b));
            if v.iter().any(|x| !x.is_finite()) {
                continue;
            }
            let inside = v.map(above);
            // The four edges, in the same order: bottom, right, top, left, each from corner k to corner k + 1.
            let edges = [horizontal(i, j), vertical(i + 1, j), horizontal(i, j + 1), vertical(i, j)];
            let mut crossed = [false; 4];
            for k in 0..4 {
                let l = (k + 1) % 4;
                if inside[k] != inside[l] {
                    crossed[k] = true;
                    let (a, b) = (corners[k], corners[l]);
                    points[edges[k]] = crossing((grid.q(a.0), grid.qd(a.1), v[k]), (grid.q(b.0), grid.qd(b.1), v[l]));
                }
            }
            let cut: Vec<usize> = (0..4).filter(|&k| crossed[k]).collect();
            match cut.len() {
                2 => link(&mut links, edges[cut[0]], edges[cut[1]]),
                4 => {
                    // A saddle cell: corners 0 and 2 on one side of the level, 1 and 3 on the other. When the
                    // centre is on the side of corners 0 and 2, they are joined through it and the segments cut off
                    // corners 1 (bottom–right) and 3 (top–left); otherwise they cut off corners 0 and 2.
                    let centre = above(0.25 * (v[0] + v[1] + v[2] + v[3]));
                    if centre == inside[0] {
                        link(&mut links, edges[0], edges[1]);
                        link(&mut links, edges[2], edges[3]);
                    } else {
                        link(&mut links, edges[3], edges[0]);
                        link(&mut links, edges[1], edges[2]);
                    }
                }
                _ => {}
            }
        }
    }

    let mut visited = vec![false; edge_count];
    let mut curves = Vec::new();
    let walk = |start: usize, visited: &mut Vec<bool>| {
        let mut path = vec![points[start]];
        visited[start] = true;
        let (mut previous, mut current) = (NO_LINK, start);
        loop {
            let [a, b] = links[current];
            let next = if a != previous && a != NO_LINK && !visited[a] {
                a
            } else if b != previous && b != NO_LINK && !visited[b] {
                b
            } else {
                break;
            };
            visited[next] = true;
            path.push(points[next]);
            (previous, current) = (current, next);
        }
        path
    };
    // Open curves start at an edge with one link; what is left after them are cycles.
    for e in 0..edge_count {
        if !visited[e] && links[e][0] != NO_LINK && links[e][1] == NO_LINK {
            curves.push(Polyline { points: walk(e, &mut visited), closed: false });
        }
    }
    for e in 0..edge_count {
        if !visited[e] && links[e][0] != NO_LINK {
            curves.push(Polyline { points: walk(e, &mut visited), closed: true });
        }
    }
    LevelSet { level, curves }
}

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

/// A family of orbits shown in one colour with one legend entry, for example the oscillations of a pendulum.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OrbitFamily {
    /// The legend entry, for example `oscillations`.
    pub label: String,
    /// The orbits.
    pub orbits: Vec<Orbit<2>>,
}

/// Everything a phase portrait of a one-degree-of-freedom system shows, ready to be drawn by the `plot` feature.
#[derive(Clone, Debug, PartialEq)]
pub struct PhasePortrait {
    /// The window of the picture and the grid of the arrows.
    pub grid: PhaseGrid,
    /// The vector field on the grid.
    pub field: VectorField,
    /// The rest points on the axis q̇ = 0.
    pub equilibria: Vec<Equilibrium>,
    /// Trajectories, grouped into families drawn in one colour each.
    pub families: Vec<OrbitFamily>,
    /// Level sets of the energy, drawn thin.
    pub level_sets: Vec<LevelSet>,
    /// Separatrices (level sets through saddles), drawn thick and in a colour of their own.
    pub separatrices: Vec<LevelSet>,
    /// The symbol of the function whose levels are drawn, for the legend; `E` by default.
    pub energy_symbol: String,
}

impl PhasePortrait {
    /// The vector field and the equilibria of `system` on `grid`, with the input of `controller`; no
    /// trajectories or level sets yet (push them onto the public fields).
    ///
    /// # Errors
    /// [`PhaseError::InvalidGrid`] when the grid cannot be sampled.
    pub fn new<S, C, const NU: usize>(system: &S, grid: &PhaseGrid, controller: C) -> Result<Self, PhaseError>
    where
        S: FirstOrderSystem<2, NU, Scalar = f64>,
        C: Controller<f64, 2, NU> + Clone,
    {
        Ok(Self {
            grid: *grid,
            field: vector_field(system, grid, controller.clone())?,
            equilibria: equilibria(system, grid, controller)?,
            families: Vec::new(),
            level_sets: Vec::new(),
            separatrices: Vec::new(),
            energy_symbol: "E".to_owned(),
        })
    }

    /// Adds the orbits from `starts` as a family labelled `label`.
    pub fn add_orbits<S, C, const NU: usize>(
        &mut self,
        label: impl Into<String>,
        system: &S,
        starts: &[[f64; 2]],
        options: &TrajectoryOptions,
        controller: C,
    ) -> &mut OrbitFamily
    where
        S: FirstOrderSystem<2, NU, Scalar = f64>,
        C: Controller<f64, 2, NU> + Clone,
    {
        self.families.push(OrbitFamily { label: label.into(), orbits: orbits(system, starts, options, controller) });
        let last = self.families.len() - 1;
        &mut self.families[last]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> PhaseGrid {
        PhaseGrid::new((-2.0, 2.0), (-1.0, 1.0), 41, 21)
    }

    #[test]
    fn grid_nodes_hit_the_ends_exactly() {
        let g = PhaseGrid::new((0.1, 0.7), (-0.3, 0.9), 7, 4);
        assert_eq!((g.q(0), g.q(6), g.qd(0), g.qd(3)), (0.1, 0.7, -0.3, 0.9));
        assert!((g.q_step() - 0.1).abs() < 1e-15 && (g.qd_step() - 0.4).abs() < 1e-15);
        assert!(g.contains(0.7, 0.9) && !g.contains(0.71, 0.0));
    }

    #[test]
    fn invalid_grids_are_refused() {
        let bad = [
            PhaseGrid::new((1.0, 1.0), (0.0, 1.0), 3, 3),
            PhaseGrid::new((0.0, 1.0), (0.0, f64::NAN), 3, 3),
            PhaseGrid::new((0.0, 1.0), (0.0, 1.0), 1, 3),
        ];
        for g in bad {
            assert!(matches!(level_sets(|_, _| 0.0, &g, &[0.0]), Err(PhaseError::InvalidGrid { .. })), "{g:?}");
        }
    }

    #[test]
    fn a_circle_is_one_closed_curve_on_its_radius() {
        let sets = level_sets(|x, y| x * x + 4.0 * y * y, &grid(), &[1.0]).unwrap();
        let curves = &sets[0].curves;
        assert_eq!(curves.len(), 1);
        assert!(curves[0].closed);
        for p in &curves[0].points {
            assert!((p[0] * p[0] + 4.0 * p[1] * p[1] - 1.0).abs() < 0.02, "{p:?}");
        }
    }

    #[test]
    fn a_line_across_the_grid_is_one_open_curve() {
        let sets = level_sets(|x, y| x + y, &grid(), &[0.25]).unwrap();
        assert_eq!(sets[0].curves.len(), 1);
        let curve = &sets[0].curves[0];
        assert!(!curve.closed);
        assert!(curve.points.iter().all(|p| (p[0] + p[1] - 0.25).abs() < 1e-12));
    }

    #[test]
    fn levels_outside_the_range_are_empty() {
        let sets = level_sets(|x, y| x * x + y * y, &grid(), &[-1.0, 100.0]).unwrap();
        assert!(sets.iter().all(|s| s.curves.is_empty()));
    }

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
