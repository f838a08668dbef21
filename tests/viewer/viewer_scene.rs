//! The viewer's adapters and writers against hand computations: a robot's visuals placed by its frame placements,
//! a hybrid run's frames at its jumps, resampling, the page's embedded data read back as JSON, and bad input
//! rejected before any file is written.
#![cfg(feature = "view")]

use lagrange::controller::ZeroInput;
use lagrange::hybrid::{HybridSystem, Impact, Transition};
use lagrange::integrate::Trajectory;
use lagrange::nalgebra::{SVector, Vector2};
use lagrange::prelude::*;
use lagrange::view::{
    Dimension, Geometry, Pose, RenderOptions, Rgb, RobotModel, Samples, Scene, SceneBuilder, ViewError, render, xy,
};

robot! {
    /// A two-link arm with visuals of every kind, turning about z at both joints.
    pub struct VisualArm { urdf: "tests/data/viewer/visual_arm.urdf" }
}

fn urdf() -> RobotModel {
    RobotModel::parse(include_str!("../data/viewer/visual_arm.urdf")).unwrap()
}

/// A few seconds of the arm under gravity along −z, which turns neither joint: q moves at its initial speed.
fn arm_samples() -> Samples<4> {
    let x0 = VisualArm::state(Vector2::new(0.3, -0.5), Vector2::new(1.0, 0.5));
    let times: Vec<f64> = (0..=20).map(|k| f64::from(k) * 0.1).collect();
    let run = DormandPrince::with_tolerances(1e-10, 1e-10)
        .integrate_dense(&VisualArm::new(), (0.0, 2.0), x0, ZeroInput, &times)
        .unwrap();
    Samples::from_trajectory(&run).unwrap()
}

fn arm_scene(samples: &Samples<4>) -> Result<Scene, ViewError> {
    let arm = VisualArm::new();
    let model = urdf();
    SceneBuilder::new("visual arm", Dimension::Three, samples)
        .robot(&VisualArm::FRAMES, Some(&model), Some(2), |k, s| {
            let (r, p) = arm.frame_placement(k, &VisualArm::split_state(&s.x).0)?;
            Some(Pose::from_matrix(&r, &p))
        })
        .build()
}

fn close(a: [f64; 3], b: [f64; 3]) -> bool {
    a.iter().zip(&b).all(|(x, y)| (x - y).abs() < 1e-12)
}

#[test]
fn the_urdf_reader_finds_parents_visuals_and_colours() {
    let model = urdf();
    let names: Vec<&str> = model.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(names, VisualArm::FRAMES);
    assert_eq!(model.parents(&VisualArm::FRAMES), vec![None, Some(0), Some(1)]);
    assert_eq!(model.meshes_skipped, 1);
    assert_eq!(model.links[0].visuals[0].geometry, Geometry::Cuboid { size: [0.2, 0.2, 0.1] });
    assert_eq!(model.links[1].visuals[0].geometry, Geometry::Cylinder { radius: 0.03, length: 0.4 });
    assert_eq!(model.links[1].visuals[0].colour, Some(Rgb(153, 153, 179)));
    assert_eq!(model.links[2].visuals.len(), 1, "the mesh is skipped");
    // rpy = (0, π/2, 0) turns the cylinder's z axis onto the link's x axis.
    let r = model.links[1].visuals[0].origin.rotation;
    assert!(close([r[0][2], r[1][2], r[2][2]], [1.0, 0.0, 0.0]), "{r:?}");
}

#[test]
fn malformed_urdf_is_an_error_with_its_line() {
    let cases = [
        ("<robot>\n<link name=\"a\">\n</robot>", 3),
        ("<robot>\n<link name=\"a\"><visual><geometry><sphere/></geometry></visual></link>\n</robot>", 2),
        ("<robot>\n\n<joint name=\"j\"><parent link=\"a\"/></joint></robot>", 3),
        ("<robot><link name=\"a\"><visual><geometry><box size=\"1 2\"/></geometry></visual></link></robot>", 1),
    ];
    for (text, line) in cases {
        match RobotModel::parse(text) {
            Err(ViewError::Urdf { line: found, .. }) => assert_eq!(found, line, "{text}"),
            other => panic!("{text}: {other:?}"),
        }
    }
}

