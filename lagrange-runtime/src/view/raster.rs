//! The software rasteriser: a scene's frame drawn into an RGB image without a browser, written as PNG, and a span of
//! frames as an animated PNG (APNG), both with the `png` crate.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use super::ViewError;
use super::camera::Camera;
use super::draw::{BACKGROUND, Paint, draw_list};
use super::scene::{Rgb, Scene};

/// The largest side of a picture, in pixels.
pub const MAX_SIDE: u32 = 8192;

/// How a still or an animation is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RenderOptions {
    /// The picture's width in pixels.
    pub width: u32,
    /// The picture's height in pixels.
    pub height: u32,
    /// The camera; `None` fits one to the scene ([`Camera::fit`]).
    pub camera: Option<Camera>,
    /// Samples per pixel along each side (1 for none, 2 draws at twice the size and averages 2 × 2 blocks), which
    /// smooths the edges.
    pub supersampling: u32,
}

impl Default for RenderOptions {
    /// 800 × 600 pixels, a fitted camera, 2 × 2 samples per pixel.
    fn default() -> Self {
        RenderOptions { width: 800, height: 600, camera: None, supersampling: 2 }
    }
}

/// An RGB picture, 8 bits per channel, row by row from the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Three bytes per pixel, rows from the top, pixels from the left.
    pub rgb: Vec<u8>,
}

impl Image {
    fn new(width: u32, height: u32, fill: Rgb) -> Image {
        let rgb = [fill.0, fill.1, fill.2].repeat(width as usize * height as usize);
        Image { width, height, rgb }
    }

