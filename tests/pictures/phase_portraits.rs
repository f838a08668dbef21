//! Phase portraits checked on their data: the pendulum's separatrix, oscillations and rotations, damping and a
//! constant torque; the spring-mass-damper's decay rate; level sets; the divergence of the double pendulum; CSV
//! headers; and, with the `plot` feature, that the pictures are written.

use crate::common;

use std::f64::consts::PI;

use common::systems::DoublePendulum;
use lagrange::controller::{ConstantInput, ZeroInput};
use lagrange::error::DynamicsError;
use lagrange::phase::{
    EquilibriumKind, PhaseGrid, PhasePortrait, TimeSeries, TrajectoryOptions, divergence, equilibria, level_sets,
    level_through, orbit, orbits, peak_decay_rate, phase_energy, vector_field,
};
use lagrange::prelude::*;
use nalgebra::{SVector, Vector1, Vector2, Vector4};

lagrangian! {
    /// A pendulum with V = m g l (1 − cos θ), zero at the bottom, and viscous damping `b`.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.0],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * (1.0 - cos(theta)),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

lagrangian! {
    /// A mass `m` on a spring `k` with a damper `b`.
    pub struct SpringMassDamper {
        coordinates: [x],
        parameters: [m = 2.0, k = 8.0, b = 0.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: b / 2.0 * dot(x).powi(2),
    }
}

/// m g l of the default pendulum.
const MGL: f64 = 9.81;

/// Tight tolerances and a dense sampling, so that monotonicity and bounds are checked on many points.
fn options(t_end: f64) -> TrajectoryOptions {
    TrajectoryOptions { span: (0.0, t_end), samples: 4001, method: DormandPrince::with_tolerances(1e-10, 1e-10) }
}

fn thetas(states: &[SVector<f64, 2>]) -> Vec<f64> {
    states.iter().map(|x| x[0]).collect()
}

#[test]
fn states_inside_the_separatrix_oscillate_with_theta_below_pi() {
    let p = Pendulum::new();
    let energy = phase_energy(&p);
    // E < 2 m g l: from rest below the top, and through the bottom with less than the separatrix's speed 2√(g/l).
    let starts = [[0.5, 0.0], [2.0, 0.0], [3.0, 0.0], [3.13, 0.0], [0.0, 6.2], [-1.0, -5.0]];
    for o in orbits(&p, &starts, &options(12.0), ZeroInput) {
        assert!(o.is_complete(), "{:?}", o.error);
        assert!(energy(o.start[0], o.start[1]) < 2.0 * MGL);
        let theta = thetas(&o.trajectory.states);
        let largest = theta.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        assert!(largest < PI, "from {:?}: max |θ| = {largest}", o.start);
        let turns = o.trajectory.states.windows(2).filter(|w| w[0][1] * w[1][1] < 0.0).count();
        assert!(turns >= 2, "from {:?}: θ̇ changed sign {turns} times", o.start);
    }
}

#[test]
fn states_outside_the_separatrix_rotate_with_theta_monotone() {
    let p = Pendulum::new();
    let separatrix_speed = 2.0 * (p.g / p.l).sqrt();
    let starts =
        [[0.0, 1.01 * separatrix_speed], [0.0, -1.01 * separatrix_speed], [PI, 1.0], [-2.0, -9.0], [1.0, 12.0]];
    for o in orbits(&p, &starts, &options(8.0), ZeroInput) {
        assert!(o.is_complete(), "{:?}", o.error);
        let theta = thetas(&o.trajectory.states);
        let increasing = theta.windows(2).all(|w| w[1] > w[0]);
        let decreasing = theta.windows(2).all(|w| w[1] < w[0]);
        assert!(increasing || decreasing, "from {:?}: θ is not monotone", o.start);
        let travelled = (theta[theta.len() - 1] - theta[0]).abs();
        assert!(travelled > 2.0 * PI, "from {:?}: only {travelled} rad in 8 s", o.start);
    }
}

#[test]
fn the_separatrix_energy_is_the_energy_of_the_unstable_equilibrium() {
    let p = Pendulum::new();
    let grid = PhaseGrid::new((-4.0, 4.0), (-8.0, 8.0), 161, 161);
    let rest = equilibria(&p, &grid, ZeroInput).unwrap();
    let kinds: Vec<(f64, EquilibriumKind)> = rest.iter().map(|e| (e.q, e.kind)).collect();
    assert_eq!(kinds.len(), 3, "{kinds:?}");
    assert!((kinds[0].0 + PI).abs() < 1e-12 && kinds[0].1 == EquilibriumKind::Saddle, "{kinds:?}");
    assert!(kinds[1].0.abs() < 1e-12 && kinds[1].1 == EquilibriumKind::Center, "{kinds:?}");
    assert!((kinds[2].0 - PI).abs() < 1e-12 && kinds[2].1 == EquilibriumKind::Saddle, "{kinds:?}");

    let energy = phase_energy(&p);
    for saddle in rest.iter().filter(|e| e.kind == EquilibriumKind::Saddle) {
        let separatrix = level_through(&energy, &grid, [saddle.q, 0.0]).unwrap();
        assert_eq!(separatrix.level, energy(saddle.q, 0.0));
        assert!((separatrix.level - 2.0 * MGL).abs() < 1e-12, "{}", separatrix.level);
        let points: Vec<[f64; 2]> = separatrix.curves.iter().flat_map(|c| c.points.iter().copied()).collect();
        assert!(!points.is_empty());
        // Linear interpolation on cells of 0.05 × 0.1 puts the points within a small fraction of E of the level.
        for p in &points {
            assert!((energy(p[0], p[1]) - separatrix.level).abs() < 0.02 * separatrix.level, "{p:?}");
        }
        // Through the saddle, and at its highest over the bottom with θ̇ = 2√(g/l).
        assert!(points.iter().any(|p| (p[0] - saddle.q).abs() < 0.06 && p[1].abs() < 0.06));
        let top = points.iter().fold(0.0_f64, |m, p| m.max(p[1]));
        assert!((top - 2.0 * 9.81_f64.sqrt()).abs() < 0.01 * top, "{top}");
    }
}

#[test]
fn level_sets_inside_the_separatrix_are_closed_curves() {
    let p = Pendulum::new();
    let energy = phase_energy(&p);
    let grid = PhaseGrid::new((-PI, PI), (-8.0, 8.0), 201, 201);
    let inside = [0.05, 0.5, 1.0, 1.5, 1.95].map(|f| f * MGL);
    for set in level_sets(&energy, &grid, &inside).unwrap() {
        assert_eq!(set.curves.len(), 1, "level {}", set.level);
        let curve = &set.curves[0];
        assert!(curve.closed, "level {} is not closed", set.level);
        assert!(curve.points.len() > 20);
        for q in &curve.points {
            assert!(q[0].abs() < PI, "{q:?}");
            assert!((energy(q[0], q[1]) - set.level).abs() < 0.01 * set.level, "{q:?} at level {}", set.level);
        }
    }
    // Above the separatrix the levels are rotations: an open curve above the axis and one below, across the grid.
    for set in level_sets(&energy, &grid, &[2.5 * MGL, 3.0 * MGL]).unwrap() {
        assert_eq!(set.curves.len(), 2, "level {}", set.level);
        for curve in &set.curves {
            assert!(!curve.closed);
            assert!(curve.points.iter().all(|q| q[1].abs() > 1.0));
            let span =
                curve.points.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), q| (a.min(q[0]), b.max(q[0])));
            assert!(span.0 < -PI + 1e-9 && span.1 > PI - 1e-9, "{span:?}");
        }
    }
}