#[test]
fn visuals_and_links_follow_the_frame_placements() {
    let samples = arm_samples();
    let scene = arm_scene(&samples).unwrap();
    // Two links (base → upper, upper → fore), three visuals, the traced path of `fore`.
    assert_eq!((scene.lines.len(), scene.shapes.len(), scene.traces.len()), (2, 3, 1));
    for (frame, s) in samples.frames.iter().enumerate() {
        let (q1, q2) = (s.x[0], s.x[1]);
        let (c1, s1, c12, s12) = (q1.cos(), q1.sin(), (q1 + q2).cos(), (q1 + q2).sin());
        // By hand: the shoulder 0.1 above the base, turning by q1; the elbow 0.4 along the upper link.
        let elbow = [0.4 * c1, 0.4 * s1, 0.1];
        assert!(close(scene.shapes[0].poses[frame].translation, [0.0, 0.0, 0.05]));
        assert!(close(scene.shapes[1].poses[frame].translation, [0.2 * c1, 0.2 * s1, 0.1]));
        let cylinder_axis = scene.shapes[1].poses[frame].rotation.map(|row| row[2]);
        assert!(close(cylinder_axis, [c1, s1, 0.0]), "the cylinder lies along the upper link");
        let sphere = [elbow[0] + 0.3 * c12, elbow[1] + 0.3 * s12, 0.1];
        assert!(close(scene.shapes[2].poses[frame].translation, sphere));
        assert!(
            close(scene.lines[1].frames[frame][0], [0.0, 0.0, 0.1]) && close(scene.lines[1].frames[frame][1], elbow)
        );
        assert!(close(scene.traces[0].points[frame], elbow));
    }
    assert_eq!(scene.shapes[1].colour, Rgb(153, 153, 179));
    // A still, for the eye: target/tmp/visual_arm.png.
    let still = render(&scene, 1.0, &RenderOptions::default()).unwrap();
    still.write_png(std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("visual_arm.png")).unwrap();
    // Without the model the frames form a chain in their order, and a frame beyond them is an error.
    let arm = VisualArm::new();
    let chain = SceneBuilder::new("chain", Dimension::Three, &samples)
        .robot(&VisualArm::FRAMES, None, None, |k, s| {
            arm.frame_placement(k, &VisualArm::split_state(&s.x).0).map(|(r, p)| Pose::from_matrix(&r, &p))
        })
        .build()
        .unwrap();
    assert_eq!((chain.lines.len(), chain.shapes.len()), (2, 0));
    let beyond = SceneBuilder::new("beyond", Dimension::Three, &samples)
        .robot(&["base", "upper", "fore", "ghost"], None, None, |k, s| {
            arm.frame_placement(k, &VisualArm::split_state(&s.x).0).map(|(r, p)| Pose::from_matrix(&r, &p))
        })
        .build();
    assert!(matches!(beyond, Err(ViewError::UnknownFrame { index: 3, count: 4 })), "{beyond:?}");
}

lagrangian! {
    /// A ball at height `y` above the ground, which it touches at y = 0.
    pub struct Ball {
        coordinates: [y],
        parameters: [m = 0.5, g = 9.81],
        kinetic: m / 2.0 * dot(y).powi(2),
        potential: m * g * y,
        contacts: [y],
    }
}

