//! DDP, FDDP and the box-constrained solvers against oracles that share no code with them: the finite-horizon
//! Riccati recursion of a linear-quadratic problem, the KKT conditions of a bounded one by central differences of
//! its total cost, brute force over the active sets of a box QP; the residual costs' Jacobians against central
//! differences; and the errors with their knots and values.

use lagrange::error::DynamicsError;
use lagrange::nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector1, Vector2, Vector3, Vector4};
use lagrange::optimal::{
    Activation, BoxQpOptions, ControlResidual, Cost, CostDerivatives, CostSum, DiscreteModel, FramePlacement,
    FrameTranslation, Guess, OcpError, Problem, Residual, ResidualCost, Solver, StateResidual, StepJacobians, box_qp,
    log3,
};

/// A discrete double integrator x' = A x + B u (position, velocity; force), a linear model written by hand.
struct DoubleIntegrator {
    dt: f64,
}

impl DoubleIntegrator {
    fn matrices(&self) -> (Matrix2<f64>, SMatrix<f64, 2, 1>) {
        let h = self.dt;
        (Matrix2::new(1.0, h, 0.0, 1.0), SMatrix::<f64, 2, 1>::new(0.5 * h * h, h))
    }
}

impl DiscreteModel<2, 1> for DoubleIntegrator {
    type Scalar = f64;

    fn step(&self, _k: usize, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, DynamicsError> {
        let (a, b) = self.matrices();
        Ok(a * x + b * u)
    }

    fn step_jacobians(
        &self,
        k: usize,
        x: &Vector2<f64>,
        u: &Vector1<f64>,
    ) -> Result<StepJacobians<f64, 2, 1>, DynamicsError> {
        let (a, b) = self.matrices();
        Ok(StepJacobians { next: self.step(k, x, u)?, fx: a, fu: b })
    }
}

const Q: [f64; 2] = [1.0, 0.1];
const R: f64 = 0.01;
const QF: [f64; 2] = [100.0, 10.0];

fn lq_problem(horizon: usize) -> Problem<DoubleIntegrator, CostSum<2, 1>, CostSum<2, 1>, 2, 1> {
    let running = CostSum::new()
        .with("x", 1.0, ResidualCost::quadratic(StateResidual { reference: Vector2::zeros() }, Vector2::from(Q)))
        .with("u", R, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }));
    let terminal = CostSum::new().with(
        "x",
        1.0,
        ResidualCost::quadratic(StateResidual { reference: Vector2::zeros() }, Vector2::from(QF)),
    );
    Problem::new(DoubleIntegrator { dt: 0.1 }, running, terminal, Vector2::new(1.0, -0.5), horizon)
}

/// The optimal cost ½ x₀ᵀ P₀ x₀ and the first gain of the finite-horizon LQR by the backward Riccati recursion
/// P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA, P_T = Q_f.
fn riccati(horizon: usize, x0: Vector2<f64>) -> (f64, Vec<SMatrix<f64, 1, 2>>) {
    let (a, b) = DoubleIntegrator { dt: 0.1 }.matrices();
    let q = Matrix2::from_diagonal(&Vector2::from(Q));
    let mut p = Matrix2::from_diagonal(&Vector2::from(QF));
    let mut gains = vec![SMatrix::<f64, 1, 2>::zeros(); horizon];
    for t in (0..horizon).rev() {
        let s = R + (b.transpose() * p * b)[(0, 0)];
        let k = (b.transpose() * p * a) / s;
        gains[t] = k;
        p = q + a.transpose() * p * a - a.transpose() * p * b * k;
    }
    (0.5 * (x0.transpose() * p * x0)[(0, 0)], gains)
}

#[test]
fn ddp_on_a_linear_quadratic_problem_is_the_riccati_solution() {
    let horizon = 50;
    let problem = lq_problem(horizon);
    let (optimal, gains) = riccati(horizon, problem.x0);
    for solver in [Solver::ddp(), Solver::fddp()] {
        let guess = Guess::rollout(&problem, vec![Vector1::zeros(); horizon]).expect("a rollout");
        let solution = solver.solve(&problem, &guess).expect("converges");
        let error = (solution.cost - optimal).abs() / optimal;
        assert!(error < 1e-12, "{:?}: J = {}, Riccati {optimal}: {error:e}", solver.options.method, solution.cost);
        // One Newton step solves a quadratic problem; the second iteration sees the zero expected improvement.
        assert!(solution.iterations <= 2, "{} iterations", solution.iterations);
        // The controls are the Riccati feedback along the optimal states.
        for t in 0..horizon {
            let u = -(gains[t] * solution.xs[t])[(0, 0)];
            assert!((solution.us[t][0] - u).abs() < 1e-9, "knot {t}: u = {}, Riccati {u}", solution.us[t][0]);
            // The regularisation μ = 1e-9 in Vxx and Quu (R = 0.01) moves the gains by about μ/R relative.
            assert!(
                (solution.gains[t] - gains[t]).amax() < 1e-6 * gains[t].amax(),
                "knot {t}: gain {:?} vs {:?}",
                solution.gains[t],
                gains[t]
            );
        }
    }
}