#[test]
fn damped_trajectories_spiral_into_the_origin() {
    let p = Pendulum { b: 0.5, ..Pendulum::new() };
    let energy = phase_energy(&p);
    let starts = [[3.0, 0.0], [-3.0, 0.0], [0.0, 5.0], [1.0, -4.0]];
    for o in orbits(&p, &starts, &options(40.0), ZeroInput) {
        assert!(o.is_complete(), "{:?}", o.error);
        let end = o.trajectory.final_state().unwrap();
        assert!(end.norm() < 1e-3, "from {:?} to {end:?}", o.start);
        // dE/dt = −b θ̇² ≤ 0 (up to the integration error), and θ̇ keeps changing sign: a spiral, not a creep.
        let e: Vec<f64> = o.trajectory.states.iter().map(|x| energy(x[0], x[1])).collect();
        assert!(e.windows(2).all(|w| w[1] <= w[0] + 1e-8), "energy increased from {:?}", o.start);
        let turns = o.trajectory.states.windows(2).filter(|w| w[0][1] * w[1][1] < 0.0).count();
        assert!(turns >= 10, "{turns}");
    }
    let rest = equilibria(&p, &PhaseGrid::new((-1.0, 1.0), (-1.0, 1.0), 21, 3), ZeroInput).unwrap();
    assert_eq!(rest.len(), 1);
    assert_eq!(rest[0].kind, EquilibriumKind::Stable);
    assert!((rest[0].damping + 0.5).abs() < 1e-6, "{:?}", rest[0]);
}

