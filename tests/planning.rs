//! Kinodynamic planning (`lagrange::plan`, feature `plan`): plans checked by integrating them again with an RK4 and
//! obstacle tests of this file's own, determinism for a seed, SST against RRT, errors for bad input, and the
//! problem definitions that `scripts/ompl-planning.py` recorded for OMPL against ours.
#![cfg(feature = "plan")]

#[path = "../examples/plan_problems.rs"]
mod plan_problems;

use std::f64::consts::PI;

use lagrange::controller::ConstantInput;
use lagrange::nalgebra::{SVector, Vector1, Vector2, Vector3};
use lagrange::plan::{
    Budget, ControlSpace, Est, Goal, Obstacle, Plan, PlanError, Planner, Problem, Propagation, Rrt, Sst, StateSpace,
    Validity, Which,
};
use lagrange::prelude::*;
use plan_problems::{Car, Pendulum, Unicycle, car_problem, pendulum_problem, unicycle_problem};

/// The angle wrapped into [−π, π), written here again.
fn wrap(a: f64) -> f64 {
    let w = (a + PI).rem_euclid(2.0 * PI) - PI;
    if w >= PI { w - 2.0 * PI } else { w }
}

/// Dynamics ẋ = f(x, u) on arrays.
type Dynamics<const N: usize, const M: usize> = dyn Fn(&[f64; N], &[f64; M]) -> [f64; N];

