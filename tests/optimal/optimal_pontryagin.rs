//! Pontryagin's principle by multiple shooting: a linear-quadratic problem against the closed-form solution of its
//! Riccati equation, and the Lotka-Volterra fishing problem against its published optimum and against our box-FDDP
//! on the same problem (a direct method, sharing nothing with the shooting solver but the definition).

use lagrange::control_system;
use lagrange::nalgebra::{SVector, Vector1, Vector2};
use lagrange::optimal::{
    Cost, CostDerivatives, Guess, HamiltonianDerivatives, Kinematic, Options, Pontryagin, Problem, ResidualCost, Rk4,
    Solver, StateResidual,
};

/// ẋ = a x + b u, L = ½ (q x² + r u²), φ = ½ s x(T)²: H = L + λ (a x + b u), u* = −b λ / r.
struct ScalarLq {
    a: f64,
    b: f64,
    q: f64,
    r: f64,
    s: f64,
}

impl HamiltonianDerivatives<1, 1> for ScalarLq {
    fn dynamics(&self, _t: f64, x: &Vector1<f64>, u: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(self.a * x[0] + self.b * u[0])
    }
    fn running_cost(&self, _t: f64, x: &Vector1<f64>, u: &Vector1<f64>) -> f64 {
        0.5 * (self.q * x[0] * x[0] + self.r * u[0] * u[0])
    }
    fn state_gradient(&self, _t: f64, x: &Vector1<f64>, l: &Vector1<f64>, _u: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(self.q * x[0] + self.a * l[0])
    }
    fn input_gradient(&self, _t: f64, _x: &Vector1<f64>, l: &Vector1<f64>, u: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(self.r * u[0] + self.b * l[0])
    }
    fn minimizing_input(&self, _t: f64, _x: &Vector1<f64>, l: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(-self.b * l[0] / self.r)
    }
    fn terminal_cost(&self, x: &Vector1<f64>) -> f64 {
        0.5 * self.s * x[0] * x[0]
    }
    fn terminal_gradient(&self, x: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(self.s * x[0])
    }
}

impl ScalarLq {
    /// The Riccati solution p(t) of −ṗ = 2ap − (b²/r) p² + q, p(T) = s, in closed form: with the roots
    /// p± = (a ± β) r / b², β = √(a² + b² q / r), (p − p₊)/(p − p₋) = C e^{−2β(T − t)}.
    fn riccati(&self, t: f64, t_final: f64) -> f64 {
        let beta = (self.a * self.a + self.b * self.b * self.q / self.r).sqrt();
        let plus = (self.a + beta) * self.r / (self.b * self.b);
        let minus = (self.a - beta) * self.r / (self.b * self.b);
        let c = (self.s - plus) / (self.s - minus) * (-2.0 * beta * (t_final - t)).exp();
        (plus - c * minus) / (1.0 - c)
    }
}

#[test]
fn linear_quadratic_shooting_is_the_riccati_solution() {
    let lq = ScalarLq { a: 0.8, b: 1.5, q: 2.0, r: 0.5, s: 3.0 };
    let (x0, t_final) = (Vector1::new(1.7), 4.0);
    let shooting = Pontryagin { intervals: 16, substeps: 100, ..Pontryagin::default() };
    let nodes = vec![(x0, Vector1::zeros()); shooting.intervals];
    let solution = shooting.solve(&lq, &x0, t_final, &nodes).expect("converges");
    let p0 = lq.riccati(0.0, t_final);
    let optimal = 0.5 * p0 * x0[0] * x0[0];
    let error = (solution.cost - optimal).abs() / optimal;
    println!(
        "LQ: J = {} (Riccati {optimal}), {} Newton iterations, relative {error:e}",
        solution.cost, solution.iterations
    );
    assert!(error < 1e-9, "J = {}, Riccati {optimal}", solution.cost);
    // The costate is λ(t) = p(t) x(t) along the whole solution.
    for (i, t) in solution.times.iter().enumerate() {
        let expected = lq.riccati(*t, t_final) * solution.states[i][0];
        assert!((solution.costates[i][0] - expected).abs() < 1e-8 * expected.abs().max(1.0), "t = {t}");
        let stationarity = lq.input_gradient(*t, &solution.states[i], &solution.costates[i], &solution.inputs[i]);
        assert!(stationarity[0].abs() < 1e-12, "∂H/∂u = {} at t = {t}", stationarity[0]);
    }
}