#[test]
fn a_constant_torque_moves_the_equilibria_to_asin_tau_over_mgl() {
    for ratio in [0.3, 0.5, 0.9] {
        let p = Pendulum::new();
        let tau = ratio * MGL;
        let input = ConstantInput(Vector1::new(tau));
        let rest = equilibria(&p, &PhaseGrid::new((-PI, PI), (-1.0, 1.0), 121, 3), input).unwrap();
        let theta_star = ratio.asin();
        assert_eq!(rest.len(), 2, "{rest:?}");
        assert!((rest[0].q - theta_star).abs() < 1e-12 && rest[0].kind == EquilibriumKind::Center, "{rest:?}");
        assert!((rest[1].q - (PI - theta_star)).abs() < 1e-12 && rest[1].kind == EquilibriumKind::Saddle, "{rest:?}");

        // With damping, the pendulum released at the bottom settles at θ*.
        let damped = Pendulum { b: 3.0, ..p };
        let o = orbit(&damped, Pendulum::state(Vector1::new(0.0), Vector1::new(0.0)), &options(40.0), input);
        let end = o.trajectory.final_state().unwrap();
        assert!((end[0] - theta_star).abs() < 1e-5 && end[1].abs() < 1e-5, "{end:?} vs θ* = {theta_star}");
    }
}

#[test]
fn the_spring_mass_decay_rate_is_minus_b_over_2m() {
    for b in [0.2, 0.8, 2.0] {
        let s = SpringMassDamper { b, ..SpringMassDamper::new() };
        let o = orbit(&s, SpringMassDamper::state(Vector1::new(1.5), Vector1::new(0.0)), &options(25.0), ZeroInput);
        let x: Vec<f64> = o.trajectory.states.iter().map(|state| state[0]).collect();
        let fit = peak_decay_rate(&o.trajectory.times, &x, 1e-6).unwrap();
        let expected = -b / (2.0 * s.m);
        assert!(fit.points >= 3, "{fit:?}");
        assert!(((fit.rate - expected) / expected).abs() < 0.02, "b = {b}: {} vs {expected}", fit.rate);
    }
}

#[test]
fn undamped_spring_mass_orbits_are_ellipses_and_the_arrows_are_unit_vectors() {
    let s = SpringMassDamper::new();
    for o in orbits(&s, &[[0.5, 0.0], [1.0, 1.0], [0.0, -3.0]], &options(5.0), ZeroInput) {
        let c0 = s.k * o.start[0].powi(2) + s.m * o.start[1].powi(2);
        for [x, v] in o.phase_points() {
            assert!((s.k * x * x + s.m * v * v - c0).abs() < 1e-7 * c0);
        }
    }
    let grid = PhaseGrid::new((-2.0, 2.0), (-4.0, 4.0), 11, 11);
    let field = vector_field(&s, &grid, ZeroInput).unwrap();
    assert_eq!((field.arrows.len(), field.failures), (121, 0));
    for arrow in &field.arrows {
        let [x, v] = arrow.at;
        assert_eq!(arrow.velocity, [v, -s.k / s.m * x]);
        let length = arrow.direction[0].hypot(arrow.direction[1]);
        if x == 0.0 && v == 0.0 {
            assert_eq!((length, arrow.speed), (0.0, 0.0));
        } else {
            assert!((length - 1.0).abs() < 1e-12);
        }
    }
}

/// q̇ = v, v̇ = v²: v = v₀ / (1 − v₀ t) blows up at t = 1/v₀.
struct BlowUp;