    /// The colour of the pixel in column `x` and row `y`; `None` outside the picture.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = 3 * (y as usize * self.width as usize + x as usize);
        Some(Rgb(self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]))
    }

    fn set(&mut self, x: usize, y: usize, c: Rgb) {
        let i = 3 * (y * self.width as usize + x);
        self.rgb[i..i + 3].copy_from_slice(&[c.0, c.1, c.2]);
    }

    /// Writes the picture as a PNG file.
    ///
    /// # Errors
    /// [`ViewError::Io`] when the file cannot be created, [`ViewError::Encoding`] when the encoder fails.
    pub fn write_png(&self, path: impl AsRef<Path>) -> Result<(), ViewError> {
        let path = path.as_ref();
        let mut writer = encoder(path, self.width, self.height, None)?;
        let encoding = encoding_error(path);
        writer.write_image_data(&self.rgb).map_err(encoding)?;
        writer.finish().map_err(encoding_error(path))
    }

    /// Reads a PNG file (8 or 16 bits, grey, RGB or with alpha, paletted), keeping the colour and dropping any
    /// alpha; for an animated PNG, its first frame.
    ///
    /// # Errors
    /// [`ViewError::Read`] when the file cannot be opened or decoded.
    pub fn read_png(path: impl AsRef<Path>) -> Result<Image, ViewError> {
        let path = path.as_ref();
        let read = |message: String| ViewError::Read { path: path.to_owned(), message };
        let file = File::open(path).map_err(|e| read(e.to_string()))?;
        let mut decoder = png::Decoder::new(std::io::BufReader::new(file));
        decoder.set_transformations(png::Transformations::normalize_to_color8());
        let mut reader = decoder.read_info().map_err(|e| read(e.to_string()))?;
        let size = reader.output_buffer_size().ok_or_else(|| read("the picture is too large".to_owned()))?;
        let mut buffer = vec![0; size];
        let info = reader.next_frame(&mut buffer).map_err(|e| read(e.to_string()))?;
        let channels = info.color_type.samples();
        let (width, height) = (info.width, info.height);
        let mut rgb = Vec::with_capacity(3 * width as usize * height as usize);
        for y in 0..height as usize {
            let row = &buffer[y * info.line_size..];
            for x in 0..width as usize {
                let p = &row[x * channels..(x + 1) * channels];
                match channels {
                    1 | 2 => rgb.extend_from_slice(&[p[0], p[0], p[0]]),
                    _ => rgb.extend_from_slice(&p[..3]),
                }
            }
        }
        Ok(Image { width, height, rgb })
    }

    /// The rectangle of `width` × `height` pixels from column `x` and row `y`, clipped to the picture.
    #[must_use]
    pub fn crop(&self, x: u32, y: u32, width: u32, height: u32) -> Image {
        let (x1, y1) = ((x.saturating_add(width)).min(self.width), (y.saturating_add(height)).min(self.height));
        let (x0, y0) = (x.min(x1), y.min(y1));
        let mut rgb = Vec::with_capacity(3 * (x1 - x0) as usize * (y1 - y0) as usize);
        for row in y0..y1 {
            let start = 3 * (row as usize * self.width as usize + x0 as usize);
            rgb.extend_from_slice(&self.rgb[start..start + 3 * (x1 - x0) as usize]);
        }
        Image { width: x1 - x0, height: y1 - y0, rgb }
    }

    /// The mean absolute difference of the channels of two pictures of the same size, from 0 (equal) to 255;
    /// `None` when the sizes differ.
    #[must_use]
    pub fn mean_absolute_difference(&self, other: &Image) -> Option<f64> {
        if (self.width, self.height) != (other.width, other.height) {
            return None;
        }
        let sum: u64 = self.rgb.iter().zip(&other.rgb).map(|(&a, &b)| u64::from(a.abs_diff(b))).sum();
        Some(sum as f64 / self.rgb.len().max(1) as f64)
    }

    /// The average of `factor` × `factor` blocks.
    fn downsample(&self, factor: u32) -> Image {
        let (w, h, f) = (self.width / factor, self.height / factor, factor as usize);
        let mut out = Image::new(w, h, BACKGROUND);
        for y in 0..h as usize {
            for x in 0..w as usize {
                let mut sum = [0u32; 3];
                for dy in 0..f {
                    for dx in 0..f {
                        let i = 3 * ((y * f + dy) * self.width as usize + x * f + dx);
                        for c in 0..3 {
                            sum[c] += u32::from(self.rgb[i + c]);
                        }
                    }
                }
                let n = (f * f) as u32;
                let avg = |s: u32| ((s + n / 2) / n) as u8;
                out.set(x, y, Rgb(avg(sum[0]), avg(sum[1]), avg(sum[2])));
            }
        }
        out
    }
}

fn encoding_error(path: &Path) -> impl Fn(png::EncodingError) -> ViewError + '_ {
    move |error| ViewError::Encoding { path: path.to_owned(), message: error.to_string() }
}

