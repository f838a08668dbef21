//! Drawing charts with plotters: the SVG and bitmap backends, the bundled font, clipping and PNG encoding.
//!
//! A PNG is drawn at twice its size and averaged down 2 × 2, which smooths the edges of lines and arrows that the
//! bitmap backend draws without anti-aliasing. Every size in pixels (fonts, widths, arrows) is multiplied by the
//! same `scale`, so the SVG and the PNG of a chart look alike.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::coord::ranged1d::{Ranged, ValueFormatter};
use plotters::coord::types::RangedCoordf64;
use plotters::element::DashedPathElement;
use plotters::prelude::*;

use crate::analysis::phase::{Polyline, VectorField};
use crate::plot::PlotError;
use crate::plot::chart::{Chart, Layer, LegendPosition};
use crate::plot::style::{LineStyle, Marker, MarkerStyle, Rgb};

/// The factor by which a PNG is drawn larger and then averaged down.
const SUPERSAMPLING: u32 = 2;

/// The number of segments of the pieces a polyline is drawn in (see [`draw_lines`]).
const CHUNK: usize = 32;

/// The largest width or height of a picture, in pixels: a PNG of that size is drawn in a buffer of
/// 3·(2·4096)² bytes, about 200 MB.
pub(crate) const MAX_SIDE: u32 = 4096;

/// DejaVu Sans (Bitstream Vera license, see `assets/DejaVuSans-LICENSE.txt`), registered with plotters' `ab_glyph`
/// text renderer at the first drawing. Bundling it makes the text of a PNG the same on every machine and needs no
/// system font library; in an SVG the text stays text and the viewer's sans-serif font draws it.
static FONT: &[u8] = include_bytes!("../../assets/DejaVuSans.ttf");

/// The font family every text of a chart uses, the name the font is registered under.
const FAMILY: &str = "sans-serif";

/// Registers the bundled font once per process.
fn register_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).is_ok());
    if ok { Ok(()) } else { Err(PlotError::Font) }
}

/// The file formats, chosen by the extension.
enum Format {
    /// Scalable vector graphics, `.svg`.
    Svg,
    /// Portable network graphics, `.png`.
    Png,
}

/// The format of the file at `path`, from its extension (in any case).
fn format_of(path: &Path) -> Result<Format, PlotError> {
    match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
        Some("svg") => Ok(Format::Svg),
        Some("png") => Ok(Format::Png),
        _ => Err(PlotError::UnsupportedFormat { path: path.to_owned() }),
    }
}

/// A plotters error as a [`PlotError`].
fn drawing(error: impl std::fmt::Display) -> PlotError {
    PlotError::Drawing { message: error.to_string() }
}

/// Draws `charts` into the file at `path`, in a grid of `columns` columns (by default those of
/// [`near_square_columns`]), row by row from the upper left.
pub(crate) fn save(
    charts: &[Chart],
    path: &Path,
    (width, height): (u32, u32),
    columns: Option<usize>,
) -> Result<(), PlotError> {
    let format = format_of(path)?;
    if charts.is_empty() {
        return Err(PlotError::NoCharts);
    }
    if width == 0 || height == 0 || width > MAX_SIDE || height > MAX_SIDE {
        return Err(PlotError::InvalidSize { width, height });
    }
    let columns = match columns {
        Some(0) => return Err(PlotError::NoColumns),
        Some(columns) => columns,
        None => near_square_columns(charts.len(), (width, height)),
    };
    let grid = (charts.len().div_ceil(columns), columns);
    // Ranges are resolved before any drawing so that a bad range leaves no half-written file.
    let resolved = charts.iter().map(|c| resolve_ranges(c).map(|r| (c, r))).collect::<Result<Vec<_>, _>>()?;
    register_font()?;
    let io = |source| PlotError::Io { path: path.to_owned(), source };
    match format {
        Format::Svg => {
            let mut text = String::new();
            {
                let root = SVGBackend::with_string(&mut text, (width, height)).into_drawing_area();
                draw_figure(&root, &resolved, grid, 1.0)?;
                root.present().map_err(drawing)?;
            }
            std::fs::write(path, text).map_err(io)
        }
        Format::Png => {
            let (w, h) = (width * SUPERSAMPLING, height * SUPERSAMPLING);
            let mut pixels = vec![255u8; 3 * w as usize * h as usize];
            {
                let root = BitMapBackend::with_buffer(&mut pixels, (w, h)).into_drawing_area();
                draw_figure(&root, &resolved, grid, f64::from(SUPERSAMPLING))?;
                root.present().map_err(drawing)?;
            }
            let small = downsample(&pixels, w as usize, h as usize, SUPERSAMPLING as usize);
            write_png(path, (width, height), &small)
        }
    }
}

