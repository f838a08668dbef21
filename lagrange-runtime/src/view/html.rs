//! The self-contained viewer page: the scene as JSON and our own Canvas-2D script (`viewer.js`) inlined into one
//! HTML file that opens without a network.

use std::fmt::Write as _;
use std::path::Path;

use super::ViewError;
use super::scene::{Dimension, Geometry, Scene};

/// The page's script, written for this crate (no third-party code).
const SCRIPT: &str = include_str!("viewer.js");

/// The page around the script: a canvas, the title, and the controls (play/pause, time slider with the jumps
/// marked, speed).
const PAGE_HEAD: &str = r#"<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="generator" content="lagrange_runtime::view">
<title>lagrange viewer</title>
<style>
html, body { margin: 0; height: 100%; overflow: hidden; font: 14px system-ui, sans-serif; background: #fff; }
#view { position: absolute; left: 0; top: 0; width: 100%; height: calc(100% - 48px); display: block; touch-action: none; }
#title { position: absolute; left: 12px; top: 8px; color: #333; pointer-events: none; }
#bar { position: absolute; left: 0; bottom: 0; width: 100%; height: 48px; display: flex; align-items: center; gap: 10px;
  padding: 0 12px; box-sizing: border-box; background: #f4f4f4; border-top: 1px solid #ddd; }
#play { width: 40px; height: 30px; font-size: 14px; }
#track { position: relative; flex: 1; height: 30px; }
#time { position: absolute; left: 0; top: 6px; width: 100%; margin: 0; }
#jumps { position: absolute; left: 8px; right: 8px; top: 0; height: 8px; pointer-events: none; }
.jump { position: absolute; top: 0; width: 2px; height: 8px; margin-left: -1px; background: #d55e00; pointer-events: auto; }
#clock { width: 92px; font-variant-numeric: tabular-nums; color: #333; }
</style>
</head>
<body>
<canvas id="view"></canvas>
<div id="title"></div>
<div id="bar">
<button id="play" title="play or pause (space)">▶</button>
<div id="track"><div id="jumps"></div><input id="time" type="range" aria-label="time"></div>
<span id="clock"></span>
<select id="speed" title="speed" aria-label="speed">
<option value="0.1">0.1×</option><option value="0.25">0.25×</option><option value="0.5">0.5×</option>
<option value="1" selected>1×</option><option value="2">2×</option><option value="4">4×</option>
</select>
</div>
<script>
const SCENE = "#;

const PAGE_TAIL: &str = "</script>\n</body>\n</html>\n";

/// A number with at most six decimals and no trailing zeros: a micrometre in metres, a microsecond in seconds.
fn push_number(out: &mut String, v: f64) {
    let mut text = format!("{v:.6}");
    if text.contains('.') {
        while text.ends_with('0') {
            text.pop();
        }
        if text.ends_with('.') {
            text.pop();
        }
    }
    if text == "-0" {
        text = "0".to_owned();
    }
    out.push_str(&text);
}

fn push_numbers(out: &mut String, values: impl IntoIterator<Item = f64>) {
    out.push('[');
    for (i, v) in values.into_iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        push_number(out, v);
    }
    out.push(']');
}

/// A JSON string; `<` is escaped too, so that no text can close the script element.
fn push_string(out: &mut String, s: &str) {
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '<' => out.push_str("\\u003c"),
            c if u32::from(c) < 0x20 => {
                let _ = write!(out, "\\u{:04x}", u32::from(c));
            }
            c => out.push(c),
        }
    }
    out.push('"');
}

