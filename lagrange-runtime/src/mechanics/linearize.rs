//! Linearisation of the phase-space dynamics, equilibria and their stability, and the discrete LQR gain.
//!
//! The equations of motion of a mechanical system are written as a residual that vanishes along every motion,
//!
//! ```text
//! r(q, q̇, q̈, t, u) = M(q, t) q̈ + b(q, q̇, t) − Q(q, q̇, t, u) = 0,
//! ```
//!
//! whose partial derivatives `lagrangian!` derives symbolically ([`ResidualJacobians`]). Differentiating
//! r(q, q̇, q̈(q, q̇, u), t, u) = 0 gives the Jacobians of the forward dynamics without a symbolic inverse of M:
//! ∂q̈/∂q = −M⁻¹ ∂r/∂q, ∂q̈/∂q̇ = −M⁻¹ ∂r/∂q̇ and ∂q̈/∂u = −M⁻¹ ∂r/∂u, one Cholesky factorization of M for all
//! of them. With x = (q, q̇) the phase-space Jacobians are
//!
//! ```text
//! A = ∂f/∂x = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]],     B = ∂f/∂u = [[0], [∂q̈/∂u]].
//! ```
//!
//! An equilibrium of the system held at a constant input u is a rest point: q̇ = 0 and q̈ = 0, that is
//! r(q, 0, 0, t, u) = 0, which reads g(q) = Q(q, 0, t, u) (∂V/∂q = 0 for the unforced conservative system). Its
//! Jacobian ∂r/∂q at rest is the symbolic Hessian of the effective potential, so Newton's method converges
//! quadratically ([`Linearize::find_equilibrium`]); the eigenvalues of A then classify it ([`Stability`]).

use nalgebra::{Complex, DMatrix, SMatrix, SVector};

use crate::actuated::Actuated;
use crate::error::{DynamicsError, SolveError};
use crate::linalg::{backward_substitute, cholesky_factor, forward_substitute};
use crate::scalar::{Real, constant, epsilon, to_f64};

/// The partial derivatives of the residual r = M q̈ + b − Q at one point (q, q̇, q̈, t, u).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResidualJacobians<T: Real, const N: usize, const NU: usize> {
    /// ∂r/∂q̈ = M(q, t).
    pub mass: SMatrix<T, N, N>,
    /// ∂r/∂q, including ∂M/∂q q̈ and −∂Q/∂q.
    pub position: SMatrix<T, N, N>,
    /// ∂r/∂q̇, including −∂Q/∂q̇.
    pub velocity: SMatrix<T, N, N>,
    /// ∂r/∂u = −B.
    pub input: SMatrix<T, N, NU>,
}

/// The Jacobians of ẋ = f(t, x, u) at one point: δẋ ≈ A δx + B δu.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearization<T: Real, const NX: usize, const NU: usize> {
    /// A = ∂f/∂x.
    pub a: SMatrix<T, NX, NX>,
    /// B = ∂f/∂u.
    pub b: SMatrix<T, NX, NU>,
}

/// The linear stability of an equilibrium, from the real parts of the eigenvalues of A.
///
/// A real part counts as zero when its magnitude is at most [`ZERO_REAL_PART`] times the largest eigenvalue
/// magnitude (and at least that fraction of one), since the eigenvalues of a matrix are computed with errors of
/// about √ε times its norm where it has a repeated eigenvalue (the free cart of a cart-pole has a double zero).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Stability {
    /// Every eigenvalue has a negative real part: asymptotically stable (the damped pendulum hanging down).
    Stable,
    /// Some eigenvalues have positive and some negative real parts: a saddle (the inverted pendulum).
    Saddle,
    /// Some eigenvalue has a positive real part and none a negative one: a source.
    Unstable,
    /// Every eigenvalue is on the imaginary axis: a linear centre (the undamped pendulum hanging down). The
    /// linearisation alone does not decide whether the nonlinear system is stable.
    Center,
    /// No eigenvalue has a positive real part, some a negative one and some are on the imaginary axis (a damped
    /// cart-pole hanging down, whose cart may sit anywhere).
    Marginal,
}

