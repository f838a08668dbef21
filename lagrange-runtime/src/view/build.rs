//! From a trajectory to a scene: the frames ([`Samples`], every point or resampled to a frame rate, hybrid arcs
//! joined with their jumps) and the adapters that turn each frame's state into shapes, lines and traces
//! ([`SceneBuilder`]: rigid bodies, points, chains, robots from their frame placements).

use nalgebra::SVector;

use super::ViewError;
use super::scene::{Dimension, Geometry, Line, PALETTE, Pose, Rgb, Scene, Shape, Trace};
use super::urdf::RobotModel;
use crate::hybrid::HybridTrajectory;
use crate::integrate::Trajectory;

/// One frame of a trajectory: its time and state, and for a hybrid run the arc (segment) and mode it belongs to.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample<const NX: usize> {
    /// The time.
    pub t: f64,
    /// The state.
    pub x: SVector<f64, NX>,
    /// The index of the hybrid arc (0 for a plain trajectory), which counts the jumps before this frame.
    pub segment: usize,
    /// The mode of that arc (0 for a plain trajectory).
    pub mode: usize,
}

/// The frames of a scene, checked: at least one, finite times that never decrease, finite states.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples<const NX: usize> {
    /// The frames in order.
    pub frames: Vec<Sample<NX>>,
    /// The jump times of a hybrid run, to mark on the time slider.
    pub jumps: Vec<f64>,
}

/// The times k/fps from `start` up to `end`, with `end` itself appended when it falls between two.
fn grid(start: f64, end: f64, fps: f64) -> Result<Vec<f64>, ViewError> {
    let count = ((end - start) * fps).floor();
    if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0 && count <= 1e6) {
        return Err(ViewError::InvalidFrameRate { fps });
    }
    let mut times: Vec<f64> = (0..=count as u64).map(|k| start + k as f64 / fps).collect();
    if times.last().is_some_and(|&t| t < end) {
        times.push(end);
    }
    Ok(times)
}

/// The state at `t` by linear interpolation between the trajectory's neighbouring points (clamped to its span).
fn interpolate<const NX: usize>(times: &[f64], states: &[SVector<f64, NX>], t: f64) -> SVector<f64, NX> {
    let i = times.partition_point(|&s| s <= t);
    if i == 0 {
        return states[0];
    }
    if i == times.len() {
        return states[i - 1];
    }
    let (t0, t1) = (times[i - 1], times[i]);
    let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
    states[i - 1] + (states[i] - states[i - 1]) * w
}

