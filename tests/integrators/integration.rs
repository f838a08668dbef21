//! Integrating generated systems: conservation of energy, measured orders of convergence, dissipation, and the
//! pendulum's separatrix.

use crate::common;

use common::systems::DoublePendulumRelative;
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2, Vector4};

lagrangian! {
    /// A pendulum with its potential zero at the bottom, V = m g l (1 − cos θ), and viscous damping `b`.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.0],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * (1.0 - cos(theta)),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

fn energy(system: &DoublePendulumRelative, x: &Vector4<f64>) -> f64 {
    let (q, qd) = DoublePendulumRelative::split_state(x);
    system.total_energy(&q, &qd)
}

#[test]
fn dormand_prince_conserves_the_double_pendulums_energy() {
    let system = DoublePendulumRelative::new();
    let x0 = DoublePendulumRelative::state(Vector2::new(3.0, 0.5), Vector2::zeros());
    let trajectory = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&system, (0.0, 10.0), x0).unwrap();
    let e0 = energy(&system, &x0);
    let drift = trajectory.states.iter().map(|x| ((energy(&system, x) - e0) / e0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-8, "relative energy drift {drift:e} over 10 s");
    assert_eq!(*trajectory.times.last().unwrap(), 10.0);
}

/// The global error at t = 2 of a fixed-step method with step `h` on the undamped pendulum, against a tight
/// Dormand-Prince reference.
fn global_error(method: &dyn Fn(f64) -> SVector<f64, 2>, reference: &SVector<f64, 2>, h: f64) -> f64 {
    (method(h) - reference).norm()
}

#[test]
fn rk4_and_euler_converge_at_their_orders() {
    let system = Pendulum::new();
    let x0 = Pendulum::state(SVector::from([1.0]), SVector::from([0.0]));
    let span = (0.0, 2.0);
    let reference =
        *DormandPrince::with_tolerances(1e-13, 1e-13).integrate_free(&system, span, x0).unwrap().final_state().unwrap();
    let rk4 = |h: f64| *Rk4::new(h).integrate_free(&system, span, x0).unwrap().final_state().unwrap();
    let euler = |h: f64| *Euler::new(h).integrate_free(&system, span, x0).unwrap().final_state().unwrap();
    for (name, method, steps, order) in [
        ("RK4", &rk4 as &dyn Fn(f64) -> SVector<f64, 2>, [0.02, 0.01, 0.005], 4.0),
        ("Euler", &euler, [1e-3, 5e-4, 2.5e-4], 1.0),
    ] {
        let errors = steps.map(|h| global_error(method, &reference, h));
        for pair in errors.windows(2) {
            let measured = (pair[0] / pair[1]).log2();
            assert!((measured - order).abs() < 0.1 * order, "{name}: measured order {measured} from errors {errors:?}");
        }
    }
}

#[test]
fn damping_never_increases_the_energy() {
    let system = Pendulum { b: 0.3, ..Pendulum::new() };
    let x0 = Pendulum::state(SVector::from([2.5]), SVector::from([1.0]));
    let trajectory = DormandPrince::with_tolerances(1e-10, 1e-12).integrate_free(&system, (0.0, 20.0), x0).unwrap();
    let energies: Vec<f64> = trajectory
        .states
        .iter()
        .map(|x| {
            let (q, qd) = Pendulum::split_state(x);
            system.total_energy(&q, &qd)
        })
        .collect();
    // dE/dt = −b θ̇² ≤ 0; allow the integrator's local error, far below the energy lost per step.
    for (i, pair) in energies.windows(2).enumerate() {
        assert!(pair[1] <= pair[0] + 1e-10, "energy rose at step {i}: {} -> {}", pair[0], pair[1]);
    }
    assert!(energies.last().unwrap() < &(0.01 * energies[0]), "the damped pendulum comes to rest");
}

#[test]
fn the_separatrix_passes_through_the_upright_state() {
    let system = Pendulum { m: 0.7, l: 1.3, ..Pendulum::new() };
    let (m, g, l) = (system.m, system.g, system.l);
    let upright = system.total_energy(&SVector::from([std::f64::consts::PI]), &SVector::from([0.0]));
    assert!((upright - 2.0 * m * g * l).abs() < 1e-12, "E(π, 0) = {upright}, 2mgL = {}", 2.0 * m * g * l);
    // From the bottom, the speed that reaches E = 2mgL is θ̇ = 2 sqrt(g / l); just below it the pendulum
    // oscillates, just above it rotates.
    let critical = 2.0 * (g / l).sqrt();
    let final_angle = |speed: f64| {
        let x0 = Pendulum::state(SVector::from([0.0]), SVector::from([speed]));
        let trajectory = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&system, (0.0, 10.0), x0).unwrap();
        trajectory.states.iter().map(|x| x[0].abs()).fold(0.0, f64::max)
    };
    assert!(final_angle(0.99 * critical) < std::f64::consts::PI, "inside the separatrix the pendulum oscillates");
    assert!(final_angle(1.01 * critical) > 2.0 * std::f64::consts::PI, "outside it rotates over the top");
}