#[test]
fn a_hybrid_run_shows_both_sides_of_every_jump_at_its_time() {
    let ball = Ball::new();
    let impact = Impact::new(&ball, ball, 0.5).unwrap();
    let hybrid = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(0), &impact));
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let run = hybrid.integrate(&dp, (0.0, 1.2), 0, Vector2::new(1.0, 0.0), ZeroInput).unwrap();
    assert!(run.jumps.len() >= 2);
    let samples = Samples::from_hybrid(&run, Some(30.0)).unwrap();
    assert_eq!(samples.jumps, run.jump_times());
    for (k, jump) in run.jumps.iter().enumerate() {
        let at: Vec<_> = samples.frames.iter().filter(|s| s.t == jump.t).collect();
        assert_eq!(at.len(), 2, "jump {k}");
        assert_eq!((at[0].x, at[0].segment), (jump.before, k));
        assert_eq!((at[1].x, at[1].segment), (jump.after, k + 1));
    }
    assert!(samples.frames.windows(2).all(|w| w[0].t <= w[1].t && w[0].segment <= w[1].segment));
    // Between the jumps, the frames are the 30 per second clock's, and the last frame is the run's end.
    let on_clock = samples.frames.iter().filter(|s| (s.t * 30.0 - (s.t * 30.0).round()).abs() < 1e-9).count();
    assert!(on_clock >= 30, "{on_clock} frames on the clock");
    assert_eq!(samples.frames.last().map(|s| s.t), Some(1.2));
    let scene = SceneBuilder::new("ball", Dimension::Two, &samples)
        .point_body("ball", Geometry::Sphere { radius: 0.05 }, Rgb::BLUE, |s| xy(0.0, s.x[0]))
        .build()
        .unwrap();
    // The page shows the state after the jump at the jump's time.
    let k = scene.frame_at(run.jumps[0].t);
    assert_eq!(samples.frames[k].x, run.jumps[0].after);
    assert_eq!(scene.jumps, run.jump_times());
}

#[test]
fn resampling_interpolates_linearly_between_points() {
    // x(t) = (t, 2t) at uneven times: linear interpolation is exact, so every frame is (t, 2t) at t = k / 4.
    let times = vec![0.0, 0.1, 0.7, 0.75, 1.3];
    let states = times.iter().map(|&t| Vector2::new(t, 2.0 * t)).collect();
    let trajectory = Trajectory { times, states, ..Default::default() };
    let samples = Samples::resampled(&trajectory, 4.0).unwrap();
    let expected = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25, 1.3];
    assert_eq!(samples.times(), expected);
    for s in &samples.frames {
        assert!((s.x - Vector2::new(s.t, 2.0 * s.t)).norm() < 1e-15, "{s:?}");
    }
    for fps in [0.0, -1.0, f64::NAN, f64::INFINITY, 1e4] {
        assert!(matches!(Samples::resampled(&trajectory, fps), Err(ViewError::InvalidFrameRate { .. })), "{fps}");
    }
}

#[test]
fn the_page_holds_the_scene_and_needs_no_network() {
    let samples = arm_samples();
    let scene = arm_scene(&samples).unwrap();
    let page = scene.to_html().unwrap();
    assert!(!page.contains("http://") && !page.contains("https://") && !page.contains(" src="), "a link out");
    let start = page.find("const SCENE = ").unwrap() + "const SCENE = ".len();
    let end = start + page[start..].find(";\n").unwrap();
    let json: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    let n = samples.frames.len();
    assert_eq!(json["dim"], 3);
    assert_eq!(json["times"].as_array().unwrap().len(), n);
    assert_eq!(json["shapes"][1]["geometry"]["kind"], "cylinder");
    assert_eq!(json["shapes"][1]["poses"].as_array().unwrap().len(), 12 * n);
    assert_eq!(json["lines"][0]["vertices"], 2);
    assert_eq!(json["lines"][0]["frames"].as_array().unwrap().len(), 6 * n);
    // The numbers round to six decimals: the sphere's x at frame 7 by hand.
    let s = &samples.frames[7];
    let x = 0.4 * s.x[0].cos() + 0.3 * (s.x[0] + s.x[1]).cos();
    let written = json["shapes"][2]["poses"][12 * 7 + 9].as_f64().unwrap();
    assert!((written - x).abs() <= 5e-7, "{written} against {x}");
}

