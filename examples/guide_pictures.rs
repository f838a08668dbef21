//! The pictures of the newcomer's guide (`lagrange::guide`, `src/guide.rs`): the pendulum against its
//! small-angle law, the double pendulum's slow normal mode and a chaotic release, the cart-pole balanced by LQR,
//! the heavy top's precession and nutation, the Panda held by gravity compensation and dropped, the bouncing
//! ball, the pendulum swung up by trajectory optimisation, and SST's tree for the torque-limited swing-up (with
//! `plan`). With `--features plot` it writes `docs/guide/*.png` and, next to each, the base64 text the guide embeds
//! as a data URI; without the feature it says so.
//!
//! Run with `cargo run --release --features plot,plan --example guide_pictures`.

use lagrange::controller::{ConstantInput, ZeroInput, feedback};
use lagrange::hybrid::{HybridSystem, Impact, Transition, contact};
use lagrange::linearize::Linearize;
use lagrange::linearize::{discrete_lqr, discretize};
use lagrange::prelude::*;
use nalgebra::{Matrix1, SMatrix, SVector, Vector1, Vector2, Vector3, Vector4};

lagrangian! {
    /// The guide's pendulum: a point mass `m` on a massless rod of length `l`, `theta` from the downward vertical.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let x = l * sin(theta);
        let y = -l * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

lagrangian! {
    /// The guide's double pendulum: `th2` relative to link 1, as in the seed's derivation.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th1 + th2);
        let y2 = y1 - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

lagrangian! {
    /// The guide's cart-pole: `theta` from upright, the force `f` on the cart.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
        forces: [f, 0.0],
    }
}

lagrangian! {
    /// The guide's torque-limited pendulum of step 8, hanging at θ = 0 with a torque `u` at its pivot.
    pub struct DrivenPendulum {
        coordinates: [theta],
        inputs: [u],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
        forces: [u],
    }
}

lagrangian! {
    /// The guide's heavy top on its tip, in z-x-z Euler angles.
    pub struct Top {
        coordinates: [phi, theta, psi],
        parameters: [m = 0.5, l = 0.1, g = 9.81, i1 = 0.002, i3 = 0.003],
        let r = rot_z(phi) * rot_x(theta) * rot_z(psi);
        bodies: [Body { mass: m, position: r * [0.0, 0.0, l], rotation: r, inertia: diag(i1, i1, i3) }],
        gravity: [0.0, 0.0, -g],
        outputs: [figure_axis = r * [0.0, 0.0, 1.0]],
    }
}

robot! {
    /// The guide's Panda, from example-robot-data's URDF.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

lagrangian! {
    /// The guide's ball at height `y`.
    pub struct Ball {
        coordinates: [y],
        parameters: [m = 0.5, g = 9.81],
        kinetic: m / 2.0 * dot(y).powi(2),
        potential: m * g * y,
    }
}

/// A sampled curve: (t, value) points.
type Curve = Vec<[f64; 2]>;

/// θ(t) of the pendulum from rest at `theta0`, sampled every 0.01 s for `t_end` seconds.
fn pendulum_swing(theta0: f64, t_end: f64) -> Result<Curve, Box<dyn std::error::Error>> {
    let times: Vec<f64> = (0..=(t_end * 100.0).round() as usize).map(|k| k as f64 * 0.01).collect();
    let x0 = Pendulum::state(Vector1::new(theta0), Vector1::zeros());
    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    let run = dp.integrate_dense(&Pendulum::new(), (0.0, t_end), x0, ZeroInput, &times)?;
    Ok(run.times.iter().zip(&run.states).map(|(t, x)| [*t, x[0]]).collect())
}

/// Sampled states: (t, x) pairs.
type Samples = Vec<(f64, Vector4<f64>)>;

/// The double pendulum's (θ₁, θ₂) over `t_end` seconds from rest at `q0`, every 0.01 s.
fn double_swing(q0: Vector2<f64>, t_end: f64) -> Result<Samples, Box<dyn std::error::Error>> {
    let times: Vec<f64> = (0..=(t_end * 100.0).round() as usize).map(|k| k as f64 * 0.01).collect();
    let x0 = DoublePendulum::state(q0, Vector2::zeros());
    let dp = DormandPrince::with_tolerances(1e-10, 1e-10);
    let run = dp.integrate_dense(&DoublePendulum::new(), (0.0, t_end), x0, ZeroInput, &times)?;
    Ok(run.times.into_iter().zip(run.states).collect())
}

/// The cart-pole from 0.3 rad under the sampled LQR feedback of the guide: (t, x, θ, f) every 10 ms for 6 s.
fn balance() -> Result<Vec<[f64; 4]>, Box<dyn std::error::Error>> {
    let p = CartPole::new();
    let upright = p.find_equilibrium(0.0, &Vector2::new(0.0, 0.1), &Vector1::zeros())?;
    let dt = 0.01;
    let (ad, bd) = discretize(&upright.linearization, dt);
    let q = SMatrix::<f64, 4, 4>::from_diagonal(&Vector4::new(1.0, 10.0, 1.0, 1.0));
    let lqr = discrete_lqr(&ad, &bd, &q, &Matrix1::new(0.1), 100_000)?;
    let mut x = CartPole::state(Vector2::new(0.0, 0.3), Vector2::zeros());
    let rk4 = Rk4::new(dt / 10.0);
    let mut samples = Vec::new();
    for step in 0..600 {
        let t = f64::from(step) * dt;
        let u = -lqr.gain * x;
        samples.push([t, x[0], x[1], u[0]]);
        x = *rk4.integrate(&p, (t, t + dt), x, ConstantInput(u))?.final_state().expect("a step was taken");
    }
    Ok(samples)
}

/// The top spun at 150 rad/s at θ₀ = 0.6, started with the slow steady precession rate (`steady`) or with none:
/// (t, θ, φ, the figure axis's x and y) every 2 ms for 1.5 s.
fn top_run(steady: bool) -> Result<Vec<[f64; 5]>, Box<dyn std::error::Error>> {
    let top = Top::new();
    let (i1, i3) = (top.i1 + top.m * top.l * top.l, top.i3);
    let (theta0, spin) = (0.6_f64, 150.0);
    let (a, b, k) = (i1 * theta0.cos(), -i3 * spin, top.m * top.g * top.l);
    let rate = if steady { (-b - (b * b - 4.0 * a * k).sqrt()) / (2.0 * a) } else { 0.0 };
    let x0 = Top::state(Vector3::new(0.0, theta0, 0.0), Vector3::new(rate, 0.0, spin - rate * theta0.cos()));
    let times: Vec<f64> = (0..=750).map(|k| f64::from(k) * 0.002).collect();
    let dp = DormandPrince::with_tolerances(1e-11, 1e-11);
    let run = dp.integrate_dense(&top, (0.0, 1.5), x0, ZeroInput, &times)?;
    Ok(run
        .times
        .iter()
        .zip(&run.states)
        .map(|(t, x)| {
            let (q, _) = Top::split_state(x);
            let axis = top.figure_axis(&q);
            [*t, q[1], q[0], axis.x, axis.y]
        })
        .collect())
}

/// A time, the hand's height and the joints.
type ArmSample = (f64, f64, SVector<f64, 7>);

/// The swing-up's samples (t, θ, θ̇, u) and its cost per iteration.
type SwingUp = (Vec<[f64; 4]>, Vec<f64>);

/// The Panda from the ready pose for 0.5 s, held by τ = g(q) (`held`) or with no torque: (t, the hand's height,
/// the seven joints) every 1 ms.
fn panda_run(held: bool) -> Result<Vec<ArmSample>, Box<dyn std::error::Error>> {
    let panda = Panda::new();
    let hand = Panda::frame_index("panda_hand").ok_or("no hand")?;
    let q0 = SVector::<f64, 7>::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
    let x0 = Panda::state(q0, SVector::zeros());
    let torque = feedback(
        |_t: f64, x: &SVector<f64, 14>| if held { panda.gravity(&Panda::split_state(x).0) } else { SVector::zeros() },
    );
    let run = Rk4::new(1e-3).integrate(&panda, (0.0, 0.5), x0, torque)?;
    run.iter()
        .map(|(t, x)| {
            let (q, _) = Panda::split_state(x);
            let (_, origin) = panda.frame_placement(hand, &q).ok_or("no hand")?;
            Ok((t, origin.z, q))
        })
        .collect()
}

/// The ball dropped from 1 m with restitution 0.8 until 3.5 s: its (t, y) at every step and the bounce times.
fn bounces() -> Result<(Curve, Vec<f64>), Box<dyn std::error::Error>> {
    let ball = Ball::new();
    let ground = contact(|q: &Vector1<f64>| *q, |_q: &Vector1<f64>| Matrix1::new(1.0));
    let impact = Impact::new(&ball, ground, 0.8)?;
    let bouncing = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(0), &impact));
    // Fixed steps of 5 ms draw each parabola; the bounces are still located in time between them.
    let run = bouncing.integrate(&Rk4::new(0.005), (0.0, 3.5), 0, Vector2::new(1.0, 0.0), ZeroInput)?;
    let mut height = Curve::new();
    for segment in &run.segments {
        for (t, x) in segment.trajectory.iter() {
            height.push([t, x[0]]);
        }
    }
    Ok((height, run.jump_times()))
}

