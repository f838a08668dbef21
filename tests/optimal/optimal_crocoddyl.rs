//! The pendubot swing-up and the force-limited cart-pole swing-up solved by our FDDP and box-FDDP against
//! Crocoddyl 3.2.1, the same problems defined identically, from the data `scripts/crocoddyl-reference.sh` records
//! (`tests/data/crocoddyl/*.json`; CI reads the JSON, no Python).
//!
//! Each model is first checked against Pinocchio's forward dynamics at the recorded samples, so that a cost
//! mismatch cannot hide a model mismatch; then the optimum: the same cost to 1e-6 relative, the same number of
//! iterations and the same controls.

use lagrange::FirstOrderSystem;
use lagrange::error::DynamicsError;
use lagrange::nalgebra::{SVector, Vector1, Vector2, Vector4};
use lagrange::optimal::{CostSum, DiscreteModel, Guess, Problem, Solver, StepJacobians};
use serde_json::Value;

use crate::ocp_problems::{
    CART_POLE_DT, CART_POLE_FORCE, CART_POLE_HORIZON, CART_POLE_WEIGHTS, CartPole, PENDUBOT_DT, PENDUBOT_HORIZON,
    PENDUBOT_X0, Pendubot, cart_pole_guess, cart_pole_problem, cart_pole_solver, cart_pole_x0, pendubot_guess,
    pendubot_problem,
};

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
    // The recorded definition is the shared one.
    let dt = data["definition"]["dt"].as_f64().expect("dt");
    let horizon = data["definition"]["T"].as_u64().expect("T") as usize;
    let x0 = SVector::<f64, 4>::from_column_slice(&floats(&data["definition"]["x0"]));
    assert_eq!((dt, horizon, x0), (PENDUBOT_DT, PENDUBOT_HORIZON, Vector4::from(PENDUBOT_X0)));
    let problem = pendubot_problem();
    let solution = Solver::fddp().solve(&problem, &pendubot_guess()).expect("converges");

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
    // The recorded definition is the shared one.
    let dt = definition["dt"].as_f64().expect("dt");
    let horizon = definition["T"].as_u64().expect("T") as usize;
    let force = definition["force"].as_f64().expect("force");
    let x0 = SVector::<f64, 4>::from_column_slice(&floats(&definition["x0"]));
    let weights = SVector::<f64, 4>::from_column_slice(&floats(&definition["x_weights"]));
    assert_eq!((dt, horizon, force, x0), (CART_POLE_DT, CART_POLE_HORIZON, CART_POLE_FORCE, cart_pole_x0()));
    assert_eq!(weights, Vector4::from(CART_POLE_WEIGHTS));
    let problem = cart_pole_problem();
    let solution = cart_pole_solver().solve(&problem, &cart_pole_guess()).expect("converges");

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

/// A discrete model that forwards only the step and its Jacobians, hiding that it is a semi-implicit Euler step,
/// so that the solver takes its dense backward pass: the oracle of the structured one.
struct Dense<M>(M);

impl<M: DiscreteModel<4, 1, Scalar = f64>> DiscreteModel<4, 1> for Dense<M> {
    type Scalar = f64;

    fn step(&self, k: usize, x: &Vector4<f64>, u: &Vector1<f64>) -> Result<Vector4<f64>, DynamicsError> {
        self.0.step(k, x, u)
    }

    fn step_jacobians(
        &self,
        k: usize,
        x: &Vector4<f64>,
        u: &Vector1<f64>,
    ) -> Result<StepJacobians<f64, 4, 1>, DynamicsError> {
        self.0.step_jacobians(k, x, u)
    }
}

/// The backward pass that multiplies by the lower rows of a semi-implicit Euler step's Jacobians alone gives the
/// dense products' solve up to rounding, which the 54 iterations of the swing-up amplify to about 10⁻¹² of the
/// cost: the same iterations, steps, costs and controls, unbounded (pendubot) and bounded (cart-pole).
#[test]
fn the_semi_implicit_backward_pass_matches_the_dense_one() {
    fn compare<M: DiscreteModel<4, 1, Scalar = f64>>(
        name: &str,
        make: impl Fn() -> Problem<M, CostSum<4, 1>, CostSum<4, 1>, 4, 1>,
        solver: &Solver,
        guess: &Guess<4, 1>,
    ) {
        let problem = make();
        assert!(problem.model.semi_implicit_step().is_some(), "{name}: a semi-implicit Euler step");
        let p = make();
        let dense = Problem {
            model: Dense(p.model),
            running: p.running,
            terminal: p.terminal,
            x0: p.x0,
            horizon: p.horizon,
            bounds: p.bounds,
        };
        assert_eq!(dense.model.semi_implicit_step(), None);
        let ours = solver.solve(&problem, guess).expect("solves");
        let theirs = solver.solve(&dense, guess).expect("solves");
        assert_eq!(ours.iterations, theirs.iterations, "{name}: iterations");
        for (a, b) in ours.log.iter().zip(&theirs.log) {
            assert!((a.cost - b.cost).abs() <= 1e-9 * b.cost.abs(), "{name}: cost {} against {}", a.cost, b.cost);
            assert_eq!(a.step, b.step, "{name}: step at iteration {}", a.iteration);
        }
        let worst = ours.us.iter().zip(&theirs.us).map(|(a, b)| (a - b).amax()).fold(0.0, f64::max);
        assert!(worst < 1e-9, "{name}: controls differ by {worst:e}");
    }
    compare("pendubot", pendubot_problem, &Solver::fddp(), &pendubot_guess());
    compare("cart-pole", cart_pole_problem, &cart_pole_solver(), &cart_pole_guess());
}
