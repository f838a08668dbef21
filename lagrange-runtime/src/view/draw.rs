//! The draw list of one frame: every shape, line and trace projected by the camera into flat primitives in pixels,
//! with their colours shaded and sorted far to near (the painter's algorithm). The page's script builds the same
//! list with the same rules.

use super::camera::{Camera, cross, dot, normalize, sub};
use super::scene::{Dimension, Geometry, Pose, Rgb, Scene};

/// The sides of the polygon a cylinder is drawn as.
pub(crate) const CYLINDER_SIDES: usize = 16;
/// The colour of the background.
pub(crate) const BACKGROUND: Rgb = Rgb(255, 255, 255);
/// The colour of the ground grid.
pub(crate) const GRID: Rgb = Rgb(225, 225, 225);
/// The darkening of a face's outline against its fill.
const OUTLINE_SHADE: f64 = 0.6;

/// What a primitive paints.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Paint {
    /// A filled polygon with an optional one-pixel outline.
    Polygon { points: Vec<[f64; 2]>, fill: Rgb, outline: Option<Rgb> },
    /// A polyline of this width with round caps and joins.
    Stroke { points: Vec<[f64; 2]>, width: f64, colour: Rgb },
    /// A filled disc with an optional one-pixel outline.
    Disc { centre: [f64; 2], radius: f64, fill: Rgb, outline: Option<Rgb> },
}

/// A primitive and its depth (for sorting; larger is farther).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Primitive {
    pub(crate) depth: f64,
    pub(crate) paint: Paint,
}

/// The colour scaled by `shade` in [0, 1].
pub(crate) fn shaded(c: Rgb, shade: f64) -> Rgb {
    let s = |v: u8| (f64::from(v) * shade).round().clamp(0.0, 255.0) as u8;
    Rgb(s(c.0), s(c.1), s(c.2))
}

/// The shade of a face with world normal `n` under the camera's light: 0.4 + 0.6 |n·l|, the light coming from
/// behind the eye, above and to the left.
fn shade(n: [f64; 3], light: [f64; 3]) -> f64 {
    0.4 + 0.6 * dot(normalize(n), light).abs()
}

/// A "nice" grid spacing, 1, 2 or 5 times a power of ten, near a fifth of `extent`.
pub(crate) fn grid_step(extent: f64) -> f64 {
    let raw = (extent / 5.0).max(1e-9);
    let power = 10f64.powf(raw.log10().floor());
    let m = raw / power;
    power
        * if m < 1.5 {
            1.0
        } else if m < 3.5 {
            2.0
        } else if m < 7.5 {
            5.0
        } else {
            10.0
        }
}

/// The draw list of `frame`: first the grid (in order), then every primitive far to near.
pub(crate) fn draw_list(scene: &Scene, frame: usize, camera: &Camera, width: f64, height: f64) -> Vec<Primitive> {
    let mut list = Vec::new();
    grid(scene, camera, width, height, &mut list);
    let grid_len = list.len();
    let light = match camera.basis() {
        Some(b) => normalize([
            -b.forward[0] + 0.6 * b.up[0] - 0.3 * b.right[0],
            -b.forward[1] + 0.6 * b.up[1] - 0.3 * b.right[1],
            -b.forward[2] + 0.6 * b.up[2] - 0.3 * b.right[2],
        ]),
        None => [0.0, 0.0, 1.0],
    };
    let eye = camera.basis().map(|b| b.eye);
    let project = |p: [f64; 3]| camera.project(p, width, height);
    // In a plane the depth is the drawing order: fixed shapes, traces, lines, then moving shapes, each in the
    // scene's order, so that the ground lies under the paths and the bodies on the links.
    let mut order = 0.0;
    let mut next = |depth: f64| -> f64 {
        order -= 1.0;
        if scene.dimension == Dimension::Two { order } else { depth }
    };
    for shape in scene.shapes.iter().filter(|s| s.poses.len() == 1) {
        let pose = if shape.poses.len() == 1 { &shape.poses[0] } else { &shape.poses[frame] };
        solid(&shape.geometry, pose, shape.colour, scene.dimension, camera, light, eye, width, height, &mut |p| {
            let depth = next(p.depth);
            list.push(Primitive { depth, paint: p.paint });
        });
    }
    for trace in &scene.traces {
        for pair in trace.points[..=frame].windows(2) {
            if let (Some(a), Some(b)) = (project(pair[0]), project(pair[1])) {
                let depth = next((a.depth + b.depth) / 2.0);
                let paint =
                    Paint::Stroke { points: vec![[a.x, a.y], [b.x, b.y]], width: trace.width, colour: trace.colour };
                list.push(Primitive { depth, paint });
            }
        }
    }
    for line in &scene.lines {
        let points = &line.frames[frame];
        for pair in points.windows(2) {
            if let (Some(a), Some(b)) = (project(pair[0]), project(pair[1])) {
                let depth = next((a.depth + b.depth) / 2.0);
                let paint =
                    Paint::Stroke { points: vec![[a.x, a.y], [b.x, b.y]], width: line.width, colour: line.colour };
                list.push(Primitive { depth, paint });
            }
        }
        if line.markers > 0.0 {
            for p in points.iter().filter_map(|&p| project(p)) {
                // A joint's marker sits just in front of the links that meet at it.
                let depth = next(p.depth - 1e-6);
                let paint = Paint::Disc {
                    centre: [p.x, p.y],
                    radius: line.markers,
                    fill: Rgb(255, 255, 255),
                    outline: Some(line.colour),
                };
                list.push(Primitive { depth, paint });
            }
        }
    }
    for shape in scene.shapes.iter().filter(|s| s.poses.len() != 1) {
        let pose = if shape.poses.len() == 1 { &shape.poses[0] } else { &shape.poses[frame] };
        solid(&shape.geometry, pose, shape.colour, scene.dimension, camera, light, eye, width, height, &mut |p| {
            let depth = next(p.depth);
            list.push(Primitive { depth, paint: p.paint });
        });
    }
    // Stable: equal depths keep the scene's order.
    list[grid_len..].sort_by(|a, b| b.depth.total_cmp(&a.depth));
    list
}

