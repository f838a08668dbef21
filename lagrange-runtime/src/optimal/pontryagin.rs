//! Pontryagin's maximum principle by multiple shooting: the two-point boundary-value problem of the state and
//! costate, with the control minimising the Hamiltonian.

use nalgebra::{DMatrix, DVector, SMatrix, SVector};

use crate::optimal::boxqp::{BoxQpOptions, box_qp};
use crate::optimal::error::OcpError;
use crate::scalar::{Real, constant};

/// The Hamiltonian H(t, x, λ, u) = L(t, x, u) + λᵀ f(t, x, u) of an optimal-control problem
/// min ∫₀^T L dt + φ(x(T)) subject to ẋ = f(t, x, u), x(0) = x₀, lower ≤ u(t) ≤ upper, through the derivatives the
/// maximum principle needs.
///
/// `control_system!` generates it, derived symbolically, for a declaration with `running_cost:` (and optionally
/// `terminal_cost:` and `bounds:`); by hand, it is the model, the cost and their first derivatives and ∂²H/∂u². The
/// necessary conditions are
///
/// ```text
/// ẋ = ∂H/∂λ = f,   λ̇ = −∂H/∂x = −∂L/∂x − (∂f/∂x)ᵀ λ,   u = argmin_{lower ≤ u ≤ upper} H(t, x, λ, u),
/// x(0) = x₀,       λ(T) = ∂φ/∂x(x(T)),
/// ```
///
/// so that ∂H/∂u = 0 where the minimiser is interior, and u sits on a bound where ∂H/∂u pushes outwards. The solver
/// finds the minimiser by Newton's method on the box from ∂H/∂u and ∂²H/∂u² ([`Pontryagin::minimizing_input`]),
/// which needs ∂²H/∂u² positive definite there (or made so by [`Pontryagin::input_regularization`]).
///
/// Generated code is generic over the scalar; [`Pontryagin`] solves with `Scalar = f64`.
pub trait HamiltonianDerivatives<const NX: usize, const NU: usize> {
    /// The scalar type of the states, costates and inputs.
    type Scalar: Real;

