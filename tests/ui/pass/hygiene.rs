//! Generated code stays clean under the strictest lints and next to local items that shadow every name it uses.
#![deny(missing_docs, warnings)]
#![forbid(unsafe_code)]
#![allow(dead_code)]

use lagrange::lagrangian;

/// A local `sin` that generated code must not call.
fn sin(_: f64) -> f64 {
    unreachable!("generated code must call the runtime's sine")
}

/// A local `cos`.
fn cos(_: f64) -> f64 {
    unreachable!()
}

/// A local `sqrt`.
fn sqrt(_: f64) -> f64 {
    unreachable!()
}

/// A local module named like the linear algebra crate.
mod nalgebra {}

/// A local `Vector`.
struct Vector;

/// A local `Result` with one parameter, as many crates define.
type Result<T> = core::result::Result<T, ()>;

/// A local `Option` that is not the prelude's.
enum Option {
    /// Nothing.
    None,
}

/// A local `T`, the name of the generated scalar parameter.
struct T;

/// Lowercase constants named like the parameters, coordinates and arguments: generated `let`s and function
/// arguments must not become patterns matching them.
#[allow(non_upper_case_globals)]
const m: f64 = 2.0;
#[allow(non_upper_case_globals)]
const theta: f64 = 0.5;
#[allow(non_upper_case_globals)]
const q: f64 = 0.5;
#[allow(non_upper_case_globals)]
const qd: f64 = 0.5;
#[allow(non_upper_case_globals)]
const x0: f64 = 0.5;

lagrangian! {
    /// A spherical pendulum: every function of the expression language in one declaration.
    pub struct SphericalPendulum {
        coordinates: [
            /// The polar angle from the downward vertical.
            theta,
            /// The azimuth.
            phi,
        ],
        parameters: [
            /// The bob's mass.
            m = 1.0,
            /// The rod's length.
            l = 1.0,
            /// Gravity.
            g = 9.81,
        ],
        let r = sqrt(l.powi(2));
        let x = r * sin(theta) * cos(phi);
        let y = r * sin(theta) * sin(phi);
        let z = -r * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2) + dot(z).powi(2)) + 0.0 * exp(0.0) * ln(1.0) * tan(0.0),
        potential: m * g * z,
        dissipation: 0.01 * (dot(theta).powi(2) + dot(phi).powi(2)).powf(1.0),
    }
}

fn main() {
    use lagrange::Lagrangian;
    let system = SphericalPendulum::new();
    let position = lagrange::nalgebra::Vector2::new(1.0, 0.5);
    let mass = system.mass_matrix(&position);
    assert!((mass[(0, 0)] - 1.0).abs() < 1e-12);
    let _ = (Vector, Option::None, T, sin as fn(f64) -> f64, cos as fn(f64) -> f64, sqrt as fn(f64) -> f64);
    let _: Result<()> = Ok(());
    let _ = (m, theta, q, qd, x0);
}
