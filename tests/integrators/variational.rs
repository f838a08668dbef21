//! The symplectic methods on systems declared with `lagrangian!`, against oracles that share no code with them:
//! conservation laws (energy, the angular momentum of the Kepler problem), closed forms (the Kepler period, the
//! precession of an orbit in μ/r + ε/r², a damped and driven oscillator), Hamilton's principle itself (the discrete
//! action of a computed trajectory, evaluated from a hand-written Lagrangian, is stationary under variations with
//! fixed ends) and errors that carry the time and the residual.

use crate::common;
use lagrange::hamilton::Hamiltonian;
use lagrange::integrate::VariationalDerivatives;

use common::systems::DoublePendulum;
use lagrange::controller::{ConstantInput, ZeroInput};
use lagrange::error::IntegrationError;
use lagrange::hamilton::HamiltonianFlow;
use lagrange::integrate::NewtonOptions;
use lagrange::integrate::{GeneralizedLeapfrog, Trajectory};
use lagrange::prelude::*;
use nalgebra::{SVector, Vector1, Vector2, Vector4};

lagrangian! {
    /// A unit mass in the central potential −μ/r − ε/r², in polar coordinates: φ is cyclic.
    pub struct Kepler {
        coordinates: [r, phi],
        parameters: [mu = 1.0, eps = 0.0],
        kinetic: 0.5 * (dot(r).powi(2) + r.powi(2) * dot(phi).powi(2)),
        potential: -mu / r - eps / r.powi(2),
    }
}

lagrangian! {
    /// A particle on an anisotropic spring in the plane: a constant mass matrix.
    pub struct PlaneSpring {
        coordinates: [x, y],
        parameters: [m = 2.0, kx = 3.0, ky = 0.5],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: kx / 2.0 * x.powi(2) + ky / 2.0 * y.powi(2),
    }
}

lagrangian! {
    /// A damped oscillator, driven by the generalized force u.
    pub struct Damped {
        coordinates: [x],
        parameters: [m = 1.0, k = 4.0, c = 0.4],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: c / 2.0 * dot(x).powi(2),
    }
}

/// The largest |E − E₀|/|E₀| over the first and over the last tenth of a trajectory.
fn energy_error_ends(system: &DoublePendulum, trajectory: &Trajectory<f64, 4>) -> (f64, f64) {
    let energy = |x: &SVector<f64, 4>| {
        let (q, qd) = DoublePendulum::split_state(x);
        system.total_energy(&q, &qd)
    };
    let e0 = energy(&trajectory.states[0]);
    let errors: Vec<f64> = trajectory.states.iter().map(|x| ((energy(x) - e0) / e0).abs()).collect();
    let tenth = errors.len() / 10;
    let worst = |slice: &[f64]| slice.iter().copied().fold(0.0, f64::max);
    (worst(&errors[..tenth]), worst(&errors[errors.len() - tenth..]))
}

#[test]
fn double_pendulum_energy_stays_bounded_where_rk4_and_euler_drift() {
    // 10⁵ steps of 0.01 s; the example `long_run_energy` runs 10⁶ in release and draws the picture.
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let (h, span) = (0.01, (0.0, 1000.0));
    let variational = Variational::new(h).integrate_free(&system, span, x0).unwrap();
    assert_eq!(variational.stats.accepted_steps, 100_000);
    let (first, last) = energy_error_ends(&system, &variational);
    // Bounded: the error of the last tenth is that of the first, a few 10⁻⁵ (O(h²)).
    assert!(last < 1e-4 && last < 1.5 * first, "variational: {first:e} then {last:e}");
    let rk4 = Rk4::new(h).integrate_free(&system, span, x0).unwrap();
    let (rk4_first, rk4_last) = energy_error_ends(&system, &rk4);
    // RK4 drifts linearly: ten times the error by the end.
    assert!(rk4_last > 5.0 * rk4_first, "RK4: {rk4_first:e} then {rk4_last:e}");
    let euler = Euler::new(h).integrate_free(&system, span, x0).unwrap();
    let (_, euler_last) = energy_error_ends(&system, &euler);
    assert!(euler_last > 1.0, "Euler: {euler_last:e}");
    // The Newton matrix is kept over steps: fewer than one Jacobian per step, about four iterations.
    let stats = variational.stats;
    assert!(stats.jacobian_evaluations < stats.accepted_steps && stats.newton_iterations < 6 * stats.accepted_steps);
}

