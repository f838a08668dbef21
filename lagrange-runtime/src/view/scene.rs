//! The scene: shapes with a pose per frame, lines through moving points, traced paths and marked jumps.

use super::ViewError;

/// A colour, 8 bits per channel.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rgb(pub u8, pub u8, pub u8);

impl Rgb {
    /// Blue (0, 114, 178), the first colour of the Okabe-Ito palette, readable by colour-blind viewers.
    pub const BLUE: Rgb = Rgb(0, 114, 178);
    /// Vermilion (213, 94, 0).
    pub const VERMILION: Rgb = Rgb(213, 94, 0);
    /// Bluish green (0, 158, 115).
    pub const GREEN: Rgb = Rgb(0, 158, 115);
    /// Orange (230, 159, 0).
    pub const ORANGE: Rgb = Rgb(230, 159, 0);
    /// Reddish purple (204, 121, 167).
    pub const PURPLE: Rgb = Rgb(204, 121, 167);
    /// Sky blue (86, 180, 233).
    pub const SKY_BLUE: Rgb = Rgb(86, 180, 233);
    /// Dark grey (64, 64, 64), for links and rods.
    pub const GREY: Rgb = Rgb(64, 64, 64);
    /// Light grey (200, 200, 200), for the ground and obstacles.
    pub const LIGHT_GREY: Rgb = Rgb(200, 200, 200);
    /// Black.
    pub const BLACK: Rgb = Rgb(0, 0, 0);

    /// The colour as CSS writes it, `#rrggbb`.
    #[must_use]
    pub fn to_hex(self) -> String {
        format!("#{:02x}{:02x}{:02x}", self.0, self.1, self.2)
    }
}

/// The colours given in turn to visuals without their own: blue, bluish green, orange, reddish purple, sky blue.
pub const PALETTE: [Rgb; 5] = [Rgb::BLUE, Rgb::GREEN, Rgb::ORANGE, Rgb::PURPLE, Rgb::SKY_BLUE];

/// Whether a scene is drawn in the plane (x right, y up) or in space (z up).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// A planar scene: every point's z is ignored, the camera pans and zooms.
    Two,
    /// A spatial scene: the camera orbits a target and zooms.
    Three,
}

/// A rigid placement: the rotation (local to world, by rows) and the origin in the world.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The rotation matrix, `rotation[i][j]` its row i, column j; local axes are its columns.
    pub rotation: [[f64; 3]; 3],
    /// The local origin in world coordinates.
    pub translation: [f64; 3],
}

impl Pose {
    /// The identity: local coordinates are world coordinates.
    pub const IDENTITY: Pose =
        Pose { rotation: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]], translation: [0.0, 0.0, 0.0] };

    /// A pure translation.
    #[must_use]
    pub fn at(translation: [f64; 3]) -> Pose {
        Pose { translation, ..Pose::IDENTITY }
    }

    /// A pose in the plane: the origin at (x, y) and the local x axis turned by `angle` (radians, counterclockwise).
    #[must_use]
    pub fn planar(x: f64, y: f64, angle: f64) -> Pose {
        let (s, c) = angle.sin_cos();
        Pose { rotation: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], translation: [x, y, 0.0] }
    }

    /// A pose from a nalgebra rotation (local to world) and origin, such as a robot's `frame_placement`.
    #[must_use]
    pub fn from_matrix(rotation: &nalgebra::Matrix3<f64>, translation: &nalgebra::Vector3<f64>) -> Pose {
        let r = |i: usize| [rotation[(i, 0)], rotation[(i, 1)], rotation[(i, 2)]];
        Pose { rotation: [r(0), r(1), r(2)], translation: [translation[0], translation[1], translation[2]] }
    }

    /// The composition `self * local`: `local` given in this pose's frame, returned in the world.
    #[must_use]
    pub fn then(&self, local: &Pose) -> Pose {
        let mut rotation = [[0.0; 3]; 3];
        for (i, row) in rotation.iter_mut().enumerate() {
            for (j, entry) in row.iter_mut().enumerate() {
                *entry = (0..3).map(|k| self.rotation[i][k] * local.rotation[k][j]).sum();
            }
        }
        Pose { rotation, translation: self.apply(local.translation) }
    }

    /// A point given in local coordinates, in the world.
    #[must_use]
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let r = &self.rotation;
        let t = &self.translation;
        [
            r[0][0] * p[0] + r[0][1] * p[1] + r[0][2] * p[2] + t[0],
            r[1][0] * p[0] + r[1][1] * p[1] + r[1][2] * p[2] + t[1],
            r[2][0] * p[0] + r[2][1] * p[1] + r[2][2] * p[2] + t[2],
        ]
    }

    /// The twelve numbers, rotation by rows then the origin, as the viewer's page stores them.
    pub(crate) fn numbers(&self) -> [f64; 12] {
        let (r, t) = (&self.rotation, &self.translation);
        [r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2], t[0], t[1], t[2]]
    }
}

