//! The partial derivatives `robot!` generates with `derivatives: true`, against oracles that share no code with them:
//! Pinocchio 4.1's `computeRNEADerivatives` and `computeABADerivatives` at the recorded states of
//! `tests/data/pinocchio/<robot>_derivatives.json` (written by `scripts/pinocchio-derivatives.py`; no Python here),
//! and central differences of the generated inverse and forward dynamics themselves.
//!
//! Pinocchio's RNEA and ABA leave out the joints' viscous damping d ∘ q̇, which `robot!` includes (it is in the file):
//! ∂τ/∂q̇ gains diag(d), and the forward dynamics is compared at τ + d ∘ q̇, where both give the same q̈.

use lagrange::linearize::Linearize;
use lagrange::prelude::*;
use nalgebra::{DMatrix, SMatrix, SVector};
use serde_json::Value;

use crate::models::{Kinova, PandaWithDerivatives as Panda, TestArm, Ur5};

/// The bound of the issue: 1e-10 relative to the largest entry of the two.
const TOL: f64 = 1e-10;

fn matrix(value: &Value, n: usize) -> DMatrix<f64> {
    let rows = value.as_array().expect("a matrix is a list of rows");
    DMatrix::from_fn(n, n, |i, j| rows[i][j].as_f64().expect("a number"))
}

fn vector<const N: usize>(value: &Value) -> SVector<f64, N> {
    let entries = value.as_array().expect("a vector is a list");
    SVector::from_fn(|i, _| entries[i].as_f64().expect("a number"))
}

fn dm<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> DMatrix<f64> {
    DMatrix::from_column_slice(R, C, m.as_slice())
}

/// `|a − b|∞ / max(|a|∞, |b|∞, 1)`: relative to the entries' scale, absolute below one.
fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(1.0)
}

fn check<const N: usize, const NX: usize, R>(robot: &R, name: &str, damping: [f64; N])
where
    R: Lagrangian<N, Scalar = f64> + Linearize<N, NX, N, Scalar = f64> + PhaseState<N, NX>,
{
    let path = format!("{}/tests/data/pinocchio/{name}_derivatives.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let data: Value = serde_json::from_str(&text).expect("the recorded JSON parses");
    let states = data["states"].as_array().expect("states");
    assert!(states.len() >= 5, "{name}: too few recorded states");
    let d = SVector::<f64, N>::from(damping);
    for (k, state) in states.iter().enumerate() {
        let (q, v, a, tau) =
            (vector::<N>(&state["q"]), vector::<N>(&state["v"]), vector::<N>(&state["a"]), vector::<N>(&state["tau"]));
        let zero = SVector::<f64, N>::zeros();
        // Inverse dynamics: ∂τ/∂q, ∂τ/∂q̇ (+ diag(d)) and M.
        let j = robot.residual_jacobians(0.0, &q, &v, &a, &zero);
        let dtau_dv =
            matrix(&state["dtau_dv"], N) + DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&damping));
        for (what, ours, theirs) in [
            ("dtau/dq", dm(&j.position), matrix(&state["dtau_dq"], N)),
            ("dtau/dv", dm(&j.velocity), dtau_dv),
            ("M", dm(&j.mass), matrix(&state["M"], N)),
        ] {
            let e = rel(&ours, &theirs);
            assert!(e <= TOL, "{name}, state {k}: {what} differs from Pinocchio's by {e:e}");
        }
        assert_eq!(dm(&j.input), -DMatrix::<f64>::identity(N, N), "{name}: ∂r/∂u = −B = −I");
        // The residual's recursive Newton-Euler pass agrees with M q̈ + b, built from the composite inertias.
        let id = robot.inverse_dynamics(&q, &v, &a);
        let r = robot.residual(0.0, &q, &v, &a, &id);
        assert!(r.amax() <= TOL * id.amax().max(1.0), "{name}, state {k}: residual {r}");
        // Forward dynamics: ∂q̈/∂q, ∂q̈/∂q̇ (− M⁻¹ diag(d)) and M⁻¹, at τ + d ∘ q̇.
        let x = R::phase_state(q, v);
        let lin = robot.linearize(0.0, &x, &(tau + d.component_mul(&v))).expect("the recorded states are regular");
        let block = |m: &SMatrix<f64, NX, NX>, col: usize| DMatrix::from_fn(N, N, |i, j| m[(N + i, col + j)]);
        let minv = matrix(&state["Minv"], N);
        let dqdd_dv = matrix(&state["dqdd_dv"], N)
            - &minv * DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(&damping));
        let input = DMatrix::from_fn(N, N, |i, j| lin.b[(N + i, j)]);
        for (what, ours, theirs) in [
            ("dqdd/dq", block(&lin.a, 0), matrix(&state["dqdd_dq"], N)),
            ("dqdd/dv", block(&lin.a, N), dqdd_dv),
            ("Minv", input, minv),
        ] {
            let e = rel(&ours, &theirs);
            assert!(e <= TOL, "{name}, state {k}: {what} differs from Pinocchio's by {e:e}");
        }
    }
}