/// A PNG writer for an RGB picture, animated when `frames` is given (frame count, delay numerator and denominator).
fn encoder(
    path: &Path,
    width: u32,
    height: u32,
    frames: Option<(u32, u16, u16)>,
) -> Result<png::Writer<BufWriter<File>>, ViewError> {
    let file = File::create(path).map_err(|source| ViewError::Io { path: path.to_owned(), source })?;
    let mut encoder = png::Encoder::new(BufWriter::new(file), width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    let encoding = encoding_error(path);
    if let Some((count, numerator, denominator)) = frames {
        encoder.set_animated(count, 0).map_err(&encoding)?;
        encoder.set_frame_delay(numerator, denominator).map_err(&encoding)?;
    }
    encoder.write_header().map_err(encoding)
}

fn check_options(options: &RenderOptions) -> Result<(), ViewError> {
    let side = |s: u32| (1..=MAX_SIDE).contains(&s);
    let ss = options.supersampling;
    if !side(options.width)
        || !side(options.height)
        || !(1..=4).contains(&ss)
        || !side(options.width * ss)
        || !side(options.height * ss)
    {
        return Err(ViewError::ImageSize { width: options.width, height: options.height, supersampling: ss });
    }
    Ok(())
}

/// Draws the frame shown at time `t` (the last at or before it).
///
/// # Errors
/// Whatever [`Scene::validate`] finds, and [`ViewError::ImageSize`] for a side of 0 or above [`MAX_SIDE`] or a
/// supersampling outside 1 to 4.
pub fn render(scene: &Scene, t: f64, options: &RenderOptions) -> Result<Image, ViewError> {
    scene.validate()?;
    check_options(options)?;
    Ok(render_frame(scene, scene.frame_at(t), options))
}

/// Draws frame `frame` of a validated scene.
fn render_frame(scene: &Scene, frame: usize, options: &RenderOptions) -> Image {
    let (w, h) = (f64::from(options.width), f64::from(options.height));
    let camera = options.camera.unwrap_or_else(|| Camera::fit(scene, w, h));
    let ss = options.supersampling;
    let mut image = Image::new(options.width * ss, options.height * ss, BACKGROUND);
    let f = f64::from(ss);
    // Drawing at ss times the size: every pixel coordinate and width scales with it.
    let scale = |p: &[f64; 2]| [p[0] * f, p[1] * f];
    for primitive in draw_list(scene, frame, &camera, w, h) {
        match primitive.paint {
            Paint::Polygon { points, fill, outline } => {
                let points: Vec<_> = points.iter().map(scale).collect();
                fill_polygon(&mut image, &points, fill);
                if let Some(c) = outline {
                    let mut closed = points.clone();
                    closed.push(points[0]);
                    stroke(&mut image, &closed, f, c);
                }
            }
            Paint::Stroke { points, width, colour } => {
                let points: Vec<_> = points.iter().map(scale).collect();
                stroke(&mut image, &points, width * f, colour);
            }
            Paint::Disc { centre, radius, fill, outline } => {
                let c = scale(&centre);
                match outline {
                    Some(o) => {
                        fill_disc(&mut image, c, radius * f, o);
                        fill_disc(&mut image, c, (radius - 1.0) * f, fill);
                    }
                    None => fill_disc(&mut image, c, radius * f, fill),
                }
            }
        }
    }
    if ss > 1 { image.downsample(ss) } else { image }
}

/// Writes the frame shown at time `t` as a PNG file.
///
/// # Errors
/// As [`render`], then [`ViewError::Io`] or [`ViewError::Encoding`]; nothing is written when the scene is invalid.
pub fn write_png(scene: &Scene, t: f64, path: impl AsRef<Path>, options: &RenderOptions) -> Result<(), ViewError> {
    render(scene, t, options)?.write_png(path)
}

/// Writes the whole scene as an animated PNG at `fps` frames per second of scene time, played once in real time
/// (each picture shows the frame at or before its time, as the page does).
///
/// # Errors
/// As [`render`]; [`ViewError::InvalidFrameRate`] for a rate that is not finite, positive and at most 1000, or
/// one that would make more than 100 000 pictures; then [`ViewError::Io`] or [`ViewError::Encoding`].
pub fn write_apng(scene: &Scene, path: impl AsRef<Path>, fps: f64, options: &RenderOptions) -> Result<(), ViewError> {
    scene.validate()?;
    check_options(options)?;
    let (start, end) = (scene.times[0], scene.times[scene.times.len() - 1]);
    let count = ((end - start) * fps).floor() + 1.0;
    if !(fps.is_finite() && fps > 0.0 && fps <= 1000.0 && count <= 1e5) {
        return Err(ViewError::InvalidFrameRate { fps });
    }
    let count = count as u32;
    let path = path.as_ref();
    // The delay as a fraction of a second: 1000 / (1000 fps) rounded to whole milliseconds.
    let delay_ms = (1000.0 / fps).round().clamp(1.0, f64::from(u16::MAX)) as u16;
    let mut writer = encoder(path, options.width, options.height, Some((count, delay_ms, 1000)))?;
    for k in 0..count {
        let t = start + f64::from(k) / fps;
        let image = render_frame(scene, scene.frame_at(t), options);
        writer.write_image_data(&image.rgb).map_err(encoding_error(path))?;
    }
    writer.finish().map_err(encoding_error(path))
}

/// Fills a polygon by the even-odd rule, sampling at pixel centres.
fn fill_polygon(image: &mut Image, points: &[[f64; 2]], colour: Rgb) {
    let (w, h) = (image.width as usize, image.height as usize);
    let ymin = points.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min).max(0.0);
    let ymax = points.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max).min(h as f64);
    if ymin.partial_cmp(&ymax) != Some(std::cmp::Ordering::Less) {
        return;
    }
    let mut crossings = Vec::new();
    for y in (ymin.floor() as usize)..(ymax.ceil() as usize).min(h) {
        let yc = y as f64 + 0.5;
        crossings.clear();
        for k in 0..points.len() {
            let (a, b) = (points[k], points[(k + 1) % points.len()]);
            // Half-open in y, so a vertex on the scanline counts once.
            if (a[1] <= yc) != (b[1] <= yc) {
                crossings.push(a[0] + (yc - a[1]) * (b[0] - a[0]) / (b[1] - a[1]));
            }
        }
        crossings.sort_by(f64::total_cmp);
        for pair in crossings.chunks_exact(2) {
            // Pixels whose centre x + 0.5 lies in [x₀, x₁).
            let x0 = (pair[0] - 0.5).ceil().max(0.0);
            let x1 = (pair[1] - 0.5).ceil().min(w as f64);
            let mut x = x0;
            while x < x1 {
                image.set(x as usize, y, colour);
                x += 1.0;
            }
        }
    }
}