/// The geometry of a rigid shape, in its local frame.
#[derive(Clone, Debug, PartialEq)]
pub enum Geometry {
    /// A box centred on the local origin with these side lengths along the local axes.
    Cuboid {
        /// The side lengths along local x, y and z.
        size: [f64; 3],
    },
    /// A sphere (a disc in a planar scene) centred on the local origin.
    Sphere {
        /// The radius.
        radius: f64,
    },
    /// A cylinder along the local z axis, centred on the local origin (URDF's convention).
    Cylinder {
        /// The radius.
        radius: f64,
        /// The length along local z.
        length: f64,
    },
    /// A filled polygon in the local xy plane: a rectangle, a car's outline, an obstacle.
    Polygon {
        /// The corners in order, at least three.
        points: Vec<[f64; 2]>,
    },
    /// A stroked polyline in local coordinates.
    Polyline {
        /// The vertices in order, at least two.
        points: Vec<[f64; 3]>,
        /// Whether the last vertex joins the first.
        closed: bool,
        /// The stroke width in pixels.
        width: f64,
    },
}

impl Geometry {
    /// A rectangle of `width` × `height` in the local xy plane, centred on the local origin.
    #[must_use]
    pub fn rectangle(width: f64, height: f64) -> Geometry {
        let (w, h) = (width / 2.0, height / 2.0);
        Geometry::Polygon { points: vec![[-w, -h], [w, -h], [w, h], [-w, h]] }
    }

    /// The name of the kind, as the viewer's page stores it.
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Geometry::Cuboid { .. } => "cuboid",
            Geometry::Sphere { .. } => "sphere",
            Geometry::Cylinder { .. } => "cylinder",
            Geometry::Polygon { .. } => "polygon",
            Geometry::Polyline { .. } => "polyline",
        }
    }

    /// Checks sizes: finite, positive lengths, enough points.
    fn validate(&self, item: &str) -> Result<(), ViewError> {
        let bad = |reason: &str| Err(ViewError::InvalidGeometry { item: item.to_owned(), reason: reason.to_owned() });
        let positive = |v: f64| v.is_finite() && v > 0.0;
        match self {
            Geometry::Cuboid { size } if !size.iter().all(|&s| positive(s)) => {
                bad(&format!("the box's sides {size:?} must be finite and positive"))
            }
            Geometry::Sphere { radius } if !positive(*radius) => {
                bad(&format!("the radius {radius} must be finite and positive"))
            }
            Geometry::Cylinder { radius, length } if !positive(*radius) || !positive(*length) => {
                bad(&format!("the radius {radius} and length {length} must be finite and positive"))
            }
            Geometry::Polygon { points } if points.len() < 3 => {
                bad(&format!("a polygon needs at least 3 corners, not {}", points.len()))
            }
            Geometry::Polygon { points } if !points.iter().flatten().all(|v| v.is_finite()) => {
                bad("a corner is not finite")
            }
            Geometry::Polyline { points, .. } if points.len() < 2 => {
                bad(&format!("a polyline needs at least 2 vertices, not {}", points.len()))
            }
            Geometry::Polyline { points, width, .. }
                if !points.iter().flatten().all(|v| v.is_finite()) || !positive(*width) =>
            {
                bad("a vertex or the width is not finite, or the width is not positive")
            }
            _ => Ok(()),
        }
    }
}

