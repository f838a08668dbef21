//! The order of the symplectic methods the README states: `Variational`, `GeneralizedLeapfrog` and `StormerVerlet`
//! are second order. The oracle is the closed form of the harmonic oscillator, x(t) = x₀ cos t + v₀ sin t, in
//! Cartesian coordinates (a constant M, for Störmer-Verlet) and in polar ones (M = diag(1, r²) depends on q).

use lagrange::controller::ZeroInput;
use lagrange::hamilton::HamiltonianFlow;
use lagrange::integrate::{CanonicalIntegrator, GeneralizedLeapfrog, StormerVerlet, Variational};
use lagrange::nalgebra::{Vector1, Vector2};

use lagrange::lagrangian;

lagrangian! {
    /// The harmonic oscillator of unit mass and frequency.
    pub struct Oscillator {
        coordinates: [x],
        kinetic: 0.5 * dot(x).powi(2),
        potential: 0.5 * x.powi(2),
    }
}

lagrangian! {
    /// The plane isotropic oscillator of unit mass and frequency, in polar coordinates.
    pub struct PolarOscillator {
        coordinates: [r, phi],
        kinetic: 0.5 * (dot(r).powi(2) + r.powi(2) * dot(phi).powi(2)),
        potential: 0.5 * r.powi(2),
    }
}

/// The span of every run.
const END: f64 = 2.0;

/// The errors at `END` with the steps 0.04, 0.02, 0.01 and the orders between them, log₂ of each ratio.
fn orders(error: impl Fn(f64) -> f64) -> Vec<f64> {
    let errors: Vec<f64> = [0.04, 0.02, 0.01].into_iter().map(error).collect();
    errors.windows(2).map(|pair| (pair[0] / pair[1]).log2()).collect()
}

/// The error in q of a run of `method` on the Cartesian oscillator from x = 1, ẋ = 0.
fn cartesian_error(method: &impl CanonicalIntegrator<f64>) -> f64 {
    let system = Oscillator::new();
    let z0 =
        HamiltonianFlow::new(&system).canonical_state(0.0, &Oscillator::state(Vector1::new(1.0), Vector1::new(0.0)));
    let run = method.integrate_canonical(&system, (0.0, END), z0, ZeroInput).expect("the oscillator integrates");
    let (t, z) = (*run.times.last().expect("a sample"), run.states.last().expect("a sample"));
    assert!((t - END).abs() < 1e-12, "{t}");
    (z[0] - t.cos()).abs()
}

/// The error in the position of a run of `method` on the polar oscillator from (1, 0) with velocity (0, 0.5): an
/// ellipse with 0.5 ≤ r ≤ 1.
fn polar_error(method: &impl CanonicalIntegrator<f64>) -> f64 {
    let system = PolarOscillator::new();
    let x0 = PolarOscillator::state(Vector2::new(1.0, 0.0), Vector2::new(0.0, 0.5));
    let z0 = HamiltonianFlow::new(&system).canonical_state(0.0, &x0);
    let run = method.integrate_canonical(&system, (0.0, END), z0, ZeroInput).expect("the oscillator integrates");
    let (t, z) = (*run.times.last().expect("a sample"), run.states.last().expect("a sample"));
    assert!((t - END).abs() < 1e-12, "{t}");
    let (x, y) = (t.cos(), 0.5 * t.sin());
    let (xn, yn) = (z[0] * z[1].cos(), z[0] * z[1].sin());
    (xn - x).hypot(yn - y)
}

fn assert_second_order(name: &str, orders: &[f64]) {
    assert!(orders.iter().all(|p| (p - 2.0).abs() < 0.1), "{name}: orders {orders:?}");
}

#[test]
fn the_variational_methods_are_second_order() {
    assert_second_order("Variational, Cartesian", &orders(|h| cartesian_error(&Variational::new(h))));
    assert_second_order("Variational, polar", &orders(|h| polar_error(&Variational::new(h))));
    assert_second_order("GeneralizedLeapfrog, polar", &orders(|h| polar_error(&GeneralizedLeapfrog::new(h))));
    assert_second_order("StormerVerlet, Cartesian", &orders(|h| cartesian_error(&StormerVerlet::new(h))));
}
