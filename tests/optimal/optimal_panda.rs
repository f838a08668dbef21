//! The Panda reaching a point with its hand against Crocoddyl 3.2.1 (`tests/data/crocoddyl/panda.json`): T = 100
//! knots, the frame `panda_hand_tcp` towards a target plus state and control regularisation, semi-implicit Euler.
//!
//! The dynamics' Jacobians are the ones `robot!` generates with `derivatives: true` (its `Linearize`), and the
//! frame's position and Jacobian are the generated `frame_placement` and `frame_jacobian`. Pinocchio's ABA, which
//! Crocoddyl uses, has no joint damping, so the robot is declared with `damping: false`. The same problem with
//! central-difference Jacobians of the forward dynamics (`FiniteDifferences`) reaches the same optimum too.

use lagrange::nalgebra::{SVector, Vector3};
use lagrange::optimal::{FiniteDifferences, PhaseSpace, Problem, SemiImplicitEuler, Solver};
use lagrange::{FirstOrderSystem, Lagrangian};
use serde_json::Value;

use crate::ocp_panda::{
    PANDA_DT, PANDA_FRAME, PANDA_HORIZON, PANDA_TARGET, PANDA_WEIGHTS, Panda, panda_costs, panda_frame, panda_guess,
    panda_problem, panda_x0,
};

fn floats(value: &Value) -> Vec<f64> {
    value.as_array().expect("an array").iter().map(|v| v.as_f64().expect("a number")).collect()
}

#[test]
fn panda_reach_matches_crocoddyl() {
    let path = format!("{}/tests/data/crocoddyl/panda.json", env!("CARGO_MANIFEST_DIR"));
    let data: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("the data")).expect("JSON");
    let definition = &data["definition"];
    let frame = panda_frame().expect("the frame");
    assert_eq!(definition["frame"].as_str(), Some(PANDA_FRAME));
    let plant = Panda::new();

    // The model first: forward dynamics and the frame's position at the recorded samples.
    for sample in data["dynamics_samples"].as_array().expect("samples") {
        let q = SVector::<f64, 7>::from_column_slice(&floats(&sample["q"]));
        let v = SVector::<f64, 7>::from_column_slice(&floats(&sample["v"]));
        let u = SVector::<f64, 7>::from_column_slice(&floats(&sample["u"]));
        let a = SVector::<f64, 7>::from_column_slice(&floats(&sample["a"]));
        let xdot = plant.rhs(0.0, &Panda::state(q, v), &u).expect("finite");
        let error = (xdot.fixed_rows::<7>(7) - a).amax() / a.amax().max(1.0);
        assert!(error < 1e-9, "q̈ off by {error:e}");
        let p = Vector3::from_column_slice(&floats(&sample["frame_translation"]));
        let (_, ours) = plant.frame_placement(frame, &q).expect("the frame");
        assert!((ours - p).amax() < 1e-12, "frame at {ours:?}, Pinocchio's {p:?}");
    }

    // The recorded definition is the shared one of examples/ocp_panda.rs.
    assert_eq!(definition["dt"].as_f64(), Some(PANDA_DT));
    assert_eq!(definition["T"].as_u64(), Some(PANDA_HORIZON as u64));
    assert_eq!(SVector::<f64, 14>::from_column_slice(&floats(&definition["x0"])), panda_x0());
    assert_eq!(Vector3::from_column_slice(&floats(&definition["target"])), Vector3::from(PANDA_TARGET));
    for (name, weight) in PANDA_WEIGHTS {
        assert_eq!(definition["weights"][name].as_f64(), Some(weight), "the weight {name}");
    }
    let horizon = PANDA_HORIZON;
    let target = Vector3::from(PANDA_TARGET);
    let problem = panda_problem().expect("the problem");
    let differenced = SemiImplicitEuler::new(PhaseSpace { model: FiniteDifferences::new(Panda::new()) }, PANDA_DT);
    let (running, terminal) = panda_costs().expect("the costs");
    let problem_differenced = Problem::new(differenced, running, terminal, panda_x0(), horizon);
    let u_guess = SVector::<f64, 7>::from_column_slice(&floats(&definition["u_guess"]));
    // The guess is Crocoddyl's: x0 everywhere, u = g(q0) everywhere (our g, checked against Pinocchio's).
    let guess = panda_guess();
    assert!((guess.us[0] - u_guess).amax() < 1e-9);
    assert!((Panda::new().gravity(&panda_x0().fixed_rows::<7>(0).into_owned()) - u_guess).amax() < 1e-9);
    let solution = Solver::fddp().solve(&problem, &guess).expect("converges");

    let result = &data["result"];
    let theirs = result["cost"].as_f64().expect("cost");
    let error = (solution.cost - theirs).abs() / theirs;
    println!(
        "Panda: J = {} (Crocoddyl {theirs}), {} iterations (Crocoddyl {}), relative {error:e}",
        solution.cost, solution.iterations, result["log_iterations"]
    );
    assert!(error < 1e-6, "J = {}, Crocoddyl's {theirs}: {error:e}", solution.cost);
    let differenced = Solver::fddp().solve(&problem_differenced, &guess).expect("converges");
    let gap = (differenced.cost - solution.cost).abs() / solution.cost;
    assert!(
        gap < 1e-6,
        "central differences reach J = {}, the generated derivatives {}",
        differenced.cost,
        solution.cost
    );
    let final_q = solution.xs[horizon].fixed_rows::<7>(0).into_owned();
    let (_, hand) = Panda::new().frame_placement(frame, &final_q).expect("the frame");
    assert!((hand - target).norm() < 1e-2, "the hand ends {:.3e} m from the target", (hand - target).norm());
}