/// Fills the pixels whose centres lie within `radius` of `centre`.
fn fill_disc(image: &mut Image, centre: [f64; 2], radius: f64, colour: Rgb) {
    if radius.is_nan() || radius <= 0.0 {
        return;
    }
    let (w, h) = (image.width as f64, image.height as f64);
    let y0 = (centre[1] - radius - 0.5).ceil().max(0.0);
    let y1 = (centre[1] + radius - 0.5).floor().min(h - 1.0);
    let mut y = y0;
    while y <= y1 {
        let dy = y + 0.5 - centre[1];
        let half = (radius * radius - dy * dy).max(0.0).sqrt();
        let mut x = (centre[0] - half - 0.5).ceil().max(0.0);
        let x1 = (centre[0] + half - 0.5).floor().min(w - 1.0);
        while x <= x1 {
            image.set(x as usize, y as usize, colour);
            x += 1.0;
        }
        y += 1.0;
    }
}

/// Strokes a polyline `width` pixels wide with round caps and joins: a rectangle per segment, a disc per vertex.
fn stroke(image: &mut Image, points: &[[f64; 2]], width: f64, colour: Rgb) {
    let r = width / 2.0;
    for pair in points.windows(2) {
        let (a, b) = (pair[0], pair[1]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let length = dx.hypot(dy);
        if length > 0.0 {
            let (nx, ny) = (-dy / length * r, dx / length * r);
            fill_polygon(
                image,
                &[[a[0] + nx, a[1] + ny], [b[0] + nx, b[1] + ny], [b[0] - nx, b[1] - ny], [a[0] - nx, a[1] - ny]],
                colour,
            );
        }
    }
    for &p in points {
        fill_disc(image, p, r, colour);
    }
}

#[cfg(test)]
mod tests {
    //! Pixels against projections worked out by hand.

    use super::*;
    use crate::view::scene::{Dimension, Geometry, Pose, Shape};

    const WHITE: Rgb = Rgb(255, 255, 255);

    fn one_shape(geometry: Geometry, colour: Rgb, at: [f64; 3]) -> Shape {
        Shape { name: "shape".into(), geometry, colour, poses: vec![Pose::at(at)] }
    }

    fn options(width: u32, height: u32, camera: Camera) -> RenderOptions {
        RenderOptions { width, height, camera: Some(camera), supersampling: 1 }
    }

    /// The eye at (5, 0, 0) looking at the origin: right is +y, up is +z.
    const SIDE_VIEW: Camera = Camera::Orbit { target: [0.0; 3], azimuth: 0.0, elevation: 0.0, distance: 5.0 };

    #[test]
    fn the_orbit_camera_projects_by_the_pinhole_formula() {
        // v = (0, 1, 0.5) − (5, 0, 0) = (−5, 1, 0.5): depth 5, right 1, up 0.5; F = 50 / tan 20°.
        let focal = 50.0 / 20f64.to_radians().tan();
        let p = SIDE_VIEW.project([0.0, 1.0, 0.5], 200.0, 100.0).unwrap();
        assert!((p.x - (100.0 + focal / 5.0)).abs() < 1e-12, "{p:?}");
        assert!((p.y - (50.0 - focal * 0.5 / 5.0)).abs() < 1e-12, "{p:?}");
        assert!((p.depth - 5.0).abs() < 1e-12);
        // Behind the eye nothing is drawn.
        assert_eq!(SIDE_VIEW.project([6.0, 0.0, 0.0], 200.0, 100.0), None);
        // At azimuth 0 the eye is on the +x side, so the world's +y is to the right at every elevation.
        let above = Camera::Orbit { target: [0.0; 3], azimuth: 0.0, elevation: 1.5, distance: 5.0 };
        let q = above.project([0.0, 1.0, 0.0], 200.0, 100.0).unwrap();
        assert!(q.x > 100.0 && (q.y - 50.0).abs() < 1e-9, "{q:?}");
    }

    #[test]
    fn a_sphere_is_a_shaded_disc_at_its_projected_centre() {
        let mut scene = Scene::new("sphere", Dimension::Three, vec![0.0]);
        scene.shapes.push(one_shape(Geometry::Sphere { radius: 0.2 }, Rgb(200, 0, 0), [0.0, 1.0, 0.5]));
        let image = render(&scene, 0.0, &options(200, 100, SIDE_VIEW)).unwrap();
        let focal = 50.0 / 20f64.to_radians().tan();
        let (cx, cy) = (100.0 + focal / 5.0, 50.0 - focal * 0.5 / 5.0);
        // The disc's radius is F r / depth = 5.5 pixels: filled (85 % of the colour) at the centre, outlined at
        // the rim (60 % of that), background beyond.
        let radius = focal * 0.2 / 5.0;
        assert!((radius - 5.49).abs() < 0.01);
        assert_eq!(image.pixel(cx as u32, cy as u32), Some(Rgb(170, 0, 0)));
        let rim = (cx + radius - 0.3) as u32;
        assert_eq!(image.pixel(rim, cy as u32), Some(Rgb(102, 0, 0)), "the outline at x = {rim}");
        assert_eq!(image.pixel((cx + radius + 1.5) as u32, cy as u32), Some(WHITE));
        assert_eq!(image.pixel(cx as u32, (cy - radius - 1.5) as u32), Some(WHITE));
    }

    #[test]
    fn only_the_face_towards_the_eye_of_a_box_is_drawn_with_its_shade() {
        let mut scene = Scene::new("box", Dimension::Three, vec![0.0]);
        let cube = Geometry::Cuboid { size: [1.0, 1.0, 1.0] };
        scene.shapes.push(one_shape(cube, Rgb(0, 100, 200), [0.0; 3]));
        let image = render(&scene, 0.0, &options(200, 100, SIDE_VIEW)).unwrap();
        // The +x face, normal (1, 0, 0); the light (−f + 0.6 u − 0.3 r) = (1, −0.3, 0.6) normalised.
        let shade = 0.4 + 0.6 * (1.0 / (1.0f64 + 0.09 + 0.36).sqrt());
        let expected = Rgb(0, (100.0 * shade).round() as u8, (200.0 * shade).round() as u8);
        assert_eq!(expected, Rgb(0, 90, 180));
        assert_eq!(image.pixel(100, 50), Some(expected));
        // The face spans y ∈ ±0.5 at depth 4.5: F · 0.5 / 4.5 = 15.3 pixels either side of the centre.
        let half = 50.0 / 20f64.to_radians().tan() * 0.5 / 4.5;
        assert_eq!(image.pixel((100.0 + half - 3.0) as u32, 50), Some(expected));
        assert_eq!(image.pixel((100.0 + half + 2.0) as u32, 30), Some(WHITE));
    }

    #[test]
    fn the_nearer_of_two_shapes_covers_the_farther_whatever_their_order() {
        for near_first in [true, false] {
            let mut scene = Scene::new("two", Dimension::Three, vec![0.0]);
            let near = one_shape(Geometry::Sphere { radius: 0.2 }, Rgb(0, 200, 0), [1.0, 0.0, 0.0]);
            let far = one_shape(Geometry::Sphere { radius: 0.4 }, Rgb(200, 0, 0), [-1.0, 0.0, 0.0]);
            scene.shapes = if near_first { vec![near, far] } else { vec![far, near] };
            let image = render(&scene, 0.0, &options(200, 100, SIDE_VIEW)).unwrap();
            assert_eq!(image.pixel(100, 50), Some(Rgb(0, 170, 0)), "near first: {near_first}");
        }
    }

    #[test]
    fn a_planar_rectangle_fills_the_pixels_whose_centres_it_covers() {
        // 10 pixels per unit around the origin on 100 × 100: x ↦ 50 + 10 x, y ↦ 50 − 10 y.
        let plane = Camera::Plane { centre: [0.0, 0.0], scale: 10.0 };
        let mut scene = Scene::new("plane", Dimension::Two, vec![0.0]);
        scene.shapes.push(one_shape(Geometry::rectangle(2.0, 1.0), Rgb(10, 20, 30), [1.3, 2.1, 0.0]));
        let image = render(&scene, 0.0, &options(100, 100, plane)).unwrap();
        // x ∈ [0.3, 2.3] covers the centres of columns 53 to 71 and y ∈ [1.6, 2.6] those of rows 24 to 32; the
        // one-pixel outline (60 % of the fill) centred on the edges takes columns 52 and 72, rows 23 and 33.
        let (inside, edge) = (Rgb(10, 20, 30), Rgb(6, 12, 18));
        assert_eq!(image.pixel(60, 28), Some(inside));
        for (x, colour) in [(51, WHITE), (52, edge), (53, inside), (71, inside), (72, edge), (73, WHITE)] {
            assert_eq!(image.pixel(x, 28), Some(colour), "column {x}");
        }
        for (y, colour) in [(22, WHITE), (23, edge), (24, inside), (32, inside), (33, edge), (34, WHITE)] {
            assert_eq!(image.pixel(64, y), Some(colour), "row {y}");
        }
        // The grid: every 2 units (the step for a 10-unit view); the one-pixel line at x = −2, 30 pixels, covers
        // [29.5, 30.5), which holds the centre of column 29.
        assert_eq!(image.pixel(29, 90), Some(crate::view::draw::GRID));
        assert_eq!(image.pixel(30, 90), Some(WHITE));
    }

    #[test]
    fn a_line_draws_its_segments_and_joint_markers_in_pixels() {
        let plane = Camera::Plane { centre: [0.0, 0.0], scale: 10.0 };
        let mut scene = Scene::new("line", Dimension::Two, vec![0.0, 1.0]);
        let frames = vec![vec![[-1.1, -1.1, 0.0], [1.1, -1.1, 0.0]], vec![[-1.1, 1.1, 0.0], [1.1, 1.1, 0.0]]];
        scene.lines.push(crate::view::Line {
            name: "rod".into(),
            colour: Rgb(0, 0, 0),
            width: 3.0,
            markers: 4.0,
            frames,
        });
        // At t = 0.5 the first frame is shown: y = −1.1 is row 61 (centre 61.5 is within 1.5 of 61).
        let image = render(&scene, 0.5, &options(100, 100, plane)).unwrap();
        assert_eq!(image.pixel(50, 61), Some(Rgb(0, 0, 0)));
        assert_eq!(image.pixel(50, 39), Some(WHITE));
        // The markers: white discs of radius 3 inside a one-pixel ring, centred at x = 50 ± 11.
        assert_eq!(image.pixel(39, 61), Some(WHITE));
        assert_eq!(image.pixel(39 + 3, 61), Some(Rgb(0, 0, 0)));
        let later = render(&scene, 1.0, &options(100, 100, plane)).unwrap();
        assert_eq!(later.pixel(50, 39), Some(Rgb(0, 0, 0)));
        assert_eq!(later.pixel(50, 61), Some(WHITE));
    }

    #[test]
    fn supersampling_averages_the_edges() {
        let plane = Camera::Plane { centre: [0.0, 0.0], scale: 10.0 };
        let mut scene = Scene::new("plane", Dimension::Two, vec![0.0]);
        // The left edge at x = 0.325 is at 53.25 pixels, 106.5 half-pixels: of columns 52 and 53, the half-pixel
        // columns 104 (background), 105 and 106 (the outline, 60 % of the fill) and 107 (the fill).
        let fill = Rgb(100, 100, 100);
        scene.shapes.push(one_shape(Geometry::rectangle(2.0, 1.0), fill, [1.325, 2.1, 0.0]));
        let image = render(&scene, 0.0, &RenderOptions { supersampling: 2, ..options(100, 100, plane) }).unwrap();
        assert_eq!(image.pixel(52, 28), Some(Rgb(158, 158, 158)), "(2·255 + 2·60 + 2) / 4");
        assert_eq!(image.pixel(53, 28), Some(Rgb(80, 80, 80)), "(2·60 + 2·100 + 2) / 4");
        assert_eq!(image.pixel(54, 28), Some(fill));
    }

    #[test]
    fn an_animated_png_has_one_picture_per_frame_time() {
        let dir = std::env::temp_dir().join(format!("lagrange-view-apng-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("moving.png");
        let mut scene = Scene::new("moving", Dimension::Two, vec![0.0, 0.5, 1.0]);
        let poses = vec![Pose::at([-1.0, 0.0, 0.0]), Pose::at([0.0, 0.0, 0.0]), Pose::at([1.0, 0.0, 0.0])];
        scene.shapes.push(Shape {
            name: "dot".into(),
            geometry: Geometry::Sphere { radius: 0.2 },
            colour: Rgb(0, 0, 0),
            poses,
        });
        // 1 s at 4 frames per second: the times 0, 0.25, …, 1, five pictures of 250 ms.
        write_apng(&scene, &path, 4.0, &RenderOptions { width: 40, height: 20, ..RenderOptions::default() }).unwrap();
        let decoder = png::Decoder::new(std::io::BufReader::new(File::open(&path).unwrap()));
        let reader = decoder.read_info().unwrap();
        let control = reader.info().animation_control.unwrap();
        assert_eq!(control.num_frames, 5);
        let first = Image::read_png(&path).unwrap();
        assert_eq!((first.width, first.height), (40, 20));
        assert_eq!(
            first,
            render(&scene, 0.0, &RenderOptions { width: 40, height: 20, ..RenderOptions::default() }).unwrap()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn bad_sizes_are_errors() {
        let scene = Scene::new("empty", Dimension::Two, vec![0.0]);
        for (width, height, supersampling) in
            [(0, 10, 1), (10, MAX_SIDE + 1, 1), (10, 10, 0), (10, 10, 5), (MAX_SIDE, 10, 2)]
        {
            let options = RenderOptions { width, height, camera: None, supersampling };
            assert!(matches!(render(&scene, 0.0, &options), Err(ViewError::ImageSize { .. })), "{options:?}");
        }
    }
}