/// A rigid shape: a geometry, a colour, and its pose at every frame (or one pose, for a fixed shape).
#[derive(Clone, Debug, PartialEq)]
pub struct Shape {
    /// A name for error messages and the page's legend.
    pub name: String,
    /// The geometry in the shape's frame.
    pub geometry: Geometry,
    /// The fill (or stroke) colour.
    pub colour: Rgb,
    /// One pose per frame of the scene, or a single pose for a shape that does not move.
    pub poses: Vec<Pose>,
}

/// A line through moving points, such as the links of a chain: its vertices at every frame.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// A name for error messages.
    pub name: String,
    /// The stroke colour.
    pub colour: Rgb,
    /// The stroke width in pixels.
    pub width: f64,
    /// The radius in pixels of the marker drawn at each vertex (a joint), zero for none.
    pub markers: f64,
    /// The vertices at each frame; every frame has the same number of vertices.
    pub frames: Vec<Vec<[f64; 3]>>,
}

/// The path of a point, drawn from the first frame up to the current one.
#[derive(Clone, Debug, PartialEq)]
pub struct Trace {
    /// A name for error messages.
    pub name: String,
    /// The stroke colour.
    pub colour: Rgb,
    /// The stroke width in pixels.
    pub width: f64,
    /// The point at each frame.
    pub points: Vec<[f64; 3]>,
}

/// Everything the viewer and the PNG renderer draw: frames at increasing times, and what moves through them.
///
/// A frame is a sample time; at a time t the frame shown is the last one at or before t. Times may repeat (the
/// state before and after a jump), never decrease. Build one from a trajectory with a
/// [`SceneBuilder`](super::SceneBuilder), or push shapes, lines and traces directly; [`validate`](Self::validate)
/// (which every writer calls first) checks that every item has one entry per frame and that all numbers are finite.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// A title shown on the page.
    pub title: String,
    /// Planar or spatial.
    pub dimension: Dimension,
    /// The time of each frame.
    pub times: Vec<f64>,
    /// The rigid shapes.
    pub shapes: Vec<Shape>,
    /// The lines through moving points.
    pub lines: Vec<Line>,
    /// The traced paths.
    pub traces: Vec<Trace>,
    /// Times of discrete jumps (a hybrid system's resets), marked on the time slider.
    pub jumps: Vec<f64>,
}

impl Scene {
    /// An empty scene with these frame times.
    #[must_use]
    pub fn new(title: impl Into<String>, dimension: Dimension, times: Vec<f64>) -> Scene {
        Scene {
            title: title.into(),
            dimension,
            times,
            shapes: Vec::new(),
            lines: Vec::new(),
            traces: Vec::new(),
            jumps: Vec::new(),
        }
    }

    /// The number of frames.
    #[must_use]
    pub fn frame_count(&self) -> usize {
        self.times.len()
    }

    /// The frame shown at time `t`: the last frame at or before it, the first frame before the start.
    #[must_use]
    pub fn frame_at(&self, t: f64) -> usize {
        self.times.partition_point(|&s| s <= t).saturating_sub(1)
    }

