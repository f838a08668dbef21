//! The Hamiltonian picture: momenta p = ∂L/∂q̇ against finite differences of a hand-written Lagrangian, Hamilton's
//! equations against finite differences of H(q, p) (q̇ = ∂H/∂p, ṗ = −∂H/∂q), H conserved along the flow, and the
//! canonical flow reproducing the Lagrangian trajectory, for a double pendulum and for a particle in a rotating
//! frame, whose kinetic energy has parts linear in and free of q̇, so p = M q̇ + a(q) and H = T₂ − T₀ + V.

use crate::common;

use common::Rng;
use common::systems::DoublePendulum;
use lagrange::controller::ZeroInput;
use lagrange::hamilton::{Hamiltonian, HamiltonianFlow};
use lagrange::prelude::*;
use nalgebra::{SVector, Vector2};

lagrangian! {
    /// A particle on an anisotropic spring seen from a frame rotating at the rate `w`.
    pub struct Rotating {
        coordinates: [x, y],
        parameters: [m = 1.0, w = 0.7, kx = 2.0, ky = 0.5],
        kinetic: m / 2.0 * ((dot(x) - w * y).powi(2) + (dot(y) + w * x).powi(2)),
        potential: kx / 2.0 * x.powi(2) + ky / 2.0 * y.powi(2),
    }
}

/// L of the rotating particle, written out by hand.
fn rotating_lagrangian(p: &Rotating, q: &Vector2<f64>, qd: &Vector2<f64>) -> f64 {
    let (vx, vy) = (qd[0] - p.w * q[1], qd[1] + p.w * q[0]);
    p.m / 2.0 * (vx * vx + vy * vy) - p.kx / 2.0 * q[0] * q[0] - p.ky / 2.0 * q[1] * q[1]
}

/// The central-difference gradient of a function of a 2-vector.
fn gradient(f: impl Fn(&Vector2<f64>) -> f64, at: &Vector2<f64>) -> Vector2<f64> {
    let h = 1e-6;
    Vector2::from_fn(|i, _| {
        let (mut plus, mut minus) = (*at, *at);
        plus[i] += h;
        minus[i] -= h;
        (f(&plus) - f(&minus)) / (2.0 * h)
    })
}

#[test]
fn momenta_and_hamiltons_equations_by_finite_differences() {
    let p = Rotating::new();
    let mut rng = Rng::new(17);
    let zero = Vector2::zeros();
    for _ in 0..20 {
        let (q, qd) = (rng.vector::<2>(-2.0, 2.0), rng.vector::<2>(-2.0, 2.0));
        // p = ∂L/∂q̇, L by hand.
        let momenta = p.momenta(0.0, &q, &qd);
        let want = gradient(|v| rotating_lagrangian(&p, &q, v), &qd);
        assert!((momenta - want).norm() < 1e-8, "{momenta} vs {want}");
        // q̇ = ∂H/∂p and ṗ = −∂H/∂q, H evaluated through the Legendre transform.
        let h = |q: &Vector2<f64>, pm: &Vector2<f64>| p.hamiltonian(0.0, q, pm).unwrap();
        let (qdot, pdot) = p.hamilton_equations(0.0, &q, &momenta, &zero).unwrap();
        assert!((qdot - qd).norm() < 1e-12, "the Legendre transform inverts");
        assert!((qdot - gradient(|pm| h(&q, pm), &momenta)).norm() < 1e-7);
        assert!((pdot + gradient(|q| h(q, &momenta), &q)).norm() < 1e-7, "{pdot}");
        // H is the Jacobi integral h = T₂ − T₀ + V, not T + V.
        assert!((h(&q, &momenta) - p.energy_function(&q, &qd)).abs() < 1e-12);
    }
}

/// Integrates a system in (q, q̇) and its Hamiltonian flow in (q, p) from the same state and compares them.
fn flows_agree<S>(system: &S, x0: SVector<f64, 4>, span: f64) -> (f64, f64)
where
    S: Hamiltonian<2, 4, 2, Scalar = f64> + Lagrangian<2, Scalar = f64>,
{
    let flow = HamiltonianFlow::new(system);
    let z0 = flow.canonical_state(0.0, &x0);
    let dp = DormandPrince::with_tolerances(1e-11, 1e-11);
    let times: Vec<f64> = (0..=100).map(|i| f64::from(i) * span / 100.0).collect();
    let lagrange = dp.integrate_dense(system, (0.0, span), x0, ZeroInput, &times).unwrap();
    let hamilton = dp.integrate_dense(&flow, (0.0, span), z0, ZeroInput, &times).unwrap();
    let h0 = system.hamiltonian(0.0, &z0.fixed_rows::<2>(0).into_owned(), &z0.fixed_rows::<2>(2).into_owned()).unwrap();
    let (mut distance, mut drift) = (0.0_f64, 0.0_f64);
    for ((t, x), (_, z)) in lagrange.iter().zip(hamilton.iter()) {
        distance = distance.max((flow.phase_state(t, z).unwrap() - x).amax());
        let (q, pm) = (z.fixed_rows::<2>(0).into_owned(), z.fixed_rows::<2>(2).into_owned());
        drift = drift.max((system.hamiltonian(t, &q, &pm).unwrap() - h0).abs() / h0.abs());
    }
    (distance, drift)
}

#[test]
fn hamiltons_equations_reproduce_the_trajectory_and_conserve_h() {
    // The double pendulum at this energy is chaotic, so two formulations drift apart at the Lyapunov rate; 5 s keep
    // the amplified integration errors small.
    let (distance, drift) = flows_agree(
        &DoublePendulum { m2: 1.5, l2: 0.7, ..DoublePendulum::new() },
        SVector::from([1.5, -0.5, 0.0, 2.0]),
        5.0,
    );
    assert!(distance < 1e-7 && drift < 1e-9, "double pendulum: {distance:e}, {drift:e}");
    let (distance, drift) = flows_agree(&Rotating::new(), SVector::from([1.0, 0.5, -0.3, 0.8]), 20.0);
    assert!(distance < 1e-7 && drift < 1e-9, "rotating frame: {distance:e}, {drift:e}");
    assert_eq!(<HamiltonianFlow<'_, Rotating, 2> as FirstOrderSystem<4, 2>>::STATES, ["x", "y", "p_x", "p_y"]);
}
