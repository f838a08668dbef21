//! The compass-gait passive walker (Goswami, Thuilot and Espiau 1996, INRIA RR-2996; Garcia et al. 1998): two legs
//! of mass m at distance a from the foot and b from the hip, a hip mass m_H, on a slope γ. The stance phase is the
//! declared Lagrangian in the two leg angles; heel strike is a hybrid transition whose reset swaps the legs and
//! applies the plastic impact derived by `impact_velocity` on a model with the hip position free, checked against
//! the paper's matrices Q⁻ q̇⁻ = Q⁺ q̇⁺ written out here. The periodic gait is the fixed point of the Poincaré
//! return map, found by Newton's method with a finite-difference Jacobian, for m = 5 kg, m_H = 10 kg,
//! a = b = 0.5 m, γ = 3°, equal to the published one to its 4 digits (with g = 9.8 m/s²); its eigenvalues lie
//! inside the unit circle. Energy is conserved within each stance phase,
//! each impact loses exactly the kinetic energy of the jump in velocity (Carnot's theorem), and on the periodic gait
//! that loss is the potential energy of one step down the slope.
//!

use crate::compass_gait;
use lagrange::hybrid::Contact;
use lagrange::hybrid::ResetMap;

use compass_gait::{
    CompassGait, FreeImpact, GAMMA, HeelStrike, PUBLISHED, free_walker, heel_strike_guard, on_guard, one_step,
    periodic_gait, return_jacobian, return_map, tight,
};
use lagrange::controller::ZeroInput;
use lagrange::hybrid::{HybridSystem, Transition};
use lagrange::nalgebra::{Matrix2, Vector2, Vector3, Vector4};
use lagrange::prelude::*;

#[test]
fn the_stance_phase_is_the_papers() {
    let w = CompassGait::new();
    let l = w.a + w.b;
    for (th_ns, th_s) in [(0.3_f64, -0.2_f64), (-0.7, 1.1), (2.0, 0.4)] {
        let q = Vector2::new(th_ns, th_s);
        let c = (th_s - th_ns).cos();
        let paper = Matrix2::new(
            w.m * w.b * w.b,
            -w.m * l * w.b * c,
            -w.m * l * w.b * c,
            (w.mh + w.m) * l * l + w.m * w.a * w.a,
        );
        assert!((w.mass_matrix(&q) - paper).norm() < 1e-13, "{}", w.mass_matrix(&q));
        let gravity = Vector2::new(w.m * w.b * w.g * th_ns.sin(), -(w.mh * l + w.m * w.a + w.m * l) * w.g * th_s.sin());
        assert!((w.gravity(&q) - gravity).norm() < 1e-13);
        // The declared foot height is l (cos(θ_s + γ) − cos(θ_ns + γ)), zero on the heel-strike line.
        let height = l * ((th_s + w.gamma).cos() - (th_ns + w.gamma).cos());
        assert!((w.gap(&q)[0] - height).abs() < 1e-14);
    }
    assert!(w.gap(&Vector2::new(0.3 - 2.0 * GAMMA, -0.3))[0].abs() < 1e-15);
}

#[test]
fn the_derived_impact_is_the_papers_angular_momentum_balance() {
    let w = CompassGait::new();
    let strike = HeelStrike { free: free_walker(&w) };
    let (m, mh, a, b, l) = (w.m, w.mh, w.a, w.b, w.a + w.b);
    let mut rng = 0.1_f64;
    for k in 0..20 {
        // Pre-impact states on the guard, the swing leg in front: θ_ns > θ_s.
        rng = (rng * 7.31 + 0.17).fract();
        let th_s = -0.15 - 0.4 * rng;
        let th_ns = -2.0 * GAMMA - th_s;
        let x = Vector4::new(th_ns, th_s, 0.5 - f64::from(k) * 0.07, -1.5 + rng);
        let after = strike.reset(0.0, &x).unwrap();
        // Goswami et al.'s impact: Q⁻(α) q̇⁻ = Q⁺(α) q̇⁺ with q̇ = (θ̇_ns, θ̇_s), cos 2α = cos(θ_ns − θ_s).
        let c = (th_ns - th_s).cos();
        let q_minus = Matrix2::new(-m * a * b, -m * a * b + (mh * l * l + 2.0 * m * a * l) * c, 0.0, -m * a * b);
        let q_plus =
            Matrix2::new(m * b * (b - l * c), m * l * (l - b * c) + m * a * a + mh * l * l, m * b * b, -m * b * l * c);
        let (before, after_rates) = (Vector2::new(x[2], x[3]), Vector2::new(after[2], after[3]));
        let paper = q_plus.lu().solve(&(q_minus * before)).unwrap();
        assert!((after_rates - paper).norm() < 1e-12 * (1.0 + paper.norm()), "{after_rates} vs {paper}");
        assert_eq!((after[0], after[1]), (x[1], x[0]), "the legs swap");
    }
}