#[test]
fn generalized_leapfrog_is_symplectic_and_second_order_on_the_double_pendulum() {
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let long = GeneralizedLeapfrog::new(0.01).integrate_free(&system, (0.0, 200.0), x0).unwrap();
    let (first, last) = energy_error_ends(&system, &long);
    assert!(last < 1e-3 && last < 1.5 * first, "leapfrog: {first:e} then {last:e}");
    // Order 2 against a tight Dormand-Prince reference at t = 1, for both implicit methods.
    let reference = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&system, (0.0, 1.0), x0).unwrap();
    let exact = *reference.final_state().unwrap();
    let error = |trajectory: Trajectory<f64, 4>| (trajectory.final_state().unwrap() - exact).amax();
    for h in [0.01, 0.005] {
        let (coarse, fine) = (
            error(GeneralizedLeapfrog::new(h).integrate_free(&system, (0.0, 1.0), x0).unwrap()),
            error(GeneralizedLeapfrog::new(h / 2.0).integrate_free(&system, (0.0, 1.0), x0).unwrap()),
        );
        assert!((coarse / fine - 4.0).abs() < 0.4, "leapfrog, h = {h}: {coarse:e} / {fine:e}");
        let (coarse, fine) = (
            error(Variational::new(h).integrate_free(&system, (0.0, 1.0), x0).unwrap()),
            error(Variational::new(h / 2.0).integrate_free(&system, (0.0, 1.0), x0).unwrap()),
        );
        assert!((coarse / fine - 4.0).abs() < 0.4, "variational, h = {h}: {coarse:e} / {fine:e}");
    }
}

/// The canonical start (r, φ, p_r, p_φ) of the Kepler problem at r = 1 at rest radially with φ̇ = 1.2: a
/// periapsis.
fn kepler_start(system: &Kepler) -> Vector4<f64> {
    let x0 = Kepler::state(Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.2));
    HamiltonianFlow::new(system).canonical_state(0.0, &x0)
}

/// The times and angles of the periapses (minima of r) after the start, refined by a parabola through the three
/// samples around each minimum.
fn periapses(trajectory: &Trajectory<f64, 4>) -> Vec<(f64, f64)> {
    let (t, z) = (&trajectory.times, &trajectory.states);
    let mut found = Vec::new();
    for k in 1..z.len() - 1 {
        let (a, b, c) = (z[k - 1][0], z[k][0], z[k + 1][0]);
        if b < a && b <= c {
            // The vertex of the parabola through (−1, a), (0, b), (1, c), in steps from sample k.
            let s = 0.5 * (a - c) / (a - 2.0 * b + c);
            let h = t[k + 1] - t[k];
            let (pa, pb, pc) = (z[k - 1][1], z[k][1], z[k + 1][1]);
            let phi = pb + s * (pc - pa) / 2.0 + s * s * (pa - 2.0 * pb + pc) / 2.0;
            found.push((t[k] + s * h, phi));
        }
    }
    found
}

#[test]
fn kepler_angular_momentum_is_conserved_to_the_bit_and_the_orbit_closes() {
    let system = Kepler::new();
    let z0 = kepler_start(&system);
    let run = Variational::new(1e-3).integrate_canonical(&system, (0.0, 46.0), z0, ZeroInput).unwrap();
    // ∂L/∂φ is exactly zero, so p_φ never changes: not even by one rounding error.
    let p_phi = z0[3];
    let drift = run.states.iter().map(|z| (z[3] - p_phi).abs()).fold(0.0, f64::max);
    assert!(drift <= 4.0 * f64::EPSILON * p_phi, "p_φ drift {drift:e}");
    // The energy E = p_r²/2 + p_φ²/(2r²) − μ/r fixes the semi-major axis a = −μ/(2E) and the period 2π a^(3/2)/√μ.
    let energy = |z: &Vector4<f64>| 0.5 * z[2] * z[2] + 0.5 * z[3] * z[3] / (z[0] * z[0]) - system.mu / z[0];
    let e0 = energy(&z0);
    let period = 2.0 * std::f64::consts::PI * (-system.mu / (2.0 * e0)).powf(1.5) / system.mu.sqrt();
    let worst = run.states.iter().map(|z| ((energy(z) - e0) / e0).abs()).fold(0.0, f64::max);
    assert!(worst < 1e-5, "energy error {worst:e}");
    let found = periapses(&run);
    assert_eq!(found.len(), 3, "three orbits of {period:.3}: {found:?}");
    for (n, (t, phi)) in found.iter().enumerate() {
        let turns = (n + 1) as f64;
        assert!((t - turns * period).abs() < 1e-5 * turns * period, "periapsis {n}: t = {t}, period {period}");
        // The orbit closes: each periapsis is at the same angle, 2π per turn.
        let closure = phi - turns * std::f64::consts::TAU;
        assert!(closure.abs() < 1e-5, "periapsis {n}: φ − 2πn = {closure:e}");
    }
}

