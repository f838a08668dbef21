//! Planar pursuit-evasion with simple motion: a pursuer of speed vP against an evader of speed vE, each choosing
//! its heading, declared as a two-player `control_system!` and simulated in closed loop with each player's
//! feedback strategy; capture (the distance falling to r) is a terminal event located on Dormand-Prince's dense
//! output. It prints the capture times against the closed forms, the Hamilton-Jacobi-Isaacs residual of the value
//! function at sample states, and what unilateral deviations from the saddle point do.
//!
//! Run with `cargo run --release --example pursuit_evasion`.

use lagrange::integrate::EventIntegrator;
use lagrange::kinematic::ControlSystem;
use std::f64::consts::{FRAC_PI_2, PI, TAU};

use lagrange::game::Strategy;
use lagrange::game::strategy;
use lagrange::integrate::EventSolution;
use lagrange::integrate::{Event, IntegrationFailure};
use lagrange::nalgebra::{Vector1, Vector2, Vector4};
use lagrange::prelude::*;

control_system! {
    /// Simple motion in the plane: the pursuer at (xp, yp) with heading phi, the evader at (xe, ye) with heading
    /// psi, at constant speeds vp and ve.
    pub struct Chase {
        states: [xp, yp, xe, ye],
        inputs: [pursuer: [phi], evader: [psi]],
        parameters: [vp = 1.0, ve = 0.5],
        dynamics: [vp * cos(phi), vp * sin(phi), ve * cos(psi), ve * sin(psi)],
    }
}

control_system! {
    /// The same game in relative coordinates: (x, y) is the evader's position minus the pursuer's.
    pub struct SimpleMotion {
        states: [x, y],
        inputs: [pursuer: [phi], evader: [psi]],
        parameters: [vp = 1.0, ve = 0.5],
        dynamics: [ve * cos(psi) - vp * cos(phi), ve * sin(psi) - vp * sin(phi)],
    }
}

/// The direction of the line of sight from the pursuer to the evader.
fn line_of_sight(s: &Vector4<f64>) -> f64 {
    (s[3] - s[1]).atan2(s[2] - s[0])
}

fn distance(s: &Vector4<f64>) -> f64 {
    (s[2] - s[0]).hypot(s[3] - s[1])
}

/// Pure pursuit: head at the evader.
fn pure_pursuit(_t: f64, s: &Vector4<f64>) -> Vector1<f64> {
    Vector1::new(line_of_sight(s))
}

/// The chase from the pursuer at the origin and the evader at (d, 0), up to capture or `limit`.
fn chase<E: Strategy<f64, 4, 1>>(
    game: &Chase,
    d: f64,
    r: f64,
    evader: E,
    limit: f64,
) -> Result<EventSolution<f64, 4>, IntegrationFailure<f64, 4>> {
    let capture = Event::new(move |_t, s: &Vector4<f64>| distance(s) - r).falling().terminal().named("capture");
    let law = game.play(strategy(pure_pursuit), evader);
    let start = Vector4::new(0.0, 0.0, d, 0.0);
    DormandPrince::with_tolerances(1e-12, 1e-12).integrate_with_events(game, (0.0, limit), start, law, &[capture])
}

