//! The Panda reaching a point with its hand against Crocoddyl 3.2.1 (`tests/data/crocoddyl/panda.json`): T = 100
//! knots, the frame `panda_hand_tcp` towards a target plus state and control regularisation, semi-implicit Euler.
//!
//! The dynamics' Jacobians are the ones `robot!` generates with `derivatives: true` (its `Linearize`), and the
//! frame's position and Jacobian are the generated `frame_placement` and `frame_jacobian`. Pinocchio's ABA, which
//! Crocoddyl uses, has no joint damping, so the robot is declared with `damping: false`. The same problem with
//! central-difference Jacobians of the forward dynamics (`FiniteDifferences`) reaches the same optimum too.

use lagrange::nalgebra::{SVector, Vector3};
use lagrange::optimal::{
    ControlResidual, CostSum, FiniteDifferences, FrameTranslation, Guess, Mechanical, PhaseSpace, Problem,
    ResidualCost, SemiImplicitEuler, Solver, StateResidual,
};
use lagrange::{FirstOrderSystem, Lagrangian, robot};
use serde_json::Value;

robot! {
    /// The Franka Emika Panda, fingers fixed in the file, without the joints' damping as Pinocchio's ABA, with the
    /// derivatives of its dynamics.
    pub struct Panda { urdf: "robots/panda/panda.urdf", derivatives: true, damping: false }
}

fn floats(value: &Value) -> Vec<f64> {
    value.as_array().expect("an array").iter().map(|v| v.as_f64().expect("a number")).collect()
}

#[test]
fn panda_reach_matches_crocoddyl() {
    let path = format!("{}/tests/data/crocoddyl/panda.json", env!("CARGO_MANIFEST_DIR"));
    let data: Value = serde_json::from_str(&std::fs::read_to_string(&path).expect("the data")).expect("JSON");
    let definition = &data["definition"];
    let frame = Panda::<f64>::FRAMES.iter().position(|f| *f == "panda_hand_tcp").expect("the frame");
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

    let dt = definition["dt"].as_f64().expect("dt");
    let horizon = definition["T"].as_u64().expect("T") as usize;
    let x0 = SVector::<f64, 14>::from_column_slice(&floats(&definition["x0"]));
    let target = Vector3::from_column_slice(&floats(&definition["target"]));
    let weights = &definition["weights"];
    let weight = |name: &str| weights[name].as_f64().expect("a weight");
    let arm = Panda::new();
    let reach = move || {
        ResidualCost::unit(FrameTranslation {
            frame: move |q: &SVector<f64, 7>| {
                let p = arm.frame_placement(frame, q).map_or(Vector3::zeros(), |(_, p)| p);
                let j =
                    arm.frame_jacobian(frame, q).map_or_else(Default::default, |j| j.fixed_rows::<3>(0).into_owned());
                (p, j)
            },
            target,
        })
    };
    let costs = || {
        let regularise = || ResidualCost::unit(StateResidual { reference: x0 });
        let running = CostSum::new()
            .with("translation", dt * weight("translation"), reach())
            .with("xReg", dt * weight("xReg"), regularise())
            .with(
                "uReg",
                dt * weight("uReg"),
                ResidualCost::unit(ControlResidual { reference: SVector::<f64, 7>::zeros() }),
            );
        let terminal = CostSum::new().with("translation", weight("terminal_translation"), reach()).with(
            "xReg",
            weight("terminal_xReg"),
            regularise(),
        );
        (running, terminal)
    };
    let model = SemiImplicitEuler::new(Mechanical::new(plant), dt);
    let differenced = SemiImplicitEuler::new(PhaseSpace { model: FiniteDifferences::new(Panda::new()) }, dt);
    let (running, terminal) = costs();
    let problem = Problem::new(model, running, terminal, x0, horizon);
    let (running, terminal) = costs();
    let problem_differenced = Problem::new(differenced, running, terminal, x0, horizon);
    let u_guess = SVector::<f64, 7>::from_column_slice(&floats(&definition["u_guess"]));
    // The guess is Crocoddyl's: x0 everywhere, u = g(q0) everywhere (our g, checked against Pinocchio's).
    assert!((Panda::new().gravity(&x0.fixed_rows::<7>(0).into_owned()) - u_guess).amax() < 1e-9);
    let guess = Guess::trajectory(vec![x0; horizon + 1], vec![u_guess; horizon]);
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