#[test]
fn kepler_orbit_in_an_inverse_square_perturbation_precesses_by_the_closed_form() {
    // With V = −μ/r − ε/r², u = 1/r obeys u″ + (1 − 2ε/p_φ²) u = μ/p_φ²: the periapsis advances by
    // 2π(1/k − 1) per radial period, k = √(1 − 2ε/p_φ²), and the radial period is Kepler's for the same energy.
    let system = Kepler { eps: 0.05, ..Kepler::new() };
    let z0 = kepler_start(&system);
    let run = Variational::new(1e-3).integrate_canonical(&system, (0.0, 31.0), z0, ZeroInput).unwrap();
    let p_phi = z0[3];
    let k = (1.0 - 2.0 * system.eps / (p_phi * p_phi)).sqrt();
    let advance = std::f64::consts::TAU * (1.0 / k - 1.0);
    let energy = 0.5 * z0[2] * z0[2] + 0.5 * p_phi * p_phi / (z0[0] * z0[0]) - system.mu / z0[0] - system.eps / 1.0;
    let period = std::f64::consts::TAU * (-system.mu / (2.0 * energy)).powf(1.5) / system.mu.sqrt();
    let found = periapses(&run);
    assert_eq!(found.len(), 2, "{found:?}");
    let mut previous = 0.0;
    for (n, &(t, phi)) in found.iter().enumerate() {
        let turns = (n + 1) as f64;
        let measured = phi - previous - std::f64::consts::TAU;
        previous = phi;
        assert!((measured - advance).abs() < 1e-5, "orbit {n}: advance {measured} vs {advance}");
        assert!((t - turns * period).abs() < 1e-5 * turns * period, "orbit {n}: t = {t} vs {}", turns * period);
    }
    assert!(advance > 0.2, "a visible precession: {advance}");
}

/// The discrete action Σ h·L(q̄, v) of a path with the hand-written Kepler Lagrangian
/// L = ½(ṙ² + r²φ̇²) + μ/r + ε/r², midpoint quadrature.
fn discrete_action(system: &Kepler, h: f64, path: &[Vector2<f64>]) -> f64 {
    path.windows(2)
        .map(|pair| {
            let (q, v) = ((pair[0] + pair[1]) / 2.0, (pair[1] - pair[0]) / h);
            let (r, vr, vphi) = (q[0], v[0], v[1]);
            h * (0.5 * (vr * vr + r * r * vphi * vphi) + system.mu / r + system.eps / (r * r))
        })
        .sum()
}

/// S(q + εη) − S(q) for ε = 10⁻³, 10⁻⁴, 10⁻⁵, with η vanishing at both ends.
fn first_variations(system: &Kepler, h: f64, path: &[Vector2<f64>]) -> Vec<f64> {
    let n = path.len() - 1;
    let eta = |k: usize| {
        let s = std::f64::consts::PI * k as f64 / n as f64;
        Vector2::new(s.sin(), 0.5 * s.sin() + 0.5 * (2.0 * s).sin())
    };
    let action = discrete_action(system, h, path);
    [1e-3, 1e-4, 1e-5]
        .iter()
        .map(|&epsilon| {
            let varied: Vec<Vector2<f64>> = path.iter().enumerate().map(|(k, q)| q + eta(k) * epsilon).collect();
            discrete_action(system, h, &varied) - action
        })
        .collect()
}