/// One classical RK4 step, written here again.
fn rk4<const N: usize, const M: usize>(f: &Dynamics<N, M>, x: &[f64; N], u: &[f64; M], h: f64) -> [f64; N] {
    let add = |a: &[f64; N], k: &[f64; N], s: f64| -> [f64; N] { core::array::from_fn(|i| a[i] + s * k[i]) };
    let k1 = f(x, u);
    let k2 = f(&add(x, &k1, h / 2.0), u);
    let k3 = f(&add(x, &k2, h / 2.0), u);
    let k4 = f(&add(x, &k3, h), u);
    core::array::from_fn(|i| x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

/// The car's dynamics from the textbook, L = 0.5.
fn car_f(x: &[f64; 3], u: &[f64; 2]) -> [f64; 3] {
    [u[0] * x[2].cos(), u[0] * x[2].sin(), u[0] / 0.5 * u[1].tan()]
}

/// The unicycle's dynamics.
fn unicycle_f(x: &[f64; 3], u: &[f64; 2]) -> [f64; 3] {
    [u[0] * x[2].cos(), u[0] * x[2].sin(), u[1]]
}

/// The pendulum's dynamics, m l² θ̈ = τ − m g l sin θ with m = l = 1, g = 9.81.
fn pendulum_f(x: &[f64; 2], u: &[f64; 1]) -> [f64; 2] {
    [x[1], u[0] - 9.81 * x[0].sin()]
}

/// Whether the point p lies in a shape, tested without the library's code.
fn hits(o: &Obstacle, p: [f64; 2]) -> bool {
    match o {
        Obstacle::Box { min, max } => (min[0]..=max[0]).contains(&p[0]) && (min[1]..=max[1]).contains(&p[1]),
        Obstacle::Disc { centre, radius } => (p[0] - centre[0]).hypot(p[1] - centre[1]) <= *radius,
        Obstacle::RotatedBox { centre, half_extents, angle } => {
            // The point turned back by the angle, about the centre.
            let (dx, dy) = (p[0] - centre[0], p[1] - centre[1]);
            let (r, a) = (dx.hypot(dy), dy.atan2(dx) - angle);
            (r * a.cos()).abs() <= half_extents[0] && (r * a.sin()).abs() <= half_extents[1]
        }
        Obstacle::Polygon { vertices } => {
            // Inside a convex polygon the angles subtended by its edges add up to a full turn.
            let n = vertices.len();
            let total: f64 = (0..n)
                .map(|k| {
                    let (a, b) = (vertices[k], vertices[(k + 1) % n]);
                    let (ua, ub) = ((a[1] - p[1]).atan2(a[0] - p[0]), (b[1] - p[1]).atan2(b[0] - p[0]));
                    wrap(ub - ua)
                })
                .sum();
            total.abs() > PI
        }
    }
}

/// The states of `plan` integrated again at its step with this file's RK4 and `f`, checking every step against
/// the bounds and `obstacles` on (x, y), and each segment's end against the planner's.
fn reintegrate<const N: usize, const M: usize, S>(
    problem: &Problem<'_, S, N, M>,
    plan: &Plan<N, M>,
    f: &Dynamics<N, M>,
    obstacles: &[Obstacle],
) -> Vec<[f64; N]> {
    let mut x: [f64; N] = core::array::from_fn(|i| plan.start[i]);
    let mut states = vec![x];
    let space = &problem.space;
    for (k, segment) in plan.segments.iter().enumerate() {
        let u: [f64; M] = core::array::from_fn(|i| segment.control[i]);
        assert!(problem.controls.contains(&segment.control), "segment {k}: control {u:?} out of bounds");
        assert!(segment.steps >= 1 && segment.steps <= problem.propagation.max_steps);
        for _ in 0..segment.steps {
            x = rk4(f, &x, &u, plan.step);
            for i in 0..N {
                if space.angles[i] {
                    x[i] = wrap(x[i]);
                } else {
                    assert!(space.lower[i] <= x[i] && x[i] <= space.upper[i], "segment {k}: {x:?} out of bounds");
                }
            }
            if N >= 2 {
                assert!(!obstacles.iter().any(|o| hits(o, [x[0], x[1]])), "segment {k}: {x:?} in an obstacle");
            }
            states.push(x);
        }
        for i in 0..N {
            let d = if space.angles[i] { wrap(x[i] - segment.end[i]) } else { x[i] - segment.end[i] };
            assert!(d.abs() < 1e-9, "segment {k}: the end {:?} is {x:?} integrated again", segment.end.as_slice());
        }
    }
    states
}

#[test]
fn car_plans_stay_clear_of_the_boxes_and_end_at_the_goal() {
    let car = Car::new();
    let problem = car_problem(&car);
    let obstacles = plan_problems::car_obstacles();
    for planner in [Planner::Rrt(Rrt::default()), Planner::Sst(Sst::default())] {
        let plan = problem.solve(&planner, Budget::iterations(30_000), 5).unwrap();
        let states = reintegrate(&problem, &plan, &car_f, &obstacles);
        let end = states.last().unwrap();
        let miss = (end[0] - 9.0).hypot(end[1] - 9.0);
        assert!(miss <= 0.5 + 1e-9, "{}: ends {miss} from the goal", planner.name());
        // The car cannot drive straight there: the path goes over the first wall (y > 7) and under the second
        // (y < 3) between them.
        assert!(states.iter().any(|x| (2.0..=3.0).contains(&x[0]) && x[1] > 7.0));
        assert!(states.iter().any(|x| (4.5..=5.5).contains(&x[0]) && x[1] < 3.0));
        assert!((plan.duration() - (states.len() - 1) as f64 * 0.1).abs() < 1e-9);
    }
}

#[test]
fn unicycle_plans_of_every_planner_are_valid() {
    let unicycle = Unicycle::new();
    let problem = unicycle_problem(&unicycle);
    let obstacles = plan_problems::unicycle_obstacles();
    for planner in [Planner::Rrt(Rrt::default()), Planner::Est(Est::default()), Planner::Sst(Sst::default())] {
        // RRT and EST stop at their first solution; SST spends the whole budget.
        let budget = Budget::iterations(if matches!(planner, Planner::Sst(_)) { 20_000 } else { 100_000 });
        let plan = problem.solve(&planner, budget, 11).unwrap_or_else(|e| panic!("{}: {e}", planner.name()));
        let states = reintegrate(&problem, &plan, &unicycle_f, &obstacles);
        let end = states.last().unwrap();
        let d = ((end[0] - 9.0).powi(2) + (end[1] - 9.0).powi(2) + (0.2 * wrap(end[2])).powi(2)).sqrt();
        assert!(d <= 0.5 + 1e-9, "{}: ends at distance {d}", planner.name());
        assert!(plan.stats.tree_size <= plan.stats.nodes_created && plan.stats.iterations <= 100_000);
    }
}

#[test]
fn the_pendulum_is_pumped_up_over_several_swings() {
    let pendulum = Pendulum::new();
    let problem = pendulum_problem(&pendulum);
    for seed in 0..3 {
        let plan = problem.solve(&Planner::Rrt(Rrt::default()), Budget::iterations(20_000), seed).unwrap();
        let states = reintegrate(&problem, &plan, &pendulum_f, &[]);
        let end = states.last().unwrap();
        let d = (wrap(end[0] - PI).powi(2) + (0.5 * end[1]).powi(2)).sqrt();
        assert!(d <= 0.3 + 1e-9, "ends at distance {d}");
        // With |τ| ≤ 2 < m g l the pendulum cannot be lifted in one swing: the velocity changes sign at least
        // twice on the way up (there and back, then over the top).
        let reversals = states.windows(2).filter(|w| w[0][1] * w[1][1] < 0.0).count();
        assert!(reversals >= 2, "seed {seed}: {reversals} reversals");
        // The energy E = ω²/2 − g cos θ rises from −g to about g, by no more than the work of the torque.
        let energy = |x: &[f64; 2]| 0.5 * x[1] * x[1] - 9.81 * x[0].cos();
        let work_bound = 2.0 * states.windows(2).map(|w| wrap(w[1][0] - w[0][0]).abs()).sum::<f64>();
        assert!(energy(end) - energy(&states[0]) <= work_bound * 1.001 + 1e-6);
    }
}

#[test]
fn a_seed_fixes_the_plan() {
    let unicycle = Unicycle::new();
    let problem = unicycle_problem(&unicycle);
    for planner in [Planner::Rrt(Rrt::default()), Planner::Est(Est::default()), Planner::Sst(Sst::default())] {
        let budget = Budget::iterations(3_000);
        let run = |seed| match problem.solve(&planner, budget, seed) {
            Ok(plan) => (plan.segments.clone(), plan.stats.tree_size, plan.stats.iterations),
            Err(PlanError::Exhausted { tree_size, iterations, .. }) => (Vec::new(), tree_size, iterations),
            Err(e) => panic!("{e}"),
        };
        let (a, b, c) = (run(21), run(21), run(22));
        assert_eq!(a, b, "{}", planner.name());
        assert_ne!(a, c, "{}", planner.name());
    }
}

#[test]
fn sst_finds_shorter_plans_than_rrt_on_average() {
    let pendulum = Pendulum::new();
    let problem = pendulum_problem(&pendulum);
    let budget = Budget::iterations(6_000);
    let (mut rrt, mut sst) = (Vec::new(), Vec::new());
    for seed in 0..6 {
        rrt.push(problem.solve(&Planner::Rrt(Rrt::default()), budget, seed).unwrap().duration());
        sst.push(problem.solve(&Planner::Sst(Sst::default()), budget, seed).unwrap().duration());
    }
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    assert!(mean(&sst) <= mean(&rrt), "SST {sst:?} against RRT {rrt:?}");
}

#[cfg(feature = "plan-parallel")]
#[test]
fn parallel_queries_agree_with_one_at_a_time() {
    use lagrange::plan::Query;
    let pendulum = Pendulum::new();
    let problem = pendulum_problem(&pendulum);
    let planner = Planner::Rrt(Rrt::default());
    let budget = Budget::iterations(2_000);
    let queries: Vec<Query<2>> = (0..6)
        .map(|k| Query { seed: k, start: (k % 2 == 1).then(|| Vector2::new(0.5 * k as f64 - 1.0, 0.0)) })
        .collect();
    let many = problem.solve_many(&planner, budget, &queries);
    for (q, result) in queries.iter().zip(many) {
        let single = problem.clone().with_start(q.start.unwrap_or(problem.start)).solve(&planner, budget, q.seed);
        match (result, single) {
            (Ok(a), Ok(b)) => assert_eq!((a.segments, a.start), (b.segments, b.start)),
            (Err(a), Err(b)) => assert_eq!(a, b),
            (a, b) => panic!("{a:?} against {b:?}"),
        }
    }
}

#[test]
fn a_spent_budget_reports_the_closest_state() {
    let car = Car::new();
    let problem = car_problem(&car);
    let err = problem.solve(&Planner::Rrt(Rrt::default()), Budget::iterations(50), 1).unwrap_err();
    let PlanError::Exhausted { closest, distance, tree_size, iterations } = err else { panic!("{err}") };
    assert_eq!(iterations, 50);
    assert!((1..=51).contains(&tree_size));
    let closest = Vector3::new(closest[0], closest[1], closest[2]);
    assert!(problem.is_valid(&closest));
    let expected = problem.space.distance(&closest, problem.goal.centre());
    assert!((distance - expected).abs() < 1e-12 && distance > 0.5);
    // A time budget stops too.
    let short = Budget::time(std::time::Duration::from_millis(1));
    assert!(matches!(problem.solve(&Planner::Sst(Sst::default()), short, 1), Err(PlanError::Exhausted { .. }) | Ok(_)));
}

control_system! {
    /// A state that shrinks through zero into the domain of no square root.
    pub struct Shrinking {
        states: [s],
        inputs: [u],
        dynamics: [u - sqrt(s)],
    }
}

#[test]
fn bad_input_is_named() {
    let car = Car::new();
    let rrt = Planner::Rrt(Rrt::default());
    let budget = Budget::iterations(100);
    let solve = |p: Problem<'_, Car, 3, 2>| p.solve(&rrt, budget, 0).unwrap_err();

    let outside = solve(car_problem(&car).with_start(Vector3::new(-1.0, 1.0, 0.0)));
    assert!(matches!(outside, PlanError::OutOfBounds { which: Which::Start, component: "x", value: -1.0, .. }));
    let in_wall = solve(car_problem(&car).with_start(Vector3::new(2.5, 1.0, 0.0)));
    assert!(matches!(in_wall, PlanError::InCollision { which: Which::Start, .. }));
    let mut goal_in_wall = car_problem(&car);
    goal_in_wall.goal = Goal::region(Vector3::new(5.0, 5.0, 0.0), 0.5);
    assert!(matches!(solve(goal_in_wall), PlanError::InCollision { which: Which::Goal, .. }));
    let mut goal_outside = car_problem(&car);
    goal_outside.goal = Goal::region(Vector3::new(9.0, 11.0, 0.0), 0.5);
    assert!(matches!(solve(goal_outside), PlanError::OutOfBounds { which: Which::Goal, component: "y", .. }));
    let mut inverted = car_problem(&car);
    inverted.controls = ControlSpace::new([-1.0, 0.6], [1.0, -0.6]);
    assert!(matches!(solve(inverted), PlanError::EmptyControlBounds { component: "phi", .. }));
    let mut steps = car_problem(&car);
    steps.propagation = Propagation { min_steps: 5, max_steps: 2, ..steps.propagation };
    assert!(matches!(solve(steps), PlanError::InvalidOption { name: "propagation.min_steps", .. }));
    let mut radius = car_problem(&car);
    radius.goal = Goal::region(Vector3::new(9.0, 9.0, 0.0), 0.0);
    assert!(matches!(solve(radius), PlanError::InvalidOption { name: "goal.radius", .. }));
    let concave = Obstacle::Polygon { vertices: vec![[0.0, 0.0], [2.0, 0.0], [1.0, 0.5], [2.0, 2.0], [0.0, 2.0]] };
    let shapes = car_problem(&car).with_validity(Validity::obstacles([0, 1], vec![concave]));
    assert!(matches!(solve(shapes), PlanError::InvalidObstacle { index: 0, .. }));
    assert!(matches!(
        car_problem(&car).solve(&rrt, Budget::default(), 0),
        Err(PlanError::InvalidOption { name: "budget", .. })
    ));
    assert!(matches!(
        car_problem(&car).solve(&Planner::Rrt(Rrt { goal_bias: 1.5, ..Rrt::default() }), budget, 0),
        Err(PlanError::InvalidOption { name: "goal_bias", .. })
    ));

    // The square root of a negative state is NaN: the error names the component and the edge's start.
    let shrinking = Shrinking::new();
    let space = StateSpace::new([-1.0], [1.0]);
    let problem = Problem::new(
        &shrinking,
        space,
        ControlSpace::new([-1.0], [-0.5]),
        Vector1::new(0.01),
        Goal::region(Vector1::new(0.9), 0.05),
    );
    match problem.solve(&rrt, budget, 0) {
        Err(PlanError::NonFiniteDynamics { component: "s", state, control, .. }) => {
            assert!(state[0] >= 0.0 && (-1.0..=-0.5).contains(&control[0]));
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_start_in_the_goal_is_the_empty_plan() {
    let unicycle = Unicycle::new();
    let problem = unicycle_problem(&unicycle).with_start(Vector3::new(9.1, 9.0, 0.0));
    let plan = problem.solve(&Planner::Sst(Sst::default()), Budget::iterations(10), 0).unwrap();
    assert!(plan.segments.is_empty() && plan.duration() == 0.0 && plan.end() == problem.start);
}

/// The recorded OMPL data, read with serde_json.
fn ompl_data() -> serde_json::Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/ompl/planning.json");
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Our obstacles in the recorded form.
fn recorded(o: &Obstacle) -> serde_json::Value {
    use serde_json::json;
    match o {
        Obstacle::Box { min, max } => json!({"box": {"min": min, "max": max}}),
        Obstacle::Disc { centre, radius } => json!({"disc": {"centre": centre, "radius": radius}}),
        Obstacle::RotatedBox { centre, half_extents, angle } => {
            json!({"rotated_box": {"centre": centre, "half_extents": half_extents, "angle": angle}})
        }
        Obstacle::Polygon { vertices } => json!({"polygon": {"vertices": vertices}}),
    }
}

/// Checks one problem's recorded definition against ours, and its recorded RK4 edge against our integration.
fn check_definition<S, const N: usize, const M: usize>(
    name: &str,
    problem: &Problem<'_, S, N, M>,
    data: &serde_json::Value,
) where
    S: FirstOrderSystem<N, M, Scalar = f64>,
{
    let entry = &data["problems"][name];
    let d = &entry["definition"];
    assert_eq!(d["states"].as_array().unwrap().len(), N, "{name}");
    let names: Vec<&str> = d["states"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
    assert_eq!(names, S::STATES, "{name}");
    let inputs: Vec<&str> = d["inputs"].as_array().unwrap().iter().map(|s| s.as_str().unwrap()).collect();
    assert_eq!(inputs, S::INPUTS, "{name}");
    assert_eq!(floats(&d["lower"]), problem.space.lower, "{name}");
    assert_eq!(floats(&d["upper"]), problem.space.upper, "{name}");
    assert_eq!(floats(&d["weights"]), problem.space.weights, "{name}");
    let angles: Vec<usize> = d["angles"].as_array().unwrap().iter().map(|a| a.as_u64().unwrap() as usize).collect();
    assert_eq!(angles, (0..N).filter(|&i| problem.space.angles[i]).collect::<Vec<_>>(), "{name}");
    assert_eq!(floats(&d["controls_lower"]), problem.controls.lower, "{name}");
    assert_eq!(floats(&d["controls_upper"]), problem.controls.upper, "{name}");
    assert_eq!(d["step"].as_f64().unwrap(), problem.propagation.step, "{name}");
    assert_eq!(d["min_steps"].as_u64().unwrap() as usize, problem.propagation.min_steps, "{name}");
    assert_eq!(d["max_steps"].as_u64().unwrap() as usize, problem.propagation.max_steps, "{name}");
    assert_eq!(floats(&d["start"]), problem.start.as_slice(), "{name}");
    assert_eq!(floats(&d["goal"]["centre"]), problem.goal.centre().as_slice(), "{name}");
    let radius = d["goal"]["radius"].as_f64().unwrap();
    match &problem.goal {
        Goal::Region { radius: r, .. } => assert_eq!((d["goal"]["kind"].as_str(), radius), (Some("region"), *r)),
        Goal::Predicate { .. } => {
            assert_eq!(d["goal"]["kind"].as_str(), Some("position"));
            assert_eq!((radius, plan_problems::CAR_GOAL_RADIUS), (0.5, 0.5));
        }
    }
    let ours: Vec<serde_json::Value> =
        problem.validity.workspace.iter().flat_map(|w| w.obstacles.iter().map(recorded)).collect();
    assert_eq!(d["obstacles"].as_array().unwrap(), &ours, "{name}");

    // The same edge integrated by OMPL's propagator (an RK4 step per propagation step, in Python) and by ours.
    let e = &entry["edge_check"];
    let x0 = SVector::<f64, N>::from_iterator(floats(&e["state"]));
    let u = SVector::<f64, M>::from_iterator(floats(&e["control"]));
    let steps = e["steps"].as_u64().unwrap() as usize;
    let h = problem.propagation.step;
    let trajectory = Rk4::new(h).integrate(problem.system, (0.0, h * steps as f64), x0, ConstantInput(u)).unwrap();
    let end = problem.space.wrap(*trajectory.final_state().unwrap());
    let expected = floats(&e["end"]);
    for i in 0..N {
        assert!((end[i] - expected[i]).abs() < 1e-12, "{name}: {:?} against OMPL's {expected:?}", end.as_slice());
    }
    for planner in ["RRT", "KPIECE1"] {
        let p = &entry["planners"][planner];
        let (runs, solved) = (p["runs"].as_u64().unwrap(), p["solved"].as_u64().unwrap());
        assert!(runs == data["seeds"].as_u64().unwrap() && solved <= runs, "{name} {planner}");
        assert_eq!(p["per_seed"].as_array().unwrap().len() as u64, runs);
    }
}

#[test]
fn the_ompl_problems_are_ours() {
    let data = ompl_data();
    assert_eq!(data["ompl_version"].as_str(), Some("2.0.1"));
    assert_eq!(data["time_limit"].as_f64(), Some(10.0));
    let (car, pendulum, unicycle) = (Car::new(), Pendulum::new(), Unicycle::new());
    check_definition("car", &car_problem(&car), &data);
    check_definition("pendulum", &pendulum_problem(&pendulum), &data);
    check_definition("unicycle", &unicycle_problem(&unicycle), &data);
    let p = &data["problems"]["car"]["definition"]["parameters"];
    assert_eq!(p["l"].as_f64(), Some(car.l));
    let p = &data["problems"]["pendulum"]["definition"]["parameters"];
    assert_eq!(
        (p["m"].as_f64(), p["l"].as_f64(), p["g"].as_f64()),
        (Some(pendulum.m), Some(pendulum.l), Some(pendulum.g))
    );
}
