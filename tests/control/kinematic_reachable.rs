//! Reachable sets under random piecewise-constant controls: the free particle fills a disk, the unicycle stays in
//! a thin lobe whose lateral spread is of second order in the horizon.
//!
//! Oracles: the particle's reachable set in time T under |u| ≤ vmax is exactly the disk of radius vmax·T; the
//! unicycle's lateral position under |v| ≤ 1, |ω| ≤ 1 is at most ∫₀ᵀ sin t dt = 1 − cos T (for T ≤ π/2), reached by
//! the constant control v = ω = 1; the scaling exponents are fitted over several horizons.

use crate::common;

use std::f64::consts::TAU;

use common::Rng;
use lagrange::kinematic::integrate_piecewise;
use lagrange::nalgebra::{SVector, Vector2, Vector3};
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

/// The endpoints from `x0` after `horizon` under each control sequence, its pieces of equal length.
fn endpoints<S, const N: usize>(
    system: &S,
    x0: SVector<f64, N>,
    horizon: f64,
    controls: &[Vec<Vector2<f64>>],
) -> Vec<SVector<f64, N>>
where
    S: FirstOrderSystem<N, 2, Scalar = f64>,
{
    controls
        .iter()
        .map(|sequence| {
            let piece = horizon / sequence.len() as f64;
            let pieces: Vec<(f64, Vector2<f64>)> = sequence.iter().map(|&u| (piece, u)).collect();
            let trajectory = integrate_piecewise(&Rk4::new(piece / 16.0), system, 0.0, x0, &pieces).unwrap();
            *trajectory.final_state().unwrap()
        })
        .collect()
}

/// The least-squares slope of log(y) against log(x).
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = xs.iter().zip(ys).map(|(x, y)| (x.ln(), y.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    cov / lx.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
}

fn std_dev(values: impl Iterator<Item = f64> + Clone) -> f64 {
    let n = values.clone().count() as f64;
    let mean = values.clone().sum::<f64>() / n;
    (values.map(|v| (v - mean).powi(2)).sum::<f64>() / n).sqrt()
}

#[test]
fn the_free_particle_fills_a_disk_of_radius_vmax() {
    let vmax = 1.5;
    let mut rng = Rng::new(31);
    // 1, 2, 4 or 8 pieces, each velocity uniform in the disk |u| ≤ vmax.
    let controls: Vec<Vec<Vector2<f64>>> = (0..2000)
        .map(|i| {
            (0..1 << (i % 4))
                .map(|_| {
                    let (r, a) = (vmax * rng.uniform(0.0, 1.0).sqrt(), rng.uniform(0.0, TAU));
                    Vector2::new(r * a.cos(), r * a.sin())
                })
                .collect()
        })
        .collect();
    let ends = endpoints(&Particle::new(), Vector2::zeros(), 1.0, &controls);
    let radii: Vec<f64> = ends.iter().map(|p| p.norm()).collect();
    let max = radii.iter().copied().fold(0.0, f64::max);
    assert!(max <= vmax + 1e-12, "an endpoint outside the disk: {max}");
    assert!(max > 0.99 * vmax, "the disk is not filled to its boundary: {max}");
    // Points near the boundary in every one of 16 directions.
    for sector in 0..16 {
        let (lo, hi) = (sector as f64 / 16.0 * TAU, (sector + 1) as f64 / 16.0 * TAU);
        let near = ends.iter().filter(|p| {
            let a = p[1].atan2(p[0]).rem_euclid(TAU);
            (lo..hi).contains(&a) && p.norm() > 0.9 * vmax
        });
        assert!(near.count() > 0, "no endpoint near the boundary in sector {sector}");
    }
    // And inside: the endpoints of one-piece controls are uniform in the disk, a quarter within half the radius.
    let one_piece = radii.iter().step_by(4);
    let inner = one_piece.clone().filter(|&&r| r < vmax / 2.0).count() as f64 / one_piece.count() as f64;
    assert!((inner - 0.25).abs() < 0.06, "{inner}");
}

/// Random sequences of four pieces, each input ±1 with probability ½ and uniform in [−1, 1] otherwise.
fn unicycle_controls(rng: &mut Rng, count: usize) -> Vec<Vec<Vector2<f64>>> {
    let draw = |rng: &mut Rng| {
        let a = rng.uniform(-1.0, 1.0);
        if rng.uniform(0.0, 1.0) < 0.5 { a.signum() } else { a }
    };
    (0..count).map(|_| (0..4).map(|_| Vector2::new(draw(rng), draw(rng))).collect()).collect()
}

#[test]
fn the_unicycle_stays_in_a_thin_lobe_with_lateral_spread_of_second_order() {
    let mut rng = Rng::new(32);
    let mut controls = unicycle_controls(&mut rng, 400);
    // The four corners of the input box, held constant: v = ±1, ω = ±1 reaches the lateral extremes.
    for (v, w) in [(1.0, 1.0), (1.0, -1.0), (-1.0, 1.0), (-1.0, -1.0)] {
        controls.push(vec![Vector2::new(v, w); 4]);
    }
    let horizons = [0.8, 0.4, 0.2, 0.1, 0.05];
    let (mut lateral_max, mut lateral_std, mut forward_std) = (vec![], vec![], vec![]);
    for &horizon in &horizons {
        let ends = endpoints(&Unicycle::new(), Vector3::zeros(), horizon, &controls);
        let max_y = ends.iter().map(|p| p[1].abs()).fold(0.0, f64::max);
        let max_x = ends.iter().map(|p| p[0].abs()).fold(0.0, f64::max);
        let bound = 1.0 - horizon.cos();
        assert!(max_y <= bound + 1e-9, "T = {horizon}: lateral {max_y} beyond 1 − cos T = {bound}");
        assert!(max_y > bound - 1e-9, "T = {horizon}: the extreme arc is missing: {max_y} vs {bound}");
        assert!(max_x <= horizon + 1e-12 && max_x > 0.99 * horizon.sin(), "T = {horizon}: forward {max_x}");
        // Thin: the lobe is about T/2 as wide as it is long.
        assert!(max_y / max_x < 0.55 * horizon + 0.01, "T = {horizon}: {max_y} / {max_x}");
        lateral_max.push(max_y);
        let random = &ends[..400];
        lateral_std.push(std_dev(random.iter().map(|p| p[1])));
        forward_std.push(std_dev(random.iter().map(|p| p[0])));
    }
    let (p_max, p_std, p_forward) =
        (slope(&horizons, &lateral_max), slope(&horizons, &lateral_std), slope(&horizons, &forward_std));
    assert!((p_max - 2.0).abs() < 0.05, "lateral extent ∝ T^{p_max}: {lateral_max:?}");
    assert!((p_std - 2.0).abs() < 0.05, "lateral spread ∝ T^{p_std}: {lateral_std:?}");
    assert!((p_forward - 1.0).abs() < 0.05, "forward spread ∝ T^{p_forward}: {forward_std:?}");
}
