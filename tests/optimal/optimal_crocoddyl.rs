//! The pendubot swing-up and the force-limited cart-pole swing-up solved by our FDDP and box-FDDP against
//! Crocoddyl 3.2.1, the same problems defined identically, from the data `scripts/crocoddyl-reference.sh` records
//! (`tests/data/crocoddyl/*.json`; CI reads the JSON, no Python).
//!
//! Each model is first checked against Pinocchio's forward dynamics at the recorded samples, so that a cost
//! mismatch cannot hide a model mismatch; then the optimum: the same cost to 1e-6 relative, the same number of
//! iterations and the same controls.

use lagrange::FirstOrderSystem;
use lagrange::lagrangian;
use lagrange::nalgebra::{SMatrix, SVector, Vector1, Vector2, Vector4};
use lagrange::optimal::{
    ControlResidual, Cost, CostDerivatives, CostSum, Guess, Mechanical, Problem, ResidualCost, SemiImplicitEuler,
    Solver, StateResidual,
};
use serde_json::Value;

lagrangian! {
    /// example-robot-data's double pendulum (`double_pendulum.urdf`): two links turning about the x axis, upright
    /// at q = 0, with the URDF's masses, centres of mass (their y offsets included), inertias Ixx about the centres
    /// of mass, and the second joint 0.023 m along x (irrelevant) and 0.1 m along z of the first link. No damping:
    /// Pinocchio's ABA ignores the URDF's.
    pub struct Pendubot {
        coordinates: [q1, q2],
        inputs: [u],
        parameters: [
            m1 = 0.26703, c1y = 2.1727e-06, c1z = 0.036012, i1 = 0.00040827,
            m2 = 0.33238, c2y = 1.9371e-10, c2z = 0.10088, i2 = 0.0011753,
            l1 = 0.1, g = 9.81
        ],
        let y1 = c1y * cos(q1) - c1z * sin(q1);
        let z1 = c1y * sin(q1) + c1z * cos(q1);
        let y2 = -l1 * sin(q1) + c2y * cos(q1 + q2) - c2z * sin(q1 + q2);
        let z2 = l1 * cos(q1) + c2y * sin(q1 + q2) + c2z * cos(q1 + q2);
        kinetic: m1 / 2.0 * (dot(y1).powi(2) + dot(z1).powi(2)) + i1 / 2.0 * dot(q1).powi(2)
            + m2 / 2.0 * (dot(y2).powi(2) + dot(z2).powi(2)) + i2 / 2.0 * (dot(q1) + dot(q2)).powi(2),
        potential: g * (m1 * z1 + m2 * z2),
        forces: [u, 0.0],
    }
}

lagrangian! {
    /// The cart-pole of the reference: a 1 kg cart on x, a 0.1 kg point mass 0.5 m up a pole, upright at
    /// theta = 0, the force on the cart.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let pz = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(pz).powi(2)),
        potential: mp * g * pz,
        forces: [f, 0.0],
    }
}

fn load(name: &str) -> Value {
    let path = format!("{}/tests/data/crocoddyl/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path}: {e}"))
}

fn floats(value: &Value) -> Vec<f64> {
    value.as_array().expect("an array").iter().map(|v| v.as_f64().expect("a number")).collect()
}

fn vectors<const D: usize>(value: &Value) -> Vec<SVector<f64, D>> {
    value.as_array().expect("an array").iter().map(|v| SVector::from_column_slice(&floats(v))).collect()
}

/// Checks our forward dynamics against Pinocchio's ABA at the recorded samples.
fn check_dynamics<S>(system: &S, data: &Value, tolerance: f64)
where
    S: FirstOrderSystem<4, 1, Scalar = f64>,
{
    for sample in data["dynamics_samples"].as_array().expect("samples") {
        let (q, v, u, a) = (floats(&sample["q"]), floats(&sample["v"]), floats(&sample["u"]), floats(&sample["a"]));
        let x = Vector4::new(q[0], q[1], v[0], v[1]);
        let xdot = system.rhs(0.0, &x, &Vector1::new(u[0])).expect("finite dynamics");
        let ours = Vector2::new(xdot[2], xdot[3]);
        let theirs = Vector2::new(a[0], a[1]);
        let error = (ours - theirs).amax() / theirs.amax().max(1.0);
        assert!(error < tolerance, "q̈ = {ours:?}, Pinocchio's {theirs:?} at q = {q:?}, v = {v:?}: {error:e}");
    }
}

/// Crocoddyl's `CostModelDoublePendulum` with its weighted activation: r = (sin q₁, sin q₂, 1 − cos q₁, 1 − cos q₂,
/// v₁, v₂), a = ½ Σ wᵢ rᵢ² with w = (1, 1, 1, 1, 0.1, 0.1), and its Hessian in x, diag(cos q₁, cos q₂, 0.1, 0.1),
/// which is the exact one (½ sin² q + ½ (1 − cos q)² = 1 − cos q) rather than Gauss-Newton's.
struct PendulumGoal;

impl Cost<4, 1> for PendulumGoal {
    fn value(&self, _k: usize, x: &SVector<f64, 4>, _u: &SVector<f64, 1>) -> f64 {
        let (s1, c1, s2, c2) = (x[0].sin(), x[0].cos(), x[1].sin(), x[1].cos());
        0.5 * (s1 * s1 + s2 * s2 + (1.0 - c1).powi(2) + (1.0 - c2).powi(2)) + 0.05 * (x[2] * x[2] + x[3] * x[3])
    }

