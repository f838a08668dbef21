//! The pendubot and cart-pole problems of the Crocoddyl comparison (`tests/data/crocoddyl/`), defined once for the
//! examples, the timing and the tests: the models, Crocoddyl's pendulum cost, the weights, horizons, steps and
//! initial states, and the guesses.
//!
//! `scripts/crocoddyl-reference.py` defines the same problems for Crocoddyl; `tests/optimal/optimal_crocoddyl.rs`
//! checks the definitions it recorded against these and the models against Pinocchio's forward dynamics. The
//! Panda's problem is in `examples/ocp_panda.rs`, since its `robot!` expansion is large. Run with
//! `cargo run --example ocp_problems` to print the definitions.
// Included as a module by the examples and the tests, each of which uses only some of it, with `pub` items that are
// public to no one there.
#![allow(dead_code, unreachable_pub)]

use lagrange::lagrangian;
use lagrange::nalgebra::{SMatrix, SVector, Vector1, Vector4};
use lagrange::optimal::{
    ControlResidual, Cost, CostDerivatives, CostSum, Guess, Mechanical, Options, Problem, ResidualCost,
    SemiImplicitEuler, Solver, StateResidual,
};

lagrangian! {
    /// example-robot-data's double pendulum (`double_pendulum.urdf`): two links turning about the x axis, upright
    /// at q = 0, with the URDF's masses, centres of mass (their y offsets included), inertias Ixx about the centres
    /// of mass, and the second joint 0.023 m along x (irrelevant) and 0.1 m along z of the first link; the
    /// shoulder actuated. No damping: Pinocchio's ABA ignores the URDF's.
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

/// Crocoddyl's `CostModelDoublePendulum` with its weighted activation: r = (sin q₁, sin q₂, 1 − cos q₁, 1 − cos q₂,
/// v₁, v₂), a = ½ Σ wᵢ rᵢ² with w = (1, 1, 1, 1, 0.1, 0.1), and its Hessian in x, diag(cos q₁, cos q₂, 0.1, 0.1),
/// which is the exact one (½ sin² q + ½ (1 − cos q)² = 1 − cos q) rather than Gauss-Newton's.
pub struct PendulumGoal;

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

/// The pendubot's and the cart-pole's problem type: a mechanical system of two coordinates and one input by
/// semi-implicit Euler, with sums of costs.
pub type ReferenceProblem<S> = Problem<SemiImplicitEuler<Mechanical<S, 2>, f64>, CostSum<4, 1>, CostSum<4, 1>, 4, 1>;

/// The pendubot's step, horizon and initial state: Crocoddyl's example starts at 3.14, not at π.
pub const PENDUBOT_DT: f64 = 1e-2;
/// The pendubot's number of steps.
pub const PENDUBOT_HORIZON: usize = 100;
/// The pendubot's initial state (q₁, q₂, v₁, v₂).
#[allow(clippy::approx_constant)]
pub const PENDUBOT_X0: [f64; 4] = [3.14, 0.0, 0.0, 0.0];

/// Crocoddyl 3.2.1's `double_pendulum_fwddyn.py`: running cost 1e-4/dt · uReg + 1e-5/dt · xGoal (times dt, as
/// Crocoddyl integrates it), terminal 100 · xGoal, semi-implicit Euler.
pub fn pendubot_problem() -> ReferenceProblem<Pendubot> {
    let dt = PENDUBOT_DT;
    let running = CostSum::new()
        .with("uReg", dt * (1e-4 / dt), ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("xGoal", dt * (1e-5 / dt), PendulumGoal);
    let terminal = CostSum::new().with("xGoal", 100.0, PendulumGoal);
    let model = SemiImplicitEuler::new(Mechanical::new(Pendubot::new()), dt);
    Problem::new(model, running, terminal, Vector4::from(PENDUBOT_X0), PENDUBOT_HORIZON)
}

/// The pendubot's guess, Crocoddyl's default: every state and control zero.
pub fn pendubot_guess() -> Guess<4, 1> {
    Guess::zero(PENDUBOT_HORIZON)
}

/// The cart-pole's step.
pub const CART_POLE_DT: f64 = 0.02;
/// The cart-pole's number of steps.
pub const CART_POLE_HORIZON: usize = 150;
/// The cart-pole's force limit, in newtons.
pub const CART_POLE_FORCE: f64 = 5.0;
/// The weights of the cart-pole's goal on x, theta and their rates.
pub const CART_POLE_WEIGHTS: [f64; 4] = [1.0, 1.0, 0.1, 0.1];

/// The cart-pole's initial state: hanging at rest.
pub fn cart_pole_x0() -> SVector<f64, 4> {
    Vector4::new(0.0, std::f64::consts::PI, 0.0, 0.0)
}

/// The force-limited cart-pole swing-up: running 1e-2 · uReg + 1e-1 · xGoal (times dt), terminal 1e3 · xGoal, the
/// force bounded to ±5 N.
pub fn cart_pole_problem() -> ReferenceProblem<CartPole> {
    let dt = CART_POLE_DT;
    let weights = Vector4::from(CART_POLE_WEIGHTS);
    let goal = || ResidualCost::quadratic(StateResidual { reference: Vector4::zeros() }, weights);
    let running = CostSum::new()
        .with("uReg", dt * 1e-2, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
        .with("xGoal", dt * 1e-1, goal());
    let terminal = CostSum::new().with("xGoal", 1e3, goal());
    let model = SemiImplicitEuler::new(Mechanical::new(CartPole::new()), dt);
    Problem::new(model, running, terminal, cart_pole_x0(), CART_POLE_HORIZON)
        .with_bounds(Vector1::new(-CART_POLE_FORCE), Vector1::new(CART_POLE_FORCE))
}

/// The cart-pole's guess: hanging at rest, zero force.
pub fn cart_pole_guess() -> Guess<4, 1> {
    let x0 = cart_pole_x0();
    Guess::trajectory(vec![x0; CART_POLE_HORIZON + 1], vec![Vector1::zeros(); CART_POLE_HORIZON])
}

/// The cart-pole's solver: box-FDDP, at most 200 iterations.
pub fn cart_pole_solver() -> Solver {
    Solver { options: Options::box_fddp().with_max_iterations(200) }
}

fn main() {
    let p = pendubot_problem();
    println!("pendubot: dt {PENDUBOT_DT}, T {}, x0 {:?}", p.horizon, p.x0.as_slice());
    for (name, weight) in p.running.terms() {
        println!("  running {name} × {weight}");
    }
    let c = cart_pole_problem();
    println!("cart-pole: dt {CART_POLE_DT}, T {}, x0 {:?}, |f| ≤ {CART_POLE_FORCE}", c.horizon, c.x0.as_slice());
    for (name, weight) in c.running.terms() {
        println!("  running {name} × {weight}");
    }
    println!("  controls within ±{CART_POLE_FORCE} N, at most 200 box-FDDP iterations");
}