/// The x and y ranges of a chart: the given ones, checked, or those spanning its data.
type Ranges = ((f64, f64), (f64, f64));

/// The number of columns of a grid of `n` panels in a figure of `size` pixels that gives its panels the largest
/// inscribed square, min(panel width, panel height), with ⌈n/columns⌉ rows; the fewest columns on a tie.
///
/// A wide figure of a few panels is one row, a square figure of four is 2 × 2, a tall one is one column.
pub(crate) fn near_square_columns(n: usize, (width, height): (u32, u32)) -> usize {
    let side = |columns: usize| {
        let rows = n.div_ceil(columns);
        (f64::from(width) / columns as f64).min(f64::from(height) / rows as f64)
    };
    // `max_by` keeps the last of equal elements: reversed, that is the fewest columns.
    (1..=n.max(1)).rev().max_by(|&a, &b| side(a).total_cmp(&side(b))).unwrap_or(1)
}

/// Fills the background and draws each chart in its panel of a grid of (rows, columns), row by row.
fn draw_figure<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    charts: &[(&Chart, Ranges)],
    grid: (usize, usize),
    scale: f64,
) -> Result<(), PlotError> {
    root.fill(&WHITE).map_err(drawing)?;
    let panels = root.split_evenly(grid);
    for (area, (chart, ranges)) in panels.iter().zip(charts) {
        draw_chart(area, chart, *ranges, scale)?;
    }
    Ok(())
}

/// The margin around a chart in its panel, in pixels at scale 1.
const MARGIN: f64 = 16.0;
/// The height of the area below the plot for the x tick labels and description.
const X_LABEL_AREA: f64 = 52.0;
/// The width of the area left of the plot for the y tick labels and description.
const Y_LABEL_AREA: f64 = 72.0;
/// The font size of a chart's title.
const TITLE_SIZE: f64 = 21.0;

/// The size in pixels of the plotting area of a chart with `title` in a panel of `panel` pixels at scale `s`: the
/// panel less the margins, the title and the label areas, as plotters' `ChartBuilder` lays them out (a title takes
/// its text height plus twice min(height/2, 5) pixels of padding).
pub(crate) fn plotting_size((width, height): (u32, u32), title: &str, s: f64) -> Result<(u32, u32), PlotError> {
    let margin = 2 * px(MARGIN, s);
    let title_height = if title.is_empty() {
        0
    } else {
        register_font()?;
        let font: FontDesc<'_> = (FAMILY, f64::from(px(TITLE_SIZE, s))).into_font();
        let (_, text) = font.box_size(title).map_err(drawing)?;
        let text = i32::try_from(text).unwrap_or(i32::MAX);
        text + 2 * (text / 2).min(5)
    };
    let w = i64::from(width) - i64::from(margin) - i64::from(px(Y_LABEL_AREA, s));
    let h = i64::from(height) - i64::from(margin) - i64::from(title_height) - i64::from(px(X_LABEL_AREA, s));
    let side = |v: i64| u32::try_from(v.max(0)).unwrap_or(0);
    Ok((side(w), side(h)))
}

/// `ranges` widened about their centres so that a data unit takes as many pixels on both axes of a plotting area
/// of `size` pixels: the axis with fewer units per pixel is stretched to the other's, so the requested window
/// stays visible. A degenerate area keeps the ranges.
pub(crate) fn equal_aspect(((x0, x1), (y0, y1)): Ranges, (width, height): (u32, u32)) -> Ranges {
    if width == 0 || height == 0 {
        return ((x0, x1), (y0, y1));
    }
    let (w, h) = (f64::from(width), f64::from(height));
    let (ux, uy) = ((x1 - x0) / w, (y1 - y0) / h);
    let around = |lo: f64, hi: f64, half: f64| (0.5 * (lo + hi) - half, 0.5 * (lo + hi) + half);
    if ux < uy { (around(x0, x1, 0.5 * uy * w), (y0, y1)) } else { ((x0, x1), around(y0, y1, 0.5 * ux * h)) }
}