/// The phase-space state of a robot, for the generic check.
trait PhaseState<const N: usize, const NX: usize> {
    fn phase_state(q: SVector<f64, N>, v: SVector<f64, N>) -> SVector<f64, NX>;
}

macro_rules! phase_state {
    ($robot:ident, $n:literal) => {
        impl PhaseState<$n, { 2 * $n }> for $robot {
            fn phase_state(q: SVector<f64, $n>, v: SVector<f64, $n>) -> SVector<f64, { 2 * $n }> {
                $robot::state(q, v)
            }
        }
    };
}
phase_state!(Panda, 7);
phase_state!(Ur5, 6);
phase_state!(Kinova, 6);

#[test]
fn panda_matches_pinocchio() {
    check::<7, 14, _>(&Panda::new(), "panda", Panda::DAMPING);
}

#[test]
fn ur5_matches_pinocchio() {
    check::<6, 12, _>(&Ur5::new(), "ur5", Ur5::DAMPING);
}

#[test]
fn kinova_matches_pinocchio() {
    check::<6, 12, _>(&Kinova::new(), "kinova", Kinova::DAMPING);
}

/// Central differences of the generated inverse dynamics (with step h, error O(h²) ≈ 1e-8 relative) bound the
/// generated ∂τ/∂q and ∂τ/∂q̇ at states away from Pinocchio's, with damping and arbitrary accelerations.
#[test]
fn inverse_dynamics_derivatives_match_central_differences() {
    let robot = Panda::new();
    let h = 1e-6;
    for seed in 0..5u32 {
        let f = |k: u32| ((seed * 7 + k) as f64 * 0.618_033_988_75).fract() * 2.0 - 1.0;
        let q = SVector::<f64, 7>::from_fn(|i, _| f(i as u32));
        let v = SVector::<f64, 7>::from_fn(|i, _| 2.0 * f(10 + i as u32));
        let a = SVector::<f64, 7>::from_fn(|i, _| 3.0 * f(20 + i as u32));
        let j = robot.residual_jacobians(0.0, &q, &v, &a, &SVector::zeros());
        for c in 0..7 {
            let e = SVector::<f64, 7>::from_fn(|i, _| if i == c { h } else { 0.0 });
            let dq = (robot.inverse_dynamics(&(q + e), &v, &a) - robot.inverse_dynamics(&(q - e), &v, &a)) / (2.0 * h);
            let dv = (robot.inverse_dynamics(&q, &(v + e), &a) - robot.inverse_dynamics(&q, &(v - e), &a)) / (2.0 * h);
            let scale = j.position.amax().max(j.velocity.amax()).max(1.0);
            assert!((dq - j.position.column(c)).amax() <= 1e-7 * scale, "∂τ/∂q column {c}, seed {seed}");
            assert!((dv - j.velocity.column(c)).amax() <= 1e-7 * scale, "∂τ/∂q̇ column {c}, seed {seed}");
        }
    }
}

/// A robot declared without `derivatives` does not implement `Linearize`; one with it agrees with it on everything
/// else, since the opt-in only adds functions.
#[test]
fn the_opt_in_adds_functions_only() {
    use crate::models::Panda as Plain;
    let (plain, full) = (Plain::new(), Panda::new());
    let q = SVector::<f64, 7>::from_fn(|i, _| 0.1 * i as f64);
    assert_eq!(plain.mass_matrix(&q), full.mass_matrix(&q));
    assert_eq!(plain.gravity(&q), full.gravity(&q));
    assert!(Plain::OPERATION_COUNTS.len() < Panda::OPERATION_COUNTS.len());
}

use crate::dual;

