//! Time per iteration of our FDDP on the three Crocoddyl reference problems, to run in one go with Crocoddyl's
//! own timing: `scripts/crocoddyl-reference.sh --timing` (or `cargo run --release --example ocp_timing`). Each
//! problem is the one of tests/optimal/optimal_crocoddyl.rs and tests/optimal/optimal_panda.rs; the figure is the median over 20
//! solves of (solve time / iterations), as the script measures Crocoddyl's.
//!
//! The Panda's dynamics Jacobians are the ones `robot!` generates with `derivatives: true`; its Crocoddyl side uses
//! Pinocchio's analytic ABA derivatives. Both leave out the joints' damping (`damping: false` here).

use std::time::Instant;

use lagrange::nalgebra::{SMatrix, SVector, Vector1, Vector3, Vector4};
use lagrange::optimal::{
    ControlResidual, Cost, CostDerivatives, CostSum, DiscreteModel, FrameTranslation, Guess, Mechanical, Options,
    Problem, ResidualCost, SemiImplicitEuler, Solver, StateResidual,
};
use lagrange::{Lagrangian, lagrangian, robot};

lagrangian! {
    /// example-robot-data's double pendulum (URDF values), the shoulder actuated.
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
    /// The reference cart-pole.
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

robot! {
    /// The Franka Emika Panda without the joints' damping, as Pinocchio's ABA, with the derivatives of its dynamics.
    pub struct Panda { urdf: "robots/panda/panda.urdf", derivatives: true, damping: false }
}

/// Crocoddyl's `CostModelDoublePendulum` with its exact Hessian.
struct PendulumGoal;

impl Cost<4, 1> for PendulumGoal {
    fn value(&self, _k: usize, x: &SVector<f64, 4>, _u: &SVector<f64, 1>) -> f64 {
        (1.0 - x[0].cos()) + (1.0 - x[1].cos()) + 0.05 * (x[2] * x[2] + x[3] * x[3])
    }
    fn derivatives(&self, k: usize, x: &SVector<f64, 4>, u: &SVector<f64, 1>) -> CostDerivatives<4, 1> {
        let mut d = CostDerivatives::zeros();
        d.value = self.value(k, x, u);
        d.lx = Vector4::new(x[0].sin(), x[1].sin(), 0.1 * x[2], 0.1 * x[3]);
        d.lxx = SMatrix::from_diagonal(&Vector4::new(x[0].cos(), x[1].cos(), 0.1, 0.1));
        d
    }
}

/// The Panda as Pinocchio's ABA sees it, without the URDF's joint damping.
/// The median over `repeats` solves of (solve time / iterations), the cost and the iterations.
fn time<M, C, CT, const NX: usize, const NU: usize>(
    name: &str,
    solver: &Solver,
    problem: &Problem<M, C, CT, NX, NU>,
    guess: &Guess<NX, NU>,
    repeats: usize,
) -> Result<(), Box<dyn std::error::Error>>
where
    M: DiscreteModel<NX, NU, Scalar = f64>,
    C: Cost<NX, NU>,
    CT: Cost<NX, NU>,
{
    let mut per_iteration = Vec::with_capacity(repeats);
    let mut last = None;
    for _ in 0..repeats {
        let start = Instant::now();
        let solution = solver.solve(problem, guess)?;
        per_iteration.push(start.elapsed().as_secs_f64() / solution.iterations as f64);
        last = Some(solution);
    }
    per_iteration.sort_by(f64::total_cmp);
    let solution = last.ok_or("no solve")?;
    println!(
        "{name}: lagrange FDDP cost {}, {} iterations, {:.4} ms per iteration (median of {repeats})",
        solution.cost,
        solution.iterations,
        per_iteration[repeats / 2] * 1e3
    );
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let repeats = 20;
    let only: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let wanted = |name: &str| only.is_empty() || only.iter().any(|o| o == name);

    if wanted("pendubot") {
        let (dt, horizon) = (1e-2, 100);
        let running = CostSum::new()
            .with("uReg", dt * (1e-4 / dt), ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
            .with("xGoal", dt * (1e-5 / dt), PendulumGoal);
        let terminal = CostSum::new().with("xGoal", 100.0, PendulumGoal);
        let model = SemiImplicitEuler::new(Mechanical::new(Pendubot::new()), dt);
        // Crocoddyl's example starts at 3.14, not at π.
        #[allow(clippy::approx_constant)]
        let problem = Problem::new(model, running, terminal, Vector4::new(3.14, 0.0, 0.0, 0.0), horizon);
        time("pendubot", &Solver::fddp(), &problem, &Guess::zero(horizon), repeats)?;
    }
    if wanted("cart_pole") {
        let (dt, horizon, force) = (0.02, 150, 5.0);
        let weights = Vector4::new(1.0, 1.0, 0.1, 0.1);
        let goal = || ResidualCost::quadratic(StateResidual { reference: Vector4::zeros() }, weights);
        let running = CostSum::new()
            .with("uReg", dt * 1e-2, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
            .with("xGoal", dt * 1e-1, goal());
        let terminal = CostSum::new().with("xGoal", 1e3, goal());
        let x0 = Vector4::new(0.0, std::f64::consts::PI, 0.0, 0.0);
        let model = SemiImplicitEuler::new(Mechanical::new(CartPole::new()), dt);
        let problem =
            Problem::new(model, running, terminal, x0, horizon).with_bounds(Vector1::new(-force), Vector1::new(force));
        let guess = Guess::trajectory(vec![x0; horizon + 1], vec![Vector1::zeros(); horizon]);
        let solver = Solver { options: Options::box_fddp().with_max_iterations(200) };
        time("cart_pole", &solver, &problem, &guess, repeats)?;
    }
    if wanted("panda") {
        let (dt, horizon) = (0.01, 100);
        let q0 = SVector::<f64, 7>::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
        let x0 = Panda::state(q0, SVector::zeros());
        let target = Vector3::new(0.4, 0.3, 0.4);
        let frame = Panda::<f64>::FRAMES.iter().position(|f| *f == "panda_hand_tcp").ok_or("no hand frame")?;
        let arm = Panda::new();
        let reach = move || {
            ResidualCost::unit(FrameTranslation {
                frame: move |q: &SVector<f64, 7>| {
                    let p = arm.frame_placement(frame, q).map_or(Vector3::zeros(), |(_, p)| p);
                    let j = arm
                        .frame_jacobian(frame, q)
                        .map_or_else(Default::default, |j| j.fixed_rows::<3>(0).into_owned());
                    (p, j)
                },
                target,
            })
        };
        let regularise = || ResidualCost::unit(StateResidual { reference: x0 });
        let running = CostSum::new().with("translation", dt, reach()).with("xReg", dt * 1e-2, regularise()).with(
            "uReg",
            dt * 1e-4,
            ResidualCost::unit(ControlResidual { reference: SVector::<f64, 7>::zeros() }),
        );
        let terminal = CostSum::new().with("translation", 1e3, reach()).with("xReg", 1e-2, regularise());
        let model = SemiImplicitEuler::new(Mechanical::new(Panda::new()), dt);
        let problem = Problem::new(model, running, terminal, x0, horizon);
        let guess = Guess::trajectory(vec![x0; horizon + 1], vec![Panda::new().gravity(&q0); horizon]);
        time("panda", &Solver::fddp(), &problem, &guess, repeats)?;
    }
    Ok(())
}