#[test]
fn hamiltons_principle_the_discrete_action_of_the_computed_path_is_stationary() {
    let system = Kepler { eps: 0.05, ..Kepler::new() };
    let h = 0.01;
    let run = Variational::new(h).integrate_canonical(&system, (0.0, 4.0), kepler_start(&system), ZeroInput).unwrap();
    let path: Vec<Vector2<f64>> = run.states.iter().map(|z| Vector2::new(z[0], z[1])).collect();
    // The physical path: the first variation vanishes, so δS shrinks like ε² (a factor 100 per decade).
    let physical = first_variations(&system, h, &path);
    for pair in physical.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((ratio - 100.0).abs() < 2.0, "physical path: {physical:?}");
    }
    // The same path bent away from the motion (ends fixed): δS shrinks like ε (a factor 10 per decade).
    let n = path.len() - 1;
    let bent: Vec<Vector2<f64>> = path
        .iter()
        .enumerate()
        .map(|(k, q)| q + Vector2::new(0.0, 0.2 * (std::f64::consts::PI * k as f64 / n as f64).sin()))
        .collect();
    let non_physical = first_variations(&system, h, &bent);
    for pair in non_physical.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((ratio - 10.0).abs() < 0.2, "bent path: {non_physical:?}");
    }
}

#[test]
fn discrete_lagrange_dalembert_damps_and_drives_like_the_closed_form() {
    // m ẍ + c ẋ + k x = F: x = F/k + e^(−ζωt)(A cos ω_d t + B sin ω_d t), from x = 1, ẋ = 0.
    let system = Damped::new();
    let force = 0.8;
    let (omega, zeta) = ((system.k / system.m).sqrt(), system.c / (2.0 * (system.k * system.m).sqrt()));
    let omega_d = omega * (1.0 - zeta * zeta).sqrt();
    let (a, x_eq) = (1.0 - force / system.k, force / system.k);
    let b = zeta * omega * a / omega_d;
    let exact = |t: f64| x_eq + (-zeta * omega * t).exp() * (a * (omega_d * t).cos() + b * (omega_d * t).sin());
    let x0 = Damped::state(Vector1::new(1.0), Vector1::zeros());
    let error = |h: f64| {
        let run = Variational::new(h).integrate(&system, (0.0, 10.0), x0, ConstantInput(Vector1::new(force))).unwrap();
        run.iter().map(|(t, x)| (x[0] - exact(t)).abs()).fold(0.0, f64::max)
    };
    let (coarse, fine) = (error(0.02), error(0.01));
    assert!(coarse < 1e-3, "{coarse:e}");
    assert!((coarse / fine - 4.0).abs() < 0.3, "second order with forcing and dissipation: {coarse:e} / {fine:e}");
}

#[test]
fn stormer_verlet_for_a_constant_mass_matrix_matches_the_leapfrog_and_the_closed_form() {
    let system = PlaneSpring::new();
    let x0 = PlaneSpring::state(Vector2::new(1.0, -0.5), Vector2::new(0.3, 0.8));
    let span = (0.0, 20.0);
    let verlet = StormerVerlet::new(0.01).integrate_free(&system, span, x0).unwrap();
    // One evaluation of the force per step, plus one at the start.
    assert_eq!(verlet.stats.rhs_evaluations, verlet.stats.accepted_steps + 1);
    // With a constant M the generalized leapfrog is Störmer-Verlet.
    let leapfrog = GeneralizedLeapfrog::new(0.01).integrate_free(&system, span, x0).unwrap();
    let distance = verlet.states.iter().zip(&leapfrog.states).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
    assert!(distance < 1e-12, "{distance:e}");
    // Each axis is a harmonic oscillator; Verlet's error is O(h²).
    let exact = |t: f64, i: usize| {
        let w = ([system.kx, system.ky][i] / system.m).sqrt();
        x0[i] * (w * t).cos() + x0[2 + i] / w * (w * t).sin()
    };
    let worst =
        verlet.iter().map(|(t, x)| (x[0] - exact(t, 0)).abs().max((x[1] - exact(t, 1)).abs())).fold(0.0, f64::max);
    assert!(worst < 1e-3, "{worst:e}");
}