/// Dual numbers through the generic scalar differentiate the generated M q̈ + b (the composite-rigid-body mass
/// matrix and the bias, a different program from the recursive pass the derivatives come from) exactly, one
/// direction at a time: the ε-part of τ seeded along a coordinate or a velocity is that column of ∂τ/∂q or ∂τ/∂q̇.
#[test]
fn inverse_dynamics_derivatives_match_dual_numbers() {
    use dual::Dual;
    let (robot, dual_robot) = (Panda::new(), Panda::<Dual> { __scalar: core::marker::PhantomData });
    let q = SVector::<f64, 7>::from_fn(|i, _| 0.3 - 0.2 * i as f64);
    let v = SVector::<f64, 7>::from_fn(|i, _| 0.5 * (i as f64).sin());
    let a = SVector::<f64, 7>::from_fn(|i, _| 1.0 - 0.25 * i as f64);
    let j = robot.residual_jacobians(0.0, &q, &v, &a, &SVector::zeros());
    let constant = |x: &SVector<f64, 7>| x.map(Dual::constant);
    for c in 0..7 {
        let seeded =
            |x: &SVector<f64, 7>| SVector::<Dual, 7>::from_fn(|i, _| Dual::new(x[i], if i == c { 1.0 } else { 0.0 }));
        let by_q = dual_robot.inverse_dynamics(&seeded(&q), &constant(&v), &constant(&a)).map(|d| d.eps);
        let by_v = dual_robot.inverse_dynamics(&constant(&q), &seeded(&v), &constant(&a)).map(|d| d.eps);
        let scale = j.position.amax().max(1.0);
        assert!(
            (by_q - j.position.column(c)).amax() <= 1e-12 * scale,
            "∂τ/∂q column {c}: {by_q} against {}",
            j.position.column(c)
        );
        assert!((by_v - j.velocity.column(c)).amax() <= 1e-12 * scale, "∂τ/∂q̇ column {c}");
    }
}

robot! {
    /// Solo-12 on a fixed base: four legs from one body, a branched tree of twelve joints.
    pub struct FixedSolo { urdf: "robots/solo12/solo12.urdf", derivatives: true }
}

/// The states of [`check_by_differences`]: coordinates, velocities, accelerations and torques from a seeded
/// sequence, the coordinates within a turn.
fn states<const N: usize>(count: u32) -> Vec<[SVector<f64, N>; 4]> {
    (0..count)
        .map(|seed| {
            let f = |k: usize| ((seed as usize * 4 * N + k) as f64 * 0.618_033_988_75).fract() * 2.0 - 1.0;
            [0, 1, 2, 3].map(|j| SVector::<f64, N>::from_fn(|i, _| (1.0 + j as f64) * f(j * N + i)))
        })
        .collect()
}

