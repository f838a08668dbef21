//! The description of one chart: axes, layers of arrows, lines and points, and the recipes for the usual figures.

use std::path::Path;

use crate::analysis::phase::{EquilibriumKind, PhasePortrait, Polyline, TimeSeries, VectorField};
use crate::plot::PlotError;
use crate::plot::style::{LineStyle, Marker, MarkerStyle, Rgb, palette};

/// Where the legend goes inside the plotting area.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum LegendPosition {
    /// The upper right corner.
    #[default]
    UpperRight,
    /// The upper left corner.
    UpperLeft,
    /// The lower right corner.
    LowerRight,
    /// The lower left corner.
    LowerLeft,
    /// No legend.
    Hidden,
}

/// One layer of a chart, drawn in order: later layers cover earlier ones.
#[derive(Clone, Debug, PartialEq)]
pub enum Layer {
    /// The arrows of a vector field, all of one length (a fraction of the grid's cell), centred on their nodes and
    /// pointing along the phase velocity as it appears on the picture. Arrows on or outside the border of the
    /// plotting area are left out, and none are drawn on a logarithmic y axis.
    Field {
        /// The arrows and their grid.
        field: VectorField,
        /// Their colour.
        colour: Rgb,
    },
    /// Polylines sharing one style and one legend entry, clipped to the plotting area.
    Lines {
        /// The legend entry; empty for none.
        label: String,
        /// The polylines.
        lines: Vec<Polyline>,
        /// How they are drawn.
        style: LineStyle,
    },
    /// Points sharing one marker and one legend entry; points outside the plotting area are not drawn.
    Points {
        /// The legend entry; empty for none.
        label: String,
        /// The points.
        points: Vec<[f64; 2]>,
        /// How they are drawn.
        style: MarkerStyle,
    },
}

/// A chart: a title, two labelled axes and the layers drawn on them.
///
/// Build it with [`Chart::new`] and the layer methods, or with a recipe ([`phase_portrait`](Self::phase_portrait),
/// [`time_series`](Self::time_series), [`scatter`](Self::scatter)), then [`save`](Self::save) it, or save several
/// in a grid with [`save_panels`](crate::plot::save_panels).
///
/// ```no_run
/// use lagrange_runtime::phase::Polyline;
/// use lagrange_runtime::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb};
///
/// let circle: Vec<[f64; 2]> = (0..100).map(|k| f64::from(k) * std::f64::consts::TAU / 100.0).map(|a| [a.cos(), a.sin()]).collect();
/// let mut chart = Chart::new("A circle", "x (m)", "y (m)").with_x_range((-1.5, 1.5)).with_y_range((-1.5, 1.5));
/// chart
///     .lines("unit circle", vec![Polyline { points: circle, closed: true }], LineStyle::solid(Rgb::BLUE, 2.0))
///     .points("centre", vec![[0.0, 0.0]], MarkerStyle::new(Marker::Dot, Rgb::BLACK, 5.0));
/// chart.save("circle.svg", (600, 600))?;
/// # Ok::<(), lagrange_runtime::plot::PlotError>(())
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Chart {
    /// The title above the plotting area; empty for none.
    pub title: String,
    /// The label of the horizontal axis.
    pub x_label: String,
    /// The label of the vertical axis.
    pub y_label: String,
    /// The horizontal range, `(min, max)`; `None` spans the data.
    pub x_range: Option<(f64, f64)>,
    /// The vertical range, `(min, max)`; `None` spans the data with a margin (whole decades on a log scale).
    pub y_range: Option<(f64, f64)>,
    /// Whether the vertical axis is logarithmic; non-positive values are then left out.
    pub log_y: bool,
    /// Whether a data unit takes as many pixels on both axes, so that circles are drawn round: the range with fewer
    /// units per pixel is then widened about its centre (see [`plot_area`](Self::plot_area)). Ignored on a
    /// logarithmic axis.
    pub equal_aspect: bool,
    /// Where the legend goes.
    pub legend: LegendPosition,
    /// The layers, drawn in order.
    pub layers: Vec<Layer>,
}

