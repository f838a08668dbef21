//! Pictures of the dynamics as SVG or PNG files: phase portraits, time series and generic charts (feature `plot`).
//!
//! A [`Chart`] is plain data: a title, two labelled axes (the vertical one optionally logarithmic), a legend and
//! layers of vector-field arrows, polylines and point markers. Recipes build the usual figures from the data of
//! [`crate::phase`] ([`Chart::phase_portrait`], [`Chart::time_series`], [`Chart::scatter`]); the layer methods
//! ([`Chart::field`], [`Chart::lines`], [`Chart::points`]) build any other, such as the path of a mechanism over a
//! vector field. [`Chart::save`] draws one chart and [`save_panels`] several in a grid of near-square panels
//! ([`save_grid`] with the columns given), as SVG or PNG by the file's extension. A chart drawn [with equal
//! aspect](Chart::with_equal_aspect) takes as many pixels per data unit on both axes, so a circle stays round;
//! [`Chart::plot_area`] tells where its data go. Nothing here panics on bad input: every failure is a [`PlotError`].
//!
//! The drawing is done by `plotters`. Text in a PNG is rendered from DejaVu Sans, bundled with this crate and
//! registered with plotters' pure-Rust `ab_glyph` renderer at the first drawing, rather than through plotters'
//! `ttf` feature, which finds fonts with fontconfig and FreeType: the bundled font makes a PNG look the same on
//! every machine, and building needs no system library.
//!
//! ```no_run
//! use lagrange_runtime::phase::TimeSeries;
//! use lagrange_runtime::plot::Chart;
//!
//! let times: Vec<f64> = (0..200).map(|k| f64::from(k) * 0.05).collect();
//! let decay = TimeSeries { label: "e^(−t)".into(), values: times.iter().map(|t| (-t).exp()).collect(), times };
//! Chart::time_series("Exponential decay", "t (s)", "x", &[decay]).with_log_y().save("decay.png", (800, 500))?;
//! # Ok::<(), lagrange_runtime::plot::PlotError>(())
//! ```

mod chart;
mod game;
mod render;
mod style;

use std::path::{Path, PathBuf};

use thiserror::Error;

pub use chart::{Chart, Layer, LegendPosition};
pub use style::{LineStyle, Marker, MarkerStyle, PALETTE, Rgb, palette};

/// Why a picture could not be drawn or written.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The file name does not end in `.svg` or `.png`.
    #[error("unsupported picture format `{}`: the file name must end in `.svg` or `.png`", .path.display())]
    UnsupportedFormat {
        /// The file's path.
        path: PathBuf,
    },
    /// The picture would be empty or too large.
    #[error("invalid picture size {width}×{height}: both sides must be between 1 and {} pixels", render::MAX_SIDE)]
    InvalidSize {
        /// The requested width in pixels.
        width: u32,
        /// The requested height in pixels.
        height: u32,
    },
    /// A figure needs at least one chart.
    #[error("nothing to draw: a figure needs at least one chart")]
    NoCharts,
    /// A grid needs at least one column.
    #[error("a grid of panels needs at least one column")]
    NoColumns,
    /// An axis range is not finite or not increasing, or a logarithmic range does not start above zero.
    #[error("invalid {axis} range ({}, {}): it must be finite and increasing, and positive on a log axis", .range.0, .range.1)]
    InvalidRange {
        /// `x` or `y`.
        axis: &'static str,
        /// The rejected range.
        range: (f64, f64),
    },
    /// The bundled font could not be parsed.
    #[error("the bundled font could not be loaded")]
    Font,
    /// plotters reported an error while drawing.
    #[error("drawing failed: {message}")]
    Drawing {
        /// plotters' description of the error.
        message: String,
    },
    /// The file could not be written.
    #[error("could not write `{}`", .path.display())]
    Io {
        /// The file's path.
        path: PathBuf,
        /// The error of the file system.
        #[source]
        source: std::io::Error,
    },
    /// The PNG encoder failed.
    #[error("could not encode `{}` as PNG: {message}", .path.display())]
    Encoding {
        /// The file's path.
        path: PathBuf,
        /// The encoder's description of the error.
        message: String,
    },
}

