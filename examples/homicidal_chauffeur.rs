//! Isaacs' homicidal chauffeur: a car of speed w₁ and minimum turning radius R against a slower pedestrian of speed
//! w₂ = γ·w₁ who can turn at will, in the car's frame of reference. The car plays pure pursuit within its turn limit;
//! the pedestrian flees straight away and swerves sideways when the car comes close, to slip inside its turning
//! circle. Capture is the distance falling to β, located exactly by a terminal event.
//!
//! Run with `cargo run --release --example homicidal_chauffeur`: it prints the table of capture times over speed
//! ratios and initial positions. With `--features plot` it also draws the region from which capture happens within
//! the time limit into `target/pictures/homicidal_chauffeur.{png,svg}`.

use lagrange::integrate::{Event, EventIntegrator};
use std::f64::consts::FRAC_PI_2;

use lagrange::game::strategy;
use lagrange::nalgebra::{Vector1, Vector2};
use lagrange::prelude::*;

control_system! {
    /// The homicidal chauffeur in the car's frame (Isaacs 1965, Sec. 1.9): (x, y) is the pedestrian's position with
    /// y along the car's velocity and x to its right. The car turns to the right at rate w₁·turn/R, |turn| ≤ 1;
    /// the pedestrian runs at w₂ with heading psi measured from the car's heading towards its right.
    pub struct HomicidalChauffeur {
        states: [x, y],
        inputs: [car: [turn], pedestrian: [psi]],
        parameters: [w1 = 1.0, w2 = 0.5, turn_radius = 1.0],
        dynamics: [
            -w1 / turn_radius * turn * y + w2 * sin(psi),
            w1 / turn_radius * turn * x - w1 + w2 * cos(psi),
        ],
    }
}

/// The capture radius β (in units of the turning radius R = 1).
const CAPTURE_RADIUS: f64 = 0.3;
/// The time limit of the table and of the picture, in units of R/w₁.
const TIME_LIMIT: f64 = 30.0;
/// The width of the car's proportional band around the line of sight, in radians.
const BAND: f64 = 0.02;

/// Pure pursuit within the turn limit: turn at full rate towards the pedestrian, proportionally within `BAND` of
/// the line of sight so that the steering does not chatter once aligned.
fn pursuit(_t: f64, x: &Vector2<f64>) -> Vector1<f64> {
    let bearing = x[0].atan2(x[1]);
    Vector1::new((bearing / BAND).clamp(-1.0, 1.0))
}

/// The distance at which the pedestrian swerves: halfway between β and γR, the distance within which the car,
/// turning at its limit, cannot keep a pedestrian who runs sideways in front of it (ẋ = w₂ − w₁y/R > 0).
fn swerve_distance(gamma: f64) -> f64 {
    0.5 * (CAPTURE_RADIUS + gamma)
}

/// Swerving evasion: flee straight away from the car, and within `swerve` run perpendicular to its heading, to
/// the side the pedestrian is on.
fn evasion(swerve: f64) -> impl FnMut(f64, &Vector2<f64>) -> Vector1<f64> {
    move |_t, x| {
        let psi = if x.norm() > swerve { x[0].atan2(x[1]) } else { FRAC_PI_2.copysign(x[0]) };
        Vector1::new(psi)
    }
}

/// The outcome of one chase: the capture time, or `None` within the limit, and the number of swerves.
fn chase(gamma: f64, start: Vector2<f64>, limit: f64) -> Result<(Option<f64>, usize), Box<dyn std::error::Error>> {
    let game = HomicidalChauffeur { w2: gamma, ..HomicidalChauffeur::new() };
    let swerve = swerve_distance(gamma);
    let events = [
        Event::new(|_t, x: &Vector2<f64>| x.norm() - CAPTURE_RADIUS).falling().terminal().named("capture"),
        Event::new(move |_t, x: &Vector2<f64>| x.norm() - swerve).falling().named("swerve"),
    ];
    let law = game.play(strategy(pursuit), evasion(swerve));
    let solution =
        DormandPrince::with_tolerances(1e-9, 1e-9).integrate_with_events(&game, (0.0, limit), start, law, &events)?;
    let capture = solution.terminal_crossing().map(|c| c.t);
    // A swerve at the instant of capture (when the swerve distance is β itself) is no swerve.
    let swerves = solution.crossings_of(1).filter(|c| capture.is_none_or(|t| c.t < t)).count();
    Ok((capture, swerves))
}

