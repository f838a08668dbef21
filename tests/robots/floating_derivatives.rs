//! The derivatives `robot!` generates for a floating base (`base: floating, derivatives: true`, issues 23 and 24):
//! `MultibodyDerivatives` of Solo-12 and ANYmal B against Pinocchio 4.1's `computeRNEADerivatives`,
//! `computeABADerivatives` and `computeCoriolisMatrix`, recorded by `scripts/pinocchio-derivatives.py` into
//! `tests/data/pinocchio/{solo12,anymal}_derivatives.json` (1e-10 relative), and against oracles that share no code
//! with the recursion: central differences of the generated RNEA and forward dynamics along the generated
//! `ConfigurationSpace::integrate` and along v, C v against the generated `coriolis_vector`, Ṁ − 2C skew with Ṁ
//! differenced along the motion, and `analytic_tangent_jacobians` against the numeric `tangent_jacobians`.
//!
//! Pinocchio orders the joints by the names of their child links, lagrange by the file; the comparison maps the two
//! by the joints' names, as `floating.rs` does.

use lagrange::multibody::{Multibody, MultibodyDerivatives, analytic_tangent_jacobians, tangent_jacobians};
use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector};
use serde_json::Value;

robot! {
    /// Solo-12 on a floating base, with the derivatives.
    pub struct Solo12Derivatives {
        urdf: "robots/solo12/solo12.urdf",
        base: floating,
        derivatives: true,
    }
}

robot! {
    /// ANYmal B on a floating base, with the derivatives and without the file's joint damping (Pinocchio's
    /// algorithms leave it out).
    pub struct AnymalDerivatives {
        urdf: "robots/anymal/anymal.urdf",
        base: floating,
        damping: false,
        derivatives: true,
    }
}

use crate::floating::{Data as Recorded, numbers, vector};

/// A square matrix recorded by rows in Pinocchio's order, in lagrange's.
fn matrix<const N: usize>(v: &Value, order: &[usize]) -> SMatrix<f64, N, N> {
    let rows: Vec<Vec<f64>> = v.as_array().expect("rows").iter().map(numbers).collect();
    SMatrix::from_fn(|i, j| rows[order[i]][order[j]])
}

/// `|a − b|∞ / max(|a|∞, |b|∞, 1)`: relative to the quantity's size, absolute below 1.
fn rel<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / a.amax().max(b.amax()).max(1.0)
}

/// The joints of a robot in lagrange's order: its velocities' names after the base's six.
fn joints<R: Multibody<NQ, NV>, const NQ: usize, const NV: usize>() -> Vec<&'static str> {
    R::VELOCITIES[6..].to_vec()
}

fn against_pinocchio<R, const NQ: usize, const NV: usize>(robot: &R, name: &str)
where
    R: MultibodyDerivatives<NQ, NV, Scalar = f64>,
{
    let recorded = Recorded::load_file(&format!("{name}_derivatives"), &joints::<R, NQ, NV>());
    let (cq, cv) = (&recorded.configuration, &recorded.velocity);
    let tol = 1e-10;
    let mut worst = 0.0_f64;
    for (s, state) in recorded.states().iter().enumerate() {
        let q: SVector<f64, NQ> = vector(&state["q"], cq);
        let v: SVector<f64, NV> = vector(&state["v"], cv);
        let a: SVector<f64, NV> = vector(&state["a"], cv);
        let tau: SVector<f64, NV> = vector(&state["tau"], cv);
        let mut check = |what: &str, e: f64| {
            assert!(e <= tol, "{name} state {s}: {what} differs from Pinocchio's by {e:e} (relative)");
            worst = worst.max(e);
        };
        let id = robot.inverse_dynamics_derivatives(&q, &v, &a);
        check("rnea", rel(&id.tau, &vector(&state["rnea"], cv)));
        check("dtau_dq", rel(&id.position, &matrix(&state["dtau_dq"], cv)));
        check("dtau_dv", rel(&id.velocity, &matrix(&state["dtau_dv"], cv)));
        check("M", rel(&id.mass, &matrix(&state["M"], cv)));
        let fd = robot.forward_dynamics_derivatives(&q, &v, &tau).expect("the forward dynamics' derivatives");
        check("aba", rel(&fd.qdd, &vector(&state["qdd"], cv)));
        check("dqdd_dq", rel(&fd.position, &matrix(&state["dqdd_dq"], cv)));
        check("dqdd_dv", rel(&fd.velocity, &matrix(&state["dqdd_dv"], cv)));
        check("Minv", rel(&fd.input, &matrix(&state["Minv"], cv)));
        check("C", rel(&robot.coriolis_matrix(&q, &v), &matrix(&state["C"], cv)));
    }
    eprintln!("{name}: the derivatives and C agree with Pinocchio's to {worst:.1e} relative");
}