/// Step 8: the swing-up of the guide, solved by box-FDDP; the samples (t, θ, θ̇, u) at each knot (u of the last is
/// the one before it), and the solver's cost per iteration.
fn swing_up() -> Result<SwingUp, Box<dyn std::error::Error>> {
    use lagrange::optimal::{
        ControlResidual, CostSum, Guess, Mechanical, Options, Problem, ResidualCost, SemiImplicitEuler, Solver,
        StateResidual,
    };
    let (dt, knots, limit) = (0.02, 200, 3.0);
    let upright = || StateResidual { reference: Vector2::new(std::f64::consts::PI, 0.0) };
    let running = CostSum::new()
        .with("effort", dt * 1e-2, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("goal", dt * 1e-1, ResidualCost::unit(upright()));
    let terminal = CostSum::new().with("goal", 1e3, ResidualCost::unit(upright()));
    let model = SemiImplicitEuler::new(Mechanical::new(DrivenPendulum::new()), dt);
    let problem = Problem::new(model, running, terminal, Vector2::zeros(), knots)
        .with_bounds(Vector1::new(-limit), Vector1::new(limit));
    let solver = Solver { options: Options { stop_threshold: 1e-14, ..Options::box_fddp() }.with_max_iterations(300) };
    let solution = solver.solve(&problem, &Guess::zero(knots))?;
    let samples = solution
        .xs
        .iter()
        .enumerate()
        .map(|(k, x)| [k as f64 * dt, x[0], x[1], solution.us[k.min(knots - 1)][0]])
        .collect();
    Ok((samples, solution.log.iter().map(|r| r.cost).collect()))
}

#[cfg(feature = "plot")]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    use lagrange::plot::{Chart, LegendPosition, LineStyle, Marker, MarkerStyle, Rgb, palette, save_panels};

    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs").join("guide");
    std::fs::create_dir_all(&dir)?;
    let write = |name: &str, charts: &[Chart], size: (u32, u32)| -> Result<(), Box<dyn std::error::Error>> {
        let path = dir.join(format!("{name}.png"));
        save_panels(charts, &path, size)?;
        let png = std::fs::read(&path)?;
        std::fs::write(dir.join(format!("{name}.png.b64")), encode(&png))?;
        println!("{} ({} bytes)", path.display(), png.len());
        Ok(())
    };

    // Step 1: the pendulum from 0.2 rad follows θ₀ cos ωt, ω = √(g/l); from 2 rad its period is longer.
    let omega = (9.81f64).sqrt();
    let mut swing = Chart::new("Pendulum: θ(t) from rest", "t (s)", "θ (rad)").with_legend(LegendPosition::LowerLeft);
    for (k, theta0) in [0.2, 2.0].into_iter().enumerate() {
        let curve = pendulum_swing(theta0, 4.0)?;
        let small: Curve = curve.iter().map(|&[t, _]| [t, theta0 * (omega * t).cos()]).collect();
        swing.line(format!("θ₀ = {theta0}"), curve, LineStyle::solid(palette(k), 2.0));
        swing.line(format!("θ₀ cos ωt, θ₀ = {theta0}"), small, LineStyle::dashed(palette(k), 1.2));
    }
    write("pendulum", &[swing], (720, 400))?;

    // Step 2: the slow normal mode, and the tip of a release from (3, 0.5).
    let (slow, epsilon) = ((9.81 * (2.0 - 2f64.sqrt())).sqrt(), 0.05);
    let mode = double_swing(Vector2::new(epsilon, epsilon * (2f64.sqrt() - 1.0)), 6.0)?;
    let mut normal = Chart::new("Slow normal mode, ω² = (2 − √2) g/l", "t (s)", "rad")
        .with_legend(LegendPosition::LowerLeft)
        .with_y_range((-0.075, 0.075));
    normal
        .line("θ₁", mode.iter().map(|(t, x)| [*t, x[0]]).collect(), LineStyle::solid(palette(0), 2.0))
        .line("θ₂", mode.iter().map(|(t, x)| [*t, x[1]]).collect(), LineStyle::solid(palette(1), 2.0))
        .line(
            "ε cos ωt, ε(√2 − 1) cos ωt",
            mode.iter().map(|(t, _)| [*t, epsilon * (slow * t).cos()]).collect(),
            LineStyle::dashed(Rgb::BLACK, 1.0),
        )
        .line(
            "",
            mode.iter().map(|(t, _)| [*t, epsilon * (2f64.sqrt() - 1.0) * (slow * t).cos()]).collect(),
            LineStyle::dashed(Rgb::BLACK, 1.0),
        );
    let release = double_swing(Vector2::new(3.0, 0.5), 10.0)?;
    let tip: Curve =
        release.iter().map(|(_, x)| [x[0].sin() + (x[0] + x[1]).sin(), -x[0].cos() - (x[0] + x[1]).cos()]).collect();
    let mut chaos = Chart::new("Tip of the release from (3, 0.5), 10 s", "x₂ (m)", "y₂ (m)")
        .with_x_range((-2.1, 2.1))
        .with_y_range((-2.1, 2.1))
        .with_equal_aspect()
        .with_legend(LegendPosition::Hidden);
    chaos.line("", tip, LineStyle::solid(palette(2), 1.0));
    write("double_pendulum", &[normal, chaos], (1120, 460))?;

    // Step 3: the cart-pole balanced from 0.3 rad.
    let run = balance()?;
    let mut states =
        Chart::new("Cart-pole under LQR, from θ = 0.3 rad", "t (s)", "").with_legend(LegendPosition::UpperRight);
    states.line("θ (rad)", run.iter().map(|s| [s[0], s[2]]).collect(), LineStyle::solid(palette(0), 2.0)).line(
        "x (m)",
        run.iter().map(|s| [s[0], s[1]]).collect(),
        LineStyle::solid(palette(1), 2.0),
    );
    let mut force = Chart::new("The force on the cart", "t (s)", "f (N)").with_legend(LegendPosition::Hidden);
    force.line("f", run.iter().map(|s| [s[0], s[3]]).collect(), LineStyle::solid(palette(2), 2.0));
    write("cart_pole_lqr", &[states, force], (1120, 420))?;

    // Step 5: the heavy top, precessing steadily and nutating.
    let (steady, nutating) = (top_run(true)?, top_run(false)?);
    let mut angle = Chart::new("Heavy top: nutation θ(t)", "t (s)", "θ (rad)").with_legend(LegendPosition::LowerLeft);
    angle
        .line("steady precession", steady.iter().map(|s| [s[0], s[1]]).collect(), LineStyle::solid(palette(0), 2.0))
        .line(
            "released without precession",
            nutating.iter().map(|s| [s[0], s[1]]).collect(),
            LineStyle::solid(palette(1), 1.5),
        );
    let mut trace =
        Chart::new("The figure axis seen from above", "x", "y").with_equal_aspect().with_legend(LegendPosition::Hidden);
    trace.line("steady", steady.iter().map(|s| [s[3], s[4]]).collect(), LineStyle::solid(palette(0), 2.0)).line(
        "nutating",
        nutating.iter().map(|s| [s[3], s[4]]).collect(),
        LineStyle::solid(palette(1), 1.0),
    );
    write("top", &[angle, trace], (1120, 460))?;

    // Step 6: the Panda held and dropped.
    let (held, dropped) = (panda_run(true)?, panda_run(false)?);
    let mut height = Chart::new("Panda: the hand's height", "t (s)", "z (m)").with_legend(LegendPosition::LowerLeft);
    height.line("τ = g(q)", held.iter().map(|(t, z, _)| [*t, *z]).collect(), LineStyle::solid(palette(0), 2.0)).line(
        "τ = 0",
        dropped.iter().map(|(t, z, _)| [*t, *z]).collect(),
        LineStyle::solid(palette(1), 2.0),
    );
    let mut joints = Chart::new("The dropped arm's joints", "t (s)", "q (rad)").with_legend(LegendPosition::LowerLeft);
    for k in 0..7 {
        joints.line(
            format!("q{}", k + 1),
            dropped.iter().map(|(t, _, q)| [*t, q[k]]).collect(),
            LineStyle::solid(palette(k), 1.5),
        );
    }
    write("panda_gravity", &[height, joints], (1120, 420))?;

    // Step 7: the bouncing ball, with its apexes e²ᵏ h₀ at the middle of each flight.
    let (ball, times) = bounces()?;
    let apexes: Curve =
        times.windows(2).enumerate().map(|(k, w)| [(w[0] + w[1]) / 2.0, 0.8f64.powi(2 * (k as i32 + 1))]).collect();
    let mut flight = Chart::new("Bouncing ball, e = 0.8", "t (s)", "y (m)").with_legend(LegendPosition::UpperRight);
    flight.line("y(t)", ball, LineStyle::solid(palette(0), 2.0)).points(
        "e²ᵏ h₀",
        apexes,
        MarkerStyle::new(Marker::Ring, palette(1), 4.0),
    );
    write("bouncing_ball", &[flight], (720, 400))?;

    // Step 8: the swing-up, the torque at its bound of ±3 N m while the pendulum pumps, and the cost per iteration.
    let (motion, costs) = swing_up()?;
    let mut swing = Chart::new("Swing-up by box-FDDP, |u| ≤ 3 N m", "t (s)", "θ (rad), u (N m)")
        .with_legend(LegendPosition::UpperLeft);
    swing
        .line("θ", motion.iter().map(|s| [s[0], s[1]]).collect(), LineStyle::solid(palette(0), 2.0))
        .line("u", motion.iter().map(|s| [s[0], s[3]]).collect(), LineStyle::solid(palette(1), 1.5))
        .line(
            "π (upright)",
            vec![[0.0, std::f64::consts::PI], [4.0, std::f64::consts::PI]],
            LineStyle::dashed(Rgb::GREY, 1.0),
        );
    let mut convergence = Chart::new("Cost per iteration", "iteration", "J").with_log_y();
    convergence.line(
        "J",
        costs.iter().enumerate().map(|(k, c)| [k as f64, *c]).collect(),
        LineStyle::solid(palette(2), 2.0),
    );
    write("swing_up", &[swing, convergence], (1120, 420))?;

    // Step 9: SST's tree for the swing-up with |τ| ≤ 2 N m, in the phase plane, as the guide's doctest plans it.
    #[cfg(feature = "plan")]
    {
        use lagrange::plan::{Budget, ControlSpace, Goal, Planner, Problem, Propagation, Sst, StateSpace};
        use std::f64::consts::PI;
        let pendulum = PlannedPendulum::new();
        let space = StateSpace::new([-PI, -8.0], [PI, 8.0]).with_angle(0).with_weights([1.0, 0.5]);
        let propagation = Propagation { step: 0.05, min_steps: 1, max_steps: 10, ..Propagation::default() };
        let goal = Goal::region(Vector2::new(PI, 0.0), 0.3);
        let problem = Problem::new(&pendulum, space, ControlSpace::new([-2.0], [2.0]), Vector2::zeros(), goal)
            .with_propagation(propagation);
        let plan = problem.solve(&Planner::Sst(Sst::default()), Budget::iterations(20_000), 3)?;
        let chart = lagrange::plan::picture::tree_chart(&problem, &plan, [0, 1], "SST: the swing-up, |τ| ≤ 2 N m")?;
        println!("SST: {:?}, plan of {:.2} s", plan.stats, plan.duration());
        write("plan_swing_up", &[chart], (520, 400))?;
    }
    #[cfg(not(feature = "plan"))]
    println!("no plan_swing_up.png: run with `--features plot,plan` to draw it");
    Ok(())
}

