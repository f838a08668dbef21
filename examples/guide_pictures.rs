//! The pictures of the newcomer's guide (`lagrange::guide`, `src/guide.rs`): the pendulum against its
//! small-angle law, the double pendulum's slow normal mode and a chaotic release, and the cart-pole balanced by
//! LQR. With `--features plot` it writes `docs/guide/*.png` and, next to each, the base64 text the guide embeds as
//! a data URI; without the feature it says so.
//!
//! Run with `cargo run --release --features plot --example guide_pictures`.

use lagrange::controller::{ConstantInput, ZeroInput};
use lagrange::linearize::Linearize;
use lagrange::linearize::{discrete_lqr, discretize};
use lagrange::prelude::*;
use nalgebra::{Matrix1, SMatrix, Vector1, Vector2, Vector4};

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

#[cfg(feature = "plot")]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    use lagrange::plot::{Chart, LegendPosition, LineStyle, Rgb, palette, save_panels};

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
    Ok(())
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
    println!(
        "{} + {} + {} samples computed; run with `--features plot` to draw them",
        swing.len(),
        mode.len(),
        run.len()
    );
    Ok(())
}
