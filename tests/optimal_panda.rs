//! The Panda reaching a point with its hand against Crocoddyl 3.2.1 (`tests/data/crocoddyl/panda.json`): T = 100
//! knots, the frame `panda_hand_tcp` towards a target plus state and control regularisation, semi-implicit Euler.
//!
//! `robot!` does not implement `Linearize` yet, so the dynamics' Jacobians here are central differences of its
//! forward dynamics ([`FiniteDifferences`]); the frame's position and Jacobian are the generated
//! `frame_placement` and `frame_jacobian`. Once the robot implements `Linearize`, `Mechanical::new(Panda::new())`
//! replaces `PhaseSpace { model: FiniteDifferences::new(..) }` and nothing else changes. Pinocchio's ABA, which
//! Crocoddyl uses, has no joint damping, so the plant here adds the URDF's damping torque back: τ = u + D q̇.

use lagrange::nalgebra::{SVector, Vector3};
use lagrange::optimal::{
    ControlResidual, CostSum, FiniteDifferences, FrameTranslation, Guess, PhaseSpace, Problem, ResidualCost,
    SemiImplicitEuler, Solver, StateResidual,
};
use lagrange::{DynamicsError, FirstOrderSystem, Lagrangian, robot};
use serde_json::Value;

robot! {
    /// The Franka Emika Panda, fingers fixed in the file.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

/// The Panda without joint damping, as Pinocchio's ABA sees it.
struct Undamped(Panda<f64>);

impl FirstOrderSystem<14, 7> for Undamped {
    type Scalar = f64;
    const STATES: [&'static str; 14] = Panda::<f64>::STATES;
    const INPUTS: [&'static str; 7] = Panda::<f64>::COORDINATES;

    fn rhs(&self, t: f64, x: &SVector<f64, 14>, u: &SVector<f64, 7>) -> Result<SVector<f64, 14>, DynamicsError> {
        let damping = SVector::<f64, 7>::from(Panda::<f64>::DAMPING);
        let qd = x.fixed_rows::<7>(7).into_owned();
        self.0.rhs(t, x, &(u + damping.component_mul(&qd)))
    }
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
    let plant = Undamped(Panda::new());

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
        let (_, ours) = plant.0.frame_placement(frame, &q).expect("the frame");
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
    let model = SemiImplicitEuler::new(PhaseSpace { model: FiniteDifferences::new(plant) }, dt);
    let problem = Problem::new(model, running, terminal, x0, horizon);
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
    let final_q = solution.xs[horizon].fixed_rows::<7>(0).into_owned();
    let (_, hand) = Panda::new().frame_placement(frame, &final_q).expect("the frame");
    assert!((hand - target).norm() < 1e-2, "the hand ends {:.3e} m from the target", (hand - target).norm());
}
