//! The passive compass-gait walker of `examples/compass_gait.rs` walking down its 3° slope, as an animation: a
//! hybrid run through five heel strikes, each jump marked on the time slider, the legs drawn from the stance
//! foot, which moves to the old swing foot at every strike, and the path of the hip.
//!
//! `cargo run --features view --example view_compass_gait [page.html]` writes the viewer page (by default
//! `target/viewer/compass_gait.html`) and a still at t = 2 s next to it.

#[allow(dead_code)]
#[path = "../tests/support/compass_gait.rs"]
mod compass_gait;

use compass_gait::{CompassGait, GAMMA, HeelStrike, PUBLISHED, free_walker, heel_strike_guard, tight};
use lagrange::controller::ZeroInput;
use lagrange::hybrid::{HybridSystem, Transition};
use lagrange::nalgebra::{SVector, Vector4};
use lagrange::view::{Dimension, Geometry, Pose, RenderOptions, Rgb, Samples, Scene, SceneBuilder, write_png, xy};

/// The span shown, in seconds, and the frames per second.
pub(crate) const SPAN: f64 = 4.0;
const FPS: f64 = 60.0;

/// The hip and the swing foot relative to the stance foot, for the stance state `x` (the model's positions).
fn hip_and_swing_foot(w: &CompassGait, x: &SVector<f64, 4>) -> ([f64; 2], [f64; 2]) {
    let l = w.a + w.b;
    let hip = [-l * x[1].sin(), l * x[1].cos()];
    (hip, [hip[0] + l * x[0].sin(), hip[1] - l * x[0].cos()])
}

/// The scene: the walker from the published fixed point, its stance and heel strikes as one hybrid run.
pub(crate) fn scene() -> Result<Scene, Box<dyn std::error::Error>> {
    let walker = CompassGait::new();
    let strike = HeelStrike { free: free_walker(&walker) };
    let walking = HybridSystem::new([walker]).transition(Transition::new(0, 0, heel_strike_guard(GAMMA), strike));
    let run = walking.integrate(&tight(), (0.0, SPAN), 0, Vector4::from(PUBLISHED), ZeroInput)?;
    // The stance foot of each arc: the first at the origin, each next one where the swing foot struck.
    let mut feet = vec![[0.0, 0.0]];
    for jump in &run.jumps {
        let (foot, (_, swing)) = (feet[feet.len() - 1], hip_and_swing_foot(&walker, &jump.before));
        feet.push([foot[0] + swing[0], foot[1] + swing[1]]);
    }
    let samples = Samples::from_hybrid(&run, Some(FPS))?;
    let w = &walker;
    let legs = |s: &lagrange::view::Sample<4>| {
        let foot = feet[s.segment];
        let (hip, swing) = hip_and_swing_foot(w, &s.x);
        vec![xy(foot[0], foot[1]), xy(foot[0] + hip[0], foot[1] + hip[1]), xy(foot[0] + swing[0], foot[1] + swing[1])]
    };
    // Each leg's mass sits `a` up from its foot.
    let along = |s: &lagrange::view::Sample<4>, from: usize, share: f64| {
        let v = legs(s);
        xy(v[from][0] + share * (v[1][0] - v[from][0]), v[from][1] + share * (v[1][1] - v[from][1]))
    };
    let share = w.a / (w.a + w.b);
    let reach = feet[feet.len() - 1][0] + 1.5;
    let ground = Geometry::Polygon { points: vec![[-1.0, 0.0], [reach, 0.0], [reach, -0.15], [-1.0, -0.15]] };
    let scene = SceneBuilder::new("Compass gait down a 3° slope", Dimension::Two, &samples)
        .fixed("slope", ground, Rgb::LIGHT_GREY, Pose::planar(0.0, 0.0, -GAMMA))
        .trace("path of the hip", Rgb::VERMILION, 1.5, |s| legs(s)[1])
        .line("legs", Rgb::GREY, 4.0, 4.0, legs)
        .point_body("stance leg's mass", Geometry::Sphere { radius: 0.04 }, Rgb::GREEN, |s| along(s, 0, share))
        .point_body("swing leg's mass", Geometry::Sphere { radius: 0.04 }, Rgb::GREEN, |s| along(s, 2, share))
        .point_body("hip", Geometry::Sphere { radius: 0.07 }, Rgb::BLUE, |s| legs(s)[1])
        .build()?;
    Ok(scene)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let page = std::env::args().nth(1).unwrap_or_else(|| "target/viewer/compass_gait.html".to_owned());
    let page = std::path::PathBuf::from(page);
    if let Some(dir) = page.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let scene = scene()?;
    scene.write_html(&page)?;
    let still = page.with_extension("png");
    write_png(&scene, 2.0, &still, &RenderOptions::default())?;
    println!("{} frames over {SPAN} s, {} heel strikes", scene.frame_count(), scene.jumps.len());
    println!("  {}\n  {}", page.display(), still.display());
    Ok(())
}