/// A length in pixels at the drawing's scale.
fn px(value: f64, scale: f64) -> i32 {
    (value * scale).round() as i32
}

/// Builds the coordinates of one chart, linear or logarithmic in y, and draws it.
fn draw_chart<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    chart: &Chart,
    ranges: Ranges,
    s: f64,
) -> Result<(), PlotError> {
    let ranges = if chart.equal_aspect && !chart.log_y {
        equal_aspect(ranges, plotting_size(area.dim_in_pixel(), &chart.title, s)?)
    } else {
        ranges
    };
    let ((x0, x1), (y0, y1)) = ranges;
    let mut builder = ChartBuilder::on(area);
    builder.margin(px(MARGIN, s)).x_label_area_size(px(X_LABEL_AREA, s)).y_label_area_size(px(Y_LABEL_AREA, s));
    if !chart.title.is_empty() {
        builder.caption(&chart.title, (FAMILY, px(TITLE_SIZE, s)));
    }
    if chart.log_y {
        let mut ctx = builder.build_cartesian_2d(x0..x1, (y0..y1).log_scale()).map_err(drawing)?;
        draw_layers(&mut ctx, chart, ranges, s)
    } else {
        let mut ctx = builder.build_cartesian_2d(x0..x1, y0..y1).map_err(drawing)?;
        draw_layers(&mut ctx, chart, ranges, s)
    }
}

/// Draws the mesh, the layers and the legend of a chart whose coordinates are built.
fn draw_layers<'a, DB, Y>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    chart: &Chart,
    ranges: Ranges,
    s: f64,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let ((x0, x1), (y0, y1)) = ranges;
    let x_format = |v: &f64| tick_label(*v, x1 - x0);
    let y_format = |v: &f64| if chart.log_y { power_label(*v) } else { tick_label(*v, y1 - y0) };
    ctx.configure_mesh()
        .x_desc(chart.x_label.as_str())
        .y_desc(chart.y_label.as_str())
        .axis_desc_style((FAMILY, px(17.0, s)))
        .label_style((FAMILY, px(14.0, s)))
        .x_label_formatter(&x_format)
        .y_label_formatter(&y_format)
        .x_labels(9)
        .y_labels(9)
        .bold_line_style(BLACK.mix(0.08).stroke_width(px(1.0, s).max(1) as u32))
        .light_line_style(TRANSPARENT)
        .axis_style(BLACK.mix(0.7).stroke_width(px(1.0, s).max(1) as u32))
        .set_all_tick_mark_size(px(5.0, s))
        .draw()
        .map_err(drawing)?;

    let mut labelled = false;
    for layer in &chart.layers {
        match layer {
            Layer::Field { field, colour } if !chart.log_y => draw_field(ctx, field, *colour, ranges, s)?,
            Layer::Field { .. } => {}
            Layer::Lines { label, lines, style } => {
                labelled |= !label.is_empty();
                draw_lines(ctx, label, lines, style, chart.log_y, ranges, s)?;
            }
            Layer::Points { label, points, style } => {
                labelled |= !label.is_empty();
                draw_points(ctx, label, points, style, chart.log_y, ranges, s)?;
            }
        }
    }

    let position = match chart.legend {
        LegendPosition::UpperRight => SeriesLabelPosition::UpperRight,
        LegendPosition::UpperLeft => SeriesLabelPosition::UpperLeft,
        LegendPosition::LowerRight => SeriesLabelPosition::LowerRight,
        LegendPosition::LowerLeft => SeriesLabelPosition::LowerLeft,
        LegendPosition::Hidden => return Ok(()),
    };
    if labelled {
        ctx.configure_series_labels()
            .position(position)
            .margin(px(10.0, s))
            .legend_area_size(px(30.0, s))
            .label_font((FAMILY, px(14.0, s)))
            .background_style(WHITE.mix(0.88))
            .border_style(BLACK.mix(0.35).stroke_width(px(1.0, s).max(1) as u32))
            .draw()
            .map_err(drawing)?;
    }
    Ok(())
}

/// The plotters colour of an [`Rgb`].
fn colour(c: Rgb) -> RGBColor {
    RGBColor(c.0, c.1, c.2)
}

/// The plotters stroke of a [`LineStyle`] at scale `s`.
fn stroke(style: &LineStyle, s: f64) -> ShapeStyle {
    colour(style.colour).stroke_width((style.width * s).round().max(1.0) as u32)
}