    /// ∂H/∂λ = f(t, x, u), the state's rate.
    fn state_rate(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, NX>;

    /// The running cost L(t, x, u).
    fn running_cost(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Self::Scalar;

    /// ∂H/∂x = ∂L/∂x + (∂f/∂x)ᵀ λ, so that λ̇ = −∂H/∂x.
    fn state_gradient(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        costate: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, NX>;

    /// ∂H/∂u = ∂L/∂u + (∂f/∂u)ᵀ λ, zero at an interior minimiser.
    fn input_gradient(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        costate: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, NU>;

    /// ∂²H/∂u² = ∂²L/∂u² + Σᵢ λᵢ ∂²fᵢ/∂u², for the Newton steps of the minimiser; entry (j, k) is ∂²H/∂uⱼ∂uₖ.
    fn input_hessian(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        costate: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SMatrix<Self::Scalar, NU, NU>;

    /// The terminal cost φ(x(T)); zero by default.
    fn terminal_cost(&self, x: &SVector<Self::Scalar, NX>) -> Self::Scalar {
        let _ = x;
        constant(0.0)
    }

    /// ∂φ/∂x(x(T)); zero by default.
    fn terminal_gradient(&self, x: &SVector<Self::Scalar, NX>) -> SVector<Self::Scalar, NX> {
        let _ = x;
        SVector::repeat(constant(0.0))
    }

    /// The lower bounds of the inputs, −∞ where unbounded (the default).
    fn input_lower_bounds(&self) -> SVector<Self::Scalar, NU> {
        SVector::repeat(constant(f64::NEG_INFINITY))
    }

    /// The upper bounds of the inputs, +∞ where unbounded (the default).
    fn input_upper_bounds(&self) -> SVector<Self::Scalar, NU> {
        SVector::repeat(constant(f64::INFINITY))
    }

    /// H(t, x, λ, u) = L(t, x, u) + λᵀ f(t, x, u), from [`running_cost`](Self::running_cost) and
    /// [`state_rate`](Self::state_rate).
    fn hamiltonian(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        costate: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Self::Scalar {
        self.running_cost(t, x, u) + costate.dot(&self.state_rate(t, x, u))
    }
}

/// The most Newton steps of the minimiser of H in u; a Hamiltonian quadratic in u takes one and its check.
const MINIMIZER_ITERATIONS: usize = 50;

/// The gradient of H in the free inputs below which the minimiser has converged, relative to 1 + |∂H/∂u|∞ at its
/// start.
const MINIMIZER_TOLERANCE: f64 = 1e-12;

/// The multiple-shooting solver of the boundary-value problem of [`HamiltonianDerivatives`].
///
/// [0, T] is cut into `intervals` equal intervals with nodes tᵢ; the unknowns are the state and costate
/// sᵢ = (xᵢ, λᵢ) at the start of each interval. On each interval the coupled system
/// (ẋ, λ̇) = (f, −∂H/∂x) with u = argmin H is integrated by classical RK4 with `substeps` steps, giving Φᵢ(sᵢ);
/// Newton's method solves the 2·NX·intervals equations
///
/// ```text
/// x₀ − x(0) = 0,   Φᵢ(sᵢ) − sᵢ₊₁ = 0 (i < intervals − 1),   λ_end − ∂φ/∂x(x_end) = 0 on the last interval,
/// ```
///
/// with the Jacobian of each Φᵢ by central differences and a backtracking step on the residual's norm. Shooting
/// from many nodes keeps each flow short, which tames the costate's exponential sensitivity that defeats single
/// shooting.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pontryagin {
    /// The number of shooting intervals.
    pub intervals: usize,
    /// RK4 steps per interval.
    pub substeps: usize,
    /// The Newton iteration limit.
    pub max_iterations: usize,
    /// Newton stops when the residual's infinity norm is below this.
    pub tolerance: f64,
    /// The relative perturbation of the difference quotients.
    pub difference_step: f64,
    /// ε ≥ 0: the minimiser of H is that of H + ε‖u‖². A Hamiltonian affine in u (a control-affine system whose
    /// running cost is free of u) has a bang-bang or singular minimiser, on which Newton's method on the shooting
    /// equations stalls; ε > 0 makes it a smooth saturation, and solving for a decreasing sequence of ε, each from
    /// the last ([`PontryaginSolution::nodes`]), approaches the problem itself. The penalty shapes the control only:
    /// the reported [`PontryaginSolution::cost`] is ∫L dt + φ without it. Zero by default.
    pub input_regularization: f64,
}

impl Default for Pontryagin {
    fn default() -> Self {
        Self {
            intervals: 20,
            substeps: 20,
            max_iterations: 50,
            tolerance: 1e-10,
            difference_step: 1e-7,
            input_regularization: 0.0,
        }
    }
}

/// A solution of the boundary-value problem on the fine grid of the RK4 steps.
#[derive(Clone, Debug, PartialEq)]
pub struct PontryaginSolution<const NX: usize, const NU: usize> {
    /// The grid times, from 0 to T.
    pub times: Vec<f64>,
    /// The states on the grid.
    pub states: Vec<SVector<f64, NX>>,
    /// The costates on the grid.
    pub costates: Vec<SVector<f64, NX>>,
    /// The minimising controls on the grid.
    pub inputs: Vec<SVector<f64, NU>>,
    /// The state and costate at each node, the unknowns of the shooting equations: a guess for a related solve.
    pub nodes: Vec<(SVector<f64, NX>, SVector<f64, NX>)>,
    /// ∫₀^T L dt + φ(x(T)), with the running cost integrated by the same RK4 steps (without the penalty of
    /// [`Pontryagin::input_regularization`]).
    pub cost: f64,
    /// The Newton iterations.
    pub iterations: usize,
    /// The final residual's infinity norm.
    pub residual: f64,
}

/// The flow of one interval: the end state, costate and accumulated running cost, or the time where it stopped
/// being finite.
struct Flow<const NX: usize> {
    x: SVector<f64, NX>,
    lambda: SVector<f64, NX>,
    cost: f64,
}

impl Pontryagin {
    /// Solves the boundary-value problem of `system` from x(0) = `x0` over [0, `t_final`], starting Newton from
    /// `nodes` (one (x, λ) per interval; `x0` with λ = 0 everywhere is a cold start).
    ///
    /// # Errors
    /// [`OcpError::GuessLength`] when `nodes` does not have `intervals` entries, [`OcpError::InvalidArgument`] for a
    /// bad option, [`OcpError::InvalidBounds`] for input bounds with lower above upper, [`OcpError::ShootingNonFinite`] when a flow leaves the finite numbers at the guess,
    /// [`OcpError::ShootingSingular`] for a singular Newton system and [`OcpError::ShootingNotConverged`] after
    /// `max_iterations`.
    pub fn solve<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        x0: &SVector<f64, NX>,
        t_final: f64,
        nodes: &[(SVector<f64, NX>, SVector<f64, NX>)],
    ) -> Result<PontryaginSolution<NX, NU>, OcpError>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let m = self.intervals;
        if m == 0 || self.substeps == 0 {
            return Err(OcpError::InvalidArgument { name: "intervals", value: m.min(self.substeps) as f64 });
        }
        if !(t_final.is_finite() && t_final > 0.0) {
            return Err(OcpError::InvalidArgument { name: "t_final", value: t_final });
        }
        let eps = self.input_regularization;
        if !(eps.is_finite() && eps >= 0.0) {
            return Err(OcpError::InvalidArgument { name: "input_regularization", value: eps });
        }
        let (lower, upper) = (system.input_lower_bounds(), system.input_upper_bounds());
        for k in 0..NU {
            let ordered =
                matches!(lower[k].partial_cmp(&upper[k]), Some(core::cmp::Ordering::Less | core::cmp::Ordering::Equal));
            // NaN is unordered, so it fails too.
            if !ordered || lower[k] == f64::INFINITY || upper[k] == f64::NEG_INFINITY {
                return Err(OcpError::InvalidBounds { index: k, lower: lower[k], upper: upper[k] });
            }
        }
        if nodes.len() != m {
            return Err(OcpError::GuessLength { what: "shooting nodes", expected: m, found: nodes.len() });
        }
        let width = 2 * NX;
        let size = width * m;
        let mut z = DVector::<f64>::zeros(size);
        for (i, (x, lambda)) in nodes.iter().enumerate() {
            z.fixed_rows_mut::<NX>(i * width).copy_from(x);
            z.fixed_rows_mut::<NX>(i * width + NX).copy_from(lambda);
        }
        let mut r = self.residual(system, x0, t_final, &z)?;
        let mut norm = r.amax();
        let mut iterations = 0;
        while norm > self.tolerance {
            if iterations == self.max_iterations {
                return Err(OcpError::ShootingNotConverged { iterations, residual: norm });
            }
            iterations += 1;
            let jacobian = self.jacobian(system, x0, t_final, &z, iterations)?;
            let step = jacobian.lu().solve(&(-&r)).ok_or(OcpError::ShootingSingular { iteration: iterations })?;
            if !step.iter().all(|v| v.is_finite()) {
                return Err(OcpError::ShootingSingular { iteration: iterations });
            }
            // Backtracking on the residual's norm: the full Newton step first, halved while it does not reduce it.
            let mut alpha = 1.0;
            let mut improved = false;
            for _ in 0..30 {
                let trial = &z + &step * alpha;
                if let Ok(trial_r) = self.residual(system, x0, t_final, &trial) {
                    let trial_norm = trial_r.amax();
                    if trial_norm < norm {
                        (z, r, norm, improved) = (trial, trial_r, trial_norm, true);
                        break;
                    }
                }
                alpha *= 0.5;
            }
            if !improved {
                return Err(OcpError::ShootingNotConverged { iterations, residual: norm });
            }
        }
        Ok(self.assemble(system, t_final, &z, iterations, norm))
    }

    fn interval(&self, t_final: f64) -> f64 {
        t_final / self.intervals as f64
    }

    /// The (x, λ) of node `i` in the unknowns `z`.
    fn node<const NX: usize>(z: &DVector<f64>, i: usize) -> (SVector<f64, NX>, SVector<f64, NX>) {
        let base = i * 2 * NX;
        (z.fixed_rows::<NX>(base).into_owned(), z.fixed_rows::<NX>(base + NX).into_owned())
    }

    /// The u within the bounds of `system` minimising H(t, x, λ, ·) + ε‖u‖² (ε the
    /// [`input_regularization`](Self::input_regularization)), by Newton's method on the box: from the point of
    /// the box nearest 0, each step minimises the quadratic model of H + ε‖u‖² in u over the box (projected
    /// Newton, [`box_qp`]), until the first-order conditions hold to 10⁻¹² of the first gradient: ∂H/∂uₖ = 0 on
    /// a free input, pointing out of the box on one at a bound. A Hamiltonian quadratic in u takes one step.
    ///
    /// # Errors
    /// [`OcpError::HamiltonianNotConvex`] when ∂²H/∂u² + 2εI is not positive definite on the free inputs, and
    /// [`OcpError::MinimizerNotConverged`] when the steps do not settle (or leave the finite numbers).
    pub fn minimizing_input<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        t: f64,
        x: &SVector<f64, NX>,
        lambda: &SVector<f64, NX>,
    ) -> Result<SVector<f64, NU>, OcpError>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let eps = self.input_regularization;
        let (lower, upper) = (system.input_lower_bounds(), system.input_upper_bounds());
        let mut u = SVector::<f64, NU>::zeros().sup(&lower).inf(&upper);
        let mut gradient = system.input_gradient(t, x, lambda, &u) + u * (2.0 * eps);
        let tolerance = MINIMIZER_TOLERANCE * (1.0 + gradient.amax());
        let mut step = f64::NAN;
        for _ in 0..MINIMIZER_ITERATIONS {
            let hessian = system.input_hessian(t, x, lambda, &u) + SMatrix::<f64, NU, NU>::identity() * (2.0 * eps);
            let not_convex = OcpError::HamiltonianNotConvex { t, value: hessian.min() };
            let delta = if NU == 1 {
                // One input: the box QP's minimiser is the clamped Newton point.
                // NaN fails too.
                if hessian[0].partial_cmp(&0.0) != Some(core::cmp::Ordering::Greater) {
                    return Err(not_convex);
                }
                (u - gradient / hessian[0]).sup(&lower).inf(&upper) - u
            } else {
                let options =
                    BoxQpOptions { gradient_tolerance: tolerance, max_iterations: 50, ..BoxQpOptions::default() };
                box_qp(&hessian, &gradient, &(lower - u), &(upper - u), &SVector::zeros(), &options)
                    .ok_or(not_convex)?
                    .x
            };
            u = (u + delta).sup(&lower).inf(&upper);
            step = delta.amax();
            if !step.is_finite() {
                break;
            }
            gradient = system.input_gradient(t, x, lambda, &u) + u * (2.0 * eps);
            let optimal = (0..NU).all(|k| {
                let g = gradient[k];
                g.abs() <= tolerance || (u[k] == lower[k] && g > 0.0) || (u[k] == upper[k] && g < 0.0)
            });
            if optimal {
                return Ok(u);
            }
        }
        Err(OcpError::MinimizerNotConverged { t, step })
    }

    /// The right-hand side (ẋ, λ̇, L) at one point, and the minimising input.
    #[allow(clippy::type_complexity)]
    fn rate<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        t: f64,
        x: &SVector<f64, NX>,
        lambda: &SVector<f64, NX>,
    ) -> Result<(SVector<f64, NX>, SVector<f64, NX>, f64, SVector<f64, NU>), OcpError>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let u = self.minimizing_input(system, t, x, lambda)?;
        Ok((system.state_rate(t, x, &u), -system.state_gradient(t, x, lambda, &u), system.running_cost(t, x, &u), u))
    }

    /// RK4 over interval `i` from (x, λ), calling `visit` at every grid point with (t, x, λ, u).
    fn flow<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        t_final: f64,
        i: usize,
        mut x: SVector<f64, NX>,
        mut lambda: SVector<f64, NX>,
        mut visit: impl FnMut(f64, &SVector<f64, NX>, &SVector<f64, NX>, &SVector<f64, NU>),
    ) -> Result<Flow<NX>, OcpError>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let width = self.interval(t_final);
        let h = width / self.substeps as f64;
        let t0 = width * i as f64;
        let mut cost = 0.0;
        for s in 0..self.substeps {
            let t = t0 + h * s as f64;
            let (dx1, dl1, c1, u) = self.rate::<H, NX, NU>(system, t, &x, &lambda)?;
            visit(t, &x, &lambda, &u);
            let (dx2, dl2, c2, _) =
                self.rate::<H, NX, NU>(system, t + h / 2.0, &(x + dx1 * (h / 2.0)), &(lambda + dl1 * (h / 2.0)))?;
            let (dx3, dl3, c3, _) =
                self.rate::<H, NX, NU>(system, t + h / 2.0, &(x + dx2 * (h / 2.0)), &(lambda + dl2 * (h / 2.0)))?;
            let (dx4, dl4, c4, _) = self.rate::<H, NX, NU>(system, t + h, &(x + dx3 * h), &(lambda + dl3 * h))?;
            x += (dx1 + (dx2 + dx3) * 2.0 + dx4) * (h / 6.0);
            lambda += (dl1 + (dl2 + dl3) * 2.0 + dl4) * (h / 6.0);
            cost += (c1 + 2.0 * (c2 + c3) + c4) * (h / 6.0);
            if !(x.iter().chain(lambda.iter()).all(|v| v.is_finite()) && cost.is_finite()) {
                return Err(OcpError::ShootingNonFinite { interval: i, t: t + h });
            }
        }
        Ok(Flow { x, lambda, cost })
    }

    /// The shooting residual at the unknowns `z`.
    fn residual<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        x0: &SVector<f64, NX>,
        t_final: f64,
        z: &DVector<f64>,
    ) -> Result<DVector<f64>, OcpError>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let m = self.intervals;
        let width = 2 * NX;
        let mut r = DVector::<f64>::zeros(width * m);
        let (first, _) = Self::node::<NX>(z, 0);
        r.fixed_rows_mut::<NX>(0).copy_from(&(first - x0));
        for i in 0..m {
            let (x, lambda) = Self::node::<NX>(z, i);
            let end = self.flow::<H, NX, NU>(system, t_final, i, x, lambda, |_, _, _, _| {})?;
            if i + 1 < m {
                let (next_x, next_lambda) = Self::node::<NX>(z, i + 1);
                r.fixed_rows_mut::<NX>(NX + i * width).copy_from(&(end.x - next_x));
                r.fixed_rows_mut::<NX>(2 * NX + i * width).copy_from(&(end.lambda - next_lambda));
            } else {
                r.fixed_rows_mut::<NX>(NX + i * width).copy_from(&(end.lambda - system.terminal_gradient(&end.x)));
            }
        }
        Ok(r)
    }

    /// The Jacobian of the residual: the boundary rows exactly, the flows' blocks by central differences.
    fn jacobian<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        x0: &SVector<f64, NX>,
        t_final: f64,
        z: &DVector<f64>,
        iteration: usize,
    ) -> Result<DMatrix<f64>, OcpError>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let _ = (x0, iteration);
        let m = self.intervals;
        let width = 2 * NX;
        let size = width * m;
        let mut j = DMatrix::<f64>::zeros(size, size);
        for k in 0..NX {
            j[(k, k)] = 1.0;
        }
        for i in 0..m {
            let (x, lambda) = Self::node::<NX>(z, i);
            for c in 0..width {
                let h = self.difference_step * z[i * width + c].abs().max(1.0);
                let (mut xp, mut lp, mut xm, mut lm) = (x, lambda, x, lambda);
                if c < NX {
                    xp[c] += h;
                    xm[c] -= h;
                } else {
                    lp[c - NX] += h;
                    lm[c - NX] -= h;
                }
                let plus = self.flow::<H, NX, NU>(system, t_final, i, xp, lp, |_, _, _, _| {})?;
                let minus = self.flow::<H, NX, NU>(system, t_final, i, xm, lm, |_, _, _, _| {})?;
                let column = i * width + c;
                if i + 1 < m {
                    for k in 0..NX {
                        j[(NX + i * width + k, column)] = (plus.x[k] - minus.x[k]) / (2.0 * h);
                        j[(2 * NX + i * width + k, column)] = (plus.lambda[k] - minus.lambda[k]) / (2.0 * h);
                    }
                } else {
                    let gp = plus.lambda - system.terminal_gradient(&plus.x);
                    let gm = minus.lambda - system.terminal_gradient(&minus.x);
                    for k in 0..NX {
                        j[(NX + i * width + k, column)] = (gp[k] - gm[k]) / (2.0 * h);
                    }
                }
            }
            if i + 1 < m {
                for k in 0..width {
                    j[(NX + i * width + k, (i + 1) * width + k)] = -1.0;
                }
            }
        }
        Ok(j)
    }

    /// The fine-grid solution at converged unknowns.
    fn assemble<H, const NX: usize, const NU: usize>(
        &self,
        system: &H,
        t_final: f64,
        z: &DVector<f64>,
        iterations: usize,
        residual: f64,
    ) -> PontryaginSolution<NX, NU>
    where
        H: HamiltonianDerivatives<NX, NU, Scalar = f64>,
    {
        let mut solution = PontryaginSolution {
            times: Vec::new(),
            states: Vec::new(),
            costates: Vec::new(),
            inputs: Vec::new(),
            nodes: Vec::new(),
            cost: 0.0,
            iterations,
            residual,
        };
        let mut end = None;
        for i in 0..self.intervals {
            let (x, lambda) = Self::node::<NX>(z, i);
            solution.nodes.push((x, lambda));
            let flow = self.flow::<H, NX, NU>(system, t_final, i, x, lambda, |t, x, l, u| {
                solution.times.push(t);
                solution.states.push(*x);
                solution.costates.push(*l);
                solution.inputs.push(*u);
            });
            if let Ok(flow) = flow {
                solution.cost += flow.cost;
                end = Some(flow);
            }
        }
        if let Some(flow) = end {
            solution.cost += system.terminal_cost(&flow.x);
            solution.times.push(t_final);
            solution.states.push(flow.x);
            solution.costates.push(flow.lambda);
            // The minimiser succeeded all along the last interval; at its end it fails only in a contrived case, in
            // which the last control is repeated.
            let last = solution.inputs.last().copied().unwrap_or_else(SVector::zeros);
            solution.inputs.push(self.minimizing_input(system, t_final, &flow.x, &flow.lambda).unwrap_or(last));
        }
        solution
    }
}