#[test]
fn solo12_derivatives_match_pinocchio() {
    against_pinocchio(&Solo12Derivatives::new(), "solo12");
}

#[test]
fn anymal_derivatives_match_pinocchio() {
    against_pinocchio(&AnymalDerivatives::new(), "anymal");
}

/// A seeded state: the recorded configuration and velocity of state `s`, accelerations and torques from them.
fn state<R, const NQ: usize, const NV: usize>(name: &str, s: usize) -> [SVector<f64, NV>; 3]
where
    R: Multibody<NQ, NV>,
{
    let recorded = Recorded::load_file(&format!("{name}_derivatives"), &joints::<R, NQ, NV>());
    let state = &recorded.states()[s];
    let cv = &recorded.velocity;
    [vector(&state["v"], cv), vector(&state["a"], cv), vector(&state["tau"], cv)]
}

fn configuration<R, const NQ: usize, const NV: usize>(name: &str, s: usize) -> SVector<f64, NQ>
where
    R: Multibody<NQ, NV>,
{
    let recorded = Recorded::load_file(&format!("{name}_derivatives"), &joints::<R, NQ, NV>());
    vector(&recorded.states()[s]["q"], &recorded.configuration)
}

/// Central differences of the generated RNEA and forward dynamics along q ⊕ h eₖ (the generated `integrate`) and
/// along v, against the recursion's derivatives; C v against `coriolis_vector`; Ṁ − 2C skew, Ṁ differenced along
/// q ⊕ h v.
fn against_differences<R, const NQ: usize, const NV: usize>(robot: &R, name: &str)
where
    R: MultibodyDerivatives<NQ, NV, Scalar = f64>,
{
    let h = 1e-5;
    let tol = 1e-7;
    let unit = |k: usize| SVector::<f64, NV>::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
    for s in 0..3 {
        let q = configuration::<R, NQ, NV>(name, s);
        let [v, a, tau] = state::<R, NQ, NV>(name, s);
        let id = robot.inverse_dynamics_derivatives(&q, &v, &a);
        let fd = robot.forward_dynamics_derivatives(&q, &v, &tau).expect("derivatives");
        let fdyn = |q: &SVector<f64, NQ>, v: &SVector<f64, NV>| robot.forward_dynamics(q, v, &tau).expect("FD");
        let (mut dtau_dq, mut dtau_dv) = (SMatrix::<f64, NV, NV>::zeros(), SMatrix::<f64, NV, NV>::zeros());
        let (mut dqdd_dq, mut dqdd_dv) = (SMatrix::<f64, NV, NV>::zeros(), SMatrix::<f64, NV, NV>::zeros());
        for k in 0..NV {
            let (plus, minus) = (robot.integrate(&q, &(unit(k) * h)), robot.integrate(&q, &(unit(k) * -h)));
            let column = (robot.inverse_dynamics(&plus, &v, &a) - robot.inverse_dynamics(&minus, &v, &a)) / (2.0 * h);
            dtau_dq.set_column(k, &column);
            dqdd_dq.set_column(k, &((fdyn(&plus, &v) - fdyn(&minus, &v)) / (2.0 * h)));
            let (vp, vm) = (v + unit(k) * h, v - unit(k) * h);
            let column = (robot.inverse_dynamics(&q, &vp, &a) - robot.inverse_dynamics(&q, &vm, &a)) / (2.0 * h);
            dtau_dv.set_column(k, &column);
            dqdd_dv.set_column(k, &((fdyn(&q, &vp) - fdyn(&q, &vm)) / (2.0 * h)));
        }
        let check = |what: &str, e: f64| assert!(e <= tol, "{name} state {s}: {what} off by {e:e} (relative)");
        check("dtau/dq", rel(&id.position, &dtau_dq));
        check("dtau/dv", rel(&id.velocity, &dtau_dv));
        check("dqdd/dq", rel(&fd.position, &dqdd_dq));
        check("dqdd/dv", rel(&fd.velocity, &dqdd_dv));
        check("qdd", rel(&fd.qdd, &robot.forward_dynamics(&q, &v, &tau).expect("FD")));
        check("tau", rel(&id.tau, &robot.inverse_dynamics(&q, &v, &a)));
        let m = robot.mass_matrix(&q);
        check("Minv", rel(&(fd.input * m), &SMatrix::<f64, NV, NV>::identity()));
        let c = robot.coriolis_matrix(&q, &v);
        let cv = robot.coriolis_vector(&q, &v);
        assert!(rel(&(c * v), &cv) <= 1e-12, "{name} state {s}: C v is not coriolis_vector");
        let (ahead, behind) = (robot.integrate(&q, &(v * h)), robot.integrate(&q, &(v * -h)));
        let m_dot = (robot.mass_matrix(&ahead) - robot.mass_matrix(&behind)) / (2.0 * h);
        let n = m_dot - c * 2.0;
        let skew = (n + n.transpose()).amax() / m_dot.amax().max(c.amax()).max(1.0);
        assert!(skew <= tol, "{name} state {s}: M-dot - 2C is not skew ({skew:e})");
    }
}