/// Arrows of one length along the phase velocity as drawn: the velocity is mapped to pixels with the axes' scales,
/// so that arrows are tangent to the trajectories on the picture, then normalised.
fn draw_field<'a, DB, Y>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    field: &VectorField,
    c: Rgb,
    ((x0, x1), (y0, y1)): Ranges,
    s: f64,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let (a, b) = (ctx.backend_coord(&(x0, y0)), ctx.backend_coord(&(x1, y1)));
    let sx = f64::from(b.0 - a.0) / (x1 - x0);
    let sy = f64::from(b.1 - a.1) / (y1 - y0);
    let cell = (field.grid.q_step() * sx.abs()).min(field.grid.qd_step() * sy.abs());
    let length = 0.8 * cell;
    let head = (0.32 * length).max(3.0 * s);
    let style = colour(c).stroke_width((1.0 * s).round().max(1.0) as u32);
    let fill = colour(c).filled();
    // Arrows are centred on their nodes, so those on the window's border would stick out of it.
    let inside = |p: [f64; 2]| x0 < p[0] && p[0] < x1 && y0 < p[1] && p[1] < y1;
    let arrows = field.arrows.iter().filter(|arrow| inside(arrow.at)).filter_map(|arrow| {
        let (dx, dy) = (arrow.velocity[0] * sx, arrow.velocity[1] * sy);
        let norm = dx.hypot(dy);
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        let (ux, uy) = (dx / norm, dy / norm);
        let tip = (0.5 * length * ux, 0.5 * length * uy);
        let tail = (-tip.0, -tip.1);
        // The head's two back corners, ±24° off the shaft.
        let (sin, cos) = 0.42_f64.sin_cos();
        let back = |sign: f64| {
            let (rx, ry) = (ux * cos - sign * uy * sin, sign * ux * sin + uy * cos);
            (tip.0 - head * rx, tip.1 - head * ry)
        };
        let pixel = |(x, y): (f64, f64)| (x.round() as i32, y.round() as i32);
        Some(
            EmptyElement::at((arrow.at[0], arrow.at[1]))
                + PathElement::new(vec![pixel(tail), pixel(tip)], style)
                + Polygon::new(vec![pixel(tip), pixel(back(1.0)), pixel(back(-1.0))], fill),
        )
    });
    ctx.draw_series(arrows).map_err(drawing)?;
    Ok(())
}

/// One layer of polylines, clipped to the plotting area, with its legend entry.
fn draw_lines<'a, DB, Y>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    label: &str,
    lines: &[Polyline],
    style: &LineStyle,
    log_y: bool,
    (xr, yr): Ranges,
    s: f64,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let shape = stroke(style, s);
    let mut pieces: Vec<Vec<(f64, f64)>> = Vec::new();
    let mut joints: Vec<(f64, f64)> = Vec::new();
    for piece in lines.iter().flat_map(|line| clip(line, xr, yr, log_y)) {
        // Consecutive points on one pixel are dropped: the backend's thick-line outline divides by their distance.
        let mut kept: Vec<((f64, f64), (f64, f64))> = Vec::with_capacity(piece.len());
        for p in piece {
            let (x, y) = ctx.backend_coord(&p);
            let pixel = (f64::from(x), f64::from(y));
            if kept.last().is_none_or(|&(_, last)| last != pixel) {
                kept.push((p, pixel));
            }
        }
        if style.dashed {
            // Each dash is a path of its own already.
            pieces.push(kept.into_iter().map(|(p, _)| p).collect());
            continue;
        }
        // The bitmap backend fills a thick line as one polygon: the parts of it that overlap cancel, so a
        // trajectory that retraces itself would be drawn hollow, and the outline's corner at a sharp turn shoots
        // far out of the line. So the line is drawn in chunks of at most `CHUNK` segments, cut at every turn
        // sharper than 60°, where a disc of the line's width rounds the joint.
        let mut start = 0;
        for i in 1..kept.len() {
            let sharp = i + 1 < kept.len() && {
                let (a, b, c) = (kept[i - 1].1, kept[i].1, kept[i + 1].1);
                let (u, v) = ((b.0 - a.0, b.1 - a.1), (c.0 - b.0, c.1 - b.1));
                u.0 * v.0 + u.1 * v.1 < 0.5 * u.0.hypot(u.1) * v.0.hypot(v.1)
            };
            if sharp || i - start == CHUNK || i + 1 == kept.len() {
                pieces.push(kept[start..=i].iter().map(|&(p, _)| p).collect());
                if sharp {
                    joints.push(kept[i].0);
                }
                start = i;
            }
        }
    }
    let (dash, gap) = (px(7.0, s), px(5.0, s));
    let key = px(24.0, s);
    if style.dashed {
        let anno = ctx
            .draw_series(pieces.into_iter().map(|p| DashedPathElement::new(p, dash, gap, shape)))
            .map_err(drawing)?;
        if !label.is_empty() {
            anno.label(label)
                .legend(move |(x, y)| DashedPathElement::new(vec![(x, y), (x + key, y)], dash, gap, shape));
        }
    } else {
        let radius = (shape.stroke_width / 2) as i32;
        if radius >= 1 {
            let fill = shape.color.filled();
            ctx.draw_series(joints.into_iter().map(|p| Circle::new(p, radius, fill))).map_err(drawing)?;
        }
        let anno = ctx.draw_series(pieces.into_iter().map(|p| PathElement::new(p, shape))).map_err(drawing)?;
        if !label.is_empty() {
            anno.label(label).legend(move |(x, y)| PathElement::new(vec![(x, y), (x + key, y)], shape));
        }
    }
    Ok(())
}