#[test]
fn fddp_closes_the_gaps_of_an_infeasible_guess() {
    let horizon = 50;
    let problem = lq_problem(horizon);
    let (optimal, _) = riccati(horizon, problem.x0);
    // States nowhere near a rollout, x₀ included.
    let xs: Vec<Vector2<f64>> =
        (0..=horizon).map(|k| Vector2::new((k as f64).sin() * 3.0, (k as f64 * 0.37).cos())).collect();
    let guess = Guess::trajectory(xs, vec![Vector1::new(2.0); horizon]);
    for solver in [Solver::fddp(), Solver::ddp()] {
        let solution = solver.solve(&problem, &guess).expect("converges");
        assert!(solution.log[0].gaps > 1.0, "the guess has gaps");
        assert!(solution.gaps < 1e-12, "gaps left: {:e}", solution.gaps);
        assert!((solution.xs[0] - problem.x0).amax() == 0.0);
        let error = (solution.cost - optimal).abs() / optimal;
        assert!(error < 1e-12, "{:?}: J = {}, Riccati {optimal}", solver.options.method, solution.cost);
    }
}

/// The KKT conditions of min J(u) over lower ≤ u ≤ upper at the solver's controls, the gradient by central
/// differences of the rolled-out total cost: zero where a control is free, pointing outwards where it is at a bound.
#[test]
fn box_fddp_meets_the_kkt_conditions_of_a_bounded_problem() {
    let horizon = 40;
    let limit = 1.5;
    let problem = lq_problem(horizon).with_bounds(Vector1::new(-limit), Vector1::new(limit));
    for solver in [Solver::box_fddp(), Solver::box_ddp()] {
        let guess = Guess::rollout(&problem, vec![Vector1::zeros(); horizon]).expect("a rollout");
        let solution = solver.solve(&problem, &guess).expect("converges");
        let total = |us: &[Vector1<f64>]| {
            let xs = problem.rollout(us).expect("a rollout");
            problem.cost(&xs, us).expect("a cost")
        };
        let mut clamped = 0;
        for t in 0..horizon {
            let h = 1e-6;
            let (mut plus, mut minus) = (solution.us.clone(), solution.us.clone());
            plus[t][0] += h;
            minus[t][0] -= h;
            let gradient = (total(&plus) - total(&minus)) / (2.0 * h);
            let u = solution.us[t][0];
            assert!(u.abs() <= limit, "knot {t}: u = {u} outside the bounds");
            if u <= -limit + 1e-9 {
                clamped += 1;
                assert!(gradient > -1e-5, "knot {t}: at the lower bound with gradient {gradient}");
            } else if u >= limit - 1e-9 {
                clamped += 1;
                assert!(gradient < 1e-5, "knot {t}: at the upper bound with gradient {gradient}");
            } else {
                assert!(gradient.abs() < 1e-4, "knot {t}: free with gradient {gradient}");
            }
        }
        assert!(clamped >= 2, "the bound is active at {clamped} knots only");
        let (unbounded, _) = riccati(horizon, problem.x0);
        assert!(solution.cost > unbounded, "the bound costs something");
    }
}