/// The speed ratios γ = w₂/w₁ of the table.
const RATIOS: [f64; 5] = [0.0, 0.3, 0.5, 0.7, 0.9];
/// The initial positions (x₀, y₀) of the pedestrian in the car's frame, one row of the table each.
const STARTS: [(f64, f64); 7] = [(0.0, 4.0), (3.0, 3.0), (4.0, 0.0), (3.0, -3.0), (0.0, -4.0), (1.0, 0.5), (-0.5, 1.5)];

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("homicidal chauffeur: R = 1, w₁ = 1, capture radius β = {CAPTURE_RADIUS}, time limit {TIME_LIMIT}");
    println!("capture times (swerves) of pure pursuit with a turn limit against swerving evasion; — is no capture");
    println!("(γ = 0 is a standing pedestrian: the car turns onto the tangent line and drives straight at it)\n");
    print!("  {:>12}", "(x₀, y₀)");
    for gamma in RATIOS {
        print!("  {:>12}", format!("γ = {gamma}"));
    }
    println!();
    for (x, y) in STARTS {
        print!("  {:>12}", format!("({x}, {y})"));
        for gamma in RATIOS {
            let (time, swerves) = chase(gamma, Vector2::new(x, y), TIME_LIMIT)?;
            let cell = time.map_or_else(|| format!("— ({swerves})"), |t| format!("{t:.3} ({swerves})"));
            print!("  {cell:>12}");
        }
        println!();
    }
    println!("\n(1, 0.5) lies inside the car's right turning circle: a standing pedestrian there is never reached.");
    let (time, swerves) = chase(0.9, Vector2::new(0.0, 1.2), 300.0)?;
    println!(
        "γ = 0.9 from (0, 1.2) for 300: {}, after {swerves} swerves; Isaacs' condition for capture from everywhere,",
        time.map_or_else(|| "no capture".to_owned(), |t| format!("captured at {t:.3}"))
    );
    println!("β/R ≥ √(1 − γ²) + arcsin γ − 1 = {:.3}, fails for β = {CAPTURE_RADIUS}", isaacs_bound(0.9));
    #[cfg(feature = "plot")]
    pictures::draw()?;
    #[cfg(not(feature = "plot"))]
    println!("\nno picture: run with `--features plot` to draw the capture region");
    Ok(())
}

/// Isaacs' bound: the car captures from every initial position (with optimal play) iff β/R is at least this.
fn isaacs_bound(gamma: f64) -> f64 {
    (1.0 - gamma * gamma).sqrt() + gamma.asin() - 1.0
}

#[cfg(feature = "plot")]
mod pictures {
    //! The capture regions and two chases, drawn only with the `plot` feature.

    use super::{CAPTURE_RADIUS, HomicidalChauffeur, TIME_LIMIT, chase, evasion, pursuit, swerve_distance};
    use lagrange::game::CaptureRegion;
    use lagrange::game::strategy;
    use lagrange::integrate::Event;
    use lagrange::integrate::EventIntegrator;
    use lagrange::integrate::Tolerances;
    use lagrange::nalgebra::Vector2;
    use lagrange::phase::Polyline;
    use lagrange::plot::{Chart, LegendPosition, LineStyle, Marker, MarkerStyle, Rgb, palette, save_panels};
    use lagrange::prelude::*;

    /// The circle of `radius` about `centre`, as a closed polyline.
    fn circle(centre: [f64; 2], radius: f64) -> Polyline {
        let points = (0..120)
            .map(|k| f64::from(k) * std::f64::consts::TAU / 120.0)
            .map(|a| [centre[0] + radius * a.cos(), centre[1] + radius * a.sin()])
            .collect();
        Polyline { points, closed: true }
    }