/// The Lotka-Volterra fishing problem of the mintOC library (Sager 2006), relaxed: minimise
/// ∫₀¹² (x₀ − 1)² + (x₁ − 1)² dt with ẋ₀ = x₀ − x₀x₁ − c₀x₀w, ẋ₁ = −x₁ + x₀x₁ − c₁x₁w, x(0) = (0.5, 0.7),
/// c = (0.4, 0.2), w ∈ [0, 1]. Its published optimum is 1.34408. H is affine in w: the optimal w is bang-bang with
/// a singular arc; the minimiser of H + ε w² is w = clamp(σ/(2ε), 0, 1) with the switching function
/// σ = c₀x₀λ₀ + c₁x₁λ₁, and ε → 0 by continuation. The penalty ε w² changes neither f nor ∂H/∂x, so
/// `running_cost`, used only for the reported objective, leaves it out.
struct Fishing {
    epsilon: f64,
}

const C0: f64 = 0.4;
const C1: f64 = 0.2;
const PUBLISHED: f64 = 1.34408;

impl HamiltonianDerivatives<2, 1> for Fishing {
    fn dynamics(&self, _t: f64, x: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(x[0] - x[0] * x[1] - C0 * x[0] * w[0], -x[1] + x[0] * x[1] - C1 * x[1] * w[0])
    }
    fn running_cost(&self, _t: f64, x: &Vector2<f64>, _w: &Vector1<f64>) -> f64 {
        (x[0] - 1.0).powi(2) + (x[1] - 1.0).powi(2)
    }
    fn state_gradient(&self, _t: f64, x: &Vector2<f64>, l: &Vector2<f64>, w: &Vector1<f64>) -> Vector2<f64> {
        Vector2::new(
            2.0 * (x[0] - 1.0) + l[0] * (1.0 - x[1] - C0 * w[0]) + l[1] * x[1],
            2.0 * (x[1] - 1.0) - l[0] * x[0] + l[1] * (-1.0 + x[0] - C1 * w[0]),
        )
    }
    fn input_gradient(&self, _t: f64, x: &Vector2<f64>, l: &Vector2<f64>, w: &Vector1<f64>) -> Vector1<f64> {
        Vector1::new(2.0 * self.epsilon * w[0] - C0 * x[0] * l[0] - C1 * x[1] * l[1])
    }
    fn minimizing_input(&self, _t: f64, x: &Vector2<f64>, l: &Vector2<f64>) -> Vector1<f64> {
        let sigma = C0 * x[0] * l[0] + C1 * x[1] * l[1];
        Vector1::new((sigma / (2.0 * self.epsilon)).clamp(0.0, 1.0))
    }
}

/// The objectives of the fishing problem by shooting with ε from 0.1 down to 1e-3, each solve started from the last.
/// Below 1e-3 the minimiser σ/(2ε) is so steep on the singular arc that Newton with difference Jacobians stalls;
/// at 1e-3 the objective already agrees with the published five digits.
fn fishing_by_shooting() -> Vec<(f64, lagrange::optimal::PontryaginSolution<2, 1>)> {
    let x0 = Vector2::new(0.5, 0.7);
    let shooting =
        Pontryagin { intervals: 60, substeps: 40, max_iterations: 40, tolerance: 1e-9, ..Pontryagin::default() };
    let mut nodes = vec![(x0, Vector2::zeros()); shooting.intervals];
    let mut results = Vec::new();
    for epsilon in [1e-1, 3e-2, 1e-2, 3e-3, 1e-3] {
        let solution =
            shooting.solve(&Fishing { epsilon }, &x0, 12.0, &nodes).unwrap_or_else(|e| panic!("ε = {epsilon}: {e}"));
        println!(
            "fishing, ε = {epsilon:.0e}: objective {:.6}, {} Newton iterations",
            solution.cost, solution.iterations
        );
        nodes.clone_from(&solution.nodes);
        results.push((epsilon, solution));
    }
    results
}