#[test]
fn box_qp_matches_brute_force_over_the_active_sets() {
    let h = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, -0.7, 0.5, -0.7, 2.0);
    let lower = Vector3::new(-1.0, -0.2, -1.0);
    let upper = Vector3::new(1.0, 0.3, 0.1);
    for q in [Vector3::new(1.0, -2.0, 3.0), Vector3::new(-5.0, 0.4, -0.2), Vector3::new(0.1, 0.1, 0.1)] {
        let objective = |x: &Vector3<f64>| 0.5 * x.dot(&(h * x)) + q.dot(x);
        // Every assignment of each component to lower, upper or free; the free part solved exactly.
        let mut best = f64::INFINITY;
        let mut best_x = Vector3::zeros();
        for code in 0..27 {
            let state = [code % 3, (code / 3) % 3, code / 9];
            let free: Vec<usize> = (0..3).filter(|&i| state[i] == 2).collect();
            let mut x = Vector3::zeros();
            for i in 0..3 {
                x[i] = match state[i] {
                    0 => lower[i],
                    1 => upper[i],
                    _ => 0.0,
                };
            }
            if !free.is_empty() {
                let n = free.len();
                let hf = lagrange::nalgebra::DMatrix::from_fn(n, n, |a, b| h[(free[a], free[b])]);
                let rhs = lagrange::nalgebra::DVector::from_fn(n, |a, _| {
                    -(q[free[a]] + (0..3).filter(|j| state[*j] != 2).map(|j| h[(free[a], j)] * x[j]).sum::<f64>())
                });
                let y = hf.lu().solve(&rhs).expect("positive definite");
                for (a, &i) in free.iter().enumerate() {
                    x[i] = y[a];
                }
            }
            if (0..3).all(|i| x[i] >= lower[i] - 1e-12 && x[i] <= upper[i] + 1e-12) && objective(&x) < best {
                best = objective(&x);
                best_x = x;
            }
        }
        let options = BoxQpOptions { gradient_tolerance: 1e-12, ..BoxQpOptions::default() };
        let solution = box_qp(&h, &q, &lower, &upper, &Vector3::zeros(), &options).expect("positive definite");
        assert!((solution.x - best_x).amax() < 1e-10, "box QP {:?}, brute force {best_x:?}", solution.x);
    }
}

/// A planar two-link arm in the x-y plane of ℝ³ (unit links), as a frame closure: the tip's position, rotation
/// about z and world-aligned Jacobian.
fn arm(q: &Vector2<f64>) -> (Matrix3<f64>, Vector3<f64>, SMatrix<f64, 6, 2>) {
    let (a, b) = (q[0], q[0] + q[1]);
    let p = Vector3::new(a.cos() + b.cos(), a.sin() + b.sin(), 0.0);
    let r = *lagrange::nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), b).matrix();
    let mut j = SMatrix::<f64, 6, 2>::zeros();
    j[(0, 0)] = -a.sin() - b.sin();
    j[(0, 1)] = -b.sin();
    j[(1, 0)] = a.cos() + b.cos();
    j[(1, 1)] = b.cos();
    j[(5, 0)] = 1.0;
    j[(5, 1)] = 1.0;
    (r, p, j)
}

fn check_residual_jacobian<Rs: Residual<NR, 4, 1>, const NR: usize>(name: &str, residual: &Rs, x: Vector4<f64>) {
    let u = Vector1::new(0.3);
    let (_, rx, _) = residual.jacobians(0, &x, &u);
    let h = 1e-6;
    for j in 0..4 {
        let (mut plus, mut minus) = (x, x);
        plus[j] += h;
        minus[j] -= h;
        let column = (residual.residual(0, &plus, &u) - residual.residual(0, &minus, &u)) / (2.0 * h);
        let error = (rx.column(j) - column).amax();
        assert!(error < 1e-8, "{name}: column {j} off by {error:e}");
    }
}

#[test]
fn frame_residual_jacobians_match_differences() {
    let x = Vector4::new(0.4, 1.1, 0.2, -0.3);
    let translation = FrameTranslation {
        frame: |q: &Vector2<f64>| {
            let (_, p, j) = arm(q);
            (p, j.fixed_rows::<3>(0).into_owned())
        },
        target: Vector3::new(0.5, 1.0, 0.0),
    };
    check_residual_jacobian("translation", &translation, x);
    let target = *lagrange::nalgebra::Rotation3::from_euler_angles(0.2, -0.1, 2.5).matrix();
    let placement =
        FramePlacement { frame: arm, target_rotation: target, target_position: Vector3::new(0.5, 1.0, 0.1) };
    check_residual_jacobian("placement", &placement, x);
    // Near the identity the rotation error is small and the series branch of J_r⁻¹ is taken.
    let near = FramePlacement {
        frame: arm,
        target_rotation: *lagrange::nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), 1.5 + 1e-5).matrix(),
        target_position: Vector3::zeros(),
    };
    check_residual_jacobian("placement near its target", &near, x);
}

/// A residual that forwards only `residual` and `jacobians`, so that its cost takes the provided, dense
/// `add_cost_derivatives`: the oracle of the structured ones.
struct Dense<'a, Rs>(&'a Rs);

impl<Rs: Residual<NR, 4, 1>, const NR: usize> Residual<NR, 4, 1> for Dense<'_, Rs> {
    fn residual(&self, k: usize, x: &Vector4<f64>, u: &Vector1<f64>) -> SVector<f64, NR> {
        self.0.residual(k, x, u)
    }

    fn jacobians(
        &self,
        k: usize,
        x: &Vector4<f64>,
        u: &Vector1<f64>,
    ) -> (SVector<f64, NR>, SMatrix<f64, NR, 4>, SMatrix<f64, NR, 1>) {
        self.0.jacobians(k, x, u)
    }
}