/// One layer of points inside the plotting area, with its legend entry.
fn draw_points<'a, DB, Y>(
    ctx: &mut ChartContext<'a, DB, Cartesian2d<RangedCoordf64, Y>>,
    label: &str,
    points: &[[f64; 2]],
    style: &MarkerStyle,
    log_y: bool,
    ((x0, x1), (y0, y1)): Ranges,
    s: f64,
) -> Result<(), PlotError>
where
    DB: DrawingBackend + 'a,
    Y: Ranged<ValueType = f64> + ValueFormatter<f64>,
{
    let visible: Vec<(f64, f64)> = points
        .iter()
        .filter(|p| (x0..=x1).contains(&p[0]) && (y0..=y1).contains(&p[1]) && (!log_y || p[1] > 0.0))
        .map(|p| (p[0], p[1]))
        .collect();
    let r = px(style.size, s).max(1);
    let c = colour(style.colour);
    let line = c.stroke_width(px(1.6, s).max(1) as u32);
    let key = px(12.0, s);
    // The legend closures draw the marker at (x + key, y), the middle of the legend's key area.
    match style.marker {
        Marker::Dot => {
            let anno = ctx.draw_series(visible.iter().map(|&p| Circle::new(p, r, c.filled()))).map_err(drawing)?;
            if !label.is_empty() {
                anno.label(label).legend(move |(x, y)| Circle::new((x + key, y), r, c.filled()));
            }
        }
        Marker::Ring => {
            let ring =
                move |p| EmptyElement::at(p) + Circle::new((0, 0), r, WHITE.filled()) + Circle::new((0, 0), r, line);
            let anno = ctx.draw_series(visible.iter().map(|&p| ring(p))).map_err(drawing)?;
            if !label.is_empty() {
                anno.label(label).legend(move |(x, y)| {
                    EmptyElement::at((x + key, y))
                        + Circle::new((0, 0), r, WHITE.filled())
                        + Circle::new((0, 0), r, line)
                });
            }
        }
        Marker::Cross => {
            let anno = ctx.draw_series(visible.iter().map(|&p| Cross::new(p, r, line))).map_err(drawing)?;
            if !label.is_empty() {
                anno.label(label).legend(move |(x, y)| Cross::new((x + key, y), r, line));
            }
        }
        Marker::Square => {
            let square = move |p| EmptyElement::at(p) + Rectangle::new([(-r, -r), (r, r)], c.filled());
            let anno = ctx.draw_series(visible.iter().map(|&p| square(p))).map_err(drawing)?;
            if !label.is_empty() {
                anno.label(label)
                    .legend(move |(x, y)| Rectangle::new([(x + key - r, y - r), (x + key + r, y + r)], c.filled()));
            }
        }
    }
    Ok(())
}