impl<const NX: usize> Samples<NX> {
    /// Checks the points of a trajectory, so that resampling and the adapters see only good data.
    fn check(trajectory: &Trajectory<f64, NX>, offset: usize) -> Result<(), ViewError> {
        if trajectory.is_empty() {
            return Err(ViewError::EmptyTrajectory);
        }
        if trajectory.times.len() != trajectory.states.len() {
            let item = "trajectory states".to_owned();
            return Err(ViewError::FrameCountMismatch {
                item,
                expected: trajectory.times.len(),
                found: trajectory.states.len(),
            });
        }
        for (i, (t, x)) in trajectory.iter().enumerate() {
            let index = offset + i;
            if !t.is_finite() {
                return Err(ViewError::NonFiniteTime { index, value: t });
            }
            if i > 0 && t < trajectory.times[i - 1] {
                return Err(ViewError::TimesDecrease { index, previous: trajectory.times[i - 1], value: t });
            }
            if let Some((component, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Err(ViewError::NonFiniteState { index, time: t, component, value });
            }
        }
        Ok(())
    }

    /// Every point of the trajectory as a frame.
    ///
    /// # Errors
    /// [`ViewError::EmptyTrajectory`], [`ViewError::NonFiniteTime`], [`ViewError::TimesDecrease`] or
    /// [`ViewError::NonFiniteState`] (with the point's index, time and component).
    pub fn from_trajectory(trajectory: &Trajectory<f64, NX>) -> Result<Samples<NX>, ViewError> {
        Self::check(trajectory, 0)?;
        let frames = trajectory.iter().map(|(t, x)| Sample { t, x: *x, segment: 0, mode: 0 }).collect();
        Ok(Samples { frames, jumps: Vec::new() })
    }

    /// Frames at `fps` per second of the trajectory's time, from its start to its end, each state interpolated
    /// linearly between the neighbouring points (for an accurate picture of a trajectory with long steps, integrate
    /// with dense output at the frame times instead and use [`from_trajectory`](Self::from_trajectory)).
    ///
    /// # Errors
    /// As [`from_trajectory`](Self::from_trajectory), and [`ViewError::InvalidFrameRate`] for a rate that is not
    /// finite, positive and at most 1000, or that would make more than a million frames.
    pub fn resampled(trajectory: &Trajectory<f64, NX>, fps: f64) -> Result<Samples<NX>, ViewError> {
        Self::check(trajectory, 0)?;
        let (start, end) = (trajectory.times[0], trajectory.times[trajectory.len() - 1]);
        let frames = grid(start, end, fps)?
            .into_iter()
            .map(|t| Sample { t, x: interpolate(&trajectory.times, &trajectory.states, t), segment: 0, mode: 0 })
            .collect();
        Ok(Samples { frames, jumps: Vec::new() })
    }

    /// The frames of a hybrid run: every arc in turn (every point, or resampled at `fps` on one clock for the whole
    /// run, each arc's first and last point kept), so that each jump is two frames at its time, the state before and
    /// after; the jump times are kept for the slider.
    ///
    /// # Errors
    /// As [`resampled`](Self::resampled), the index of a bad point counting the points of the earlier arcs.
    pub fn from_hybrid(run: &HybridTrajectory<f64, NX>, fps: Option<f64>) -> Result<Samples<NX>, ViewError> {
        let mut frames = Vec::new();
        let mut offset = 0;
        let first = run.segments.iter().find_map(|s| s.trajectory.times.first().copied());
        let Some(start) = first else { return Err(ViewError::EmptyTrajectory) };
        for (segment, arc) in run.segments.iter().enumerate() {
            let trajectory = &arc.trajectory;
            // An arc may be empty only as the last, failed one of a partial run.
            if trajectory.is_empty() {
                continue;
            }
            Self::check(trajectory, offset)?;
            if let Some(previous) = frames.last().map(|s: &Sample<NX>| s.t)
                && trajectory.times[0] < previous
            {
                return Err(ViewError::TimesDecrease { index: offset, previous, value: trajectory.times[0] });
            }
            let sample = |t: f64, x: SVector<f64, NX>| Sample { t, x, segment, mode: arc.mode };
            match fps {
                None => frames.extend(trajectory.iter().map(|(t, x)| sample(t, *x))),
                Some(fps) => {
                    let (a, b) = (trajectory.times[0], trajectory.times[trajectory.len() - 1]);
                    let clock = grid(start, b, fps)?;
                    frames.push(sample(a, trajectory.states[0]));
                    for &t in clock.iter().filter(|&&t| t > a && t < b) {
                        frames.push(sample(t, interpolate(&trajectory.times, &trajectory.states, t)));
                    }
                    if b > a {
                        frames.push(sample(b, trajectory.states[trajectory.len() - 1]));
                    }
                }
            }
            offset += trajectory.len();
        }
        Ok(Samples { frames, jumps: run.jump_times() })
    }

    /// The frame times.
    #[must_use]
    pub fn times(&self) -> Vec<f64> {
        self.frames.iter().map(|s| s.t).collect()
    }
}

/// Builds a [`Scene`] from [`Samples`]: each adapter evaluates a function of the frame for every frame.
///
/// The first error of any adapter is kept and returned by [`build`](Self::build), which also validates the scene,
/// so that a NaN pose or a missing frame is an error before any file is written.
///
/// ```
/// use lagrange_runtime::nalgebra::Vector2;
/// use lagrange_runtime::view::{Dimension, Geometry, Rgb, Samples, SceneBuilder, xy};
/// use lagrange_runtime::integrate::Trajectory;
///
/// // A pendulum's angle at three times, drawn as a rod from the pivot and a bob.
/// let trajectory = Trajectory { times: vec![0.0, 0.5, 1.0], states: vec![Vector2::new(0.3, 0.0); 3], ..Default::default() };
/// let samples = Samples::from_trajectory(&trajectory)?;
/// let bob = |th: f64| xy(th.sin(), -th.cos());
/// let scene = SceneBuilder::new("pendulum", Dimension::Two, &samples)
///     .line("rod", Rgb::GREY, 3.0, 4.0, |s| vec![xy(0.0, 0.0), bob(s.x[0])])
///     .point_body("bob", Geometry::Sphere { radius: 0.1 }, Rgb::BLUE, |s| bob(s.x[0]))
///     .build()?;
/// assert_eq!(scene.frame_count(), 3);
/// # Ok::<(), lagrange_runtime::view::ViewError>(())
/// ```
pub struct SceneBuilder<'s, const NX: usize> {
    samples: &'s Samples<NX>,
    scene: Scene,
    error: Option<ViewError>,
}

