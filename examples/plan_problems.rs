//! The three planning problems of the OMPL comparison, defined once for the examples, the benchmark and the tests:
//! the kinematic car through a field of boxes, the torque-limited pendulum swing-up and the unicycle among discs, a
//! rotated box and a triangle.
//!
//! `scripts/ompl-planning.py` defines the same problems for OMPL; `tests/planning.rs` checks that the definitions
//! it recorded into `tests/data/ompl/planning.json` are these. Run with `cargo run --example plan_problems
//! --features plan` to print them.
// Included as a module by the benchmark and the tests, each of which uses only some of it, with `pub` items that
// are public to no one there.
#![allow(dead_code, unreachable_pub)]

use std::f64::consts::{FRAC_PI_2, PI};

use lagrange::nalgebra::{Vector2, Vector3};
use lagrange::plan::{ControlSpace, Goal, Obstacle, Problem, Propagation, StateSpace, Validity};
use lagrange::prelude::*;

control_system! {
    /// The kinematic car with the steering angle as an input: rear axle at (x, y), heading `theta`, speed `us`,
    /// steering angle `phi`, wheelbase `l`.
    pub struct Car {
        states: [x, y, theta],
        inputs: [us, phi],
        parameters: [
            /// The wheelbase, in metres.
            l = 0.5,
        ],
        dynamics: [us * cos(theta), us * sin(theta), us / l * tan(phi)],
    }
}

control_system! {
    /// The unicycle: it rolls along its heading at speed `v` and turns at rate `omega`.
    pub struct Unicycle {
        states: [x, y, theta],
        inputs: [v, omega],
        dynamics: [v * cos(theta), v * sin(theta), omega],
    }
}

lagrangian! {
    /// A point mass on a massless rod, `th` from hanging down, driven by the torque at the pivot (u = τ).
    pub struct Pendulum {
        coordinates: [th],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(th)).powi(2),
        potential: -m * g * l * cos(th),
    }
}

/// The car's obstacles: two walls to go over and under, and three blocks.
pub fn car_obstacles() -> Vec<Obstacle> {
    [
        ([2.0, 0.0], [3.0, 7.0]),
        ([4.5, 3.0], [5.5, 10.0]),
        ([7.0, 5.0], [8.0, 6.0]),
        ([0.5, 4.0], [1.5, 5.0]),
        ([6.5, 1.0], [7.5, 2.0]),
    ]
    .into_iter()
    .map(|(min, max)| Obstacle::Box { min, max })
    .collect()
}

/// The car's goal: the rear axle within `CAR_GOAL_RADIUS` of (9, 9), any heading.
pub const CAR_GOAL: [f64; 2] = [9.0, 9.0];
/// The radius of the car's goal, in metres.
pub const CAR_GOAL_RADIUS: f64 = 0.5;

/// From (1, 1) heading east to the disc of 0.5 m about (9, 9), over the first wall and under the second, with
/// |us| ≤ 1 m/s and |phi| ≤ 0.6 rad (a turning radius of 0.73 m), controls held for 0.1 to 1 s.
pub fn car_problem(car: &Car) -> Problem<'_, Car, 3, 2> {
    let space = StateSpace::new([0.0, 0.0, -PI], [10.0, 10.0, PI]).with_angle(2).with_weights([1.0, 1.0, 0.5]);
    let controls = ControlSpace::new([-1.0, -0.6], [1.0, 0.6]);
    let goal = Goal::predicate(Vector3::new(CAR_GOAL[0], CAR_GOAL[1], FRAC_PI_2), |x| {
        (x[0] - CAR_GOAL[0]).hypot(x[1] - CAR_GOAL[1]) <= CAR_GOAL_RADIUS
    });
    Problem::new(car, space, controls, Vector3::new(1.0, 1.0, 0.0), goal)
        .with_validity(Validity::obstacles([0, 1], car_obstacles()))
        .with_propagation(Propagation { step: 0.1, min_steps: 1, max_steps: 10, ..Propagation::default() })
}

