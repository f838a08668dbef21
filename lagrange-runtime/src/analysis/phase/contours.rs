//! Level sets of a function of the phase plane by marching squares, such as the energy's separatrix.

use nalgebra::Vector1;

use crate::analysis::phase::grid::{PhaseError, PhaseGrid};
use crate::mechanics::system::Lagrangian;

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

#[cfg(test)]
mod tests {
    use super::*;

    fn grid() -> PhaseGrid {
        PhaseGrid::new((-2.0, 2.0), (-1.0, 1.0), 41, 21)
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
}