/// The point (x, y) of a planar scene, z = 0.
#[must_use]
pub fn xy(x: f64, y: f64) -> [f64; 3] {
    [x, y, 0.0]
}

/// The joints of a planar chain hanging from `pivot`: link k of length `lengths[k]` at the absolute angle
/// `angles[k]` from the downward vertical (the convention of `planar_chain!` and the textbook's double pendulum),
/// so joint k + 1 is joint k plus lₖ (sin θₖ, −cos θₖ). The pivot comes first; the extra angles or lengths of the
/// longer slice are ignored.
#[must_use]
pub fn chain_joints(pivot: [f64; 2], lengths: &[f64], angles: &[f64]) -> Vec<[f64; 3]> {
    let mut joints = vec![xy(pivot[0], pivot[1])];
    let (mut x, mut y) = (pivot[0], pivot[1]);
    for (l, a) in lengths.iter().zip(angles) {
        x += l * a.sin();
        y -= l * a.cos();
        joints.push(xy(x, y));
    }
    joints
}

impl<'s, const NX: usize> SceneBuilder<'s, NX> {
    /// A scene titled `title` with one frame per sample.
    #[must_use]
    pub fn new(title: impl Into<String>, dimension: Dimension, samples: &'s Samples<NX>) -> Self {
        let mut scene = Scene::new(title, dimension, samples.times());
        scene.jumps.clone_from(&samples.jumps);
        SceneBuilder { samples, scene, error: None }
    }

    /// A rigid body whose pose (body to world) is `pose` of each frame: a body of `bodies:` from its `rotation`
    /// and `position` (through an output of the declaration), a car, a link.
    #[must_use]
    pub fn body(
        mut self,
        name: impl Into<String>,
        geometry: Geometry,
        colour: Rgb,
        pose: impl Fn(&Sample<NX>) -> Pose,
    ) -> Self {
        let poses = self.samples.frames.iter().map(pose).collect();
        self.scene.shapes.push(Shape { name: name.into(), geometry, colour, poses });
        self
    }

    /// A shape without rotation whose centre is `position` of each frame: a point mass, a bob, a hip.
    #[must_use]
    pub fn point_body<P: Into<[f64; 3]>>(
        self,
        name: impl Into<String>,
        geometry: Geometry,
        colour: Rgb,
        position: impl Fn(&Sample<NX>) -> P,
    ) -> Self {
        self.body(name, geometry, colour, |s| Pose::at(position(s).into()))
    }

    /// A shape that does not move: the ground, an obstacle, a wall.
    #[must_use]
    pub fn fixed(mut self, name: impl Into<String>, geometry: Geometry, colour: Rgb, pose: Pose) -> Self {
        self.scene.shapes.push(Shape { name: name.into(), geometry, colour, poses: vec![pose] });
        self
    }

    /// A polyline through `vertices` of each frame (the same number every frame), `width` pixels wide, with a
    /// marker of radius `markers` pixels at each vertex (0 for none): links and their joints, a rod, a spring.
    #[must_use]
    pub fn line<P: Into<[f64; 3]>>(
        mut self,
        name: impl Into<String>,
        colour: Rgb,
        width: f64,
        markers: f64,
        vertices: impl Fn(&Sample<NX>) -> Vec<P>,
    ) -> Self {
        let frames = self.samples.frames.iter().map(|s| vertices(s).into_iter().map(Into::into).collect()).collect();
        self.scene.lines.push(Line { name: name.into(), colour, width, markers, frames });
        self
    }