#[cfg(feature = "plan")]
lagrangian! {
    /// The pendulum of the guide's planning step: `theta` from hanging down, the torque at the pivot its input.
    pub struct PlannedPendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
    }
}

/// Standard base64 (RFC 4648, with padding).
#[cfg(feature = "plot")]
fn encode(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut text = String::with_capacity(bytes.len().div_ceil(3) * 4);
    for chunk in bytes.chunks(3) {
        let word = chunk.iter().enumerate().fold(0u32, |w, (i, &b)| w | u32::from(b) << (16 - 8 * i));
        for i in 0..4 {
            text.push(if i <= chunk.len() { char::from(ALPHABET[(word >> (18 - 6 * i) & 63) as usize]) } else { '=' });
        }
    }
    text
}

#[cfg(not(feature = "plot"))]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (swing, mode, run) = (pendulum_swing(2.0, 4.0)?, double_swing(Vector2::new(3.0, 0.5), 10.0)?, balance()?);
    let (top, panda, (ball, _), (up, _)) = (top_run(false)?, panda_run(false)?, bounces()?, swing_up()?);
    println!(
        "{} + {} + {} + {} + {} + {} + {} samples computed; run with `--features plot` to draw them",
        swing.len(),
        mode.len(),
        run.len(),
        top.len(),
        panda.len(),
        ball.len(),
        up.len()
    );
    Ok(())
}