/// The structured `add_cost_derivatives` of a residual (diagonal, one block) against the dense products, onto a
/// non-zero accumulator with a weight, for a quadratic and a barrier activation.
fn check_structured_derivatives<Rs: Residual<NR, 4, 1>, const NR: usize>(name: &str, residual: &Rs) {
    let (x, u) = (Vector4::new(0.4, 1.1, 0.2, -0.3), Vector1::new(0.3));
    let weights = SVector::<f64, NR>::from_fn(|i, _| 0.5 + i as f64);
    let activations = [
        Activation::Quadratic { weights },
        Activation::QuadraticBarrier { lower: SVector::repeat(-0.2), upper: SVector::repeat(0.1), weights },
    ];
    for activation in &activations {
        let mut start = CostDerivatives::<4, 1>::zeros();
        start.value = 0.7;
        start.lx = Vector4::new(0.1, -0.2, 0.3, 0.4);
        start.lxx = SMatrix::from_fn(|i, j| 1.0 / (1.0 + i as f64 + j as f64));
        start.lu = Vector1::new(-0.5);
        let (mut ours, mut dense) = (start, start);
        residual.add_cost_derivatives(0, &x, &u, activation, 0.3, &mut ours);
        Dense(residual).add_cost_derivatives(0, &x, &u, activation, 0.3, &mut dense);
        assert!((ours.value - dense.value).abs() < 1e-15, "{name}: value");
        for (what, a, b) in [
            ("lx", ours.lx.as_slice(), dense.lx.as_slice()),
            ("lu", ours.lu.as_slice(), dense.lu.as_slice()),
            ("lxx", ours.lxx.as_slice(), dense.lxx.as_slice()),
            ("lxu", ours.lxu.as_slice(), dense.lxu.as_slice()),
            ("luu", ours.luu.as_slice(), dense.luu.as_slice()),
        ] {
            let error = a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
            assert!(error < 1e-14, "{name}: {what} off by {error:e}");
        }
    }
}

#[test]
fn structured_residual_derivatives_match_the_dense_products() {
    check_structured_derivatives("state", &StateResidual { reference: Vector4::new(0.1, 0.2, -0.3, 0.0) });
    check_structured_derivatives("control", &ControlResidual { reference: Vector1::new(0.1) });
    let translation = FrameTranslation {
        frame: |q: &Vector2<f64>| {
            let (_, p, j) = arm(q);
            (p, j.fixed_rows::<3>(0).into_owned())
        },
        target: Vector3::new(0.5, 1.0, 0.0),
    };
    check_structured_derivatives("translation", &translation);
    let target = *lagrange::nalgebra::Rotation3::from_euler_angles(0.2, -0.1, 2.5).matrix();
    let placement =
        FramePlacement { frame: arm, target_rotation: target, target_position: Vector3::new(0.5, 1.0, 0.1) };
    check_structured_derivatives("placement", &placement);
}

#[test]
fn log3_inverts_the_exponential_map() {
    for (axis, angle) in [
        (Vector3::new(1.0, 2.0, -0.5), 0.7),
        (Vector3::new(0.0, 0.0, 1.0), 1e-8),
        (Vector3::new(0.3, -1.0, 0.2), std::f64::consts::PI - 1e-6),
        (Vector3::new(-0.2, 0.5, 1.0), std::f64::consts::PI - 1e-2),
        (Vector3::new(1.0, 1.0, 1.0), 3.0),
    ] {
        let e = axis.normalize() * angle;
        let r = *lagrange::nalgebra::Rotation3::new(e).matrix();
        let back = log3(&r);
        assert!((back - e).amax() < 1e-9 * angle.max(1.0), "log3 of exp({e:?}) = {back:?}");
    }
}

#[test]
fn quadratic_barrier_is_zero_inside_and_quadratic_outside() {
    let activation = Activation::QuadraticBarrier {
        lower: Vector2::new(-1.0, 0.0),
        upper: Vector2::new(1.0, 2.0),
        weights: Vector2::new(2.0, 3.0),
    };
    let (value, gradient, hessian) = activation.evaluate(&Vector2::new(0.5, 1.0));
    assert_eq!((value, gradient, hessian), (0.0, Vector2::zeros(), Vector2::zeros()));
    let r = Vector2::new(1.5, -0.5);
    let (value, gradient, hessian) = activation.evaluate(&r);
    assert!((value - (0.5 * 2.0 * 0.25 + 0.5 * 3.0 * 0.25)).abs() < 1e-15);
    assert_eq!(gradient, Vector2::new(2.0 * 0.5, 3.0 * -0.5));
    assert_eq!(hessian, Vector2::new(2.0, 3.0));
}