    /// A point drawn as a marker of radius `radius` pixels at `position` of each frame: an output of the
    /// declaration, a tool tip.
    #[must_use]
    pub fn point<P: Into<[f64; 3]>>(
        self,
        name: impl Into<String>,
        colour: Rgb,
        radius: f64,
        position: impl Fn(&Sample<NX>) -> P,
    ) -> Self {
        self.line(name, colour, 1.0, radius, |s| vec![position(s)])
    }

    /// The path of `position` of each frame, drawn up to the current frame, `width` pixels wide.
    #[must_use]
    pub fn trace<P: Into<[f64; 3]>>(
        mut self,
        name: impl Into<String>,
        colour: Rgb,
        width: f64,
        position: impl Fn(&Sample<NX>) -> P,
    ) -> Self {
        let points = self.samples.frames.iter().map(|s| position(s).into()).collect();
        self.scene.traces.push(Trace { name: name.into(), colour, width, points });
        self
    }

    /// A robot drawn from its frame placements: `placement(k, sample)` is the pose of frame `k` of `frames` (a
    /// `robot!` system's `FRAMES` and `frame_placement`, which return `None` beyond the frames).
    ///
    /// Each link is a line from its parent's origin to its own, with a joint marker at both ends; the parents are
    /// the URDF's when `model` is given ([`RobotModel::parse`] of the same file), the previous frame otherwise (a
    /// chain in the file's order). The model's visual boxes, cylinders and spheres are drawn at their origins in
    /// their links. With `traced = Some(k)`, the path of frame k's origin is traced.
    #[must_use]
    pub fn robot(
        mut self,
        frames: &[&str],
        model: Option<&RobotModel>,
        traced: Option<usize>,
        placement: impl Fn(usize, &Sample<NX>) -> Option<Pose>,
    ) -> Self {
        let mut poses: Vec<Vec<Pose>> = Vec::with_capacity(frames.len());
        for k in 0..frames.len() {
            let column: Option<Vec<Pose>> = self.samples.frames.iter().map(|s| placement(k, s)).collect();
            match column {
                Some(c) => poses.push(c),
                None => {
                    self.error.get_or_insert(ViewError::UnknownFrame { index: k, count: frames.len() });
                    return self;
                }
            }
        }
        let parents = match model {
            Some(m) => m.parents(frames),
            None => (0..frames.len()).map(|k| k.checked_sub(1)).collect(),
        };
        for (k, parent) in parents.iter().enumerate() {
            if let Some(p) = *parent {
                let ends = poses[p].iter().zip(&poses[k]).map(|(a, b)| vec![a.translation, b.translation]).collect();
                let name = format!("link from `{}` to `{}`", frames[p], frames[k]);
                self.scene.lines.push(Line { name, colour: Rgb::GREY, width: 4.0, markers: 4.0, frames: ends });
            }
        }
        if let Some(m) = model {
            let mut colours = 0;
            for (k, name) in frames.iter().enumerate() {
                let Some(link) = m.links.iter().find(|l| l.name == *name) else { continue };
                for (v, visual) in link.visuals.iter().enumerate() {
                    let colour = visual.colour.unwrap_or_else(|| {
                        colours += 1;
                        PALETTE[(colours - 1) % PALETTE.len()]
                    });
                    let placed = poses[k].iter().map(|pose| pose.then(&visual.origin)).collect();
                    let name = format!("visual {v} of `{name}`");
                    self.scene.shapes.push(Shape { name, geometry: visual.geometry.clone(), colour, poses: placed });
                }
            }
        }
        if let Some(k) = traced {
            match poses.get(k) {
                Some(column) => self.scene.traces.push(Trace {
                    name: format!("path of `{}`", frames[k]),
                    colour: Rgb::VERMILION,
                    width: 2.0,
                    points: column.iter().map(|p| p.translation).collect(),
                }),
                None => {
                    self.error.get_or_insert(ViewError::UnknownFrame { index: k, count: frames.len() });
                }
            }
        }
        self
    }

    /// The scene, validated.
    ///
    /// # Errors
    /// The first error an adapter met ([`ViewError::UnknownFrame`]), then whatever [`Scene::validate`] finds.
    pub fn build(self) -> Result<Scene, ViewError> {
        if let Some(error) = self.error {
            return Err(error);
        }
        self.scene.validate()?;
        Ok(self.scene)
    }
}