#[test]
fn lotka_volterra_fishing_reaches_the_published_optimum() {
    let results = fishing_by_shooting();
    // Each regularised control is admissible for the relaxed problem, so its objective lies above the optimum and
    // falls towards it as ε shrinks.
    for pair in results.windows(2) {
        assert!(pair[1].1.cost < pair[0].1.cost + 1e-9, "not decreasing in ε");
    }
    let (_, last) = results.last().expect("solves");
    // The published value has five decimals: the optimum lies within 5e-6 of it.
    assert!(last.cost > PUBLISHED - 5e-6, "below the optimum: {}", last.cost);
    assert!(last.cost - PUBLISHED < 2e-5, "objective {} vs published {PUBLISHED}", last.cost);
    // The structure: no fishing at first (w = 0), then fishing at full rate (w = 1).
    assert!(last.inputs[0][0] == 0.0, "w(0) = {}", last.inputs[0][0]);
    assert!(last.inputs.iter().any(|w| w[0] == 1.0), "never w = 1");
}

control_system! {
    /// The fishing problem's predator-prey dynamics with the harvesting rate `w`.
    pub struct PredatorPrey {
        states: [prey, predator],
        inputs: [w],
        parameters: [c0 = 0.4, c1 = 0.2],
        dynamics: [prey - prey * predator - c0 * prey * w, -predator + prey * predator - c1 * predator * w],
    }
}

/// h · ((x₀ − 1)² + (x₁ − 1)²) per step.
struct FishingCost {
    dt: f64,
}

impl Cost<2, 1> for FishingCost {
    fn value(&self, _k: usize, x: &Vector2<f64>, _u: &Vector1<f64>) -> f64 {
        self.dt * ((x[0] - 1.0).powi(2) + (x[1] - 1.0).powi(2))
    }
    fn derivatives(&self, k: usize, x: &Vector2<f64>, u: &Vector1<f64>) -> CostDerivatives<2, 1> {
        let mut d = CostDerivatives::zeros();
        d.value = self.value(k, x, u);
        d.lx = Vector2::new(2.0 * (x[0] - 1.0), 2.0 * (x[1] - 1.0)) * self.dt;
        d.lxx = lagrange::nalgebra::Matrix2::identity() * (2.0 * self.dt);
        // A tiny curvature in w keeps Quu positive definite where the dynamics' B vanishes.
        d.luu = SVector::<f64, 1>::new(1e-8 * self.dt);
        d
    }
}

#[test]
fn lotka_volterra_fishing_by_box_fddp_agrees_with_shooting() {
    let (t_final, horizon) = (12.0, 2000);
    let dt = t_final / horizon as f64;
    let x0 = Vector2::new(0.5, 0.7);
    let model = Rk4::new(Kinematic::new(PredatorPrey::new()), dt);
    let terminal = ResidualCost::quadratic(StateResidual { reference: Vector2::zeros() }, Vector2::zeros());
    let problem = Problem::new(model, FishingCost { dt }, terminal, x0, horizon)
        .with_bounds(Vector1::new(0.0), Vector1::new(1.0));
    let guess = Guess::rollout(&problem, vec![Vector1::new(0.5); horizon]).expect("a rollout");
    let solver = Solver { options: Options::box_fddp().with_max_iterations(300) };
    let solution = solver.solve(&problem, &guess).expect("converges");
    println!("fishing by box-FDDP: objective {:.6} in {} iterations", solution.cost, solution.iterations);
    // The left-rectangle rule of the running cost makes an O(h) discretisation error, about 2e-3 at h = 0.006.
    assert!((solution.cost - PUBLISHED).abs() < 5e-3, "box-FDDP objective {}", solution.cost);
    assert!(solution.us.iter().all(|w| (0.0..=1.0).contains(&w[0])));
}