/// The ranges of a chart: the given ones (checked), or the span of its data.
pub(crate) fn resolve_ranges(chart: &Chart) -> Result<Ranges, PlotError> {
    let check = |axis: &'static str, (lo, hi): (f64, f64), log: bool| {
        if lo.is_finite() && hi.is_finite() && lo < hi && (!log || lo > 0.0) {
            Ok((lo, hi))
        } else {
            Err(PlotError::InvalidRange { axis, range: (lo, hi) })
        }
    };
    let (mut xs, mut ys) = (Vec::new(), Vec::new());
    let mut add = |p: [f64; 2]| {
        if p[0].is_finite() && p[1].is_finite() && (!chart.log_y || p[1] > 0.0) {
            xs.push(p[0]);
            ys.push(p[1]);
        }
    };
    for layer in &chart.layers {
        match layer {
            Layer::Field { field, .. } if !chart.log_y => {
                add([field.grid.q_range.0, field.grid.qd_range.0]);
                add([field.grid.q_range.1, field.grid.qd_range.1]);
            }
            Layer::Field { .. } => {}
            Layer::Lines { lines, .. } => lines.iter().flat_map(|l| &l.points).copied().for_each(&mut add),
            Layer::Points { points, .. } => points.iter().copied().for_each(&mut add),
        }
    }
    let span = |values: &[f64]| {
        let lo = values.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = values.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        (lo, hi)
    };
    // Time series fill the width; markers on the border would be cut in half, so charts with points get a margin.
    let x_margin = if chart.layers.iter().any(|l| matches!(l, Layer::Points { .. })) { 0.03 } else { 0.0 };
    let x = match chart.x_range {
        Some(range) => check("x", range, false)?,
        None => widen(span(&xs), x_margin),
    };
    let y = match chart.y_range {
        Some(range) => check("y", range, chart.log_y)?,
        None if chart.log_y => {
            let (lo, hi) = span(&ys);
            if lo.is_finite() {
                (
                    10f64.powf(lo.log10().floor()),
                    10f64.powf(hi.log10().ceil()).max(10f64.powf(lo.log10().floor() + 1.0)),
                )
            } else {
                (1.0, 10.0)
            }
        }
        None => widen(span(&ys), 0.05),
    };
    Ok((x, y))
}