impl FirstOrderSystem<2, 1> for BlowUp {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["q", "v"];
    const INPUTS: [&'static str; 1] = ["u"];

    fn rhs(&self, _t: f64, x: &SVector<f64, 2>, _u: &SVector<f64, 1>) -> Result<SVector<f64, 2>, DynamicsError> {
        Ok(Vector2::new(x[1], x[1] * x[1]))
    }
}

#[test]
fn an_integration_error_keeps_the_partial_trajectory() {
    let trajectories = orbits(&BlowUp, &[[0.0, 1.0], [0.0, -1.0]], &options(2.0), ZeroInput);
    let (blown, fine) = (&trajectories[0], &trajectories[1]);
    assert!(blown.error.is_some() && !blown.is_complete());
    let (t_last, _) = blown.trajectory.last().unwrap();
    assert!(t_last > 0.9 && t_last < 1.0, "{t_last}");
    assert!(blown.trajectory.len() > 1000);
    assert!(fine.is_complete() && fine.trajectory.len() == 4001);
}

#[test]
fn the_csv_header_names_the_coordinates() {
    let p = Pendulum::new();
    let o = orbit(&p, Pendulum::state(Vector1::new(1.0), Vector1::new(0.0)), &options(1.0), ZeroInput);
    assert!(o.trajectory.to_csv(&Pendulum::<f64>::STATES).starts_with("t,theta,dot(theta)\n"));
    let d = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let o = orbit(&d, x0, &options(1.0), ZeroInput);
    let csv = o.trajectory.to_csv(&DoublePendulum::<f64>::STATES);
    assert_eq!(csv.lines().next(), Some("t,th1,th2,dot(th1),dot(th2)"));
    assert_eq!(csv.lines().count(), 4002);
    let series = TimeSeries::components(&o.trajectory, &DoublePendulum::<f64>::STATES);
    let labels: Vec<&str> = series.iter().map(|s| s.label.as_str()).collect();
    assert_eq!(labels, ["th1", "th2", "dot(th1)", "dot(th2)"]);
}

#[test]
fn double_pendulum_starts_1e9_apart_separate_exponentially() {
    let d = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(3.0, 0.5), Vector2::zeros());
    let options =
        TrajectoryOptions { span: (0.0, 12.0), samples: 2401, method: DormandPrince::with_tolerances(1e-12, 1e-12) };
    let run = divergence(&d, x0, Vector4::new(1e-9, 0.0, 0.0, 0.0), &options, ZeroInput);
    assert!(run.reference.is_complete() && run.perturbed.is_complete());
    assert_eq!(run.times.len(), 2401);
    assert!((run.distances[0] - 1e-9).abs() < 1e-15);
    let last = run.distances[run.distances.len() - 1];
    assert!(last > 1e-3, "{last}");
    let fit = run.lyapunov_fit(1e-2).unwrap();
    assert!(fit.rate > 0.5 && fit.rate < 5.0, "{fit:?}");
}

#[test]
fn a_phase_portrait_collects_field_equilibria_and_families() {
    let p = Pendulum::new();
    let grid = PhaseGrid::new((-4.0, 4.0), (-8.0, 8.0), 17, 17);
    let mut portrait = PhasePortrait::new(&p, &grid, ZeroInput).unwrap();
    assert_eq!(portrait.field.arrows.len(), 17 * 17);
    assert_eq!(portrait.equilibria.len(), 3);
    let family = portrait.add_orbits("oscillations", &p, &[[1.0, 0.0]], &options(2.0), ZeroInput);
    assert_eq!((family.label.as_str(), family.orbits.len()), ("oscillations", 1));
    assert!(PhasePortrait::new(&p, &PhaseGrid::new((1.0, -1.0), (0.0, 1.0), 5, 5), ZeroInput).is_err());
}

#[cfg(feature = "plot")]
mod pictures {
    //! With the `plot` feature: the pictures are written, and bad requests are errors.