/// The scene as the JSON object the script reads.
fn scene_json(scene: &Scene) -> String {
    let mut out = String::with_capacity(64 * scene.frame_count() * (1 + scene.shapes.len() + scene.lines.len()));
    out.push_str("{\"title\":");
    push_string(&mut out, &scene.title);
    out.push_str(",\"dim\":");
    out.push_str(if scene.dimension == Dimension::Two { "2" } else { "3" });
    out.push_str(",\"times\":");
    push_numbers(&mut out, scene.times.iter().copied());
    out.push_str(",\"jumps\":");
    push_numbers(&mut out, scene.jumps.iter().copied());
    let (lo, hi) = scene.bounds();
    out.push_str(",\"bounds\":[");
    push_numbers(&mut out, lo);
    out.push(',');
    push_numbers(&mut out, hi);
    out.push_str("],\"shapes\":[");
    for (i, shape) in scene.shapes.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str("{\"name\":");
        push_string(&mut out, &shape.name);
        out.push_str(",\"colour\":");
        push_string(&mut out, &shape.colour.to_hex());
        out.push_str(",\"geometry\":{\"kind\":");
        push_string(&mut out, shape.geometry.kind());
        match &shape.geometry {
            Geometry::Cuboid { size } => {
                out.push_str(",\"size\":");
                push_numbers(&mut out, *size);
            }
            Geometry::Sphere { radius } => {
                out.push_str(",\"radius\":");
                push_number(&mut out, *radius);
            }
            Geometry::Cylinder { radius, length } => {
                out.push_str(",\"radius\":");
                push_number(&mut out, *radius);
                out.push_str(",\"length\":");
                push_number(&mut out, *length);
            }
            Geometry::Polygon { points } => {
                out.push_str(",\"points\":[");
                for (k, p) in points.iter().enumerate() {
                    if k > 0 {
                        out.push(',');
                    }
                    push_numbers(&mut out, *p);
                }
                out.push(']');
            }
            Geometry::Polyline { points, closed, width } => {
                out.push_str(",\"points\":[");
                for (k, p) in points.iter().enumerate() {
                    if k > 0 {
                        out.push(',');
                    }
                    push_numbers(&mut out, *p);
                }
                let _ = write!(out, "],\"closed\":{closed},\"width\":");
                push_number(&mut out, *width);
            }
        }
        out.push_str("},\"poses\":");
        push_numbers(&mut out, shape.poses.iter().flat_map(|p| p.numbers()));
        out.push('}');
    }
    out.push_str("],\"lines\":[");
    for (i, line) in scene.lines.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str("{\"name\":");
        push_string(&mut out, &line.name);
        out.push_str(",\"colour\":");
        push_string(&mut out, &line.colour.to_hex());
        out.push_str(",\"width\":");
        push_number(&mut out, line.width);
        out.push_str(",\"markers\":");
        push_number(&mut out, line.markers);
        let _ = write!(out, ",\"vertices\":{},\"frames\":", line.frames.first().map_or(0, Vec::len));
        push_numbers(&mut out, line.frames.iter().flatten().flatten().copied());
        out.push('}');
    }
    out.push_str("],\"traces\":[");
    for (i, trace) in scene.traces.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        out.push_str("{\"name\":");
        push_string(&mut out, &trace.name);
        out.push_str(",\"colour\":");
        push_string(&mut out, &trace.colour.to_hex());
        out.push_str(",\"width\":");
        push_number(&mut out, trace.width);
        out.push_str(",\"points\":");
        push_numbers(&mut out, trace.points.iter().flatten().copied());
        out.push('}');
    }
    out.push_str("]}");
    out
}

impl Scene {
    /// The viewer page: one HTML file holding the scene and the script that plays it, which needs no network.
    ///
    /// The page plays the motion in real time with play/pause (or the space bar), a time slider with the jumps
    /// marked above it, a speed menu, and the arrow keys stepping through the frames; in space the mouse orbits
    /// (drag), pans (shift- or right-drag) and zooms (wheel), in the plane it pans and zooms about the pointer; a
    /// double click fits the camera again. Its address may end in options, `#t=1.25&paused&speed=2&az=30&el=20&zoom=1.5`
    /// (time in seconds, angles in degrees), which the page applies when it opens. Coordinates are written with six
    /// decimals.
    ///
    /// # Errors
    /// Whatever [`Scene::validate`] finds.
    pub fn to_html(&self) -> Result<String, ViewError> {
        self.validate()?;
        let json = scene_json(self);
        let mut page = String::with_capacity(PAGE_HEAD.len() + json.len() + SCRIPT.len() + PAGE_TAIL.len() + 4);
        page.push_str(PAGE_HEAD);
        page.push_str(&json);
        page.push_str(";\n");
        page.push_str(SCRIPT);
        page.push_str(PAGE_TAIL);
        Ok(page)
    }

    /// Writes [`to_html`](Self::to_html) to `path`, replacing the file; nothing is written when the scene is invalid.
    ///
    /// # Errors
    /// Whatever [`Scene::validate`] finds, then [`ViewError::Io`].
    pub fn write_html(&self, path: impl AsRef<Path>) -> Result<(), ViewError> {
        let page = self.to_html()?;
        let path = path.as_ref();
        std::fs::write(path, page).map_err(|source| ViewError::Io { path: path.to_owned(), source })
    }
}
