//! Seeing the motion: a trajectory as an animated scene, played in a self-contained HTML page or drawn to PNG
//! frames and animated PNGs without a browser (feature `view`).
//!
//! A [`Scene`] is plain data: frame times, rigid [`Shape`]s with a [`Pose`] per frame (boxes, spheres, cylinders,
//! polygons, polylines), [`Line`]s through moving points (links with joint markers), [`Trace`]s (the path of a
//! point) and the jump times of a hybrid run. Adapters build one from a trajectory: [`Samples`] takes its points
//! (every point, resampled to a frame rate, or a hybrid run's arcs joined at their jumps) and a [`SceneBuilder`]
//! evaluates, for every frame, the poses of bodies (a `bodies:` declaration's rotation and position, through its
//! outputs), points, chains (planar pendulums, the cart-pole, a car and its obstacles), and robots from their frame
//! placements (`robot!`'s `FRAMES` and `frame_placement`, with a [`RobotModel`] read from the URDF for the link
//! tree and its visual boxes, cylinders and spheres).
//!
//! Two renderers draw the same scene with the same camera ([`Camera`]: an orbit camera with perspective in space,
//! pan and zoom in the plane) and the same painter's algorithm: [`Scene::write_html`] writes one HTML file whose
//! embedded script (our own, on a 2D canvas, no third-party code) plays the motion, and [`write_png`] and
//! [`write_apng`] rasterise frames in software. Every writer validates the scene first: an empty trajectory,
//! mismatched frame counts or a NaN are a [`ViewError`] before any file is written.
//!
//! ```no_run
//! use lagrange_runtime::nalgebra::Vector4;
//! use lagrange_runtime::view::{Dimension, RenderOptions, Rgb, Samples, SceneBuilder, write_png, xy};
//! # fn trajectory() -> lagrange_runtime::integrate::Trajectory<f64, 4> { unimplemented!() }
//!
//! // A double pendulum's trajectory in absolute angles (th1, th2, ...), unit lengths.
//! let trajectory = trajectory();
//! let samples = Samples::resampled(&trajectory, 60.0)?;
//! let joints = |x: &Vector4<f64>| {
//!     let elbow = xy(x[0].sin(), -x[0].cos());
//!     vec![xy(0.0, 0.0), elbow, xy(elbow[0] + x[1].sin(), elbow[1] - x[1].cos())]
//! };
//! let scene = SceneBuilder::new("double pendulum", Dimension::Two, &samples)
//!     .line("links", Rgb::GREY, 4.0, 5.0, |s| joints(&s.x))
//!     .trace("tip", Rgb::VERMILION, 2.0, |s| joints(&s.x)[2])
//!     .build()?;
//! scene.write_html("target/double_pendulum.html")?;
//! write_png(&scene, 2.5, "target/double_pendulum.png", &RenderOptions::default())?;
//! # Ok::<(), lagrange_runtime::view::ViewError>(())
//! ```

mod build;
mod camera;
mod draw;
mod html;
mod raster;
mod scene;
mod urdf;

use std::path::PathBuf;

use thiserror::Error;

pub use build::{Sample, Samples, SceneBuilder, chain_joints, xy};
pub use camera::{Camera, DEFAULT_AZIMUTH, DEFAULT_ELEVATION, FIELD_OF_VIEW, FILL, NEAR, Projected};
pub use raster::{Image, MAX_SIDE, RenderOptions, render, write_apng, write_png};
pub use scene::{Dimension, Geometry, Line, PALETTE, Pose, Rgb, Scene, Shape, Trace};
pub use urdf::{RobotLink, RobotModel, Visual};

/// Why a scene could not be built, drawn or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ViewError {
    /// The trajectory (or the scene) has no frame.
    #[error("nothing to show: the trajectory has no points")]
    EmptyTrajectory,
    /// A frame's time is NaN or infinite.
    #[error("the time of frame {index} is {value}, not a finite number")]
    NonFiniteTime {
        /// The frame's index.
        index: usize,
        /// The time.
        value: f64,
    },
    /// A frame's time is earlier than the one before it.
    #[error("the time of frame {index}, {value}, is before the previous frame's {previous}")]
    TimesDecrease {
        /// The frame's index.
        index: usize,
        /// The previous frame's time.
        previous: f64,
        /// This frame's time.
        value: f64,
    },
    /// A state of the trajectory holds a NaN or an infinity.
    #[error("state {index} (t = {time}) has component {component} = {value}, not a finite number")]
    NonFiniteState {
        /// The point's index in the trajectory (counting earlier arcs of a hybrid run).
        index: usize,
        /// Its time.
        time: f64,
        /// The component of the state.
        component: usize,
        /// The value.
        value: f64,
    },
    /// An item of the scene does not have one entry per frame (or a line's vertices change in number).
    #[error("`{item}` has {found} entries where {expected} are needed")]
    FrameCountMismatch {
        /// The item's name.
        item: String,
        /// The number needed.
        expected: usize,
        /// The number found.
        found: usize,
    },
    /// A coordinate of an item is NaN or infinite.
    #[error("`{item}` has the coordinate {value} at frame {frame}, not a finite number")]
    NonFinite {
        /// The item's name.
        item: String,
        /// The frame.
        frame: usize,
        /// The value.
        value: f64,
    },
    /// A size of a shape or a stroke width is not positive, or a polygon lacks corners.
    #[error("`{item}`: {reason}")]
    InvalidGeometry {
        /// The item's name.
        item: String,
        /// What is wrong.
        reason: String,
    },
    /// A jump time lies outside the frames' span.
    #[error("the jump at t = {time} is outside the frames' span [{start}, {end}]")]
    JumpOutsideSpan {
        /// The jump's time.
        time: f64,
        /// The first frame's time.
        start: f64,
        /// The last frame's time.
        end: f64,
    },
    /// A robot's frame placement returned `None`.
    #[error("frame {index} has no placement (the robot has {count} frames)")]
    UnknownFrame {
        /// The frame's index.
        index: usize,
        /// The number of frames.
        count: usize,
    },
    /// A frame rate is not finite and positive, above 1000 per second, or makes too many frames.
    #[error(
        "invalid frame rate {fps}: it must be finite, positive, at most 1000 per second and make at most a million frames"
    )]
    InvalidFrameRate {
        /// The rate asked for.
        fps: f64,
    },
    /// A picture size (or supersampling) outside the limits.
    #[error(
        "invalid picture size {width}×{height} with supersampling {supersampling}: the sides must be 1 to {MAX_SIDE} pixels, times the supersampling of 1 to 4"
    )]
    ImageSize {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
        /// The supersampling asked for.
        supersampling: u32,
    },
    /// A URDF file could not be read for its visuals.
    #[error("URDF line {line}: {message}")]
    Urdf {
        /// The line of the problem.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file could not be written.
    #[error("could not write `{}`", .path.display())]
    Io {
        /// The file's path.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A PNG file could not be opened or decoded.
    #[error("could not read `{}`: {message}", .path.display())]
    Read {
        /// The file's path.
        path: PathBuf,
        /// The decoder's or the system's message.
        message: String,
    },
    /// The PNG encoder failed.
    #[error("could not encode `{}`: {message}", .path.display())]
    Encoding {
        /// The file's path.
        path: PathBuf,
        /// The encoder's message.
        message: String,
    },
}