/// ∂τ/∂q, ∂τ/∂q̇ of `residual_jacobians` and ∂q̈/∂q, ∂q̈/∂q̇, ∂q̈/∂τ of `forward_dynamics_derivatives` against
/// central differences of the generated inverse and forward dynamics (M q̈ + b through the composite inertias, a
/// different program from the recursion the derivatives come from) and against dual numbers through them.
fn check_by_differences<const N: usize, const NX: usize, R, D>(robot: &R, dual_robot: &D, name: &str)
where
    R: Lagrangian<N, Scalar = f64> + Linearize<N, NX, N, Scalar = f64>,
    D: Lagrangian<N, Scalar = dual::Dual>,
{
    use dual::Dual;
    let h = 1e-6;
    let fd = |q: &SVector<f64, N>, v: &SVector<f64, N>, tau: &SVector<f64, N>| {
        robot.forward_dynamics(q, v, tau).expect("a regular state")
    };
    let constant = |x: &SVector<f64, N>| x.map(Dual::constant);
    for (k, [q, v, a, tau]) in states::<N>(4).iter().enumerate() {
        let j = robot.residual_jacobians(0.0, q, v, a, &SVector::zeros());
        let d = robot.forward_dynamics_derivatives(0.0, q, v, tau).expect("a regular state");
        let qdd = fd(q, v, tau);
        assert!((d.qdd - qdd).amax() <= 1e-12 * qdd.amax().max(1.0), "{name}, state {k}: q̈ {} against {qdd}", d.qdd);
        let inverse_scale = j.position.amax().max(j.velocity.amax()).max(1.0);
        let forward_scale = d.position.amax().max(d.velocity.amax()).max(d.input.amax()).max(1.0);
        for c in 0..N {
            let e = SVector::<f64, N>::from_fn(|i, _| if i == c { h } else { 0.0 });
            let id = |q: &SVector<f64, N>, v: &SVector<f64, N>| robot.inverse_dynamics(q, v, a);
            let by_q = (id(&(q + e), v) - id(&(q - e), v)) / (2.0 * h);
            let by_v = (id(q, &(v + e)) - id(q, &(v - e))) / (2.0 * h);
            assert!((by_q - j.position.column(c)).amax() <= 1e-7 * inverse_scale, "{name} {k}: ∂τ/∂q column {c}");
            assert!((by_v - j.velocity.column(c)).amax() <= 1e-7 * inverse_scale, "{name} {k}: ∂τ/∂q̇ column {c}");
            let by_q = (fd(&(q + e), v, tau) - fd(&(q - e), v, tau)) / (2.0 * h);
            let by_v = (fd(q, &(v + e), tau) - fd(q, &(v - e), tau)) / (2.0 * h);
            let by_tau = (fd(q, v, &(tau + e)) - fd(q, v, &(tau - e))) / (2.0 * h);
            for (what, difference, ours) in [
                ("∂q̈/∂q", by_q, d.position.column(c)),
                ("∂q̈/∂q̇", by_v, d.velocity.column(c)),
                ("∂q̈/∂τ", by_tau, d.input.column(c)),
            ] {
                assert!(
                    (difference - ours).amax() <= 1e-7 * forward_scale,
                    "{name} {k}: {what} column {c}: {ours} against {difference}"
                );
            }
            // Dual numbers: exact directional derivatives of the same generated functions.
            let seeded = |x: &SVector<f64, N>| {
                SVector::<Dual, N>::from_fn(|i, _| Dual::new(x[i], if i == c { 1.0 } else { 0.0 }))
            };
            let by_q = dual_robot.inverse_dynamics(&seeded(q), &constant(v), &constant(a)).map(|x| x.eps);
            let by_v = dual_robot.inverse_dynamics(&constant(q), &seeded(v), &constant(a)).map(|x| x.eps);
            assert!((by_q - j.position.column(c)).amax() <= 1e-10 * inverse_scale, "{name} {k}: dual ∂τ/∂q {c}");
            assert!((by_v - j.velocity.column(c)).amax() <= 1e-10 * inverse_scale, "{name} {k}: dual ∂τ/∂q̇ {c}");
            let forward = |q: SVector<Dual, N>, v: SVector<Dual, N>| {
                dual_robot.forward_dynamics(&q, &v, &constant(tau)).expect("regular").map(|x| x.eps)
            };
            let by_q = forward(seeded(q), constant(v));
            let by_v = forward(constant(q), seeded(v));
            assert!((by_q - d.position.column(c)).amax() <= 1e-10 * forward_scale, "{name} {k}: dual ∂q̈/∂q {c}");
            assert!((by_v - d.velocity.column(c)).amax() <= 1e-10 * forward_scale, "{name} {k}: dual ∂q̈/∂q̇ {c}");
        }
    }
}

#[test]
fn a_prismatic_joint_and_a_fixed_tool_differentiate() {
    check_by_differences(&TestArm::new(), &TestArm::<dual::Dual> { __scalar: core::marker::PhantomData }, "test arm");
}

#[test]
fn a_branched_tree_differentiates() {
    check_by_differences(&FixedSolo::new(), &FixedSolo::<dual::Dual> { __scalar: core::marker::PhantomData }, "solo");
}

#[test]
fn the_chains_differentiate_against_their_own_dynamics() {
    let pd = |_: ()| core::marker::PhantomData;
    check_by_differences(&Panda::new(), &Panda::<dual::Dual> { __scalar: pd(()) }, "panda");
    check_by_differences(&Ur5::new(), &Ur5::<dual::Dual> { __scalar: pd(()) }, "ur5");
    check_by_differences(&Kinova::new(), &Kinova::<dual::Dual> { __scalar: pd(()) }, "kinova");
}

/// `forward_dynamics_derivatives` computes q̈ with the forward dynamics' own solve and tests, so a state the
/// forward dynamics refuses gives the same error, and `linearize` passes it on.
#[test]
fn the_forward_derivatives_fail_as_the_forward_dynamics() {
    let robot = Panda::new();
    let [q, v, _, tau] = states::<7>(1)[0];
    for (which, at) in [(0, 3), (1, 0), (2, 6)] {
        let (mut q, mut v, mut tau) = (q, v, tau);
        [&mut q, &mut v, &mut tau][which][at] = f64::NAN;
        let expected = robot.forward_dynamics(&q, &v, &tau).expect_err("a NaN is refused");
        let got = robot.forward_dynamics_derivatives(0.0, &q, &v, &tau).expect_err("a NaN is refused");
        // The errors carry the NaN, which compares unequal to itself: compare what they print.
        let expected = format!("{expected:?}");
        assert_eq!(format!("{got:?}"), expected, "argument {which}, entry {at}");
        let by_linearize = robot.linearize(0.0, &Panda::state(q, v), &tau).expect_err("a NaN is refused");
        assert_eq!(format!("{by_linearize:?}"), expected, "linearize, argument {which}, entry {at}");
    }
}