    /// Checks the scene before anything is drawn or written.
    ///
    /// # Errors
    /// [`ViewError::EmptyTrajectory`] without frames; [`ViewError::NonFiniteTime`] or
    /// [`ViewError::TimesDecrease`] for a bad time; [`ViewError::FrameCountMismatch`] when a shape's poses, a
    /// line's or a trace's frames are not one per frame (a shape may have one pose); [`ViewError::NonFinite`] for a
    /// NaN or infinite coordinate, with the item and frame; [`ViewError::InvalidGeometry`] for a bad size; a
    /// [`ViewError::JumpOutsideSpan`] for a jump time outside the frames' span.
    pub fn validate(&self) -> Result<(), ViewError> {
        let n = self.times.len();
        if n == 0 {
            return Err(ViewError::EmptyTrajectory);
        }
        for (index, &t) in self.times.iter().enumerate() {
            if !t.is_finite() {
                return Err(ViewError::NonFiniteTime { index, value: t });
            }
            if index > 0 && t < self.times[index - 1] {
                return Err(ViewError::TimesDecrease { index, previous: self.times[index - 1], value: t });
            }
        }
        let count = |item: &str, found: usize, fixed_allowed: bool| {
            if found == n || (fixed_allowed && found == 1) {
                Ok(())
            } else {
                Err(ViewError::FrameCountMismatch { item: item.to_owned(), expected: n, found })
            }
        };
        let finite = |item: &str, frame: usize, values: &[f64]| match values.iter().find(|v| !v.is_finite()) {
            Some(&value) => Err(ViewError::NonFinite { item: item.to_owned(), frame, value }),
            None => Ok(()),
        };
        for shape in &self.shapes {
            shape.geometry.validate(&shape.name)?;
            count(&shape.name, shape.poses.len(), true)?;
            for (frame, pose) in shape.poses.iter().enumerate() {
                finite(&shape.name, frame, &pose.numbers())?;
            }
        }
        for line in &self.lines {
            count(&line.name, line.frames.len(), false)?;
            if !(line.width.is_finite() && line.width > 0.0 && line.markers.is_finite() && line.markers >= 0.0) {
                let reason =
                    format!("the width {} must be positive and the markers {} not negative", line.width, line.markers);
                return Err(ViewError::InvalidGeometry { item: line.name.clone(), reason });
            }
            let vertices = line.frames[0].len();
            for (frame, points) in line.frames.iter().enumerate() {
                if points.len() != vertices {
                    let item = format!("{} (vertices of frame {frame})", line.name);
                    return Err(ViewError::FrameCountMismatch { item, expected: vertices, found: points.len() });
                }
                finite(&line.name, frame, points.as_flattened())?;
            }
        }
        for trace in &self.traces {
            count(&trace.name, trace.points.len(), false)?;
            if !(trace.width.is_finite() && trace.width > 0.0) {
                let reason = format!("the width {} must be positive", trace.width);
                return Err(ViewError::InvalidGeometry { item: trace.name.clone(), reason });
            }
            for (frame, p) in trace.points.iter().enumerate() {
                finite(&trace.name, frame, p)?;
            }
        }
        let (start, end) = (self.times[0], self.times[n - 1]);
        if let Some(&time) = self.jumps.iter().find(|&&t| !(t >= start && t <= end)) {
            return Err(ViewError::JumpOutsideSpan { time, start, end });
        }
        Ok(())
    }

    /// The smallest box holding every point any frame draws: (lower, upper) corners.
    pub(crate) fn bounds(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut add = |p: [f64; 3], r: f64| {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k] - r);
                hi[k] = hi[k].max(p[k] + r);
            }
        };
        for shape in &self.shapes {
            // The points that bound the shape in its own frame, and a radius around each.
            let (points, reach): (Vec<[f64; 3]>, f64) = match &shape.geometry {
                Geometry::Cuboid { size } => {
                    let h = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
                    let corners = (0..8)
                        .map(|k| {
                            let sign = |bit: usize| if k & bit == 0 { -1.0 } else { 1.0 };
                            [sign(1) * h[0], sign(2) * h[1], sign(4) * h[2]]
                        })
                        .collect();
                    (corners, 0.0)
                }
                Geometry::Sphere { radius } => (vec![[0.0; 3]], *radius),
                Geometry::Cylinder { radius, length } => {
                    (vec![[0.0, 0.0, -length / 2.0], [0.0, 0.0, length / 2.0]], *radius)
                }
                Geometry::Polygon { points } => (points.iter().map(|p| [p[0], p[1], 0.0]).collect(), 0.0),
                Geometry::Polyline { points, .. } => (points.clone(), 0.0),
            };
            for pose in &shape.poses {
                for p in &points {
                    add(pose.apply(*p), reach);
                }
            }
        }
        for line in &self.lines {
            for p in line.frames.iter().flatten() {
                add(*p, 0.0);
            }
        }
        for trace in &self.traces {
            for p in &trace.points {
                add(*p, 0.0);
            }
        }
        if lo[0] > hi[0] {
            return ([-1.0; 3], [1.0; 3]);
        }
        if self.dimension == Dimension::Two {
            (lo[2], hi[2]) = (0.0, 0.0);
        }
        (lo, hi)
    }
}
