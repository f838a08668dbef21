//! Validity of states: planar obstacles (boxes, rotated boxes, discs, convex polygons) on two state components, and
//! user checks.

use std::sync::Arc;

use nalgebra::SVector;

use crate::plan::error::PlanError;

/// A planar obstacle, a closed set: a point on its boundary is in collision.
#[derive(Clone, Debug, PartialEq)]
pub enum Obstacle {
    /// The axis-aligned box `min` ≤ p ≤ `max`.
    Box {
        /// The lower left corner.
        min: [f64; 2],
        /// The upper right corner.
        max: [f64; 2],
    },
    /// A box of half sides `half_extents` about `centre`, turned by `angle` (radians, counter-clockwise).
    RotatedBox {
        /// The centre.
        centre: [f64; 2],
        /// Half the sides along the box's own axes.
        half_extents: [f64; 2],
        /// The angle of the box's first axis from the x axis.
        angle: f64,
    },
    /// The disc of `radius` about `centre`.
    Disc {
        /// The centre.
        centre: [f64; 2],
        /// The radius.
        radius: f64,
    },
    /// A convex polygon through `vertices`, in either orientation.
    Polygon {
        /// The vertices in order around the polygon, at least three.
        vertices: Vec<[f64; 2]>,
    },
}

impl Obstacle {
    /// Whether the point `p` lies in the obstacle or on its boundary.
    #[must_use]
    pub fn contains(&self, p: [f64; 2]) -> bool {
        match self {
            Self::Box { min, max } => min[0] <= p[0] && p[0] <= max[0] && min[1] <= p[1] && p[1] <= max[1],
            Self::RotatedBox { centre, half_extents, angle } => {
                let (s, c) = angle.sin_cos();
                let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
                // The point in the box's own axes: the inverse rotation.
                let (u, v) = (c * dx + s * dy, -s * dx + c * dy);
                u.abs() <= half_extents[0] && v.abs() <= half_extents[1]
            }
            Self::Disc { centre, radius } => (p[0] - centre[0]).powi(2) + (p[1] - centre[1]).powi(2) <= radius * radius,
            Self::Polygon { vertices } => {
                let orientation = signed_area(vertices).signum();
                (0..vertices.len()).all(|k| {
                    let (a, b) = (vertices[k], vertices[(k + 1) % vertices.len()]);
                    orientation * cross(a, b, p) >= 0.0
                })
            }
        }
    }