/// A data span with a relative margin on each side; an empty span becomes (0, 1) and a single value
/// v becomes v ± max(|v|/10, 1).
fn widen((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo <= f64::EPSILON * lo.abs().max(hi.abs()).max(1.0) {
        let half = (0.1 * lo.abs()).max(1.0);
        return (lo - half, hi + half);
    }
    let pad = margin * (hi - lo);
    (lo - pad, hi + pad)
}

/// The pieces of `line` inside the rectangle, in plot coordinates (log₁₀ y on a log axis, back to y on output).
fn clip(line: &Polyline, xr: (f64, f64), yr: (f64, f64), log_y: bool) -> Vec<Vec<(f64, f64)>> {
    let to_axis = |y: f64| {
        if !log_y {
            y
        } else if y > 0.0 {
            y.log10()
        } else {
            f64::NAN
        }
    };
    let from_axis = |y: f64| if log_y { 10f64.powf(y) } else { y };
    let yr = (to_axis(yr.0), to_axis(yr.1));
    let mut points: Vec<[f64; 2]> = line.points.iter().map(|p| [p[0], to_axis(p[1])]).collect();
    if line.closed && points.len() > 2 {
        points.push(points[0]);
    }
    let mut pieces = Vec::new();
    let mut current: Vec<(f64, f64)> = Vec::new();
    let mut flush = |current: &mut Vec<(f64, f64)>| {
        if current.len() >= 2 {
            pieces.push(std::mem::take(current));
        } else {
            current.clear();
        }
    };
    for w in points.windows(2) {
        let (p, q) = (w[0], w[1]);
        let Some((t0, t1)) = clip_segment(p, q, xr, yr) else {
            flush(&mut current);
            continue;
        };
        let at = |t: f64| (p[0] + t * (q[0] - p[0]), from_axis(p[1] + t * (q[1] - p[1])));
        if t0 > 0.0 || current.is_empty() {
            flush(&mut current);
            current.push(at(t0));
        }
        current.push(at(t1));
        if t1 < 1.0 {
            flush(&mut current);
        }
    }
    flush(&mut current);
    pieces
}

/// Liang–Barsky: the parameter interval [t0, t1] ⊂ [0, 1] of the segment p + t (q − p) inside the rectangle, or
/// `None` when the segment misses it or has a non-finite end.
fn clip_segment(p: [f64; 2], q: [f64; 2], xr: (f64, f64), yr: (f64, f64)) -> Option<(f64, f64)> {
    if !(p.iter().chain(&q).all(|v| v.is_finite())) {
        return None;
    }
    let (dx, dy) = (q[0] - p[0], q[1] - p[1]);
    let (mut t0, mut t1) = (0.0_f64, 1.0_f64);
    for (pk, qk) in [(-dx, p[0] - xr.0), (dx, xr.1 - p[0]), (-dy, p[1] - yr.0), (dy, yr.1 - p[1])] {
        if pk == 0.0 {
            if qk < 0.0 {
                return None;
            }
        } else {
            let r = qk / pk;
            if pk < 0.0 {
                t0 = t0.max(r);
            } else {
                t1 = t1.min(r);
            }
            if t0 > t1 {
                return None;
            }
        }
    }
    Some((t0, t1))
}

/// A tick label: zero for rounding noise next to the axis span; scientific notation with up to four significant
/// digits below 10⁻³ or from 10⁶ on; otherwise at most six significant digits; no trailing zeros, and a true minus.
fn tick_label(value: f64, span: f64) -> String {
    if value.abs() <= 1e-9 * span.abs() || value == 0.0 {
        return "0".to_owned();
    }
    let magnitude = value.abs().log10().floor() as i64;
    let text = if !(-3..6).contains(&magnitude) {
        let text = format!("{value:.3e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        format!("{}e{exponent}", trim_zeros(mantissa))
    } else {
        let decimals = (5 - magnitude).clamp(0, 12) as usize;
        trim_zeros(&format!("{value:.decimals$}")).to_owned()
    };
    text.replace('-', "\u{2212}")
}

/// A decimal number without the trailing zeros of its fraction (and without a trailing point).
fn trim_zeros(text: &str) -> &str {
    if text.contains('.') { text.trim_end_matches('0').trim_end_matches('.') } else { text }
}

/// A tick label of a log axis: 10 with a superscript exponent for powers of ten, scientific notation otherwise.
fn power_label(value: f64) -> String {
    let exponent = value.log10().round();
    if value > 0.0 && (value / 10f64.powf(exponent) - 1.0).abs() < 1e-9 {
        const DIGITS: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let mut text = String::from("10");
        if exponent < 0.0 {
            text.push('⁻');
        }
        for digit in format!("{}", exponent.abs() as i64).bytes() {
            text.push(DIGITS[usize::from(digit - b'0')]);
        }
        text
    } else {
        format!("{value:e}")
    }
}

/// Averages `factor` × `factor` blocks of an RGB buffer of `width` × `height` pixels.
fn downsample(pixels: &[u8], width: usize, height: usize, factor: usize) -> Vec<u8> {
    let (w, h) = (width / factor, height / factor);
    let mut out = vec![0u8; 3 * w * h];
    let area = (factor * factor) as u32;
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..factor {
                    let row = (y * factor + dy) * width;
                    for dx in 0..factor {
                        sum += u32::from(pixels[3 * (row + x * factor + dx) + c]);
                    }
                }
                out[3 * (y * w + x) + c] = ((sum + area / 2) / area) as u8;
            }
        }
    }
    out
}

