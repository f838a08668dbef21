//! The double pendulum of `examples/double_pendulum.rs` (absolute angles, from (3.0, 0.5) at rest) as an animation:
//! the links with their joints, the bobs, and the path of the tip.
//!
//! `cargo run --features view --example view_double_pendulum [page.html]` writes the viewer page (by default
//! `target/viewer/double_pendulum.html`), a still at t = 2.5 s and an animated PNG of the whole motion next to it.

use lagrange::controller::ZeroInput;
use lagrange::nalgebra::{Vector2, Vector4};
use lagrange::prelude::*;
use lagrange::view::{
    Dimension, Geometry, Pose, RenderOptions, Rgb, Samples, Scene, SceneBuilder, chain_joints, write_apng, write_png,
    xy,
};

lagrangian! {
    /// The planar double pendulum with point masses, both angles from the downward vertical.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th2);
        let y2 = y1 - l2 * cos(th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

/// The span shown, in seconds, and the frames per second.
pub(crate) const SPAN: f64 = 10.0;
const FPS: f64 = 60.0;

/// The pivot, the elbow and the tip of the state `x`.
fn joints(p: &DoublePendulum, x: &Vector4<f64>) -> Vec<[f64; 3]> {
    chain_joints([0.0, 0.0], &[p.l1, p.l2], &[x[0], x[1]])
}

/// The scene: 10 s of the motion, integrated with Dormand-Prince's dense output at the frame times.
pub(crate) fn scene() -> Result<Scene, Box<dyn std::error::Error>> {
    let pendulum = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(3.0, 0.5), Vector2::zeros());
    let times: Vec<f64> = (0..=(SPAN * FPS) as usize).map(|k| k as f64 / FPS).collect();
    let run =
        DormandPrince::with_tolerances(1e-10, 1e-10).integrate_dense(&pendulum, (0.0, SPAN), x0, ZeroInput, &times)?;
    let samples = Samples::from_trajectory(&run)?;
    let p = &pendulum;
    let scene = SceneBuilder::new("Double pendulum from (3.0, 0.5) rad", Dimension::Two, &samples)
        .fixed("pivot", Geometry::rectangle(0.3, 0.06), Rgb::LIGHT_GREY, Pose::at(xy(0.0, 0.03)))
        .trace("path of the tip", Rgb::VERMILION, 1.5, |s| joints(p, &s.x)[2])
        .line("links", Rgb::GREY, 4.0, 4.0, |s| joints(p, &s.x))
        .point_body("bob 1", Geometry::Sphere { radius: 0.08 }, Rgb::BLUE, |s| joints(p, &s.x)[1])
        .point_body("bob 2", Geometry::Sphere { radius: 0.08 }, Rgb::BLUE, |s| joints(p, &s.x)[2])
        .build()?;
    Ok(scene)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let page = std::env::args().nth(1).unwrap_or_else(|| "target/viewer/double_pendulum.html".to_owned());
    let page = std::path::PathBuf::from(page);
    if let Some(dir) = page.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let scene = scene()?;
    scene.write_html(&page)?;
    let still = page.with_extension("png");
    write_png(&scene, 2.5, &still, &RenderOptions::default())?;
    // The whole motion as an animated PNG, 15 pictures a second at 400 × 300, which browsers play as an image.
    let animation = page.with_extension("apng.png");
    write_apng(&scene, &animation, 15.0, &RenderOptions { width: 400, height: 300, ..RenderOptions::default() })?;
    println!("{} frames over {SPAN} s", scene.frame_count());
    println!("  {}\n  {}\n  {}", page.display(), still.display(), animation.display());
    Ok(())
}
