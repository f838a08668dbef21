//! The vector field (q, q̇) → (q̇, q̈) of a one-degree-of-freedom system on a grid, and its rest points on the
//! axis q̇ = 0 with their linear type.

use nalgebra::SVector;

use crate::analysis::phase::grid::{PhaseError, PhaseGrid};
use crate::controller::Controller;
use crate::mechanics::system::FirstOrderSystem;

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
pub struct RestPoint {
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
) -> Result<Vec<RestPoint>, PhaseError>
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
        found.push(RestPoint { q, stiffness, damping, kind });
    }
    Ok(found)
}
