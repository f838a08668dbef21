//! The Newton-Euler planar chain integrated: energy conservation of the free chain and power balance under forcing.

use lagrange_runtime::FirstOrderSystem;
use lagrange_runtime::error::DynamicsError;
use lagrange_runtime::integrate::{DormandPrince, Integrator, Rk4};
use lagrange_test_support::PlanarChain;
use nalgebra::{SVector, Vector3};

/// A five-link chain in phase space, x = (q, q̇), with the generalized forces Q as its input.
struct FiveLinks(PlanarChain<f64, 5>);

impl FirstOrderSystem<10, 5> for FiveLinks {
    type Scalar = f64;
    const STATES: [&'static str; 10] = ["q1", "q2", "q3", "q4", "q5", "qd1", "qd2", "qd3", "qd4", "qd5"];
    const INPUTS: [&'static str; 5] = ["Q1", "Q2", "Q3", "Q4", "Q5"];

    fn rhs(&self, _t: f64, x: &SVector<f64, 10>, u: &SVector<f64, 5>) -> Result<SVector<f64, 10>, DynamicsError> {
        let (q, qd) = split(x);
        let qdd = self.0.forward_dynamics(&q, &qd, u)?;
        Ok(SVector::from_fn(|i, _| if i < 5 { qd[i] } else { qdd[i - 5] }))
    }
}

impl FiveLinks {
    fn chain() -> Self {
        Self(PlanarChain::new([1.0, 0.7, 1.3, 0.5, 0.9], [0.8, 1.0, 0.6, 0.9, 0.7], 9.81))
    }

    fn energy(&self, x: &SVector<f64, 10>) -> f64 {
        let (q, qd) = split(x);
        self.0.kinetic_energy(&q, &qd) + self.0.potential_energy(&q)
    }
}

fn split(x: &SVector<f64, 10>) -> (SVector<f64, 5>, SVector<f64, 5>) {
    (x.fixed_rows::<5>(0).into_owned(), x.fixed_rows::<5>(5).into_owned())
}

fn initial_state() -> SVector<f64, 10> {
    SVector::from([0.8, -0.5, 1.2, 0.3, -1.0, 0.4, -0.3, 0.0, 0.6, -0.2])
}

/// A smooth, time-dependent generalized force.
fn forcing(t: f64) -> SVector<f64, 5> {
    SVector::from_fn(|i, _| (1.0 + i as f64) * (0.7 * t * (1.0 + 0.3 * i as f64) + i as f64).sin())
}

#[test]
fn the_free_five_link_chain_conserves_energy() {
    let system = FiveLinks::chain();
    let x0 = initial_state();
    // The angles and velocities are of order one, so the relative tolerance governs; the absolute one only keeps
    // components passing through zero accurate (at 1e-10 the drift is 1.4e-8, at 1e-12 it is 4.4e-9).
    let method = DormandPrince::with_tolerances(1e-10, 1e-12);
    let trajectory = method.integrate_free(&system, (0.0, 5.0), x0).unwrap();
    let e0 = system.energy(&x0);
    let drift = trajectory.states.iter().map(|x| (system.energy(x) - e0).abs()).fold(0.0, f64::max);
    assert!(drift < 1e-8, "T + V drifted by {drift:e} from {e0} in {} steps", trajectory.len());
    // The motion is not trivial: the chain swings through a large range of angles.
    let swing = trajectory.states.iter().map(|x| (x[2] - x0[2]).abs()).fold(0.0, f64::max);
    assert!(swing > 1.0, "link 3 swung by {swing} only");
}

#[test]
fn the_power_of_the_forces_is_the_rate_of_change_of_energy() {
    let system = FiveLinks::chain();
    let controller = |t: f64, _: &SVector<f64, 10>| forcing(t);
    let method = DormandPrince::with_tolerances(1e-10, 1e-10);
    let trajectory = method.integrate(&system, (0.0, 4.0), initial_state(), controller).unwrap();
    // The energy at t + ih from a fine RK4 integration, then its fourth-order central difference at t. The tip links
    // whip round, so the energy has large high derivatives: the difference error is about 1e-4 h⁴ at h = 1e-3 and
    // falls as h⁴ (measured), while rounding grows as ε|E|/h ≈ 1e-10 at this h.
    let h = 2.5e-4;
    let fine = Rk4::new(h / 8.0);
    let mut checked = 0;
    for (t, x) in trajectory.iter().step_by(trajectory.len() / 20) {
        let energy_at = |offset: f64| {
            let piece = fine.integrate(&system, (t, t + offset), *x, controller).unwrap();
            system.energy(piece.final_state().unwrap())
        };
        let rate = (energy_at(-2.0 * h) - 8.0 * energy_at(-h) + 8.0 * energy_at(h) - energy_at(2.0 * h)) / (12.0 * h);
        let (_, qd) = split(x);
        let power = qd.dot(&forcing(t));
        assert!((rate - power).abs() < 1e-7 * power.abs().max(1.0), "t = {t}: dE/dt = {rate}, q̇·Q = {power}");
        checked += 1;
    }
    assert!(checked >= 20, "{checked} points checked");
}

#[test]
fn works_in_f32() {
    let chain = PlanarChain::<f32, 3>::new([1.0, 0.5, 0.8], [1.0, 0.7, 0.4], 9.81);
    let (q, qd, qdd) = (Vector3::new(0.3, -1.1, 2.0), Vector3::new(0.5, 0.2, -0.7), Vector3::new(1.0, -2.0, 0.5));
    let tau = chain.inverse_dynamics(&q, &qd, &qdd);
    let back = chain.forward_dynamics(&q, &qd, &tau).unwrap();
    assert!((back - qdd).amax() < 1e-4, "{back} against {qdd}");
}