#[test]
fn stormer_verlet_refuses_a_mass_matrix_that_depends_on_q() {
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(1.0, 0.5), Vector2::zeros());
    let failure = StormerVerlet::new(0.01).integrate_free(&system, (0.0, 1.0), x0).unwrap_err();
    match failure.error {
        // The first step starts where M was taken; the second finds it changed.
        IntegrationError::MassMatrixNotConstant { t, change } => assert!(t == 0.01 && change > 1e-6, "{t} {change}"),
        other => panic!("{other}"),
    }
    assert_eq!(failure.partial.len(), 2);
}

#[test]
fn newton_failure_is_an_error_with_the_time_and_the_residual() {
    let system = DoublePendulum::new();
    let x0 = DoublePendulum::state(Vector2::new(2.5, -1.0), Vector2::new(3.0, -4.0));
    let method = Variational {
        newton: NewtonOptions { max_iterations: 1, ..NewtonOptions::default() },
        ..Variational::new(0.2)
    };
    let failure = method.integrate_free(&system, (0.0, 10.0), x0).unwrap_err();
    match failure.error {
        IntegrationError::NewtonNotConverged { t, iterations, residual } => {
            // t is the start of the failing step, a point of the grid, and the partial trajectory ends there.
            assert_eq!(Some(t), failure.partial.times.last().copied());
            assert!(iterations == 1 && residual > 0.0 && residual.is_finite(), "{iterations} {residual}");
        }
        other => panic!("{other}"),
    }
    assert_eq!(failure.error.time(), failure.partial.times.last().copied());
    // An invalid option is rejected before the first step.
    let zero =
        Variational { newton: NewtonOptions { tolerance: 0.0, ..NewtonOptions::default() }, ..Variational::new(0.01) };
    assert!(matches!(
        zero.integrate_free(&system, (0.0, 1.0), x0).unwrap_err().error,
        IntegrationError::InvalidArgument { .. }
    ));
}

/// Central differences of a vector function of one vector argument, written here so that the oracle shares no
/// code with the runtime's defaults nor with the generated derivatives.
fn central<const N: usize>(
    x: &SVector<f64, N>,
    f: impl Fn(&SVector<f64, N>) -> SVector<f64, N>,
) -> nalgebra::SMatrix<f64, N, N> {
    let mut jacobian = nalgebra::SMatrix::<f64, N, N>::zeros();
    for j in 0..N {
        let h = 1e-6 * x[j].abs().max(1.0);
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += h;
        minus[j] -= h;
        jacobian.set_column(j, &((f(&plus) - f(&minus)) / (2.0 * h)));
    }
    jacobian
}

#[test]
fn generated_variational_derivatives_match_central_differences() {
    let pendulum = DoublePendulum::new();
    let damped = Damped::new();
    for (k, (q, qd)) in
        [(Vector2::new(0.3, -1.1), Vector2::new(0.7, 0.2)), (Vector2::new(2.0, 0.4), Vector2::new(-1.3, 0.9))]
            .into_iter()
            .enumerate()
    {
        let exact = pendulum.momentum_jacobian(0.0, &q, &qd);
        let numeric = central(&q, |q| pendulum.momenta(0.0, q, &qd));
        assert!((exact - numeric).amax() < 1e-7, "state {k}: ∂p/∂q {exact} vs {numeric}");
        let u = Vector2::new(0.5, -0.25);
        let exact = pendulum.canonical_force_jacobians(0.0, &q, &qd, &u);
        let position = central(&q, |q| pendulum.canonical_force(0.0, q, &qd, &u));
        let velocity = central(&qd, |qd| pendulum.canonical_force(0.0, &q, qd, &u));
        assert!((exact.position - position).amax() < 1e-6, "state {k}: ∂F/∂q {} vs {position}", exact.position);
        assert!((exact.velocity - velocity).amax() < 1e-6, "state {k}: ∂F/∂q̇ {} vs {velocity}", exact.velocity);
    }
    // Dissipation enters ∂F/∂q̇: −c for the damped oscillator, whatever the state.
    let jacobians = damped.canonical_force_jacobians(0.0, &Vector1::new(0.3), &Vector1::new(-2.0), &Vector1::new(1.0));
    assert!(
        (jacobians.velocity[(0, 0)] + damped.c).abs() < 1e-15 && (jacobians.position[(0, 0)] + damped.k).abs() < 1e-15
    );
}
