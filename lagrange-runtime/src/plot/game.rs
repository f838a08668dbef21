//! The pictures of differential games: a capture region coloured by capture time.

use crate::game::CaptureRegion;
use crate::plot::{Chart, Marker, MarkerStyle, Rgb};

impl CaptureRegion {
    /// The region as a chart: one filled square of radius `cell` pixels per node, coloured by its capture time in
    /// `bands` equal bands from 0 to the limit (dark early, bright late), each a legend entry, and light grey for
    /// the nodes not captured within the limit. The window is the grid's, widened by half a cell, and drawn with
    /// [equal aspect](Chart::with_equal_aspect) (one axis widened further to fit the panel), so that
    /// distances in the plane look the same in every direction and the capture circle is round; choose `cell` at
    /// least half the spacing of the nodes in pixels so that the squares meet.
    #[must_use]
    pub fn chart(&self, title: &str, x_label: &str, y_label: &str, bands: usize, cell: f64) -> Chart {
        let bands = bands.max(1);
        let half = |(lo, hi): (f64, f64), n: usize| {
            let h = 0.5 * (hi - lo) / (n - 1) as f64;
            (lo - h, hi + h)
        };
        let mut chart = Chart::new(title, x_label, y_label)
            .with_x_range(half(self.x_range, self.points.0))
            .with_y_range(half(self.y_range, self.points.1))
            .with_equal_aspect();
        let width = self.limit / bands as f64;
        for band in 0..bands {
            let (lo, hi) = (width * band as f64, width * (band + 1) as f64);
            let nodes: Vec<[f64; 2]> = self
                .iter()
                .filter(|(_, t)| t.is_some_and(|t| t >= lo && (t < hi || band + 1 == bands)))
                .map(|(p, _)| p)
                .collect();
            let close = if band + 1 == bands { ']' } else { ')' };
            let label = format!("captured in [{}, {}{close}", trim(lo), trim(hi));
            chart.points(label, nodes, MarkerStyle::new(Marker::Square, ramp(band, bands), cell));
        }
        let missed: Vec<[f64; 2]> = self.iter().filter(|(_, t)| t.is_none()).map(|(p, _)| p).collect();
        if !missed.is_empty() {
            let label = format!("not captured within {}", trim(self.limit));
            chart.points(label, missed, MarkerStyle::new(Marker::Square, Rgb(225, 225, 225), cell));
        }
        chart
    }
}

/// A number for a legend: at most two decimals, without trailing zeros.
fn trim(value: f64) -> String {
    let text = format!("{value:.2}");
    text.trim_end_matches('0').trim_end_matches('.').to_owned()
}

/// Colour `k` of `n` on a sequential ramp from dark blue to yellow (the end points and middle of viridis).
fn ramp(k: usize, n: usize) -> Rgb {
    const STOPS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let s = if n <= 1 { 0.0 } else { k as f64 / (n - 1) as f64 } * (STOPS.len() - 1) as f64;
    let i = (s.floor() as usize).min(STOPS.len() - 2);
    let f = s - i as f64;
    let mix = |a: f64, b: f64| (a + (b - a) * f).round().clamp(0.0, 255.0) as u8;
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    Rgb(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}