#[test]
fn the_periodic_gait_is_a_stable_fixed_point_of_the_return_map() {
    let w = CompassGait::new();
    let guess = Vector3::new(PUBLISHED[1], PUBLISHED[2], PUBLISHED[3]);
    let (z, residual) = periodic_gait(&w, guess).unwrap();
    let (image, period) = return_map(&w, &z).unwrap();
    let residual_again = (image - z).amax();
    println!(
        "fixed point after heel strike: θ_ns = {:.6}, θ_s = {:.6}, θ̇_ns = {:.6}, θ̇_s = {:.6}",
        -2.0 * GAMMA - z[0],
        z[0],
        z[1],
        z[2]
    );
    println!("step period {period:.6} s; residual {residual:e}, again {residual_again:e}");
    assert!(residual < 1e-10 && residual_again < 1e-10, "{residual:e}, {residual_again:e}");
    // The published fixed point to 1e-3 with g = 9.81 m/s²; with g = 9.8 m/s², which scales the rates by
    // √(9.8/9.81) and leaves the angles, to the rounding of its 4 digits.
    let x = on_guard(&z);
    for (k, (&ours, &theirs)) in x.iter().zip(PUBLISHED.iter()).enumerate() {
        assert!((ours - theirs).abs() < 1e-3, "component {k}: {ours} vs {theirs}");
    }
    let w98 = CompassGait { g: 9.8, ..w };
    let x98 = on_guard(&periodic_gait(&w98, z).unwrap().0);
    println!("with g = 9.8: ({:.6}, {:.6}, {:.6}, {:.6})", x98[0], x98[1], x98[2], x98[3]);
    for (k, (&ours, &theirs)) in x98.iter().zip(PUBLISHED.iter()).enumerate() {
        assert!((ours - theirs).abs() < 5.1e-5, "g = 9.8, component {k}: {ours} vs {theirs}");
    }
    let eigenvalues = return_jacobian(&w, &z).unwrap().complex_eigenvalues();
    println!("eigenvalues of the return map: {eigenvalues:?}");
    for e in &eigenvalues {
        assert!(e.norm() < 1.0, "unstable mode {e}");
    }
    // A perturbed gait returns to the cycle at the rate of the largest eigenvalue.
    let largest = eigenvalues.iter().map(|e| e.norm()).fold(0.0, f64::max);
    let mut p = z + Vector3::new(1e-5, -2e-5, 3e-5);
    let mut errors = vec![(p - z).norm()];
    for _ in 0..12 {
        p = return_map(&w, &p).unwrap().0;
        errors.push((p - z).norm());
    }
    let rate = (errors[12] / errors[2]).powf(0.1);
    println!("perturbation over 12 steps {errors:?}; mean contraction per step {rate:.4}, |λ|max = {largest:.4}");
    assert!(errors[12] < 0.01 * errors[0], "{errors:?}");
    assert!((rate - largest).abs() < 0.05, "{rate} vs {largest}");
}