    use super::*;
    use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, PlotError, Rgb, save_grid, save_panels};

    fn folder(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("lagrange-phase-portraits-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn portrait() -> Chart {
        let p = Pendulum::new();
        let grid = PhaseGrid::new((-2.0 * PI, 2.0 * PI), (-10.0, 10.0), 21, 17);
        let fine = PhaseGrid::new(grid.q_range, grid.qd_range, 201, 161);
        let mut portrait = PhasePortrait::new(&p, &grid, ZeroInput).unwrap();
        portrait.separatrices.push(level_through(phase_energy(&p), &fine, [PI, 0.0]).unwrap());
        portrait.level_sets = level_sets(phase_energy(&p), &fine, &[MGL, 3.0 * MGL]).unwrap();
        portrait.add_orbits("oscillations", &p, &[[1.0, 0.0], [2.5, 0.0]], &options(4.0), ZeroInput);
        portrait.add_orbits("rotations", &p, &[[-2.0 * PI, 8.0]], &options(3.0), ZeroInput);
        Chart::phase_portrait(&portrait, "Pendulum", "θ (rad)", "dθ/dt (rad/s)")
    }

    fn assert_written(path: &std::path::Path) {
        let bytes = std::fs::read(path).unwrap();
        assert!(bytes.len() > 1000, "{}: {} bytes", path.display(), bytes.len());
        if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
            assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        } else {
            let text = String::from_utf8(bytes).unwrap();
            assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
            assert!(text.contains("separatrix") || text.contains("distance"));
        }
    }

    #[test]
    fn phase_portraits_are_written_as_svg_and_png() {
        let dir = folder("portrait");
        let chart = portrait();
        for name in ["pendulum.svg", "pendulum.png", "PENDULUM.PNG"] {
            let path = dir.join(name);
            chart.save(&path, (640, 480)).unwrap();
            assert_written(&path);
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn time_series_on_a_log_scale_and_panels_are_written() {
        let dir = folder("series");
        let d = DoublePendulum::new();
        let x0 = DoublePendulum::state(Vector2::new(3.0, 0.5), Vector2::zeros());
        let run = divergence(&d, x0, Vector4::new(1e-9, 0.0, 0.0, 0.0), &options(6.0), ZeroInput);
        let log = Chart::time_series("Divergence", "t (s)", "distance", &[run.series("distance")]).with_log_y();
        let coordinates = TimeSeries::components(&run.reference.trajectory, &DoublePendulum::<f64>::STATES);
        let linear = Chart::time_series("Coordinates", "t (s)", "rad", &coordinates[..2]);
        let mut scatter =
            Chart::scatter("Points", "x", "y", &[("a", vec![[0.0, 0.0], [1.0, 1.0]]), ("b", vec![[0.5, 0.2]])]);
        for (k, marker) in [Marker::Dot, Marker::Ring, Marker::Cross, Marker::Square].into_iter().enumerate() {
            scatter.points(
                format!("{marker:?}"),
                vec![[0.1 * k as f64, 0.9]],
                MarkerStyle::new(marker, Rgb::BLACK, 4.0),
            );
        }
        scatter.line("dashed", vec![[0.0, 1.0], [1.0, 0.0]], LineStyle::dashed(Rgb::VERMILION, 2.0));
        for name in ["divergence.svg", "divergence.png"] {
            let path = dir.join(name);
            log.save(&path, (640, 400)).unwrap();
            assert_written(&path);
        }
        let path = dir.join("panels.png");
        save_panels(&[linear, log, scatter, portrait()], &path, (2000, 500)).unwrap();
        assert_written(&path);
        std::fs::remove_dir_all(dir).unwrap();
    }

    /// The width and height of a PNG file, from its IHDR chunk.
    fn png_size(path: &std::path::Path) -> (u32, u32) {
        let bytes = std::fs::read(path).unwrap();
        assert_eq!(&bytes[12..16], b"IHDR");
        let word = |at: usize| u32::from_be_bytes(bytes[at..at + 4].try_into().unwrap());
        (word(16), word(20))
    }

    /// The (x, y) of the SVG text element that reads `text`.
    fn text_position(svg: &str, text: &str) -> (f64, f64) {
        let (tag, _) = svg
            .split("<text")
            .skip(1)
            .filter_map(|element| element.split_once('>'))
            .find(|(_, rest)| rest.split("</text>").next().is_some_and(|content| content.trim() == text))
            .unwrap_or_else(|| panic!("no text {text:?}"));
        let number = |name: &str| {
            let value = tag.split(&format!(" {name}=\"")).nth(1).and_then(|v| v.split('"').next()).unwrap();
            value.parse::<f64>().unwrap()
        };
        (number("x"), number("y"))
    }

    #[test]
    fn panels_are_laid_out_in_a_grid() {
        let dir = folder("grid");
        let charts: Vec<Chart> =
            (1..=4).map(|k| Chart::new(format!("panel {k}"), "x", "y").with_x_range((0.0, 1.0))).collect();
        // Four charts in 1000 × 800: 2 × 2 panels of 500 × 400, titles centred at the top of each.
        let svg = dir.join("grid.svg");
        save_panels(&charts, &svg, (1000, 800)).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        let at: Vec<(f64, f64)> = (1..=4).map(|k| text_position(&text, &format!("panel {k}"))).collect();
        assert_eq!((at[0].0, at[1].0, at[2].0, at[3].0), (250.0, 750.0, 250.0, 750.0), "{at:?}");
        assert!(at[0].1 == at[1].1 && at[2].1 == at[3].1 && at[2].1 - at[0].1 == 400.0, "{at:?}");
        let png = dir.join("grid.png");
        save_panels(&charts, &png, (1000, 800)).unwrap();
        assert_eq!(png_size(&png), (1000, 800));
        // The same four in one row when the figure is wide, and in three columns when asked: the fourth starts
        // the second row.
        save_panels(&charts, &svg, (2000, 500)).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        let row: Vec<(f64, f64)> = (1..=4).map(|k| text_position(&text, &format!("panel {k}"))).collect();
        assert_eq!(row.iter().map(|p| p.0).collect::<Vec<_>>(), [250.0, 750.0, 1250.0, 1750.0]);
        assert!(row.iter().all(|p| p.1 == row[0].1));
        save_grid(&charts, 3, &svg, (1200, 800)).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        let (first, fourth) = (text_position(&text, "panel 1"), text_position(&text, "panel 4"));
        assert_eq!((first.0, fourth.0, fourth.1 - first.1), (200.0, 200.0, 400.0));
        save_grid(&charts, 3, &png, (1200, 800)).unwrap();
        assert_eq!(png_size(&png), (1200, 800));
        assert!(matches!(save_grid(&charts, 0, &png, (1200, 800)), Err(PlotError::NoColumns)));
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn bad_requests_are_errors_not_panics() {
        let dir = folder("errors");
        let chart = portrait();
        assert!(matches!(chart.save(dir.join("a.jpg"), (100, 100)), Err(PlotError::UnsupportedFormat { .. })));
        assert!(matches!(chart.save(dir.join("a"), (100, 100)), Err(PlotError::UnsupportedFormat { .. })));
        assert!(matches!(chart.save(dir.join("a.png"), (0, 100)), Err(PlotError::InvalidSize { .. })));
        assert!(matches!(chart.save(dir.join("a.svg"), (100, 100_000)), Err(PlotError::InvalidSize { .. })));
        assert!(matches!(save_panels(&[], dir.join("a.svg"), (100, 100)), Err(PlotError::NoCharts)));
        let bad_range = Chart::new("", "x", "y").with_x_range((1.0, 1.0));
        assert!(matches!(
            bad_range.save(dir.join("a.svg"), (100, 100)),
            Err(PlotError::InvalidRange { axis: "x", .. })
        ));
        let bad_log = Chart::new("", "x", "y").with_y_range((0.0, 1.0)).with_log_y();
        assert!(matches!(bad_log.save(dir.join("a.png"), (100, 100)), Err(PlotError::InvalidRange { axis: "y", .. })));
        let missing = dir.join("no such folder").join("a.png");
        assert!(matches!(chart.save(&missing, (100, 100)), Err(PlotError::Io { .. })));
        // An empty chart, NaN data and a single point still draw.
        let mut odd = Chart::new("odd", "x", "y");
        odd.line("nan", vec![[f64::NAN, 1.0], [0.0, f64::INFINITY]], LineStyle::solid(Rgb::BLUE, 1.0));
        odd.points("one", vec![[2.0, 3.0]], MarkerStyle::new(Marker::Dot, Rgb::BLACK, 3.0));
        Chart::new("empty", "x", "y").save(dir.join("empty.png"), (200, 100)).unwrap();
        odd.save(dir.join("odd.svg"), (200, 100)).unwrap();
        odd.with_log_y().save(dir.join("odd.png"), (200, 100)).unwrap();
        assert!(!std::fs::exists(dir.join("a.png")).unwrap());
        std::fs::remove_dir_all(dir).unwrap();
    }
}
