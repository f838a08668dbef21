//! The systems of the MuJoCo throughput comparison (issue 28) are the same systems on both sides: the mass matrix
//! and the unforced joint accelerations that `scripts/mujoco-throughput.py` recorded with MuJoCo into
//! `tests/data/mujoco/*.json` against `robot!`'s Panda (from the same URDF) and the `lagrangian!` double pendulum.
//!
//! MuJoCo's side has damping and armature zeroed; the Panda's URDF damping, which `robot!` keeps, is cancelled
//! here by the torque τ = d q̇. MuJoCo's double pendulum gives its point masses an inertia of 1e-9 kg m² about
//! the hinge axes, which is added to lagrange's M exactly (both hinges turn the lower mass, only the first the
//! upper one).

use std::path::Path;

use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector};
use serde_json::Value;

use crate::systems::{DoublePendulum, Panda};

/// One recorded state: q, v, MuJoCo's M and q̈ under zero force.
struct Recorded<const N: usize> {
    q: SVector<f64, N>,
    v: SVector<f64, N>,
    m: SMatrix<f64, N, N>,
    qacc: SVector<f64, N>,
}

fn numbers(value: &Value, what: &str) -> Vec<f64> {
    let array = value.as_array().unwrap_or_else(|| panic!("`{what}` is not an array"));
    array.iter().map(|x| x.as_f64().unwrap_or_else(|| panic!("`{what}` holds a non-number"))).collect()
}

fn load<const N: usize>(model: &str) -> (Value, Vec<Recorded<N>>) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/mujoco/{model}.json"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let document: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(document["nv"].as_u64(), Some(N as u64), "{model}: degrees of freedom");
    let states = document["states"].as_array().expect("`states`").iter().map(|state| {
        let rows: Vec<Vec<f64>> = state["M"].as_array().expect("`M`").iter().map(|row| numbers(row, "M")).collect();
        Recorded {
            q: SVector::from_column_slice(&numbers(&state["q"], "q")),
            v: SVector::from_column_slice(&numbers(&state["v"], "v")),
            m: SMatrix::from_fn(|i, j| rows[i][j]),
            qacc: SVector::from_column_slice(&numbers(&state["qacc"], "qacc")),
        }
    });
    let states: Vec<_> = states.collect();
    assert!(states.len() >= 3, "{model}: too few states");
    (document, states)
}

/// `|a − b|∞ / |b|∞`.
fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax()
}

#[test]
fn the_pandas_mass_matrix_and_accelerations_are_mujocos() {
    let (document, states) = load::<7>("panda");
    assert_eq!(document["source"].as_str(), Some("robots/panda/panda.urdf"));
    assert_eq!(numbers(&document["gravity"], "gravity"), [0.0, 0.0, -9.81]);
    let panda = Panda::new();
    let damping = SVector::<f64, 7>::from(Panda::DAMPING);
    assert!(damping.iter().all(|&d| d > 0.0), "the URDF's damping, which the τ below cancels");
    for state in &states {
        let m = panda.mass_matrix(&state.q);
        let e = rel(&m, &state.m);
        assert!(e < 1e-12, "M differs from MuJoCo's by {e:e} at q = {}", state.q);
        // q̈ relative to its size and M's conditioning, as the Pinocchio comparison scales ABA's.
        let qdd = panda.forward_dynamics(&state.q, &state.v, &damping.component_mul(&state.v)).unwrap();
        let eigen = m.symmetric_eigenvalues();
        let e = rel(&qdd, &state.qacc) / (eigen.max() / eigen.min());
        assert!(e < 1e-13, "q̈ differs from MuJoCo's by {e:e} (over cond M) at q = {}", state.q);
    }
}

#[test]
fn the_double_pendulums_mass_matrix_and_accelerations_are_mujocos() {
    let (_, states) = load::<2>("double_pendulum");
    let system = DoublePendulum::new();
    let inertia = 1e-9 * SMatrix::<f64, 2, 2>::new(2.0, 1.0, 1.0, 1.0);
    for state in &states {
        let m = system.mass_matrix(&state.q) + inertia;
        let e = rel(&m, &state.m);
        assert!(e < 1e-14, "M differs from MuJoCo's by {e:e} at q = {}", state.q);
        // MuJoCo's q̈ solves (M + I) q̈ = −b, with b = C q̇ + g from the inverse dynamics at q̈ = 0.
        let bias = system.inverse_dynamics(&state.q, &state.v, &SVector::zeros());
        let qdd = m.cholesky().expect("M + I is positive definite").solve(&(-bias));
        let e = rel(&qdd, &state.qacc);
        assert!(e < 1e-12, "q̈ differs from MuJoCo's by {e:e} at q = {}", state.q);
    }
}

#[test]
fn the_throughput_figures_are_recorded_with_their_conditions() {
    for model in ["panda", "double_pendulum"] {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/mujoco/{model}.json"));
        let document: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let throughput = &document["throughput"];
        assert_eq!(throughput["steps"].as_u64(), Some(1000));
        assert_eq!(throughput["timestep"].as_f64(), Some(0.002));
        let episodes = throughput["episodes"].as_u64().unwrap() as usize;
        assert_eq!(throughput["initial_q"].as_array().map(Vec::len), Some(episodes));
        assert!(document["mujoco_version"].as_str().is_some_and(|v| !v.is_empty()));
        for integrator in ["euler", "rk4"] {
            let figures = throughput["figures"][integrator].as_object().expect("figures");
            assert_eq!(figures.len(), 7, "{model} {integrator}");
            assert!(figures.values().all(|f| f.as_f64().is_some_and(|us| us > 0.0 && us < 1e3)));
        }
    }
}