    /// The obstacle's outline as a closed polyline: the corners of a box or polygon, 64 points on a circle.
    #[must_use]
    pub fn outline(&self) -> Vec<[f64; 2]> {
        match self {
            Self::Box { min, max } => vec![*min, [max[0], min[1]], *max, [min[0], max[1]]],
            Self::RotatedBox { centre, half_extents, angle } => {
                let (s, c) = angle.sin_cos();
                [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
                    .iter()
                    .map(|(a, b)| {
                        let (u, v) = (a * half_extents[0], b * half_extents[1]);
                        [centre[0] + c * u - s * v, centre[1] + s * u + c * v]
                    })
                    .collect()
            }
            Self::Disc { centre, radius } => (0..64)
                .map(|k| {
                    let a = f64::from(k) * core::f64::consts::TAU / 64.0;
                    [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()]
                })
                .collect(),
            Self::Polygon { vertices } => vertices.clone(),
        }
    }

    /// Checks the obstacle's shape: finite numbers, sizes not negative, a polygon of at least three vertices that
    /// is convex and not degenerate.
    fn check(&self, index: usize) -> Result<(), PlanError> {
        let bad = |reason| Err(PlanError::InvalidObstacle { index, reason });
        let finite = |p: &[f64; 2]| p[0].is_finite() && p[1].is_finite();
        match self {
            Self::Box { min, max } => {
                if !(finite(min) && finite(max)) {
                    return bad("a corner is not finite");
                }
                if min[0] > max[0] || min[1] > max[1] {
                    return bad("its `min` corner is above or right of its `max` corner");
                }
            }
            Self::RotatedBox { centre, half_extents, angle } => {
                if !(finite(centre) && finite(half_extents) && angle.is_finite()) {
                    return bad("a number is not finite");
                }
                if half_extents[0] < 0.0 || half_extents[1] < 0.0 {
                    return bad("a half extent is negative");
                }
            }
            Self::Disc { centre, radius } => {
                if !(finite(centre) && radius.is_finite() && *radius >= 0.0) {
                    return bad("its centre is not finite or its radius is negative");
                }
            }
            Self::Polygon { vertices } => {
                if vertices.len() < 3 {
                    return bad("a polygon needs at least three vertices");
                }
                if !vertices.iter().all(finite) {
                    return bad("a vertex is not finite");
                }
                let orientation = signed_area(vertices);
                if orientation == 0.0 {
                    return bad("the polygon has no area");
                }
                let n = vertices.len();
                let convex = (0..n).all(|k| {
                    let (a, b, c) = (vertices[k], vertices[(k + 1) % n], vertices[(k + 2) % n]);
                    orientation.signum() * cross(a, b, c) >= 0.0
                });
                if !convex {
                    return bad("the polygon is not convex");
                }
            }
        }
        Ok(())
    }
}

/// The cross product (b − a) × (p − a): positive when p lies left of the line from a to b.
fn cross(a: [f64; 2], b: [f64; 2], p: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
}

/// Twice the signed area of a polygon, positive when its vertices run counter-clockwise (the shoelace formula).
fn signed_area(vertices: &[[f64; 2]]) -> f64 {
    let n = vertices.len();
    (0..n)
        .map(|k| {
            let (a, b) = (vertices[k], vertices[(k + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum()
}

/// Obstacles in the plane of two state components, such as the position (x, y) of a car.
#[derive(Clone, Debug, PartialEq)]
pub struct Workspace {
    /// The state components that are the plane's coordinates, (horizontal, vertical).
    pub components: [usize; 2],
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
}

impl Workspace {
    /// Obstacles in the plane of state components `components`.
    #[must_use]
    pub fn new(components: [usize; 2], obstacles: Vec<Obstacle>) -> Self {
        Self { components, obstacles }
    }

    /// Whether the point `p` of the plane is free of every obstacle.
    #[must_use]
    pub fn is_free(&self, p: [f64; 2]) -> bool {
        !self.obstacles.iter().any(|o| o.contains(p))
    }
}

/// A user's validity check: true for a valid state.
pub type StateCheck<const NX: usize> = Arc<dyn Fn(&SVector<f64, NX>) -> bool + Send + Sync>;

/// Which states are valid, beyond the bounds of the state space: free of the obstacles of a [`Workspace`] and
/// accepted by a user's check, both optional.
///
/// The planners check every state of every propagation step, so an edge that crosses a thin obstacle between two
/// steps is missed only if the obstacle is thinner than one step's motion; choose the propagation step with that in
/// mind.
#[derive(Clone, Default)]
pub struct Validity<const NX: usize> {
    /// The obstacles, if any.
    pub workspace: Option<Workspace>,
    /// The user's check, if any.
    pub check: Option<StateCheck<NX>>,
}

impl<const NX: usize> core::fmt::Debug for Validity<NX> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Validity")
            .field("workspace", &self.workspace)
            .field("check", &self.check.as_ref().map(|_| "<closure>"))
            .finish()
    }
}

impl<const NX: usize> Validity<NX> {
    /// Every state within the bounds is valid.
    #[must_use]
    pub fn always() -> Self {
        Self::default()
    }

    /// States whose components `components` = (horizontal, vertical) lie outside every obstacle are valid.
    #[must_use]
    pub fn obstacles(components: [usize; 2], obstacles: Vec<Obstacle>) -> Self {
        Self { workspace: Some(Workspace::new(components, obstacles)), check: None }
    }

    /// States that `check` accepts are valid.
    #[must_use]
    pub fn custom(check: impl Fn(&SVector<f64, NX>) -> bool + Send + Sync + 'static) -> Self {
        Self { workspace: None, check: Some(Arc::new(check)) }
    }

    /// These obstacles and, in addition, the user's `check`.
    #[must_use]
    pub fn and(mut self, check: impl Fn(&SVector<f64, NX>) -> bool + Send + Sync + 'static) -> Self {
        self.check = Some(Arc::new(check));
        self
    }

    /// Whether `x` is valid.
    #[must_use]
    pub fn is_valid(&self, x: &SVector<f64, NX>) -> bool {
        let free = self.workspace.as_ref().is_none_or(|w| w.is_free([x[w.components[0]], x[w.components[1]]]));
        free && self.check.as_ref().is_none_or(|check| check(x))
    }

    /// Checks the obstacles' shapes and components.
    pub(crate) fn check_shapes(&self) -> Result<(), PlanError> {
        if let Some(w) = &self.workspace {
            if let Some(&index) = w.components.iter().find(|&&i| i >= NX) {
                return Err(PlanError::InvalidComponent { index, dimension: NX });
            }
            for (index, o) in w.obstacles.iter().enumerate() {
                o.check(index)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_contain_their_points_and_not_others() {
        let square = Obstacle::Box { min: [0.0, 0.0], max: [1.0, 2.0] };
        assert!(square.contains([0.5, 1.9]) && square.contains([1.0, 2.0]) && !square.contains([1.01, 1.0]));
        // A unit square turned by 45°: its corners lie at distance √2/2 along the axes.
        let diamond =
            Obstacle::RotatedBox { centre: [0.0, 0.0], half_extents: [0.5, 0.5], angle: 0.25 * core::f64::consts::PI };
        assert!(diamond.contains([0.7, 0.0]) && !diamond.contains([0.45, 0.45]));
        let disc = Obstacle::Disc { centre: [1.0, 1.0], radius: 0.5 };
        assert!(disc.contains([1.3, 1.3]) && !disc.contains([1.4, 1.4]));
        // A triangle given clockwise and counter-clockwise.
        let ccw = vec![[0.0, 0.0], [2.0, 0.0], [0.0, 2.0]];
        let cw: Vec<[f64; 2]> = ccw.iter().rev().copied().collect();
        for vertices in [ccw, cw] {
            let t = Obstacle::Polygon { vertices };
            assert!(t.contains([0.5, 0.5]) && t.contains([1.0, 1.0]) && !t.contains([1.1, 1.0]));
        }
    }

    #[test]
    fn outlines_lie_on_the_boundary() {
        // Each shape with a point inside it: moving an outline point towards that point by a millionth of the way
        // goes inside, moving it away goes outside, since the shapes are convex.
        let shapes = [
            (Obstacle::Box { min: [0.0, 0.0], max: [1.0, 2.0] }, [0.5, 1.0]),
            (Obstacle::RotatedBox { centre: [1.0, -1.0], half_extents: [0.5, 0.2], angle: 0.3 }, [1.0, -1.0]),
            (Obstacle::Disc { centre: [1.0, 1.0], radius: 0.5 }, [1.0, 1.0]),
        ];
        for (shape, c) in shapes {
            for p in shape.outline() {
                let towards = |f: f64| [c[0] + (p[0] - c[0]) * f, c[1] + (p[1] - c[1]) * f];
                assert!(shape.contains(towards(1.0 - 1e-6)), "{shape:?} at {p:?}");
                assert!(!shape.contains(towards(1.0 + 1e-6)), "{shape:?} at {p:?}");
            }
        }
    }

    #[test]
    fn malformed_obstacles_are_rejected() {
        let concave = Obstacle::Polygon { vertices: vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]] };
        let validity =
            Validity::<3>::obstacles([0, 1], vec![Obstacle::Disc { centre: [0.0, 0.0], radius: 1.0 }, concave]);
        assert!(matches!(validity.check_shapes(), Err(PlanError::InvalidObstacle { index: 1, .. })));
        let outside = Validity::<3>::obstacles([0, 3], vec![]);
        assert!(matches!(outside.check_shapes(), Err(PlanError::InvalidComponent { index: 3, dimension: 3 })));
    }
}
