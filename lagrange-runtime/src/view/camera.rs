//! The cameras of both renderers: an orbit camera with perspective for spatial scenes, a pan-and-zoom plane for
//! planar ones, and their fit to a scene. The page's script (`viewer.js`) implements the same formulas.

use super::scene::{Dimension, Scene};

/// The vertical field of view of the orbit camera, in radians (40°).
pub const FIELD_OF_VIEW: f64 = 40.0 * std::f64::consts::PI / 180.0;
/// The azimuth of a fitted orbit camera, in radians: looking from the front right (−60° from the x axis).
pub const DEFAULT_AZIMUTH: f64 = -60.0 * std::f64::consts::PI / 180.0;
/// The elevation of a fitted orbit camera above the xy plane, in radians (25°).
pub const DEFAULT_ELEVATION: f64 = 25.0 * std::f64::consts::PI / 180.0;
/// The share of the picture's smaller side a fitted camera fills with the scene.
pub const FILL: f64 = 0.9;
/// Points closer to the eye than this, in scene units along the view direction, are not drawn.
pub const NEAR: f64 = 1e-3;

/// How the scene is seen: where points land on the picture, in pixels from its top-left corner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Camera {
    /// A perspective camera on a sphere around `target`, z up.
    Orbit {
        /// The point looked at, at the centre of the picture.
        target: [f64; 3],
        /// The angle of the eye around the z axis from the x axis, radians.
        azimuth: f64,
        /// The angle of the eye above the xy plane, radians, below ±π/2.
        elevation: f64,
        /// The eye's distance from the target.
        distance: f64,
    },
    /// A planar view: x right, y up, `scale` pixels per unit around `centre`.
    Plane {
        /// The point at the centre of the picture.
        centre: [f64; 2],
        /// Pixels per scene unit.
        scale: f64,
    },
}

/// A point seen by a camera: pixel coordinates and the depth along the view direction (0 for a plane).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Projected {
    /// Pixels from the left edge.
    pub x: f64,
    /// Pixels from the top edge.
    pub y: f64,
    /// Distance in front of the eye along the view direction; larger is farther.
    pub depth: f64,
}

/// The eye's orthonormal frame: right, up and forward (towards the target).
pub(crate) struct Basis {
    pub(crate) eye: [f64; 3],
    pub(crate) right: [f64; 3],
    pub(crate) up: [f64; 3],
    pub(crate) forward: [f64; 3],
}

pub(crate) fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

pub(crate) fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub(crate) fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

pub(crate) fn normalize(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    if n > 0.0 { [a[0] / n, a[1] / n, a[2] / n] } else { a }
}

impl Camera {
    /// The camera that shows every point of every frame of `scene` on a `width` × `height` picture: the orbit camera
    /// at the default angles around the centre of the scene's bounding box, its bounding sphere filling [`FILL`] of
    /// the smaller side; the plane centred on the box, which fills [`FILL`] of the picture.
    #[must_use]
    pub fn fit(scene: &Scene, width: f64, height: f64) -> Camera {
        let (lo, hi) = scene.bounds();
        let centre = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0, (lo[2] + hi[2]) / 2.0];
        match scene.dimension {
            Dimension::Two => {
                let (w, h) = ((hi[0] - lo[0]).max(1e-9), (hi[1] - lo[1]).max(1e-9));
                Camera::Plane { centre: [centre[0], centre[1]], scale: FILL * (width / w).min(height / h) }
            }
            Dimension::Three => {
                let radius = (0.5 * dot(sub(hi, lo), sub(hi, lo)).sqrt()).max(1e-9);
                // The half-angle the sphere may take in the narrower direction of the picture.
                let half = (FILL * (FIELD_OF_VIEW / 2.0).tan() * (width / height).min(1.0)).atan();
                Camera::Orbit {
                    target: centre,
                    azimuth: DEFAULT_AZIMUTH,
                    elevation: DEFAULT_ELEVATION,
                    distance: radius / half.sin(),
                }
            }
        }
    }

    /// The eye's frame of an orbit camera; `None` for a plane.
    pub(crate) fn basis(&self) -> Option<Basis> {
        let Camera::Orbit { target, azimuth, elevation, distance } = *self else { return None };
        let (ce, se) = (elevation.cos(), elevation.sin());
        let eye = [
            target[0] + distance * ce * azimuth.cos(),
            target[1] + distance * ce * azimuth.sin(),
            target[2] + distance * se,
        ];
        let forward = normalize(sub(target, eye));
        let right = normalize(cross(forward, [0.0, 0.0, 1.0]));
        let up = cross(right, forward);
        Some(Basis { eye, right, up, forward })
    }

    /// Where the world point `p` lands on a `width` × `height` picture; `None` behind (or too near) the eye.
    ///
    /// For the orbit camera, with the eye frame (r, u, f) and v = p − eye: x = w/2 + F (v·r)/(v·f),
    /// y = h/2 − F (v·u)/(v·f), with the focal length F = (h/2)/tan(fov/2). For the plane, x = w/2 + s (pₓ − cₓ),
    /// y = h/2 − s (p_y − c_y).
    #[must_use]
    pub fn project(&self, p: [f64; 3], width: f64, height: f64) -> Option<Projected> {
        match *self {
            Camera::Plane { centre, scale } => Some(Projected {
                x: width / 2.0 + scale * (p[0] - centre[0]),
                y: height / 2.0 - scale * (p[1] - centre[1]),
                depth: 0.0,
            }),
            Camera::Orbit { .. } => {
                let b = self.basis()?;
                let v = sub(p, b.eye);
                let depth = dot(v, b.forward);
                if depth < NEAR {
                    return None;
                }
                let focal = self.focal(height);
                Some(Projected {
                    x: width / 2.0 + focal * dot(v, b.right) / depth,
                    y: height / 2.0 - focal * dot(v, b.up) / depth,
                    depth,
                })
            }
        }
    }

    /// The focal length in pixels of the orbit camera on a picture `height` pixels high.
    pub(crate) fn focal(&self, height: f64) -> f64 {
        (height / 2.0) / (FIELD_OF_VIEW / 2.0).tan()
    }
}