/// Encodes an 8-bit RGB buffer as a PNG file.
fn write_png(path: &Path, (width, height): (u32, u32), rgb: &[u8]) -> Result<(), PlotError> {
    let encoding =
        |error: png::EncodingError| PlotError::Encoding { path: path.to_owned(), message: error.to_string() };
    let file = File::create(path).map_err(|source| PlotError::Io { path: path.to_owned(), source })?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(encoding)?;
    writer.write_image_data(rgb).map_err(encoding)?;
    writer.finish().map_err(encoding)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn open(points: &[[f64; 2]]) -> Polyline {
        Polyline { points: points.to_vec(), closed: false }
    }

    #[test]
    fn a_line_crossing_the_window_is_cut_at_its_border() {
        let pieces = clip(&open(&[[-1.0, 0.5], [2.0, 0.5]]), (0.0, 1.0), (0.0, 1.0), false);
        assert_eq!(pieces, vec![vec![(0.0, 0.5), (1.0, 0.5)]]);
    }

    #[test]
    fn a_line_leaving_and_coming_back_is_two_pieces() {
        let line = open(&[[0.2, 0.5], [0.5, 2.0], [0.8, 0.5]]);
        let pieces = clip(&line, (0.0, 1.0), (0.0, 1.0), false);
        assert_eq!(pieces.len(), 2);
        assert!(pieces.iter().flatten().all(|&(x, y)| (0.0..=1.0).contains(&x) && (0.0..=1.0).contains(&y)));
    }

    #[test]
    fn non_positive_values_break_a_log_line() {
        let line = open(&[[0.0, 1.0], [1.0, 10.0], [2.0, 0.0], [3.0, 10.0], [4.0, 100.0]]);
        let pieces = clip(&line, (0.0, 4.0), (0.5, 1000.0), true);
        assert_eq!(pieces.len(), 2);
        assert!((pieces[1][1].1 - 100.0).abs() < 1e-9);
    }

    #[test]
    fn labels() {
        assert_eq!(tick_label(-2.5, 10.0), "\u{2212}2.5");
        assert_eq!(tick_label(1e-17, 1.0), "0");
        assert_eq!(tick_label(0.30000000000000004, 1.0), "0.3");
        assert_eq!(tick_label(-1.5e-10, 1e-9), "\u{2212}1.5e\u{2212}10");
        assert_eq!(tick_label(2.0e7, 1e8), "2e7");
        assert_eq!(power_label(1e-9), "10⁻⁹");
        assert_eq!(power_label(100.0), "10²");
        assert_eq!(power_label(2e-3), "2e-3");
    }

    #[test]
    fn the_predicted_plotting_area_is_the_one_plotters_builds() {
        for (panel, title, s) in [((600, 640), "Captured within 25, γ = 0.6", 1.0), ((1200, 1280), "A title", 2.0)]
            .into_iter()
            .chain([((333, 250), "", 1.0), ((500, 400), "Åg", 2.0)])
        {
            let mut text = String::new();
            let built = {
                let root = SVGBackend::with_string(&mut text, panel).into_drawing_area();
                let mut builder = ChartBuilder::on(&root);
                builder
                    .margin(px(MARGIN, s))
                    .x_label_area_size(px(X_LABEL_AREA, s))
                    .y_label_area_size(px(Y_LABEL_AREA, s));
                register_font().unwrap();
                if !title.is_empty() {
                    builder.caption(title, (FAMILY, px(TITLE_SIZE, s)));
                }
                let ctx = builder.build_cartesian_2d(0.0..1.0, 0.0..1.0).unwrap();
                ctx.plotting_area().dim_in_pixel()
            };
            assert_eq!(plotting_size(panel, title, s).unwrap(), built, "{panel:?} {title:?} at scale {s}");
        }
    }

    #[test]
    fn equal_aspect_widens_the_axis_with_fewer_units_per_pixel() {
        assert_eq!(equal_aspect(((0.0, 2.0), (-1.0, 1.0)), (400, 100)), ((-3.0, 5.0), (-1.0, 1.0)));
        assert_eq!(equal_aspect(((0.0, 2.0), (-1.0, 1.0)), (100, 100)), ((0.0, 2.0), (-1.0, 1.0)));
        assert_eq!(equal_aspect(((0.0, 1.0), (0.0, 4.0)), (200, 100)), ((-3.5, 4.5), (0.0, 4.0)));
        assert_eq!(equal_aspect(((0.0, 4.0), (0.0, 1.0)), (100, 100)), ((0.0, 4.0), (-1.5, 2.5)));
        assert_eq!(equal_aspect(((0.0, 1.0), (0.0, 1.0)), (0, 100)), ((0.0, 1.0), (0.0, 1.0)));
    }

    #[test]
    fn the_grid_is_the_one_of_nearest_square_panels() {
        assert_eq!(near_square_columns(1, (640, 480)), 1);
        assert_eq!(near_square_columns(3, (1800, 640)), 3);
        assert_eq!(near_square_columns(4, (1000, 800)), 2);
        assert_eq!(near_square_columns(4, (2000, 500)), 4);
        assert_eq!(near_square_columns(3, (400, 1200)), 1);
        assert_eq!(near_square_columns(6, (1200, 800)), 3);
        assert_eq!(near_square_columns(5, (1000, 1000)), 2);
    }

    #[test]
    fn downsampling_averages_blocks() {
        let pixels = [0, 0, 0, 255, 255, 255, 255, 255, 255, 0, 0, 0];
        assert_eq!(downsample(&pixels, 2, 2, 2), vec![128, 128, 128]);
    }
}
