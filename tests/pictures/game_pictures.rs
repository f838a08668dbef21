//! The picture of the homicidal chauffeur's capture region (feature `plot`): the files are written, every node of
//! the grid is drawn in the band of its capture time with equal aspect, and the region drawn is what the chases say (mirror
//! symmetric, the tail chase dead ahead taking (y − β)/(w₁ − w₂) before any swerve, nothing beyond the limit).
#![cfg(feature = "plot")]

use lagrange::integrate::EventIntegrator;
use std::f64::consts::FRAC_PI_2;

use lagrange::game::CaptureRegion;
use lagrange::game::strategy;
use lagrange::integrate::{Event, IntegrationFailure};
use lagrange::nalgebra::{Vector1, Vector2};
use lagrange::plot::{Chart, save_panels};
use lagrange::prelude::*;

control_system! {
    /// The homicidal chauffeur in the car's frame (see `tests/control/game_chauffeur.rs`).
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

const BETA: f64 = 0.3;
const LIMIT: f64 = 30.0;

fn capture_time(gamma: f64, [x, y]: [f64; 2], swerve: f64) -> Result<Option<f64>, IntegrationFailure<f64, 2>> {
    let game = HomicidalChauffeur { w2: gamma, ..HomicidalChauffeur::new() };
    let car = strategy(|_t, x: &Vector2<f64>| Vector1::new((x[0].atan2(x[1]) / 0.02).clamp(-1.0, 1.0)));
    let pedestrian = strategy(move |_t, x: &Vector2<f64>| {
        Vector1::new(if x.norm() > swerve { x[0].atan2(x[1]) } else { FRAC_PI_2.copysign(x[0]) })
    });
    let capture = Event::new(|_t, x: &Vector2<f64>| x.norm() - BETA).falling().terminal();
    let solution = DormandPrince::with_tolerances(1e-9, 1e-9).integrate_with_events(
        &game,
        (0.0, LIMIT + 1.0),
        Vector2::new(x, y),
        game.play(car, pedestrian),
        &[capture],
    )?;
    Ok(solution.terminal_crossing().map(|c| c.t))
}

fn occurrences(path: &std::path::Path, needle: &str) -> usize {
    std::fs::read_to_string(path).unwrap().matches(needle).count()
}

#[test]
fn the_capture_region_is_drawn() {
    let gamma = 0.8;
    let swerve = 0.5 * (BETA + gamma);
    let region =
        CaptureRegion::compute((-4.0, 4.0), (-4.0, 4.0), (17, 17), LIMIT, |p| capture_time(gamma, p, swerve)).unwrap();
    assert_eq!(region.times.len(), 17 * 17);
    // Mirror symmetric, nothing beyond the limit, and both captured and missed nodes.
    for j in 0..17 {
        for i in 0..17 {
            assert_eq!(region.time(i, j), region.time(16 - i, j), "node ({i}, {j})");
        }
    }
    assert!(region.times.iter().flatten().all(|&t| (0.0..=LIMIT).contains(&t)));
    let captured = region.captured();
    assert!(captured > 100 && captured < 17 * 17, "{captured}");
    // Dead ahead at y = 2.5 the tail chase closes at w₁ − w₂ = 0.2 until the swerve at ρ = 0.55: the capture
    // comes later than (2.5 − 0.55)/0.2, and the node straight behind at 4 is not captured within the limit
    // (the car must first turn round).
    let ahead = region.time(8, 13).unwrap();
    assert_eq!(region.node(8, 13), [0.0, 2.5]);
    assert!(ahead > (2.5 - swerve) / (1.0 - gamma), "{ahead}");
    assert_eq!(region.time(8, 0), None);

    let dir = std::env::temp_dir().join(format!("lagrange-game-pictures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let chart = region.chart("Captured within 30", "x", "y", 5, 8.0);
    // Equal aspect in the panels of the figure below (500 × 500) and of the example's (600 × 640): a unit of the
    // plane takes as many pixels across as up, so the capture circle is drawn round, and the grid's window (the
    // nodes ± half a cell, −4.25..4.25) stays whole.
    for panel in [(500, 500), (600, 640), (1800, 640)] {
        let area = chart.plot_area(panel).unwrap();
        let (ux, uy) = area.units_per_pixel();
        assert!((ux - uy).abs() <= 1e-12 * uy, "{panel:?}: {ux} vs {uy} units per pixel");
        assert!(area.x_range.0 <= -4.25 && area.x_range.1 >= 4.25 && area.y_range.0 <= -4.25 && area.y_range.1 >= 4.25);
        assert!(area.size.0 > 300 && area.size.1 > 300, "{panel:?}: {:?}", area.size);
    }
    let stretched = Chart { equal_aspect: false, ..chart.clone() }.plot_area((1800, 640)).unwrap().units_per_pixel();
    assert!(stretched.1 > 2.0 * stretched.0, "without equal aspect the circle would be an ellipse: {stretched:?}");
    for extension in ["svg", "png"] {
        let path = dir.join(format!("capture_region.{extension}"));
        save_panels(&[chart.clone(), chart.clone()], &path, (1000, 500)).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 10_000, "{} is too small", path.display());
    }
    let svg = dir.join("capture_region.svg");
    // One square per node in each panel, plus the legend's keys.
    assert!(occurrences(&svg, "<rect") >= 2 * 17 * 17, "{}", occurrences(&svg, "<rect"));
    assert!(occurrences(&svg, "captured in [24, 30]") == 2 && occurrences(&svg, "not captured within 30") == 2);
    let png = std::fs::read(dir.join("capture_region.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    std::fs::remove_dir_all(&dir).unwrap();
}