    fn derivatives(&self, k: usize, x: &SVector<f64, 4>, u: &SVector<f64, 1>) -> CostDerivatives<4, 1> {
        let (s1, c1, s2, c2) = (x[0].sin(), x[0].cos(), x[1].sin(), x[1].cos());
        let mut d = CostDerivatives::zeros();
        d.value = self.value(k, x, u);
        // Rxᵀ W r, term by term as Crocoddyl forms it.
        d.lx = Vector4::new(c1 * s1 + s1 * (1.0 - c1), c2 * s2 + s2 * (1.0 - c2), 0.1 * x[2], 0.1 * x[3]);
        d.lxx = SMatrix::from_diagonal(&Vector4::new(c1, c2, 0.1, 0.1));
        d
    }
}

#[test]
fn pendubot_model_matches_pinocchio() {
    check_dynamics(&Pendubot::new(), &load("pendubot"), 1e-10);
}

#[test]
fn cart_pole_model_matches_pinocchio() {
    check_dynamics(&CartPole::new(), &load("cart_pole"), 1e-12);
}

#[test]
fn pendubot_fddp_matches_crocoddyl() {
    let data = load("pendubot");
    let result = &data["result"];
    let dt = data["definition"]["dt"].as_f64().expect("dt");
    let horizon = data["definition"]["T"].as_u64().expect("T") as usize;
    let x0 = SVector::<f64, 4>::from_column_slice(&floats(&data["definition"]["x0"]));
    // Crocoddyl multiplies a running cost by dt, hence the weights 1e-4/dt and 1e-5/dt times dt.
    let running = CostSum::new()
        .with("uReg", dt * (1e-4 / dt), ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("xGoal", dt * (1e-5 / dt), PendulumGoal);
    let terminal = CostSum::new().with("xGoal", 100.0, PendulumGoal);
    let model = SemiImplicitEuler::new(Mechanical::new(Pendubot::new()), dt);
    let problem = Problem::new(model, running, terminal, x0, horizon);
    let solution = Solver::fddp().solve(&problem, &Guess::zero(horizon)).expect("converges");

    let theirs = result["cost"].as_f64().expect("cost");
    let error = (solution.cost - theirs).abs() / theirs;
    println!(
        "pendubot: J = {} (Crocoddyl {theirs}), {} iterations (Crocoddyl {}), relative {error:e}",
        solution.cost, solution.iterations, result["log_iterations"]
    );
    assert!(error < 1e-6, "J = {}, Crocoddyl's {theirs}: {error:e}", solution.cost);
    assert_eq!(solution.iterations as u64, result["log_iterations"].as_u64().expect("iterations"));
    let us = vectors::<1>(&data["us"]);
    let worst = solution.us.iter().zip(&us).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
    println!("pendubot: controls within {worst:e} of Crocoddyl's");
    assert!(worst < 1e-8, "controls differ by {worst:e}");
}

#[test]
fn cart_pole_box_fddp_matches_crocoddyl() {
    let data = load("cart_pole");
    let result = &data["result"];
    let definition = &data["definition"];
    let dt = definition["dt"].as_f64().expect("dt");
    let horizon = definition["T"].as_u64().expect("T") as usize;
    let force = definition["force"].as_f64().expect("force");
    let x0 = SVector::<f64, 4>::from_column_slice(&floats(&definition["x0"]));
    let weights = SVector::<f64, 4>::from_column_slice(&floats(&definition["x_weights"]));
    let goal = || ResidualCost::quadratic(StateResidual { reference: Vector4::zeros() }, weights);
    let running = CostSum::new()
        .with("uReg", dt * 1e-2, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("xGoal", dt * 1e-1, goal());
    let terminal = CostSum::new().with("xGoal", 1e3, goal());
    let model = SemiImplicitEuler::new(Mechanical::new(CartPole::new()), dt);
    let problem =
        Problem::new(model, running, terminal, x0, horizon).with_bounds(Vector1::new(-force), Vector1::new(force));
    let guess = Guess::trajectory(vec![x0; horizon + 1], vec![Vector1::zeros(); horizon]);
    let solver = Solver { options: lagrange::optimal::Options::box_fddp().with_max_iterations(200) };
    let solution = solver.solve(&problem, &guess).expect("converges");

    let theirs = result["cost"].as_f64().expect("cost");
    let error = (solution.cost - theirs).abs() / theirs;
    println!(
        "cart-pole: J = {} (Crocoddyl {theirs}), {} iterations (Crocoddyl {}), relative {error:e}",
        solution.cost, solution.iterations, result["log_iterations"]
    );
    assert!(error < 1e-6, "J = {}, Crocoddyl's {theirs}: {error:e}", solution.cost);
    assert_eq!(solution.iterations as u64, result["log_iterations"].as_u64().expect("iterations"));
    assert!(solution.us.iter().all(|u| u[0].abs() <= force), "a control leaves the bounds");
    let us = vectors::<1>(&data["us"]);
    let worst = solution.us.iter().zip(&us).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
    println!("cart-pole: controls within {worst:e} of Crocoddyl's");
    assert!(worst < 1e-8, "controls differ by {worst:e}");
}