/// The time and state of the capture.
fn captured(solution: &EventSolution<f64, 4>) -> Result<(f64, Vector4<f64>), &'static str> {
    solution.terminal_crossing().map(|c| (c.t, c.x)).ok_or("no capture")
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let game = Chase::new();
    let (vp, ve, d) = (game.vp, game.ve, 1.0);

    let t0 = d * vp / (vp * vp - ve * ve);
    println!("pure pursuit of an evader on a straight line perpendicular to the initial line of sight");
    println!("vP = {vp}, vE = {ve}, d = {d}: closed form T₀ = d·vP/(vP² − vE²) = {t0:.12} for r → 0\n");
    println!(
        "  {:>8}  {:>15}  {:>12}  {:>20}  {:>16}",
        "r", "T(r)", "T₀ − T(r)", "(T₀ − T)(vP − vE)/r", "|ρ − r| at T"
    );
    for r in [0.1, 0.03, 0.01, 0.003, 0.001, 0.0003, 0.0001] {
        let straight = strategy(|_t, _s: &Vector4<f64>| Vector1::new(FRAC_PI_2));
        let (time, end) = captured(&chase(&game, d, r, straight, 10.0)?)?;
        println!(
            "  {r:>8}  {time:>15.12}  {:>12.3e}  {:>20.6}  {:>16.1e}",
            t0 - time,
            (t0 - time) * (vp - ve) / r,
            (distance(&end) - r).abs()
        );
    }
    println!("  T(r) → T₀ linearly, with slope 1/(vP − vE): the chase ends tail-on");

    let r = 0.05;
    println!("\nother evasions, d = {d}, r = {r}:");
    let perpendicular = strategy(|_t, s: &Vector4<f64>| Vector1::new(line_of_sight(s) + FRAC_PI_2));
    let (time, _) = captured(&chase(&game, d, r, perpendicular, 10.0)?)?;
    println!("  perpendicular to the line of sight: T = {time:.12}, closed form (d − r)/vP = {:.12}", (d - r) / vp);
    let away = strategy(|_t, s: &Vector4<f64>| Vector1::new(line_of_sight(s)));
    let (time, _) = captured(&chase(&game, d, r, away, 10.0)?)?;
    println!(
        "  directly away:                      T = {time:.12}, closed form (d − r)/(vP − vE) = {:.12}",
        (d - r) / (vp - ve)
    );
    for (vp, ve) in [(1.0, 1.0), (0.8, 1.0)] {
        let slow = Chase { vp, ve };
        let away = strategy(|_t, s: &Vector4<f64>| Vector1::new(line_of_sight(s)));
        let solution = chase(&slow, d, r, away, 20.0)?;
        let distances: Vec<f64> = solution.trajectory.states.iter().map(distance).collect();
        let never_closer = distances.windows(2).all(|w| w[1] >= w[0] - 1e-12);
        println!(
            "  vP = {vp}, vE = {ve}, directly away: {} within 20, distance {:.6} → {:.6}, never decreasing: {never_closer}",
            if solution.stopped_by.is_some() { "captured" } else { "no capture" },
            distances[0],
            distances[distances.len() - 1]
        );
    }

    hamilton_jacobi_isaacs()?;
    Ok(())
}

