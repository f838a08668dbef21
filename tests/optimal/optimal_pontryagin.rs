//! Pontryagin's principle on Hamiltonians that `control_system!` derives at compile time, solved by multiple
//! shooting: a scalar linear-quadratic problem against the closed-form solution of its Riccati equation, a
//! double integrator against its matrix Riccati equation integrated by code of its own, the Lotka-Volterra fishing
//! problem with a bounded harvesting rate against its published optimum and against our box-FDDP on the same
//! problem (a direct method sharing nothing with the shooting solver but the declaration's dynamics), and the
//! generated ∂H/∂x, ∂H/∂u, ∂²H/∂u², ∂φ/∂x against central differences of H = L + λᵀf and φ themselves.

use lagrange::control_system;
use lagrange::nalgebra::{Matrix2, SMatrix, SVector, Vector1, Vector2, Vector3};
use lagrange::optimal::{
    Cost, CostDerivatives, Guess, HamiltonianDerivatives, Kinematic, OcpError, Options, Pontryagin, PontryaginSolution,
    Problem, ResidualCost, Rk4, Solver, StateResidual,
};

control_system! {
    /// ẋ = a x + b u with L = ½ (q x² + r u²) and φ = ½ s x(T)².
    pub struct ScalarLq {
        states: [x],
        inputs: [u],
        parameters: [a = 0.8, b = 1.5, q = 2.0, r = 0.5, s = 3.0],
        dynamics: [a * x + b * u],
        running_cost: 0.5 * (q * x * x + r * u * u),
        terminal_cost: 0.5 * s * x * x,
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
fn linear_quadratic_shooting_through_the_macro_is_the_riccati_solution() {
    let lq = ScalarLq::new();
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
    // The costate is λ(t) = p(t) x(t) and the control u = −b p x / r along the whole solution.
    for (i, t) in solution.times.iter().enumerate() {
        let (x, lambda, u) = (solution.states[i][0], solution.costates[i][0], solution.inputs[i][0]);
        let p = lq.riccati(*t, t_final);
        assert!((lambda - p * x).abs() < 1e-8 * (p * x).abs().max(1.0), "λ at t = {t}");
        assert!((u + lq.b * p * x / lq.r).abs() < 1e-8, "u at t = {t}");
        let stationarity = lq.input_gradient(*t, &solution.states[i], &solution.costates[i], &solution.inputs[i]);
        assert!(stationarity[0].abs() < 1e-12, "∂H/∂u = {} at t = {t}", stationarity[0]);
    }
}

#[test]
fn a_hamiltonian_concave_in_the_input_is_an_error_with_its_time() {
    let lq = ScalarLq { r: -0.5, ..ScalarLq::new() };
    let x0 = Vector1::new(1.0);
    let shooting = Pontryagin { intervals: 4, substeps: 10, ..Pontryagin::default() };
    let nodes = vec![(x0, Vector1::zeros()); shooting.intervals];
    match shooting.solve(&lq, &x0, 1.0, &nodes) {
        Err(OcpError::HamiltonianNotConvex { t, value }) => assert!(t == 0.0 && value == -0.5, "t = {t}, {value}"),
        other => panic!("expected a non-convex Hamiltonian, got {other:?}"),
    }
}

control_system! {
    /// A double integrator (position, velocity; force) with L = ½ (xᵀQx + r u²), φ = ½ xᵀSx.
    pub struct DoubleIntegratorLq {
        states: [p, v],
        inputs: [f],
        parameters: [q1 = 1.0, q2 = 0.5, r = 0.2, s1 = 4.0, s2 = 1.0],
        dynamics: [v, f],
        running_cost: 0.5 * (q1 * p * p + q2 * v * v + r * f * f),
        terminal_cost: 0.5 * (s1 * p * p + s2 * v * v),
    }
}

/// The matrix Riccati equation −Ṗ = AᵀP + PA − PBR⁻¹BᵀP + Q, P(T) = S, integrated backwards from T to 0 by RK4 with
/// `steps` steps: code of its own, written from the equation, sharing nothing with the shooting solver.
fn riccati_backwards(sys: &DoubleIntegratorLq, t_final: f64, steps: usize) -> Matrix2<f64> {
    let a = Matrix2::new(0.0, 1.0, 0.0, 0.0);
    let b = Vector2::new(0.0, 1.0);
    let q = Matrix2::new(sys.q1, 0.0, 0.0, sys.q2);
    let rate = |p: &Matrix2<f64>| -> Matrix2<f64> {
        // dP/dτ with τ = T − t.
        a.transpose() * p + p * a - p * b * b.transpose() * p / sys.r + q
    };
    let mut p = Matrix2::new(sys.s1, 0.0, 0.0, sys.s2);
    let h = t_final / steps as f64;
    for _ in 0..steps {
        let k1 = rate(&p);
        let k2 = rate(&(p + k1 * (h / 2.0)));
        let k3 = rate(&(p + k2 * (h / 2.0)));
        let k4 = rate(&(p + k3 * h));
        p += (k1 + (k2 + k3) * 2.0 + k4) * (h / 6.0);
    }
    p
}

#[test]
fn double_integrator_shooting_is_the_matrix_riccati_solution() {
    let sys = DoubleIntegratorLq::new();
    let (x0, t_final) = (Vector2::new(1.0, -0.5), 3.0);
    let shooting = Pontryagin { intervals: 12, substeps: 100, ..Pontryagin::default() };
    let nodes = vec![(x0, Vector2::zeros()); shooting.intervals];
    let solution = shooting.solve(&sys, &x0, t_final, &nodes).expect("converges");
    let p0 = riccati_backwards(&sys, t_final, 20_000);
    let optimal = 0.5 * x0.dot(&(p0 * x0));
    let error = (solution.cost - optimal).abs() / optimal;
    println!("double integrator: J = {} (Riccati {optimal}), relative {error:e}", solution.cost);
    assert!(error < 1e-9, "J = {}, Riccati {optimal}", solution.cost);
    // λ(0) = P(0) x(0).
    let lambda0 = p0 * x0;
    assert!((solution.costates[0] - lambda0).amax() < 1e-8, "λ(0) = {}, P x = {lambda0}", solution.costates[0]);
}

control_system! {
    /// The Lotka-Volterra fishing problem of the mintOC library (Sager 2006), relaxed: the predator-prey system
    /// harvested at the rate `w` ∈ [0, 1], steered towards the equilibrium (1, 1).
    pub struct Fishing {
        states: [prey, predator],
        inputs: [w],
        parameters: [c0 = 0.4, c1 = 0.2, w_max = 1.0],
        dynamics: [prey - prey * predator - c0 * prey * w, -predator + prey * predator - c1 * predator * w],
        running_cost: (prey - 1.0).powi(2) + (predator - 1.0).powi(2),
        bounds: [0.0..=w_max],
    }
}

/// The published optimum of the relaxed fishing problem (mintOC, "Lotka Volterra fishing problem": 1.34408).
const PUBLISHED: f64 = 1.34408;

/// The objectives of the fishing problem over [0, 12] from x(0) = (0.5, 0.7) by shooting, with the regularisation
/// ε from 0.1 down to 1e-3, each solve started from the last. H is affine in w, so its minimiser is bang-bang with
/// a singular arc; that of H + ε w² is a smooth saturation. Below 1e-3 it is so steep on the singular arc that
/// Newton with difference Jacobians stalls; at 1e-3 the objective already agrees with the published five digits.
/// Twenty RK4 steps of 0.01 per interval: the objectives agree with those of forty steps of 0.005 to 10⁻⁶ at every
/// ε, five times closer than the window around the published value, at half the cost of the difference Jacobians.
fn fishing_by_shooting() -> Vec<(f64, PontryaginSolution<2, 1>)> {
    let x0 = Vector2::new(0.5, 0.7);
    let system = Fishing::new();
    let mut shooting =
        Pontryagin { intervals: 60, substeps: 20, max_iterations: 40, tolerance: 1e-9, ..Pontryagin::default() };
    let mut nodes = vec![(x0, Vector2::zeros()); shooting.intervals];
    let mut results = Vec::new();
    for epsilon in [1e-1, 3e-2, 1e-2, 3e-3, 1e-3] {
        shooting.input_regularization = epsilon;
        let solution = shooting.solve(&system, &x0, 12.0, &nodes).unwrap_or_else(|e| panic!("ε = {epsilon}: {e}"));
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
    // The structure: no fishing at first (w = 0), then fishing at full rate (w = 1), always within the bounds.
    assert!(last.inputs[0][0] == 0.0, "w(0) = {}", last.inputs[0][0]);
    assert!(last.inputs.iter().any(|w| w[0] == 1.0), "never w = 1");
    assert!(last.inputs.iter().all(|w| (0.0..=1.0).contains(&w[0])));
}

#[test]
fn the_declared_bounds_are_the_generated_ones_and_bad_bounds_are_an_error() {
    let fishing = Fishing { w_max: 0.75, ..Fishing::new() };
    assert_eq!(fishing.input_lower_bounds(), Vector1::new(0.0));
    assert_eq!(fishing.input_upper_bounds(), Vector1::new(0.75));
    // No `bounds:`: unbounded on both sides.
    let lq = ScalarLq::new();
    assert_eq!((lq.input_lower_bounds()[0], lq.input_upper_bounds()[0]), (f64::NEG_INFINITY, f64::INFINITY));
    let inverted = Fishing { w_max: -1.0, ..Fishing::new() };
    let x0 = Vector2::new(0.5, 0.7);
    let shooting = Pontryagin { intervals: 2, ..Pontryagin::default() };
    let result = shooting.solve(&inverted, &x0, 1.0, &[(x0, Vector2::zeros()); 2]);
    assert_eq!(result.err(), Some(OcpError::InvalidBounds { index: 0, lower: 0.0, upper: -1.0 }));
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
        d.lxx = Matrix2::identity() * (2.0 * self.dt);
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
    // The same declaration: its `ControlSystem` side, discretised by RK4.
    let model = Rk4::new(Kinematic::new(Fishing::new()), dt);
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

control_system! {
    /// A unicycle with a cost non-linear in everything, two inputs coupled in L, and a terminal cost: a test bed
    /// for every generated derivative.
    pub struct CoupledUnicycle {
        states: [px, py, th],
        inputs: [v, om],
        parameters: [k = 0.7],
        let speed = v * (1.0 + k * px * px);
        dynamics: [speed * cos(th), speed * sin(th), om * v],
        running_cost: v * v + om * om * (1.0 + px * px) + exp(py) * v * om + sin(th) * v * v * om,
        terminal_cost: px * px * py + cos(th) * k,
    }
}

/// The central difference of `f` along coordinate `i` of a vector, step `h`.
fn central<const N: usize>(f: impl Fn(&SVector<f64, N>) -> f64, at: &SVector<f64, N>, i: usize, h: f64) -> f64 {
    let (mut plus, mut minus) = (*at, *at);
    plus[i] += h;
    minus[i] -= h;
    (f(&plus) - f(&minus)) / (2.0 * h)
}

#[test]
fn generated_derivatives_match_central_differences_of_the_hamiltonian() {
    let sys = CoupledUnicycle::new();
    let h = 1e-5;
    // A few points spread over the space, from a fixed linear congruential sequence.
    let mut seed = 12345u64;
    let mut next = || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((seed >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    };
    for _ in 0..20 {
        let x = Vector3::new(next(), next(), 3.0 * next());
        let lambda = Vector3::new(next(), next(), next()) * 2.0;
        let u = Vector2::new(next(), next()) * 1.5;
        let t = 0.3;
        let hx = sys.state_gradient(t, &x, &lambda, &u);
        let hu = sys.input_gradient(t, &x, &lambda, &u);
        let huu = sys.input_hessian(t, &x, &lambda, &u);
        for i in 0..3 {
            let fd = central(|x| sys.hamiltonian(t, x, &lambda, &u), &x, i, h);
            assert!((hx[i] - fd).abs() < 1e-8 * (1.0 + fd.abs()), "∂H/∂x{i}: {} vs {fd}", hx[i]);
            // ∂H/∂λ = f: the costate's side of H is the state rate.
            let fl = central(|l| sys.hamiltonian(t, &x, l, &u), &lambda, i, h);
            assert!((sys.state_rate(t, &x, &u)[i] - fl).abs() < 1e-8 * (1.0 + fl.abs()), "∂H/∂λ{i}");
            let fphi = central(|x| sys.terminal_cost(x), &x, i, h);
            let gphi = sys.terminal_gradient(&x)[i];
            assert!((gphi - fphi).abs() < 1e-8 * (1.0 + fphi.abs()), "∂φ/∂x{i}: {gphi} vs {fphi}");
        }
        for j in 0..2 {
            let fd = central(|u| sys.hamiltonian(t, &x, &lambda, u), &u, j, h);
            assert!((hu[j] - fd).abs() < 1e-8 * (1.0 + fd.abs()), "∂H/∂u{j}: {} vs {fd}", hu[j]);
            for k in 0..2 {
                // The second derivative by differences of H's own first differences, not of the generated gradient.
                let dk = |u: &Vector2<f64>| central(|w| sys.hamiltonian(t, &x, &lambda, w), u, k, 1e-4);
                let fd2 = central(dk, &u, j, 1e-4);
                assert!(
                    (huu[(j, k)] - fd2).abs() < 1e-5 * (1.0 + fd2.abs()),
                    "∂²H/∂u{j}∂u{k}: {} vs {fd2}",
                    huu[(j, k)]
                );
            }
        }
        assert_eq!(huu, huu.transpose());
    }
    // The generated Hessian of a problem the Lotka-Volterra declaration makes affine in w is zero.
    let fishing = Fishing::new();
    let zero = fishing.input_hessian(0.0, &Vector2::new(0.3, 0.4), &Vector2::new(1.0, 2.0), &Vector1::new(0.5));
    assert_eq!(zero, SMatrix::<f64, 1, 1>::zeros());
}