/// A cost that is NaN beyond a position, to provoke the error.
struct Poisoned;

impl Cost<2, 1> for Poisoned {
    fn value(&self, k: usize, x: &Vector2<f64>, u: &Vector1<f64>) -> f64 {
        if k == 7 { f64::NAN } else { x.norm_squared() + 0.5 * u.norm_squared() }
    }

    fn derivatives(&self, k: usize, x: &Vector2<f64>, u: &Vector1<f64>) -> CostDerivatives<2, 1> {
        let mut d = CostDerivatives::zeros();
        d.value = self.value(k, x, u);
        d.lx = x * 2.0;
        d.lu = *u;
        d.lxx = Matrix2::identity() * 2.0;
        d.luu = SMatrix::identity();
        d
    }
}

/// A model whose step fails at knot 5.
struct Failing;

impl DiscreteModel<2, 1> for Failing {
    type Scalar = f64;

    fn step(&self, k: usize, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, DynamicsError> {
        if k == 5 {
            return Err(DynamicsError::NonFiniteOutput { index: 1, value: f64::INFINITY });
        }
        DoubleIntegrator { dt: 0.1 }.step(k, x, u)
    }

    fn step_jacobians(
        &self,
        k: usize,
        x: &Vector2<f64>,
        u: &Vector1<f64>,
    ) -> Result<StepJacobians<f64, 2, 1>, DynamicsError> {
        let (a, b) = DoubleIntegrator { dt: 0.1 }.matrices();
        Ok(StepJacobians { next: self.step(k, x, u)?, fx: a, fu: b })
    }
}

#[test]
fn bad_input_is_an_error_with_its_knot_and_values() {
    let horizon = 10;
    let bounded = lq_problem(horizon).with_bounds(Vector1::new(1.0), Vector1::new(-1.0));
    let error = Solver::box_fddp().solve(&bounded, &Guess::zero(horizon)).unwrap_err();
    assert_eq!(error, OcpError::InvalidBounds { index: 0, lower: 1.0, upper: -1.0 });

    let poisoned = Problem::new(DoubleIntegrator { dt: 0.1 }, Poisoned, Poisoned, Vector2::new(1.0, 0.0), horizon);
    let error = Solver::fddp().solve(&poisoned, &Guess::zero(horizon)).unwrap_err();
    assert!(matches!(error, OcpError::NonFiniteCost { knot: 7, value } if value.is_nan()), "{error:?}");

    let failing = Problem::new(Failing, Poisoned, Poisoned, Vector2::new(1.0, 0.0), 4);
    let short = Solver::fddp().solve(&failing, &Guess::zero(4));
    assert!(short.is_ok(), "knot 5 is beyond a horizon of 4: {short:?}");
    let failing = Problem { horizon, ..failing };
    let error = Solver::fddp().solve(&failing, &Guess::zero(horizon)).unwrap_err();
    assert!(matches!(error, OcpError::Dynamics { knot: 5, .. }), "{error:?}");
    let error = failing.rollout(&vec![Vector1::zeros(); horizon]).unwrap_err();
    assert!(matches!(error, OcpError::Dynamics { knot: 5, .. }), "{error:?}");

    let error = Solver::fddp().solve(&lq_problem(horizon), &Guess::zero(horizon - 1)).unwrap_err();
    assert_eq!(error, OcpError::GuessLength { what: "states", expected: horizon + 1, found: horizon });

    let mut guess = Guess::zero(horizon);
    guess.us[3][0] = f64::NAN;
    let error = Solver::fddp().solve(&lq_problem(horizon), &guess).unwrap_err();
    assert!(matches!(error, OcpError::InvalidArgument { name: "guess.us", .. }), "{error:?}");

    // One iteration from an infeasible guess cannot meet the stopping test: the error says how far it got.
    let solver = Solver { options: lagrange::optimal::Options::fddp().with_max_iterations(1) };
    let xs: Vec<Vector2<f64>> = (0..=horizon).map(|k| Vector2::new(k as f64, 1.0)).collect();
    let error =
        solver.solve(&lq_problem(horizon), &Guess::trajectory(xs, vec![Vector1::zeros(); horizon])).unwrap_err();
    match error {
        OcpError::NotConverged { iterations, cost, step, .. } => {
            assert_eq!(iterations, 1);
            assert!(cost.is_finite() && step > 0.0);
        }
        other => panic!("{other:?}"),
    }
}