/// The value V(x) = (‖x‖ − r)/(vP − vE): the HJI residual by brute force over sampled headings, and the saddle
/// point against unilateral deviations in simulation.
fn hamilton_jacobi_isaacs() -> Result<(), Box<dyn std::error::Error>> {
    let game = SimpleMotion::new();
    let (vp, ve, r) = (game.vp, game.ve, 0.05);
    let value = |z: &Vector2<f64>| (z.norm() - r) / (vp - ve);
    let gradient = |z: &Vector2<f64>| {
        let h = 1e-6;
        let d = |e: Vector2<f64>| (value(&(z + e * h)) - value(&(z - e * h))) / (2.0 * h);
        Vector2::new(d(Vector2::x()), d(Vector2::y()))
    };
    println!("\nvalue V(x) = (‖x‖ − r)/(vP − vE): min over φ of max over ψ of ∇V·f by brute force (∇V by differences)");
    println!(
        "  {:>16}  {:>5}  {:>14}  {:>16}  {:>9}  {:>10}  {:>10}",
        "x", "n", "min max ∇V·f", "residual |H + 1|", "bound Δ²/8", "φ* − θ", "ψ* − θ"
    );
    let states = [Vector2::new(1.0, 0.5), Vector2::new(-2.0, 1.3), Vector2::new(0.3, -2.7), Vector2::new(-1.1, -0.4)];
    for z in states {
        let g = gradient(&z);
        let theta = z[1].atan2(z[0]);
        // Grid sizes that are not multiples of one another, so that each grid misses θ by a different amount.
        for n in [89, 367, 1447] {
            let headings: Vec<f64> = (0..n).map(|k| 0.123 + TAU * f64::from(k) / f64::from(n) - PI).collect();
            let h = |phi: f64, psi: f64| g.dot(&game.dynamics(&z, &Vector2::new(phi, psi)));
            let (mut best, mut phi_star, mut psi_star) = (f64::INFINITY, 0.0, 0.0);
            for &phi in &headings {
                let (inner, psi) = headings
                    .iter()
                    .map(|&psi| (h(phi, psi), psi))
                    .fold((f64::NEG_INFINITY, 0.0), |a, b| if b.0 > a.0 { b } else { a });
                if inner < best {
                    (best, phi_star, psi_star) = (inner, phi, psi);
                }
            }
            let wrap = |a: f64| (a + PI).rem_euclid(TAU) - PI;
            let spacing = TAU / f64::from(n);
            println!(
                "  {:>16}  {n:>5}  {best:>14.10}  {:>16.2e}  {:>9.1e}  {:>10.2e}  {:>10.2e}",
                format!("({}, {})", z[0], z[1]),
                (best + 1.0).abs(),
                spacing * spacing / 8.0,
                wrap(phi_star - theta),
                wrap(psi_star - theta)
            );
        }
    }
    println!(
        "  the optimisers are the analytic saddle point φ* = ψ* = θ (both along the line of sight) to within half"
    );
    println!("  the grid spacing Δ, and the residual 1 − cos ε stays below Δ²/8");

    let z0 = Vector2::new(2.0, 1.0);
    let capture_time = |pursuer: &dyn Fn(f64, &Vector2<f64>) -> f64, evader: &dyn Fn(f64, &Vector2<f64>) -> f64| {
        let capture = Event::new(|_t, z: &Vector2<f64>| z.norm() - r).falling().terminal();
        let law = game.play(
            strategy(|t, z: &Vector2<f64>| Vector1::new(pursuer(t, z))),
            strategy(|t, z: &Vector2<f64>| Vector1::new(evader(t, z))),
        );
        DormandPrince::with_tolerances(1e-11, 1e-11)
            .integrate_with_events(&game, (0.0, 100.0), z0, law, &[capture])
            .map(|s| s.terminal_crossing().map(|c| c.t))
    };
    let los = |_t: f64, z: &Vector2<f64>| z[1].atan2(z[0]);
    let best = capture_time(&los, &los)?.ok_or("no capture")?;
    println!("\nsaddle play from x₀ = (2, 1): T = {best:.12}, V(x₀) = {:.12}", value(&z0));
    let show = |t: Option<f64>| t.map_or_else(|| "no capture".to_owned(), |t| format!("{t:.6}"));
    println!("  the pursuer deviates (the evader flees), capture no sooner:");
    let off = |delta: f64| move |_t: f64, z: &Vector2<f64>| z[1].atan2(z[0]) + delta;
    let wiggle = |t: f64, z: &Vector2<f64>| z[1].atan2(z[0]) + 0.8 * (2.0 * t).sin();
    for (name, t) in [
        ("off the line of sight by 0.2", capture_time(&off(0.2), &los)?),
        ("off by 1.0", capture_time(&off(1.0), &los)?),
        ("wiggling by 0.8 sin 2t", capture_time(&wiggle, &los)?),
    ] {
        println!("    {name:<36} {}", show(t));
    }
    println!("  the evader deviates (the pursuer pursues), capture no later:");
    let straight = |_t: f64, _z: &Vector2<f64>| 2.0;
    for (name, t) in [
        ("perpendicular to the line of sight", capture_time(&los, &off(FRAC_PI_2))?),
        ("off by 0.3", capture_time(&los, &off(0.3))?),
        ("a straight line at heading 2", capture_time(&los, &straight)?),
    ] {
        println!("    {name:<36} {}", show(t));
    }
    Ok(())
}