/// The ground grid: in space, squares on the plane z = min(0, lowest point) around the target; in the plane, lines
/// across the whole picture.
fn grid(scene: &Scene, camera: &Camera, width: f64, height: f64, list: &mut Vec<Primitive>) {
    let (lo, hi) = scene.bounds();
    let mut push = |a: [f64; 3], b: [f64; 3]| {
        if let (Some(p), Some(q)) = (camera.project(a, width, height), camera.project(b, width, height)) {
            let paint = Paint::Stroke { points: vec![[p.x, p.y], [q.x, q.y]], width: 1.0, colour: GRID };
            list.push(Primitive { depth: 0.0, paint });
        }
    };
    match *camera {
        Camera::Plane { centre, scale } => {
            let (half_w, half_h) = (width / 2.0 / scale, height / 2.0 / scale);
            let step = grid_step(2.0 * half_w.max(half_h));
            let (x0, x1) = (centre[0] - half_w, centre[0] + half_w);
            let (y0, y1) = (centre[1] - half_h, centre[1] + half_h);
            let mut x = (x0 / step).ceil() * step;
            while x <= x1 {
                push([x, y0, 0.0], [x, y1, 0.0]);
                x += step;
            }
            let mut y = (y0 / step).ceil() * step;
            while y <= y1 {
                push([x0, y, 0.0], [x1, y, 0.0]);
                y += step;
            }
        }
        Camera::Orbit { .. } => {
            let z = lo[2].min(0.0);
            let (cx, cy) = ((lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0);
            let half = 0.5 * (hi[0] - lo[0]).max(hi[1] - lo[1]).max(hi[2] - lo[2]).max(1e-9);
            let step = grid_step(2.0 * half);
            let n = (half / step).ceil() as i64;
            let (gx, gy) = ((cx / step).round() * step, (cy / step).round() * step);
            let reach = n as f64 * step;
            for k in -n..=n {
                let o = k as f64 * step;
                push([gx + o, gy - reach, z], [gx + o, gy + reach, z]);
                push([gx - reach, gy + o, z], [gx + reach, gy + o, z]);
            }
        }
    }
}

/// The primitives of one rigid shape.
#[allow(clippy::too_many_arguments)]
fn solid(
    geometry: &Geometry,
    pose: &Pose,
    colour: Rgb,
    dimension: Dimension,
    camera: &Camera,
    light: [f64; 3],
    eye: Option<[f64; 3]>,
    width: f64,
    height: f64,
    emit: &mut dyn FnMut(Primitive),
) {
    let project = |p: [f64; 3]| camera.project(p, width, height);
    // A closed face is drawn when it faces the eye (always in a plane), shaded by its normal.
    let mut face = |corners: &[[f64; 3]], normal: [f64; 3], closed: bool| {
        if let Some(eye) = eye
            && closed
        {
            let centroid = mean(corners);
            if dot(normal, sub(centroid, eye)) >= 0.0 {
                return;
            }
        }
        let projected: Option<Vec<_>> = corners.iter().map(|&c| project(c)).collect();
        let Some(projected) = projected else { return };
        let depth = projected.iter().map(|p| p.depth).sum::<f64>() / projected.len() as f64;
        let fill = if eye.is_some() { shaded(colour, shade(normal, light)) } else { colour };
        let points = projected.iter().map(|p| [p.x, p.y]).collect();
        emit(Primitive { depth, paint: Paint::Polygon { points, fill, outline: Some(shaded(fill, OUTLINE_SHADE)) } });
    };
    let rotate = |v: [f64; 3]| {
        let r = &pose.rotation;
        [dot(r[0], v), dot(r[1], v), dot(r[2], v)]
    };
    match (geometry, dimension) {
        (Geometry::Cuboid { size }, Dimension::Three) => {
            let h = [size[0] / 2.0, size[1] / 2.0, size[2] / 2.0];
            // Each face by its outward axis k and sign s; the corners go around it.
            for k in 0..3 {
                for s in [-1.0, 1.0] {
                    let (i, j) = ((k + 1) % 3, (k + 2) % 3);
                    let corner = |a: f64, b: f64| {
                        let mut p = [0.0; 3];
                        p[k] = s * h[k];
                        p[i] = a * h[i];
                        p[j] = b * h[j];
                        pose.apply(p)
                    };
                    let corners = [corner(-1.0, -1.0), corner(1.0, -1.0), corner(1.0, 1.0), corner(-1.0, 1.0)];
                    let mut n = [0.0; 3];
                    n[k] = s;
                    face(&corners, rotate(n), true);
                }
            }
        }
        (Geometry::Cylinder { radius, length }, Dimension::Three) => {
            let ring = |z: f64| -> Vec<[f64; 3]> {
                (0..CYLINDER_SIDES)
                    .map(|k| {
                        let a = std::f64::consts::TAU * k as f64 / CYLINDER_SIDES as f64;
                        pose.apply([radius * a.cos(), radius * a.sin(), z])
                    })
                    .collect()
            };
            let (bottom, top) = (ring(-length / 2.0), ring(length / 2.0));
            for k in 0..CYLINDER_SIDES {
                let l = (k + 1) % CYLINDER_SIDES;
                let a = std::f64::consts::TAU * (k as f64 + 0.5) / CYLINDER_SIDES as f64;
                face(&[bottom[k], bottom[l], top[l], top[k]], rotate([a.cos(), a.sin(), 0.0]), true);
            }
            let reversed: Vec<_> = bottom.iter().rev().copied().collect();
            face(&reversed, rotate([0.0, 0.0, -1.0]), true);
            face(&top, rotate([0.0, 0.0, 1.0]), true);
        }
        (Geometry::Sphere { radius }, _) | (Geometry::Cylinder { radius, .. }, Dimension::Two) => {
            let Some(c) = project(pose.translation) else { return };
            let pixels = match *camera {
                Camera::Plane { scale, .. } => radius * scale,
                Camera::Orbit { .. } => camera.focal(height) * radius / c.depth,
            };
            let fill = if eye.is_some() { shaded(colour, 0.85) } else { colour };
            let paint =
                Paint::Disc { centre: [c.x, c.y], radius: pixels, fill, outline: Some(shaded(fill, OUTLINE_SHADE)) };
            emit(Primitive { depth: c.depth, paint });
        }
        (Geometry::Cuboid { size }, Dimension::Two) => {
            let (w, h) = (size[0] / 2.0, size[1] / 2.0);
            let corners: Vec<_> =
                [[-w, -h], [w, -h], [w, h], [-w, h]].iter().map(|p| pose.apply([p[0], p[1], 0.0])).collect();
            face(&corners, rotate([0.0, 0.0, 1.0]), false);
        }
        (Geometry::Polygon { points }, _) => {
            let corners: Vec<_> = points.iter().map(|p| pose.apply([p[0], p[1], 0.0])).collect();
            let n = cross(sub(corners[1], corners[0]), sub(corners[2], corners[0]));
            let n = if dot(n, n) > 0.0 { n } else { rotate([0.0, 0.0, 1.0]) };
            face(&corners, n, false);
        }
        (Geometry::Polyline { points, closed, width: stroke }, _) => {
            let mut vertices: Vec<_> = points.iter().map(|&p| pose.apply(p)).collect();
            if *closed {
                vertices.push(vertices[0]);
            }
            for pair in vertices.windows(2) {
                if let (Some(a), Some(b)) = (project(pair[0]), project(pair[1])) {
                    let paint = Paint::Stroke { points: vec![[a.x, a.y], [b.x, b.y]], width: *stroke, colour };
                    emit(Primitive { depth: (a.depth + b.depth) / 2.0, paint });
                }
            }
        }
    }
}

fn mean(points: &[[f64; 3]]) -> [f64; 3] {
    let n = points.len() as f64;
    let s = points.iter().fold([0.0; 3], |s, p| [s[0] + p[0], s[1] + p[1], s[2] + p[2]]);
    [s[0] / n, s[1] / n, s[2] / n]
}
