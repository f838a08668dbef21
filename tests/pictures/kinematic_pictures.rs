//! The pictures of the kinematic examples (feature `plot`): the files are written, and the data drawn in them is
//! what the chapter says, the particle's endpoints in the disk of radius vmax and the unicycle's within the lateral
//! bound 1 − cos T.
#![cfg(feature = "plot")]

use crate::common;

use std::f64::consts::TAU;

use common::Rng;
use lagrange::controller::ConstantInput;
use lagrange::kinematic::integrate_piecewise;
use lagrange::nalgebra::{SVector, Vector2, Vector3};
use lagrange::phase::Polyline;
use lagrange::plot::{Chart, LineStyle, Marker, MarkerStyle, Rgb, save_panels};
use lagrange::prelude::*;

control_system! {
    /// A free particle in the plane driven by its velocity.
    pub struct Particle {
        states: [x, y],
        inputs: [u1, u2],
        dynamics: [u1, u2],
    }
}

control_system! {
    /// The unicycle.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta), omega],
    }
}

fn endpoints<S, const N: usize>(system: &S, controls: &[Vec<Vector2<f64>>]) -> Vec<[f64; 2]>
where
    S: FirstOrderSystem<N, 2, Scalar = f64>,
{
    controls
        .iter()
        .map(|sequence| {
            let piece = 1.0 / sequence.len() as f64;
            let pieces: Vec<(f64, Vector2<f64>)> = sequence.iter().map(|&u| (piece, u)).collect();
            let trajectory =
                integrate_piecewise(&Rk4::new(piece / 16.0), system, 0.0, SVector::zeros(), &pieces).unwrap();
            let end = trajectory.final_state().unwrap();
            [end[0], end[1]]
        })
        .collect()
}

/// The number of times `needle` occurs in the file at `path`.
fn occurrences(path: &std::path::Path, needle: &str) -> usize {
    std::fs::read_to_string(path).unwrap().matches(needle).count()
}

#[test]
fn reachable_sets_and_a_trajectory_are_drawn() {
    let dir = std::env::temp_dir().join(format!("lagrange-kinematic-pictures-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut rng = Rng::new(41);
    let disk: Vec<Vec<Vector2<f64>>> = (0..300)
        .map(|_| {
            let (r, a) = (rng.uniform(0.0, 1.0).sqrt(), rng.uniform(0.0, TAU));
            vec![Vector2::new(r * a.cos(), r * a.sin())]
        })
        .collect();
    let boxed: Vec<Vec<Vector2<f64>>> = (0..300).map(|_| (0..4).map(|_| rng.vector(-1.0, 1.0)).collect()).collect();
    let (particle, unicycle) = (endpoints(&Particle::new(), &disk), endpoints(&Unicycle::new(), &boxed));
    assert!(particle.iter().all(|p| p[0].hypot(p[1]) <= 1.0 + 1e-12));
    assert!(unicycle.iter().all(|p| p[1].abs() <= 1.0 - 1.0f64.cos() + 1e-9));

    let dots = |colour| MarkerStyle::new(Marker::Dot, colour, 1.6);
    let circle: Vec<[f64; 2]> = (0..100).map(|k| f64::from(k) * TAU / 100.0).map(|a| [a.cos(), a.sin()]).collect();
    let mut left = Chart::new("Free particle", "x (m)", "y (m)").with_x_range((-1.2, 1.2)).with_y_range((-1.2, 1.2));
    left.points("endpoints", particle.clone(), dots(Rgb::BLUE)).lines(
        "|x| = vmax",
        [Polyline { points: circle, closed: true }],
        LineStyle::dashed(Rgb::VERMILION, 1.5),
    );
    let mut right = Chart::new("Unicycle", "x (m)", "y (m)").with_x_range((-1.2, 1.2)).with_y_range((-1.2, 1.2));
    right.points("endpoints", unicycle.clone(), dots(Rgb::GREEN));
    for extension in ["svg", "png"] {
        let path = dir.join(format!("reachable_sets.{extension}"));
        save_panels(&[left.clone(), right.clone()], &path, (1000, 500)).unwrap();
        assert!(std::fs::metadata(&path).unwrap().len() > 10_000, "{} is too small", path.display());
    }
    let svg = dir.join("reachable_sets.svg");
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    // Every endpoint is a marker inside the window, so each is drawn.
    assert!(occurrences(&svg, "<circle") >= particle.len() + unicycle.len(), "{}", occurrences(&svg, "<circle"));
    let png = std::fs::read(dir.join("reachable_sets.png")).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");

    // The worked example over the unicycle's field.
    let system = Unicycle::new();
    let u = Vector2::new(1.0, std::f64::consts::FRAC_PI_4);
    let trajectory = Rk4::new(1e-2).integrate(&system, (0.0, 2.0), Vector3::zeros(), ConstantInput(u)).unwrap();
    let path: Vec<[f64; 2]> = trajectory.states.iter().map(|s| [s[0], s[1]]).collect();
    let end = *path.last().unwrap();
    assert!((end[0] - 4.0 / std::f64::consts::PI).abs() < 1e-8 && (end[1] - 4.0 / std::f64::consts::PI).abs() < 1e-8);
    let mut chart = Chart::new("Unicycle", "x (m)", "y (m)");
    chart.line("trajectory", path, LineStyle::solid(Rgb::BLUE, 2.0));
    let file = dir.join("unicycle_trajectory.svg");
    chart.save(&file, (600, 600)).unwrap();
    assert!(occurrences(&file, "<polyline") + occurrences(&file, "<path") > 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