    /// The capture circle and the car's two turning circles.
    fn outlines(chart: &mut Chart) {
        chart
            .lines(
                "turning circles",
                [circle([-1.0, 0.0], 1.0), circle([1.0, 0.0], 1.0)],
                LineStyle::dashed(Rgb::GREY, 1.2),
            )
            .lines("capture circle", [circle([0.0, 0.0], CAPTURE_RADIUS)], LineStyle::solid(Rgb::BLACK, 1.6))
            .points("car, heading up", vec![[0.0, 0.0]], MarkerStyle::new(Marker::Dot, Rgb::BLACK, 3.0));
    }

    /// Points of the plane, as the charts take them.
    type Points = Vec<[f64; 2]>;

    /// The pedestrian's path in the car's frame and the points where it swerved.
    fn path(gamma: f64, start: Vector2<f64>) -> Result<(Points, Points), Box<dyn std::error::Error>> {
        let game = HomicidalChauffeur { w2: gamma, ..HomicidalChauffeur::new() };
        let swerve = swerve_distance(gamma);
        let events = [
            Event::new(|_t, x: &Vector2<f64>| x.norm() - CAPTURE_RADIUS).falling().terminal(),
            Event::new(move |_t, x: &Vector2<f64>| x.norm() - swerve).falling(),
        ];
        let dp = DormandPrince::from(Tolerances::new(1e-9, 1e-9).with_max_step(0.05));
        let law = game.play(strategy(pursuit), evasion(swerve));
        let solution = dp.integrate_with_events(&game, (0.0, 20.0), start, law, &events)?;
        let points = solution.trajectory.states.iter().map(|s| [s[0], s[1]]).collect();
        let swerves = solution.crossings_of(1).map(|c| [c.x[0], c.x[1]]).collect();
        Ok((points, swerves))
    }

    pub(super) fn draw() -> Result<(), Box<dyn std::error::Error>> {
        let mut charts = Vec::new();
        for gamma in [0.6, 0.8] {
            let region = CaptureRegion::compute((-4.0, 4.0), (-4.0, 4.0), (81, 81), TIME_LIMIT, |[x, y]| {
                chase(gamma, Vector2::new(x, y), TIME_LIMIT).map(|(time, _)| time)
            })?;
            println!(
                "  γ = {gamma}: {} of {} starting points captured within {TIME_LIMIT}",
                region.captured(),
                region.times.len()
            );
            let title = format!("Captured within {TIME_LIMIT}, γ = {gamma}, β = {CAPTURE_RADIUS}");
            let mut chart = region
                .chart(&title, "x (right of the car)", "y (ahead of the car)", 5, 3.5)
                .with_y_range((-4.05, 6.6))
                .with_legend(LegendPosition::UpperLeft);
            outlines(&mut chart);
            charts.push(chart);
        }
        let mut chases = Chart::new("Two chases in the car's frame", "x (right of the car)", "y (ahead of the car)")
            .with_x_range((-4.0, 4.0))
            .with_y_range((-4.0, 6.6))
            .with_equal_aspect()
            .with_legend(LegendPosition::UpperLeft);
        outlines(&mut chases);
        for (k, (gamma, start)) in
            [(0.9, Vector2::new(0.0, 1.2)), (0.6, Vector2::new(2.0, -2.0))].into_iter().enumerate()
        {
            let (points, swerves) = path(gamma, start)?;
            chases
                .line(
                    format!("γ = {gamma} from ({}, {})", start[0], start[1]),
                    points,
                    LineStyle::solid(palette(k), 1.8),
                )
                .points("", swerves, MarkerStyle::new(Marker::Ring, palette(k), 4.0));
        }
        charts.push(chases);
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
        std::fs::create_dir_all(&dir)?;
        println!("\npictures in {}:", dir.display());
        for extension in ["png", "svg"] {
            let path = dir.join(format!("homicidal_chauffeur.{extension}"));
            save_panels(&charts, &path, (1800, 640))?;
            println!("  {}", path.display());
        }
        Ok(())
    }
}