/// Whether an error is the one a case expects.
type Expected = fn(&ViewError) -> bool;

#[test]
fn bad_input_is_an_error_before_any_file_is_written() {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("viewer-bad-input");
    std::fs::create_dir_all(&dir).unwrap();
    let empty: Trajectory<f64, 2> = Trajectory::default();
    assert!(matches!(Samples::from_trajectory(&empty), Err(ViewError::EmptyTrajectory)));
    let nan = Trajectory {
        times: vec![0.0, 0.5, 1.0],
        states: vec![Vector2::zeros(), Vector2::new(0.0, f64::NAN), Vector2::zeros()],
        ..Default::default()
    };
    let error = Samples::from_trajectory(&nan).unwrap_err();
    assert!(matches!(error, ViewError::NonFiniteState { index: 1, time: 0.5, component: 1, .. }), "{error}");
    assert!(matches!(Samples::resampled(&nan, 10.0), Err(ViewError::NonFiniteState { index: 1, .. })));

    // Scenes built by hand: a line with a frame missing, a NaN pose, a jump outside the span, times going back.
    let good = Trajectory { times: vec![0.0, 1.0], states: vec![SVector::<f64, 2>::zeros(); 2], ..Default::default() };
    let samples = Samples::from_trajectory(&good).unwrap();
    let base = SceneBuilder::new("base", Dimension::Two, &samples)
        .line("rod", Rgb::GREY, 2.0, 0.0, |s| vec![xy(0.0, 0.0), xy(1.0, s.t)])
        .build()
        .unwrap();
    let mut short = base.clone();
    short.lines[0].frames.pop();
    let mut nan_pose = base.clone();
    nan_pose.shapes.push(lagrange::view::Shape {
        name: "bob".into(),
        geometry: Geometry::Sphere { radius: 0.1 },
        colour: Rgb::BLUE,
        poses: vec![Pose::at(xy(0.0, 0.0)), Pose::at(xy(f64::NAN, 0.0))],
    });
    let mut outside = base.clone();
    outside.jumps.push(2.0);
    let mut backwards = base.clone();
    backwards.times = vec![1.0, 0.5];
    let mut no_frames = base.clone();
    no_frames.times.clear();
    let cases: [(Scene, Expected); 5] = [
        (short, |e| matches!(e, ViewError::FrameCountMismatch { expected: 2, found: 1, .. })),
        (nan_pose, |e| matches!(e, ViewError::NonFinite { frame: 1, .. })),
        (outside, |e| matches!(e, ViewError::JumpOutsideSpan { time: 2.0, .. })),
        (backwards, |e| matches!(e, ViewError::TimesDecrease { index: 1, .. })),
        (no_frames, |e| matches!(e, ViewError::EmptyTrajectory)),
    ];
    for (k, (scene, expected)) in cases.into_iter().enumerate() {
        let (page, still) = (dir.join(format!("{k}.html")), dir.join(format!("{k}.png")));
        let (html, png) =
            (scene.write_html(&page), lagrange::view::write_png(&scene, 0.0, &still, &RenderOptions::default()));
        let (html, png) = (html.unwrap_err(), png.unwrap_err());
        assert!(expected(&html) && expected(&png), "case {k}: {html} / {png}");
        assert!(!page.exists() && !still.exists(), "case {k}: a file was written");
    }
}

