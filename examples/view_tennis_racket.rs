//! The tennis racket of `examples/tennis_racket.rs` flipping about its intermediate axis, as an animation: the body
//! of `bodies:` drawn from its rotation (the output `attitude`), a plate whose moments of inertia are in the
//! declaration's order with a handle along its smallest axis, and the intermediate axis' tip traced as it flips.
//!
//! `cargo run --features view --example view_tennis_racket [page.html]` writes the viewer page (by default
//! `target/viewer/tennis_racket.html`) and a still at t = 6 s next to it.

use lagrange::controller::ZeroInput;
use lagrange::nalgebra::Vector3;
use lagrange::prelude::*;
use lagrange::view::{Dimension, Geometry, Pose, RenderOptions, Rgb, Samples, Scene, SceneBuilder, write_png};

lagrangian! {
    /// A free rigid body in z-y-x (yaw, pitch, roll) angles with principal moments `ixx` < `izz` < `iyy`.
    pub struct Racket {
        coordinates: [yaw, pitch, roll],
        parameters: [ixx = 1.0, iyy = 3.0, izz = 2.0],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        bodies: [Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: r, inertia: diag(ixx, iyy, izz) }],
        outputs: [omega = body_angular_velocity(r), attitude = r],
    }
}

/// The span shown, in seconds, and the frames per second.
pub(crate) const SPAN: f64 = 20.0;
const FPS: f64 = 30.0;

/// The scene: 20 s of the free spin from 5 rad/s about z perturbed by 0.01 rad/s about y.
pub(crate) fn scene() -> Result<Scene, Box<dyn std::error::Error>> {
    let body = Racket::new();
    let x0 = Racket::state(Vector3::zeros(), Vector3::new(5.0, 0.01, 0.0));
    let times: Vec<f64> = (0..=(SPAN * FPS) as usize).map(|k| k as f64 / FPS).collect();
    let run =
        DormandPrince::with_tolerances(1e-11, 1e-11).integrate_dense(&body, (0.0, SPAN), x0, ZeroInput, &times)?;
    let samples = Samples::from_trajectory(&run)?;
    let attitude = |x: &lagrange::nalgebra::SVector<f64, 6>| {
        Pose::from_matrix(&body.attitude(&Racket::split_state(x).0), &Vector3::zeros())
    };
    // A plate with sides a, b, c has moments ∝ (b² + c², a² + c², a² + b²): sides (1.41, 0.08, 1) give nearly
    // 1 : 3 : 2, the declaration's ixx : iyy : izz.
    let plate = Geometry::Cuboid { size: [0.85, 0.05, 0.6] };
    let handle = Geometry::Cylinder { radius: 0.03, length: 0.5 };
    // The handle along the body's x axis: the cylinder's z turned onto x.
    let along_x =
        Pose { rotation: [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]], translation: [0.67, 0.0, 0.0] };
    let axis_tip = |x: &lagrange::nalgebra::SVector<f64, 6>| attitude(x).apply([0.0, 0.0, 0.55]);
    let scene = SceneBuilder::new("Tennis racket: flips about the intermediate axis", Dimension::Three, &samples)
        .body("plate", plate, Rgb::BLUE, |s| attitude(&s.x))
        .body("handle", handle, Rgb::ORANGE, |s| attitude(&s.x).then(&along_x))
        .line("intermediate axis", Rgb::VERMILION, 3.0, 0.0, |s| vec![[0.0; 3], axis_tip(&s.x)])
        .trace("tip of the intermediate axis", Rgb::GREEN, 1.5, |s| axis_tip(&s.x))
        .build()?;
    Ok(scene)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let page = std::env::args().nth(1).unwrap_or_else(|| "target/viewer/tennis_racket.html".to_owned());
    let page = std::path::PathBuf::from(page);
    if let Some(dir) = page.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    let scene = scene()?;
    scene.write_html(&page)?;
    let still = page.with_extension("png");
    write_png(&scene, 6.0, &still, &RenderOptions::default())?;
    println!("{} frames over {SPAN} s\n  {}\n  {}", scene.frame_count(), page.display(), still.display());
    Ok(())
}