#[test]
fn solo12_derivatives_match_differences() {
    against_differences(&Solo12Derivatives::new(), "solo12");
}

#[test]
fn anymal_derivatives_match_differences() {
    against_differences(&AnymalDerivatives::new(), "anymal");
}

/// The linearisation from the generated derivatives equals the one by central differences, chart and all.
#[test]
fn analytic_tangent_jacobians_match_the_numeric_ones() {
    let robot = Solo12Derivatives::new();
    for s in 0..2 {
        let q = configuration::<Solo12Derivatives, 19, 18>("solo12", s);
        let [v, _, tau] = state::<Solo12Derivatives, 19, 18>("solo12", s);
        let exact = analytic_tangent_jacobians(&robot, &q, &v, &tau).expect("analytic");
        let numeric = tangent_jacobians(&robot, &q, &v, &tau).expect("numeric");
        let pairs = [
            ("rate_position", exact.rate_position, numeric.rate_position),
            ("rate_velocity", exact.rate_velocity, numeric.rate_velocity),
            ("acceleration_position", exact.acceleration_position, numeric.acceleration_position),
            ("acceleration_velocity", exact.acceleration_velocity, numeric.acceleration_velocity),
            ("acceleration_force", exact.acceleration_force, numeric.acceleration_force),
        ];
        // The numeric side's steps are 1e-6, so its rounding error is about ε |v̇| / 1e-6: 1e-6 relative here.
        for (what, a, b) in pairs {
            let e = rel(&a, &b);
            eprintln!("state {s}: {what} within {e:.1e} of the numeric one");
            assert!(e <= 5e-6, "state {s}: {what} differs from the numeric one by {e:e}");
        }
    }
}

/// At a point where the forward dynamics fails, its derivatives fail with the same error; nothing panics.
#[test]
fn derivatives_fail_as_the_forward_dynamics() {
    let robot = Solo12Derivatives::new();
    let q = configuration::<Solo12Derivatives, 19, 18>("solo12", 0);
    let [v, _, tau] = state::<Solo12Derivatives, 19, 18>("solo12", 0);
    let mut nan = v;
    nan[4] = f64::NAN;
    let mut zero_quaternion = q;
    for k in 3..7 {
        zero_quaternion[k] = 0.0;
    }
    let mut infinite = tau;
    infinite[9] = f64::INFINITY;
    for (q, v, tau) in [(q, nan, tau), (zero_quaternion, v, tau), (q, v, infinite)] {
        let expected = robot.forward_dynamics(&q, &v, &tau).expect_err("the forward dynamics fails");
        let got = robot.forward_dynamics_derivatives(&q, &v, &tau).expect_err("the derivatives fail");
        // NaN is not equal to itself: the errors are compared as written.
        assert_eq!(format!("{got:?}"), format!("{expected:?}"));
    }
}