#[test]
fn energy_is_kept_in_stance_and_lost_at_impact_as_the_velocity_jump_says() {
    let w = CompassGait::new();
    let free = free_walker(&w);
    let strike = HeelStrike { free };
    let walk = HybridSystem::new([w]).transition(Transition::new(0, 0, heel_strike_guard(GAMMA), HeelStrike { free }));
    let (z, _) = periodic_gait(&w, Vector3::new(PUBLISHED[1], PUBLISHED[2], PUBLISHED[3])).unwrap();
    // Start off the cycle, so that the impacts differ from step to step.
    let x0 = on_guard(&(z + Vector3::new(0.005, 0.02, -0.03)));
    let solution = walk.integrate(&tight(), (0.0, 8.0), 0, x0, ZeroInput).unwrap();
    assert!(solution.jumps.len() >= 10, "{} steps", solution.jumps.len());
    assert!(solution.mode_sequence().iter().all(|&m| m == 0));
    let mut worst_drift = 0.0_f64;
    for segment in &solution.segments {
        let energy = |x: &Vector4<f64>| {
            let (q, qd) = CompassGait::split_state(x);
            w.total_energy(&q, &qd)
        };
        let e0 = energy(&segment.trajectory.states[0]);
        for x in &segment.trajectory.states {
            worst_drift = worst_drift.max((energy(x) - e0).abs() / e0.abs());
        }
    }
    println!("largest relative energy drift within a stance phase {worst_drift:e}");
    assert!(worst_drift < 1e-10, "{worst_drift:e}");
    let total_mass = w.mh + 2.0 * w.m;
    for jump in &solution.jumps {
        let (q, qd) = CompassGait::split_state(&jump.before);
        let (q_after, qd_after) = CompassGait::split_state(&jump.after);
        let lost = w.kinetic_energy(&q, &qd) - w.kinetic_energy(&q_after, &qd_after);
        // Carnot: a plastic impact loses ½ Δq̇ᵀ M Δq̇ of the free walker's velocity jump.
        let FreeImpact { q: qf, before, after } = strike.impact(&jump.before).unwrap();
        let jump_velocity = after - before;
        let carnot = 0.5 * (jump_velocity.transpose() * free.mass_matrix(&qf) * jump_velocity)[0];
        assert!(lost > 0.0 && (lost - carnot).abs() < 1e-12 * carnot, "{lost} vs {carnot}");
        // The potential energy is unchanged by the impact: the same positions, measured from the new foot.
        let l = w.a + w.b;
        let foot_height = l * (q[1].cos() - q[0].cos());
        let (v_before, v_after) = (w.potential_energy(&q), w.potential_energy(&q_after));
        let expected = v_before - total_mass * w.g * foot_height;
        assert!((v_after - expected).abs() < 1e-11, "{v_after} vs {expected}");
    }
    // On the periodic gait the impact takes exactly the potential energy of one step down the slope.
    let x = on_guard(&z);
    let before = one_step(&w, &x).unwrap().jumps[0].before;
    let (q, qd) = CompassGait::split_state(&before);
    let after = strike.reset(0.0, &before).unwrap();
    let (q_after, qd_after) = CompassGait::split_state(&after);
    let lost = w.kinetic_energy(&q, &qd) - w.kinetic_energy(&q_after, &qd_after);
    let step = 2.0 * (w.a + w.b) * ((q[0] - q[1]) / 2.0).sin();
    let descent = total_mass * w.g * step * GAMMA.sin();
    println!("impact loss {lost:.9} J, potential energy of one step down the slope {descent:.9} J (step {step:.6} m)");
    assert!((lost - descent).abs() < 1e-9 * descent, "{lost} vs {descent}");
    // The new stance foot stops and the old one lifts off: its velocity after the impact points up.
    let FreeImpact { q: qf, after: qd, .. } = strike.impact(&before).unwrap();
    let l = w.a + w.b;
    let trailing_foot_vy = qd[1] + l * qf[2].sin() * qd[2];
    println!("the trailing foot leaves the ground at {trailing_foot_vy:.6} m/s");
    assert!(trailing_foot_vy > 0.0, "the trailing foot would be pushed into the ground: {trailing_foot_vy}");
}

#[test]
fn a_walker_too_slow_to_vault_its_stance_leg_falls_back_and_the_map_says_so() {
    let w = CompassGait::new();
    // A fifth of the gait's stance rate cannot carry the hip over the stance foot: it falls back, never striking.
    let (z, _) = periodic_gait(&w, Vector3::new(PUBLISHED[1], PUBLISHED[2], PUBLISHED[3])).unwrap();
    let slow = Vector3::new(z[0], z[1], 0.2 * z[2]);
    let error = return_map(&w, &slow).unwrap_err();
    assert!(error.contains("the walker fell"), "{error}");
    let fall = tight().integrate_free(&w, (0.0, 1.0), on_guard(&slow)).unwrap();
    let lowest = fall.states.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
    assert!(lowest > 0.0 && fall.final_state().unwrap()[1] > z[0], "the hip never passes over the foot: {lowest}");
    // Newton's method from there reports an error rather than a false gait.
    assert!(periodic_gait(&w, slow).is_err());
}