/// From hanging at rest to upright, |Δθ| and |Δω|/2 within 0.3 in the weighted distance, with |τ| ≤ 2 N·m: a
/// fifth of m g l, so the pendulum must be pumped up over several swings. Steps of 0.05 s, held 1 to 10 steps.
pub fn pendulum_problem(pendulum: &Pendulum) -> Problem<'_, Pendulum, 2, 1> {
    let space = StateSpace::new([-PI, -8.0], [PI, 8.0]).with_angle(0).with_weights([1.0, 0.5]);
    let controls = ControlSpace::new([-2.0], [2.0]);
    let goal = Goal::region(Vector2::new(PI, 0.0), 0.3);
    Problem::new(pendulum, space, controls, Vector2::new(0.0, 0.0), goal).with_propagation(Propagation {
        step: 0.05,
        min_steps: 1,
        max_steps: 10,
        ..Propagation::default()
    })
}

/// The unicycle's obstacles: three discs, a rotated box and a triangle.
pub fn unicycle_obstacles() -> Vec<Obstacle> {
    vec![
        Obstacle::Disc { centre: [3.0, 3.0], radius: 1.2 },
        Obstacle::Disc { centre: [6.5, 7.0], radius: 1.5 },
        Obstacle::Disc { centre: [2.5, 7.5], radius: 1.0 },
        Obstacle::RotatedBox { centre: [5.5, 4.0], half_extents: [2.0, 0.3], angle: 0.6 },
        Obstacle::Polygon { vertices: vec![[7.0, 1.0], [9.0, 2.0], [8.0, 3.5]] },
    ]
}

/// From (1, 1) heading east to within 0.5 of (9, 9) heading east (the heading weighted 0.2), with |v| ≤ 1 m/s
/// and |ω| ≤ 1.5 rad/s, controls held for 0.1 to 1 s.
pub fn unicycle_problem(unicycle: &Unicycle) -> Problem<'_, Unicycle, 3, 2> {
    let space = StateSpace::new([0.0, 0.0, -PI], [10.0, 10.0, PI]).with_angle(2).with_weights([1.0, 1.0, 0.2]);
    let controls = ControlSpace::new([-1.0, -1.5], [1.0, 1.5]);
    let goal = Goal::region(Vector3::new(9.0, 9.0, 0.0), 0.5);
    Problem::new(unicycle, space, controls, Vector3::new(1.0, 1.0, 0.0), goal)
        .with_validity(Validity::obstacles([0, 1], unicycle_obstacles()))
        .with_propagation(Propagation { step: 0.1, min_steps: 1, max_steps: 10, ..Propagation::default() })
}

/// Prints a problem's definition.
fn describe<S: FirstOrderSystem<NX, NU, Scalar = f64>, const NX: usize, const NU: usize>(
    name: &str,
    p: &Problem<'_, S, NX, NU>,
) {
    println!("{name}: states {:?}, inputs {:?}", S::STATES, S::INPUTS);
    println!(
        "  bounds {:?} to {:?}, angles {:?}, weights {:?}",
        p.space.lower, p.space.upper, p.space.angles, p.space.weights
    );
    println!("  controls {:?} to {:?}", p.controls.lower, p.controls.upper);
    println!("  start {:?}, goal {:?}", p.start.as_slice(), p.goal);
    println!("  propagation {:?}", p.propagation);
    if let Some(w) = &p.validity.workspace {
        for o in &w.obstacles {
            println!("  obstacle {o:?}");
        }
    }
}

fn main() {
    let (car, pendulum, unicycle) = (Car::new(), Pendulum::new(), Unicycle::new());
    describe("car", &car_problem(&car));
    describe("pendulum", &pendulum_problem(&pendulum));
    describe("unicycle", &unicycle_problem(&unicycle));
}