/// The relative size below which the real part of an eigenvalue counts as zero in [`Stability`]: about 10√ε.
pub const ZERO_REAL_PART: f64 = 1.5e-7;

/// An equilibrium (q*, q̇ = 0) found by [`Linearize::find_equilibrium`], with its linearisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Equilibrium<T: Real, const N: usize, const NX: usize, const NU: usize> {
    /// The coordinates of the rest point.
    pub q: SVector<T, N>,
    /// The Jacobians of the dynamics at the rest point.
    pub linearization: Linearization<T, NX, NU>,
    /// The eigenvalues of A, in `f64`, sorted by decreasing real part.
    pub eigenvalues: SVector<Complex<f64>, NX>,
    /// The stability the eigenvalues imply.
    pub stability: Stability,
    /// The Newton iterations it took.
    pub iterations: usize,
}

/// The linearisation of a mechanical system with `N` coordinates, state size `NX` = 2N and `NU` inputs.
///
/// `lagrangian!` implements it for every declaration without constraints.
pub trait Linearize<const N: usize, const NX: usize, const NU: usize>: Actuated<N, NX, NU> {
    /// The residual r(q, q̇, q̈, t, u) = M q̈ + b − Q of the equations of motion, zero along motions.
    fn residual(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        qdd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, N>;

    /// The symbolic partial derivatives of the [`residual`](Self::residual) at a point.
    fn residual_jacobians(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        qdd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> ResidualJacobians<Self::Scalar, N, NU>;

    /// A = ∂f/∂x and B = ∂f/∂u of the phase-space dynamics at (t, x, u), from the residual's Jacobians and one
    /// Cholesky factorization of M (see the [module documentation](self)).
    ///
    /// # Errors
    /// The error of the forward dynamics at (t, x, u).
    fn linearize(
        &self,
        t: Self::Scalar,
        x: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<Linearization<Self::Scalar, NX, NU>, DynamicsError> {
        const { assert!(NX == 2 * N, "the phase-space state is (q, q̇)") };
        let q = x.fixed_rows::<N>(0).into_owned();
        let qd = x.fixed_rows::<N>(N).into_owned();
        let xdot = self.rhs(t, x, u)?;
        let qdd = xdot.fixed_rows::<N>(N).into_owned();
        let jacobians = self.residual_jacobians(t, &q, &qd, &qdd, u);
        let l = cholesky_factor(&jacobians.mass).map_err(|e| e.into_error(&[]))?;
        // −M⁻¹ times a column of a residual Jacobian.
        let solve = |column: SVector<Self::Scalar, N>| {
            let mut v = -column;
            forward_substitute(&l, &mut v);
            backward_substitute(&l, &mut v);
            v
        };
        let mut a = SMatrix::<Self::Scalar, NX, NX>::zeros();
        let mut b = SMatrix::<Self::Scalar, NX, NU>::zeros();
        for i in 0..N {
            a[(i, N + i)] = nalgebra::one::<Self::Scalar>();
        }
        for j in 0..N {
            a.fixed_view_mut::<N, 1>(N, j).copy_from(&solve(jacobians.position.column(j).into_owned()));
            a.fixed_view_mut::<N, 1>(N, N + j).copy_from(&solve(jacobians.velocity.column(j).into_owned()));
        }
        for k in 0..NU {
            b.fixed_view_mut::<N, 1>(N, k).copy_from(&solve(jacobians.input.column(k).into_owned()));
        }
        Ok(Linearization { a, b })
    }

    /// The rest point nearest `guess` of the system held at the constant input `u` at time `t`, by Newton's
    /// method on r(q, 0, 0, t, u) = 0 with the symbolic Jacobian ∂r/∂q, then linearised and classified.
    ///
    /// Each step solves (JᵀJ + μI) Δ = Jᵀr with μ = ε·tr(JᵀJ), a Levenberg-Marquardt step that equals the Newton
    /// step where J is invertible and stays finite where rest points form a continuum (the free cart of a
    /// cart-pole can rest anywhere, so J has a zero column). The iteration stops when a step is at rounding level.
    ///
    /// # Errors
    /// [`SolveError::NotConverged`] after 100 iterations, [`SolveError::Singular`] for a non-finite step and
    /// [`SolveError::Dynamics`] when the dynamics fail at the rest point.
    fn find_equilibrium(
        &self,
        t: Self::Scalar,
        guess: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<Equilibrium<Self::Scalar, N, NX, NU>, SolveError> {
        const ITERATIONS: usize = 100;
        let zero = SVector::<Self::Scalar, N>::zeros();
        let eps = epsilon::<Self::Scalar>();
        let mut q = *guess;
        for iteration in 1..=ITERATIONS {
            let r = self.residual(t, &q, &zero, &zero, u);
            let j = self.residual_jacobians(t, &q, &zero, &zero, u).position;
            let normal = j.transpose() * j;
            let mu = eps * normal.trace();
            let damped = normal + SMatrix::<Self::Scalar, N, N>::identity() * mu;
            let step = if r == zero {
                zero
            } else {
                crate::linalg::cholesky_solve(&damped, &(j.transpose() * r))
                    .map_err(|_| SolveError::Singular { iteration })?
            };
            if !to_f64(step.norm()).is_finite() {
                return Err(SolveError::Singular { iteration });
            }
            q -= step;
            // Near a regular root Newton doubles the correct digits each step, so a step at rounding level means
            // the iterate is as accurate as floating point allows.
            if step.norm() <= constant::<Self::Scalar>(16.0) * eps * (q.norm() + nalgebra::one::<Self::Scalar>()) {
                let mut x = SVector::<Self::Scalar, NX>::zeros();
                x.fixed_rows_mut::<N>(0).copy_from(&q);
                let linearization = self.linearize(t, &x, u)?;
                let eigenvalues = eigenvalues(&linearization.a);
                let stability = classify(&eigenvalues);
                return Ok(Equilibrium { q, linearization, eigenvalues, stability, iterations: iteration });
            }
        }
        let r = self.residual(t, &q, &zero, &zero, u);
        Err(SolveError::NotConverged { iterations: ITERATIONS, residual: to_f64(r.norm()) })
    }
}

/// The eigenvalues of a square matrix, in `f64`, sorted by decreasing real part and then decreasing imaginary part.
///
/// Computed by nalgebra's real Schur decomposition of a heap copy in `f64`: this is analysis, not a hot path.
#[must_use]
pub fn eigenvalues<T: Real, const D: usize>(a: &SMatrix<T, D, D>) -> SVector<Complex<f64>, D> {
    let dynamic = DMatrix::from_fn(D, D, |i, j| to_f64(a[(i, j)]));
    let mut values: Vec<Complex<f64>> = dynamic.complex_eigenvalues().iter().copied().collect();
    values.sort_by(|x, y| y.re.total_cmp(&x.re).then(y.im.total_cmp(&x.im)));
    SVector::from_iterator(values)
}

/// The [`Stability`] that a set of eigenvalues implies.
#[must_use]
pub fn classify<const D: usize>(eigenvalues: &SVector<Complex<f64>, D>) -> Stability {
    let scale = eigenvalues.iter().map(|z| z.norm()).fold(1.0, f64::max);
    let tolerance = ZERO_REAL_PART * scale;
    let positive = eigenvalues.iter().any(|z| z.re > tolerance);
    let negative = eigenvalues.iter().any(|z| z.re < -tolerance);
    let neutral = eigenvalues.iter().any(|z| z.re.abs() <= tolerance);
    match (positive, negative, neutral) {
        (true, true, _) => Stability::Saddle,
        (true, false, _) => Stability::Unstable,
        (false, true, false) => Stability::Stable,
        (false, true, true) => Stability::Marginal,
        (false, false, _) => Stability::Center,
    }
}

/// The zero-order-hold discretisation of a linearisation with sampling time `dt`: x₊ = A_d x + B_d u with
/// A_d = e^(A dt) and B_d = ∫₀^dt e^(A s) ds B, both read off the exponential of [[A, B], [0, 0]] dt.
///
/// The exponential is computed by scaling and squaring of a 20-term Taylor series, in `f64`.
#[must_use]
pub fn discretize<const NX: usize, const NU: usize>(
    linearization: &Linearization<f64, NX, NU>,
    dt: f64,
) -> (SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>) {
    let size = NX + NU;
    let mut m = DMatrix::<f64>::zeros(size, size);
    m.view_mut((0, 0), (NX, NX)).copy_from(&(linearization.a * dt));
    m.view_mut((0, NX), (NX, NU)).copy_from(&(linearization.b * dt));
    // Scale so that the series converges fast, ‖M / 2^s‖ ≤ 1/2, then square s times.
    let norm = m.abs().row_sum().max();
    let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as i32 } else { 0 };
    let scaled = m / 2f64.powi(squarings);
    let mut exponential = DMatrix::<f64>::identity(size, size);
    let mut term = DMatrix::<f64>::identity(size, size);
    for k in 1..=20 {
        term = &term * &scaled / f64::from(k);
        exponential += &term;
    }
    for _ in 0..squarings {
        exponential = &exponential * &exponential;
    }
    let ad = SMatrix::<f64, NX, NX>::from_fn(|i, j| exponential[(i, j)]);
    let bd = SMatrix::<f64, NX, NU>::from_fn(|i, j| exponential[(i, NX + j)]);
    (ad, bd)
}

/// The infinite-horizon discrete linear-quadratic regulator: the gain K of u = −K x minimising
/// Σ xᵀQx + uᵀRu subject to x₊ = A x + B u, and the cost matrix P of the discrete algebraic Riccati equation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Lqr<const NX: usize, const NU: usize> {
    /// The feedback gain K = (R + BᵀPB)⁻¹ BᵀPA.
    pub gain: SMatrix<f64, NU, NX>,
    /// The solution P of P = Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹ BᵀPA.
    pub cost: SMatrix<f64, NX, NX>,
    /// The Riccati iterations it took.
    pub iterations: usize,
}

/// Solves the discrete algebraic Riccati equation by its fixed-point iteration P ← Q + AᵀPA − AᵀPB (R + BᵀPB)⁻¹
/// BᵀPA from P = Q, the value iteration of dynamic programming, until a step changes P by at most 10⁻¹² of its
/// norm; it converges when (A, B) is stabilisable and (A, Q^½) detectable.
///
/// # Errors
/// [`SolveError::Singular`] when R + BᵀPB is not invertible, [`SolveError::NotConverged`] after `max_iterations`.
pub fn discrete_lqr<const NX: usize, const NU: usize>(
    a: &SMatrix<f64, NX, NX>,
    b: &SMatrix<f64, NX, NU>,
    q: &SMatrix<f64, NX, NX>,
    r: &SMatrix<f64, NU, NU>,
    max_iterations: usize,
) -> Result<Lqr<NX, NU>, SolveError> {
    let mut p = *q;
    for iteration in 1..=max_iterations {
        let inner = (r + b.transpose() * p * b).try_inverse().ok_or(SolveError::Singular { iteration })?;
        let gain = inner * b.transpose() * p * a;
        let next = q + a.transpose() * p * a - a.transpose() * p * b * gain;
        // Symmetrise against the drift of rounding, which the iteration would otherwise accumulate.
        let next = (next + next.transpose()) * 0.5;
        let change = (next - p).norm();
        p = next;
        if !change.is_finite() {
            return Err(SolveError::Singular { iteration });
        }
        if change <= 1e-12 * p.norm() {
            let inner = (r + b.transpose() * p * b).try_inverse().ok_or(SolveError::Singular { iteration })?;
            return Ok(Lqr { gain: inner * b.transpose() * p * a, cost: p, iterations: iteration });
        }
    }
    Err(SolveError::NotConverged { iterations: max_iterations, residual: f64::NAN })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1, Matrix2, Matrix2x1};

    fn eig<const D: usize>(values: [(f64, f64); D]) -> SVector<Complex<f64>, D> {
        SVector::from_fn(|i, _| Complex::new(values[i].0, values[i].1))
    }

    #[test]
    fn classifies_by_real_parts() {
        assert_eq!(classify(&eig([(-1.0, 2.0), (-1.0, -2.0)])), Stability::Stable);
        assert_eq!(classify(&eig([(3.0, 0.0), (-3.0, 0.0)])), Stability::Saddle);
        assert_eq!(classify(&eig([(0.5, 1.0), (0.5, -1.0)])), Stability::Unstable);
        assert_eq!(classify(&eig([(1e-17, 3.0), (-1e-17, -3.0)])), Stability::Center);
        assert_eq!(classify(&eig([(0.0, 0.0), (-2.0, 0.0)])), Stability::Marginal);
    }

    /// The eigenvalues of an oscillator's [[0, 1], [−k, −c]] are (−c ± √(c² − 4k)) / 2.
    #[test]
    fn eigenvalues_of_an_oscillator() {
        let (k, c): (f64, f64) = (4.0, 1.0);
        let values = eigenvalues(&Matrix2::new(0.0, 1.0, -k, -c));
        let (re, im) = (-c / 2.0, (4.0 * k - c * c).sqrt() / 2.0);
        assert!((values[0] - Complex::new(re, im)).norm() < 1e-14, "{values}");
        assert!((values[1] - Complex::new(re, -im)).norm() < 1e-14, "{values}");
    }

    /// ẋ = a x + b u held for dt: A_d = e^(a dt) and B_d = (e^(a dt) − 1) b / a.
    #[test]
    fn zero_order_hold_of_a_scalar_system() {
        let (a, b, dt) = (-0.7, 2.0, 0.3);
        let lin = Linearization { a: Matrix1::new(a), b: Matrix1::new(b) };
        let (ad, bd) = discretize(&lin, dt);
        assert!((ad[0] - (a * dt).exp()).abs() < 1e-15);
        assert!((bd[0] - ((a * dt).exp() - 1.0) * b / a).abs() < 1e-15);
        // A double integrator: A_d = [[1, dt], [0, 1]], B_d = (dt²/2, dt), exactly.
        let lin = Linearization { a: Matrix2::new(0.0, 1.0, 0.0, 0.0), b: Matrix2x1::new(0.0, 1.0) };
        let (ad, bd) = discretize(&lin, 0.5);
        assert!((ad - Matrix2::new(1.0, 0.5, 0.0, 1.0)).norm() < 1e-15);
        assert!((bd - Matrix2x1::new(0.125, 0.5)).norm() < 1e-15);
    }

    /// The scalar Riccati equation p = q + a²p − a²b²p²/(r + b²p) is the quadratic
    /// b²p² + (r − a²r − qb²) p − qr = 0, whose positive root is the cost; the gain is abp/(r + b²p).
    #[test]
    fn scalar_riccati_by_hand() {
        let (a, b, q, r) = (1.2, 0.5, 2.0, 0.3);
        let lqr = discrete_lqr(&Matrix1::new(a), &Matrix1::new(b), &Matrix1::new(q), &Matrix1::new(r), 10_000).unwrap();
        let (qa, qb, qc) = (b * b, r - a * a * r - q * b * b, -q * r);
        let p = (-qb + (qb * qb - 4.0 * qa * qc).sqrt()) / (2.0 * qa);
        assert!((lqr.cost[0] - p).abs() < 1e-10 * p, "{} vs {p}", lqr.cost[0]);
        assert!((lqr.gain[0] - a * b * p / (r + b * b * p)).abs() < 1e-10);
        // The unstable open loop a = 1.2 is stabilised: |a − b k| < 1.
        assert!((a - b * lqr.gain[0]).abs() < 1.0);
    }
}
