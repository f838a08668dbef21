//! The Panda of `examples/panda.rs` tracking its joint-space trajectory by computed torque from 0.1 rad off, as an
//! animation: every link drawn from `frame_placement` (a line and joint markers, the link tree read from the URDF),
//! and the path of the hand's tool centre point.
//!
//! `cargo run --features view --example view_panda [page.html]` writes the viewer page (by default
//! `target/viewer/panda.html`) and a still at t = 1.25 s next to it.

use lagrange::controller::feedback;
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;
use lagrange::view::{Dimension, Pose, RenderOptions, RobotModel, Samples, Scene, SceneBuilder, write_png};

robot! {
    /// The Franka Emika Panda arm, seven revolute joints, from example-robot-data's URDF.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

type V7 = SVector<f64, 7>;

/// The span shown, in seconds, and the frames per second.
pub(crate) const SPAN: f64 = 5.0;
const FPS: f64 = 30.0;

/// The desired joint trajectory of `examples/panda.rs`: each joint swings about the ready pose.
fn desired(t: f64) -> (V7, V7, V7) {
    let ready = V7::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    let (mut q, mut qd, mut qdd) = (ready, V7::zeros(), V7::zeros());
    for k in 0..7 {
        let (a, w) = (0.3, 1.0 + 0.25 * k as f64);
        q[k] += a * (w * t).sin();
        qd[k] = a * w * (w * t).cos();
        qdd[k] = -a * w * w * (w * t).sin();
    }
    (q, qd, qdd)
}

/// The scene: the computed-torque motion, integrated with Dormand-Prince's dense output at the frame times.
pub(crate) fn scene() -> Result<Scene, Box<dyn std::error::Error>> {
    let panda = Panda::new();
    let (kp, kd) = (100.0, 20.0);
    let control = |t: f64, x: &SVector<f64, 14>| {
        let (q, qd) = Panda::split_state(x);
        let (q_d, qd_d, qdd_d) = desired(t);
        panda.inverse_dynamics(&q, &qd, &(qdd_d + (qd_d - qd) * kd + (q_d - q) * kp))
    };
    let start = Panda::state(desired(0.0).0 + V7::repeat(0.1), desired(0.0).1);
    let times: Vec<f64> = (0..=(SPAN * FPS) as usize).map(|k| k as f64 / FPS).collect();
    let run = DormandPrince::with_tolerances(1e-8, 1e-8).integrate_dense(
        &panda,
        (0.0, SPAN),
        start,
        feedback(control),
        &times,
    )?;
    let samples = Samples::from_trajectory(&run)?;
    // The same file `robot!` read, for the link tree (it has no visuals: a line and joint markers per link).
    let model = RobotModel::parse(include_str!("../robots/panda/panda.urdf"))?;
    let hand = Panda::FRAMES.iter().position(|f| *f == "panda_hand_tcp").ok_or("no frame `panda_hand_tcp`")?;
    let scene = SceneBuilder::new("Panda: computed-torque tracking", Dimension::Three, &samples)
        .robot(&Panda::FRAMES, Some(&model), Some(hand), |k, s| {
            let (rotation, origin) = panda.frame_placement(k, &Panda::split_state(&s.x).0)?;
            Some(Pose::from_matrix(&rotation, &origin))
        })
        .build()?;
    Ok(scene)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let page = std::env::args().nth(1).unwrap_or_else(|| "target/viewer/panda.html".to_owned());
    let page = std::path::PathBuf::from(page);
    if let Some(dir) = page.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let scene = scene()?;
    scene.write_html(&page)?;
    let still = page.with_extension("png");
    write_png(&scene, 1.25, &still, &RenderOptions::default())?;
    println!("{} frames over {SPAN} s\n  {}\n  {}", scene.frame_count(), page.display(), still.display());
    Ok(())
}