#[test]
fn a_car_and_its_obstacles_are_drawn_where_the_plane_camera_puts_them() {
    // A car driving along a circle of radius 2 about the origin, heading tangent to it, among a disc and a box.
    let times: Vec<f64> = (0..=8).map(f64::from).collect();
    let states = times.iter().map(|&t| Vector2::new(t * std::f64::consts::FRAC_PI_4, 0.0)).collect();
    let trajectory = Trajectory { times, states, ..Default::default() };
    let samples = Samples::from_trajectory(&trajectory).unwrap();
    let pose = |a: f64| Pose::planar(2.0 * a.cos(), 2.0 * a.sin(), a + std::f64::consts::FRAC_PI_2);
    let car = Geometry::Polygon { points: vec![[-0.3, -0.15], [0.3, -0.15], [0.4, 0.0], [0.3, 0.15], [-0.3, 0.15]] };
    let (red, green, blue) = (Rgb(200, 0, 0), Rgb(0, 160, 0), Rgb(0, 0, 200));
    let scene = SceneBuilder::new("car", Dimension::Two, &samples)
        .fixed("rock", Geometry::Sphere { radius: 0.5 }, green, Pose::at(xy(-0.5, 0.5)))
        .fixed("wall", Geometry::Cuboid { size: [0.4, 1.2, 1.0] }, blue, Pose::planar(3.5, 0.0, 0.3))
        .body("car", car, red, |s| pose(s.x[0]))
        .trace("path", Rgb::GREY, 1.0, |s| pose(s.x[0]).translation)
        .build()
        .unwrap();
    // 20 pixels per unit about the origin on 200 × 200: (x, y) ↦ (100 + 20 x, 100 − 20 y).
    let camera = lagrange::view::Camera::Plane { centre: [0.0, 0.0], scale: 20.0 };
    let options = RenderOptions { width: 200, height: 200, camera: Some(camera), supersampling: 1 };
    let pixel = |x: f64, y: f64| ((100.0 + 20.0 * x) as u32, (100.0 - 20.0 * y) as u32);
    for (t, angle) in [(0.0, 0.0), (2.0, std::f64::consts::FRAC_PI_2), (3.0, 3.0 * std::f64::consts::FRAC_PI_4)] {
        let image = render(&scene, t, &options).unwrap();
        let (cx, cy) = (2.0 * f64::cos(angle), 2.0 * f64::sin(angle));
        let (px, py) = pixel(cx, cy);
        assert_eq!(image.pixel(px, py), Some(red), "the car at t = {t}");
        // Its nose, 0.35 ahead along the heading (the tangent), is the car's; 0.6 ahead is beyond it.
        let (hx, hy) = (-angle.sin(), angle.cos());
        let (nx, ny) = pixel(cx + 0.35 * hx, cy + 0.35 * hy);
        assert_eq!(image.pixel(nx, ny), Some(red), "the nose at t = {t}");
        let (fx, fy) = pixel(cx + 0.6 * hx, cy + 0.6 * hy);
        assert_ne!(image.pixel(fx, fy), Some(red), "ahead of the car at t = {t}");
        let (rx, ry) = pixel(-0.5, 0.5);
        assert_eq!(image.pixel(rx, ry), Some(green));
        let (wx, wy) = pixel(3.5, 0.0);
        assert_eq!(image.pixel(wx, wy), Some(blue));
    }
}

lagrange::planar_chain! { pub struct Chain3 { links: 3 } }

#[test]
fn chain_joints_are_where_the_chains_potential_puts_its_masses() {
    // With unit masses V = g Σ yᵢ over the joints after the pivot: the derived potential is the oracle.
    let chain = Chain3 { l1: 0.5, l2: 1.0, l3: 0.75, ..Chain3::new() };
    for q in [[0.1, -0.7, 2.0], [3.0, 0.4, -1.2], [0.0, 0.0, 0.0]] {
        let joints = lagrange::view::chain_joints([0.0, 0.0], &[chain.l1, chain.l2, chain.l3], &q);
        let v: f64 = joints[1..].iter().map(|p| chain.g * p[1]).sum();
        let derived = chain.potential_energy(&lagrange::nalgebra::Vector3::from(q));
        assert!((v - derived).abs() < 1e-12, "{q:?}: {v} against {derived}");
        // Each link keeps its length.
        for (k, l) in [chain.l1, chain.l2, chain.l3].iter().enumerate() {
            let (a, b) = (joints[k], joints[k + 1]);
            assert!(((b[0] - a[0]).hypot(b[1] - a[1]) - l).abs() < 1e-12);
        }
    }
}