/// Draws `charts` in a grid of equal panels, row by row from the upper left, into the file at `path` of `size` =
/// (width, height) pixels: SVG when the name ends in `.svg`, PNG when it ends in `.png` (in any case).
///
/// The grid has the number of columns, with ⌈n/columns⌉ rows, that gives its panels the largest inscribed square
/// (the fewest columns on a tie): three charts in 1800 × 640 pixels are one row of 600 × 640, four in 1000 × 800
/// are 2 × 2 panels of 500 × 400, three in 400 × 1200 one column. [`save_grid`] takes the columns.
/// The file is replaced. Its folder must exist.
///
/// # Errors
/// [`PlotError::UnsupportedFormat`] for another extension, [`PlotError::NoCharts`] for no chart,
/// [`PlotError::InvalidSize`] for a side of 0 or above 4096 pixels, [`PlotError::InvalidRange`] for a bad axis
/// range, and the errors of drawing, encoding and writing the file.
pub fn save_panels(charts: &[Chart], path: impl AsRef<Path>, size: (u32, u32)) -> Result<(), PlotError> {
    render::save(charts, path.as_ref(), size, None)
}

/// Draws `charts` like [`save_panels`] in a grid of `columns` columns and ⌈n/columns⌉ rows; the cells after the
/// last chart stay blank.
///
/// ```no_run
/// use lagrange_runtime::plot::{Chart, save_grid};
///
/// let charts: Vec<Chart> = (1..=6).map(|k| Chart::new(format!("panel {k}"), "x", "y")).collect();
/// save_grid(&charts, 3, "six.png", (1200, 800))?; // 2 rows of 3 panels of 400 × 400
/// # Ok::<(), lagrange_runtime::plot::PlotError>(())
/// ```
///
/// # Errors
/// As [`save_panels`], and [`PlotError::NoColumns`] for `columns` = 0.
pub fn save_grid(charts: &[Chart], columns: usize, path: impl AsRef<Path>, size: (u32, u32)) -> Result<(), PlotError> {
    render::save(charts, path.as_ref(), size, Some(columns))
}

/// Where a chart's data goes in a panel: the ranges of its axes as drawn and the size of its plotting area (the
/// panel less the margins, the title and the tick labels), in the pixels of an SVG; a PNG is drawn at twice the
/// size and averaged down, so its plotting area agrees to a pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlotArea {
    /// The horizontal range as drawn, `(min, max)`.
    pub x_range: (f64, f64),
    /// The vertical range as drawn, `(min, max)`.
    pub y_range: (f64, f64),
    /// The width and height of the plotting area in pixels.
    pub size: (u32, u32),
}

impl PlotArea {
    /// The data units per pixel along x and along y; equal for a chart drawn [with equal
    /// aspect](Chart::with_equal_aspect).
    #[must_use]
    pub fn units_per_pixel(&self) -> (f64, f64) {
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        ((self.x_range.1 - self.x_range.0) / w, (self.y_range.1 - self.y_range.0) / h)
    }
}

impl Chart {
    /// The ranges and the plotting area of the chart drawn in a panel of `panel` = (width, height) pixels, the
    /// size of a [`save`](Self::save) or one cell of [`save_panels`](crate::plot::save_panels)' grid.
    ///
    /// ```
    /// use lagrange_runtime::plot::Chart;
    ///
    /// let chart = Chart::new("", "x", "y").with_x_range((-1.0, 1.0)).with_y_range((-1.0, 3.0)).with_equal_aspect();
    /// let area = chart.plot_area((600, 400))?;
    /// let (ux, uy) = area.units_per_pixel();
    /// assert!((ux - uy).abs() < 1e-12 * uy && area.y_range == (-1.0, 3.0));
    /// # Ok::<(), lagrange_runtime::plot::PlotError>(())
    /// ```
    ///
    /// # Errors
    /// [`PlotError::InvalidRange`] for a bad axis range, [`PlotError::Font`] when the bundled font cannot be
    /// loaded to measure the title.
    pub fn plot_area(&self, panel: (u32, u32)) -> Result<PlotArea, PlotError> {
        let ranges = render::resolve_ranges(self)?;
        let size = render::plotting_size(panel, &self.title, 1.0)?;
        let (x_range, y_range) =
            if self.equal_aspect && !self.log_y { render::equal_aspect(ranges, size) } else { ranges };
        Ok(PlotArea { x_range, y_range, size })
    }
}