impl Chart {
    /// An empty chart with a title and axis labels.
    #[must_use]
    pub fn new(title: impl Into<String>, x_label: impl Into<String>, y_label: impl Into<String>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            x_range: None,
            y_range: None,
            log_y: false,
            equal_aspect: false,
            legend: LegendPosition::default(),
            layers: Vec::new(),
        }
    }

    /// The chart with the horizontal range `(min, max)`.
    #[must_use]
    pub fn with_x_range(mut self, range: (f64, f64)) -> Self {
        self.x_range = Some(range);
        self
    }

    /// The chart with the vertical range `(min, max)`.
    #[must_use]
    pub fn with_y_range(mut self, range: (f64, f64)) -> Self {
        self.y_range = Some(range);
        self
    }

    /// The chart with a logarithmic vertical axis.
    #[must_use]
    pub fn with_log_y(mut self) -> Self {
        self.log_y = true;
        self
    }

    /// The chart drawn with equal aspect: as many pixels per data unit on both axes (see
    /// [`equal_aspect`](Self::equal_aspect)).
    #[must_use]
    pub fn with_equal_aspect(mut self) -> Self {
        self.equal_aspect = true;
        self
    }

    /// The chart with its legend at `position`.
    #[must_use]
    pub fn with_legend(mut self, position: LegendPosition) -> Self {
        self.legend = position;
        self
    }

    /// Adds the arrows of `field` in `colour`.
    pub fn field(&mut self, field: &VectorField, colour: Rgb) -> &mut Self {
        self.layers.push(Layer::Field { field: field.clone(), colour });
        self
    }

    /// Adds polylines with one style and one legend entry (none when `label` is empty).
    pub fn lines(
        &mut self,
        label: impl Into<String>,
        lines: impl IntoIterator<Item = Polyline>,
        style: LineStyle,
    ) -> &mut Self {
        self.layers.push(Layer::Lines { label: label.into(), lines: lines.into_iter().collect(), style });
        self
    }

    /// Adds one open polyline through `points`.
    pub fn line(&mut self, label: impl Into<String>, points: Vec<[f64; 2]>, style: LineStyle) -> &mut Self {
        self.lines(label, [Polyline { points, closed: false }], style)
    }

    /// Adds points with one marker and one legend entry (none when `label` is empty).
    pub fn points(&mut self, label: impl Into<String>, points: Vec<[f64; 2]>, style: MarkerStyle) -> &mut Self {
        self.layers.push(Layer::Points { label: label.into(), points, style });
        self
    }

    /// The phase portrait: the vector field in grey, the energy level sets dashed and light, each family of orbits
    /// in a colour of the palette, the separatrices thick in vermilion, and the equilibria marked by their type
    /// (stable or centre: a black disc; saddle or unstable: an open circle; degenerate: a cross). The legend names
    /// the levels with the portrait's `energy_symbol`; the window is the portrait's grid.
    #[must_use]
    pub fn phase_portrait(portrait: &PhasePortrait, title: &str, x_label: &str, y_label: &str) -> Self {
        let grid = portrait.grid;
        let mut chart = Self::new(title, x_label, y_label).with_x_range(grid.q_range).with_y_range(grid.qd_range);
        chart.field(&portrait.field, Rgb::GREY);
        if !portrait.level_sets.is_empty() {
            let curves = portrait.level_sets.iter().flat_map(|set| set.curves.iter().cloned());
            chart.lines(
                format!("levels of {}", portrait.energy_symbol),
                curves,
                LineStyle::dashed(Rgb::LIGHT_GREY, 1.0),
            );
        }
        for (k, family) in portrait.families.iter().enumerate() {
            let lines = family.orbits.iter().map(|o| Polyline { points: o.phase_points(), closed: false });
            chart.lines(family.label.clone(), lines, LineStyle::solid(palette(k), 1.8));
        }
        if !portrait.separatrices.is_empty() {
            let levels: Vec<String> = portrait.separatrices.iter().map(|set| significant(set.level, 4)).collect();
            let noun = if levels.len() == 1 { "separatrix" } else { "separatrices" };
            let label = format!("{noun}, {} = {}", portrait.energy_symbol, levels.join(", "));
            let curves = portrait.separatrices.iter().flat_map(|set| set.curves.iter().cloned());
            chart.lines(label, curves, LineStyle::solid(Rgb::VERMILION, 3.0));
        }
        let kinds = [
            (EquilibriumKind::Stable, "stable equilibrium", Marker::Dot),
            (EquilibriumKind::Center, "centre", Marker::Dot),
            (EquilibriumKind::Saddle, "saddle", Marker::Ring),
            (EquilibriumKind::Unstable, "unstable equilibrium", Marker::Ring),
            (EquilibriumKind::Degenerate, "degenerate equilibrium", Marker::Cross),
        ];
        for (kind, label, marker) in kinds {
            let points: Vec<[f64; 2]> =
                portrait.equilibria.iter().filter(|e| e.kind == kind).map(|e| [e.q, 0.0]).collect();
            if !points.is_empty() {
                chart.points(label, points, MarkerStyle::new(marker, Rgb::BLACK, 6.0));
            }
        }
        chart
    }

    /// Several quantities against time, one line each in the colours of the palette, labelled with their names.
    #[must_use]
    pub fn time_series(title: &str, x_label: &str, y_label: &str, series: &[TimeSeries]) -> Self {
        let mut chart = Self::new(title, x_label, y_label);
        for (k, s) in series.iter().enumerate() {
            chart.line(s.label.clone(), s.points(), LineStyle::solid(palette(k), 1.8));
        }
        chart
    }

    /// Groups of points, one colour and one legend entry each.
    #[must_use]
    pub fn scatter(title: &str, x_label: &str, y_label: &str, groups: &[(&str, Vec<[f64; 2]>)]) -> Self {
        let mut chart = Self::new(title, x_label, y_label);
        for (k, (label, points)) in groups.iter().enumerate() {
            chart.points(*label, points.clone(), MarkerStyle::new(Marker::Dot, palette(k), 3.0));
        }
        chart
    }

    /// Draws the chart into the file at `path`, an SVG or PNG file by its extension, of `size` = (width, height)
    /// pixels.
    ///
    /// # Errors
    /// As [`save_panels`](crate::plot::save_panels).
    pub fn save(&self, path: impl AsRef<Path>, size: (u32, u32)) -> Result<(), PlotError> {
        crate::plot::save_panels(std::slice::from_ref(self), path, size)
    }
}

/// `value` with `digits` significant digits and no trailing zeros, for labels.
fn significant(value: f64, digits: usize) -> String {
    if value == 0.0 || !value.is_finite() {
        return format!("{value}");
    }
    let magnitude = value.abs().log10().floor() as i64;
    let decimals = (digits as i64 - 1 - magnitude).clamp(0, 17) as usize;
    let text = format!("{value:.decimals$}");
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.').to_owned() } else { text }
}

#[cfg(test)]
mod tests {
    use super::significant;

    #[test]
    fn significant_digits_for_labels() {
        assert_eq!(significant(19.62, 4), "19.62");
        assert_eq!(significant(2.0, 4), "2");
        assert_eq!(significant(0.000123456, 3), "0.000123");
        assert_eq!(significant(-123456.0, 3), "-123456");
    }
}
