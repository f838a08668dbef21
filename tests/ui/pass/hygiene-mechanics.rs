//! The code generated for inputs, forces, explicit time and constraints stays clean under the strictest lints and
//! next to local items named like its arguments and locals.
#![deny(missing_docs, warnings)]
#![forbid(unsafe_code)]
#![allow(dead_code)]

use lagrange::constrained::Constrained;
use lagrange::hamilton::Hamiltonian;
use lagrange::linearize::Linearize;
use lagrange::prelude::*;

/// Lowercase constants named like the generated arguments and locals: none may turn into a pattern.
#[allow(non_upper_case_globals)]
const t: f64 = 0.5;
#[allow(non_upper_case_globals)]
const u: f64 = 0.5;
#[allow(non_upper_case_globals)]
const qdd: f64 = 0.5;
#[allow(non_upper_case_globals)]
const lambda: f64 = 0.5;
#[allow(non_upper_case_globals)]
const mass: f64 = 0.5;
#[allow(non_upper_case_globals)]
const tau: f64 = 0.5;

/// A local `Result` and `SVector`.
type Result<T> = core::result::Result<T, ()>;
/// A local vector type.
struct SVector;

lagrangian! {
    /// A driven Kapitza pendulum written in Cartesian coordinates, with a torque and a stabilised constraint.
    pub struct DrivenBob {
        coordinates: [x, y],
        inputs: [
            /// A horizontal push on the bob.
            push,
        ],
        parameters: [m = 1.0, l = 1.0, g = 9.81, a = 0.05, w = 30.0, rate = 10.0],
        let pivot = a * cos(w * t);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        dissipation: 0.01 * (dot(x).powi(2) + dot(y).powi(2)),
        forces: [push, 0.0],
        constraints: [x.powi(2) + (y - pivot).powi(2) - l.powi(2)],
        baumgarte: rate,
    }
}

lagrangian! {
    /// A thruster on a rotating body, with a velocity constraint.
    pub struct Skate {
        coordinates: [x, y, theta],
        inputs: [thrust, turn],
        parameters: [m = 1.0, i = 0.2],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)) + i / 2.0 * dot(theta).powi(2),
        potential: 0.0,
        power: thrust * (dot(x) * cos(theta) + dot(y) * sin(theta)) + turn * dot(theta),
        velocity_constraints: [dot(x) * sin(theta) - dot(y) * cos(theta)],
    }
}

lagrangian! {
    /// A spring with a moving anchor and a drag: explicit time and forces without declared inputs.
    pub struct Anchor {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0, c = 0.1],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * (x - sin(t)).powi(2),
        forces: [-c * dot(x)],
    }
}

fn main() {
    let s = DrivenBob::new();
    let x0 = DrivenBob::state(nalgebra::Vector2::new(0.0, -1.0), nalgebra::Vector2::zeros());
    let _ = s.rhs(0.0, &x0, &nalgebra::Vector1::new(0.1));
    let k = Skate::new();
    let _ = k.constrained_dynamics(0.0, &nalgebra::Vector3::zeros(), &nalgebra::Vector3::zeros(), &nalgebra::Vector2::zeros());
    let a = Anchor::new();
    let _ = a.linearize(0.0, &nalgebra::Vector2::zeros(), &nalgebra::Vector1::zeros());
    let _ = a.hamiltonian(0.0, &nalgebra::Vector1::zeros(), &nalgebra::Vector1::zeros());
    let _ = (t, u, qdd, lambda, mass, tau, SVector);
    let _: Result<()> = Ok(());
}
