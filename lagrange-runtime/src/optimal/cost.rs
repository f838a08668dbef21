//! Costs of a trajectory: the user trait, residual costs ½ rᵀ W r with their Gauss-Newton Hessian, quadratic
//! barriers for bounds, the common residuals (state, control, a frame's translation or placement) and weighted sums.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

/// A cost's value at one knot and its quadratic model: l(x + δx, u + δu) ≈ l + lxᵀδx + luᵀδu +
/// ½ δxᵀ lxx δx + δxᵀ lxu δu + ½ δuᵀ luu δu.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CostDerivatives<const NX: usize, const NU: usize> {
    /// l.
    pub value: f64,
    /// ∂l/∂x.
    pub lx: SVector<f64, NX>,
    /// ∂l/∂u.
    pub lu: SVector<f64, NU>,
    /// The (approximate) Hessian ∂²l/∂x².
    pub lxx: SMatrix<f64, NX, NX>,
    /// The (approximate) mixed Hessian ∂²l/∂x∂u.
    pub lxu: SMatrix<f64, NX, NU>,
    /// The (approximate) Hessian ∂²l/∂u².
    pub luu: SMatrix<f64, NU, NU>,
}

impl<const NX: usize, const NU: usize> CostDerivatives<NX, NU> {
    /// The zero cost.
    #[must_use]
    pub fn zeros() -> Self {
        Self {
            value: 0.0,
            lx: SVector::zeros(),
            lu: SVector::zeros(),
            lxx: SMatrix::zeros(),
            lxu: SMatrix::zeros(),
            luu: SMatrix::zeros(),
        }
    }

    /// Adds `weight` times `other`.
    pub fn add_scaled(&mut self, weight: f64, other: &Self) {
        self.value += weight * other.value;
        // In place, without the temporaries of `+= other * weight`.
        let add = |a: &mut f64, b: f64| *a += weight * b;
        self.lx.zip_apply(&other.lx, add);
        self.lu.zip_apply(&other.lu, add);
        self.lxx.zip_apply(&other.lxx, add);
        self.lxu.zip_apply(&other.lxu, add);
        self.luu.zip_apply(&other.luu, add);
    }
}

/// The cost of one knot k of a trajectory, l(k, x, u), and its quadratic model.
///
/// A terminal cost is a `Cost` too: the solvers evaluate it at knot T with u = 0 and use only its x parts. The
/// Hessians need not be exact: the solvers converge to a stationary point of the exact cost whatever positive
/// semi-definite model they are given (only the gradient must be right), and the residual costs give the
/// Gauss-Newton one.
pub trait Cost<const NX: usize, const NU: usize> {
    /// l(k, x, u).
    fn value(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> f64;

    /// l and its derivatives at (k, x, u).
    fn derivatives(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> CostDerivatives<NX, NU>;

    /// Adds `weight` times l and its derivatives at (k, x, u) to `into`.
    ///
    /// The solvers and [`CostSum`] accumulate through this, in place; the provided method adds
    /// [`derivatives`](Self::derivatives), and a cost with structured derivatives (a diagonal Hessian, zero blocks)
    /// overrides it to skip the zeros, as the residual costs do.
    fn add_derivatives(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        into.add_scaled(weight, &self.derivatives(k, x, u));
    }
}

impl<C: Cost<NX, NU> + ?Sized, const NX: usize, const NU: usize> Cost<NX, NU> for Box<C> {
    fn value(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> f64 {
        (**self).value(k, x, u)
    }

    fn derivatives(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> CostDerivatives<NX, NU> {
        (**self).derivatives(k, x, u)
    }

    fn add_derivatives(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        (**self).add_derivatives(k, x, u, weight, into);
    }
}

/// A residual r(k, x, u) ∈ ℝ^NR with its Jacobians, the building block of [`ResidualCost`].
pub trait Residual<const NR: usize, const NX: usize, const NU: usize> {
    /// r(k, x, u).
    fn residual(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> SVector<f64, NR>;

    /// r and its Jacobians R_x = ∂r/∂x, R_u = ∂r/∂u.
    fn jacobians(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
    ) -> (SVector<f64, NR>, SMatrix<f64, NR, NX>, SMatrix<f64, NR, NU>);

    /// Adds `weight` times the cost a(r) of `activation` at (k, x, u), with its Gauss-Newton derivatives
    /// l_x = R_xᵀ a_r, l_xx = R_xᵀ a_rr R_x, l_xu = R_xᵀ a_rr R_u, l_uu = R_uᵀ a_rr R_u, to `into`.
    ///
    /// The provided method multiplies out the dense Jacobians of [`jacobians`](Self::jacobians), skipping an
    /// R_x or R_u that is exactly zero; a residual with more structure overrides it ([`StateResidual`] and
    /// [`ControlResidual`] add diagonals, [`FrameTranslation`] only its q block).
    fn add_cost_derivatives(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        activation: &Activation<NR>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        let (r, rx, ru) = self.jacobians(k, x, u);
        let (value, ar, arr) = activation.evaluate(&r);
        into.value += weight * value;
        // a_rr is diagonal: scale the rows of the Jacobians once.
        let mut wrx = rx;
        let mut wru = ru;
        for i in 0..NR {
            wrx.row_mut(i).scale_mut(arr[i]);
            wru.row_mut(i).scale_mut(arr[i]);
        }
        // A residual of the state alone (a frame, a state target) has Rᵤ = 0 and one of the control alone Rₓ = 0:
        // their products are skipped, exactly, rather than multiplied out.
        let (x_free, u_free) = (rx.iter().all(|v| *v == 0.0), ru.iter().all(|v| *v == 0.0));
        if !x_free {
            into.lx.gemv_tr(weight, &rx, &ar, 1.0);
            into.lxx.gemm_tr(weight, &rx, &wrx, 1.0);
        }
        if !u_free {
            into.lu.gemv_tr(weight, &ru, &ar, 1.0);
            into.luu.gemm_tr(weight, &ru, &wru, 1.0);
            if !x_free {
                into.lxu.gemm_tr(weight, &rx, &wru, 1.0);
            }
        }
    }
}

/// How a residual becomes a cost, a(r), with its gradient and diagonal Hessian in r.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Activation<const NR: usize> {
    /// a(r) = ½ Σᵢ wᵢ rᵢ².
    Quadratic {
        /// The weights wᵢ.
        weights: SVector<f64, NR>,
    },
    /// Crocoddyl's `ActivationModelQuadraticBarrier`: zero inside the box [lower, upper], quadratic outside,
    /// a(r) = ½ Σᵢ wᵢ (max(rᵢ − upperᵢ, 0)² + min(rᵢ − lowerᵢ, 0)²): a bound as a penalty.
    QuadraticBarrier {
        /// The lower ends.
        lower: SVector<f64, NR>,
        /// The upper ends.
        upper: SVector<f64, NR>,
        /// The weights wᵢ.
        weights: SVector<f64, NR>,
    },
}

impl<const NR: usize> Activation<NR> {
    /// a(r) = ½ |r|², unit weights.
    #[must_use]
    pub fn unit() -> Self {
        Self::Quadratic { weights: SVector::repeat(1.0) }
    }

    /// a(r), its gradient and the diagonal of its Hessian.
    #[must_use]
    pub fn evaluate(&self, r: &SVector<f64, NR>) -> (f64, SVector<f64, NR>, SVector<f64, NR>) {
        match self {
            Self::Quadratic { weights } => {
                let gradient = weights.component_mul(r);
                (0.5 * r.dot(&gradient), gradient, *weights)
            }
            Self::QuadraticBarrier { lower, upper, weights } => {
                let mut excess = SVector::<f64, NR>::zeros();
                let mut hessian = SVector::<f64, NR>::zeros();
                for i in 0..NR {
                    if r[i] > upper[i] {
                        excess[i] = r[i] - upper[i];
                        hessian[i] = weights[i];
                    } else if r[i] < lower[i] {
                        excess[i] = r[i] - lower[i];
                        hessian[i] = weights[i];
                    }
                }
                let gradient = weights.component_mul(&excess);
                (0.5 * excess.dot(&gradient), gradient, hessian)
            }
        }
    }
}

/// The cost a(r(k, x, u)) of a residual, with the Gauss-Newton Hessian: l_x = R_xᵀ a_r, l_xx = R_xᵀ a_rr R_x,
/// l_xu = R_xᵀ a_rr R_u, l_uu = R_uᵀ a_rr R_u (the residual's second derivatives are dropped).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ResidualCost<R, const NR: usize> {
    /// The residual.
    pub residual: R,
    /// Its activation.
    pub activation: Activation<NR>,
}

impl<R, const NR: usize> ResidualCost<R, NR> {
    /// ½ Σᵢ wᵢ rᵢ².
    #[must_use]
    pub fn quadratic(residual: R, weights: SVector<f64, NR>) -> Self {
        Self { residual, activation: Activation::Quadratic { weights } }
    }

    /// ½ |r|².
    #[must_use]
    pub fn unit(residual: R) -> Self {
        Self { residual, activation: Activation::unit() }
    }

    /// A penalty on leaving [lower, upper] (see [`Activation::QuadraticBarrier`]).
    #[must_use]
    pub fn barrier(residual: R, lower: SVector<f64, NR>, upper: SVector<f64, NR>, weights: SVector<f64, NR>) -> Self {
        Self { residual, activation: Activation::QuadraticBarrier { lower, upper, weights } }
    }
}

impl<R, const NR: usize, const NX: usize, const NU: usize> Cost<NX, NU> for ResidualCost<R, NR>
where
    R: Residual<NR, NX, NU>,
{
    fn value(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> f64 {
        self.activation.evaluate(&self.residual.residual(k, x, u)).0
    }

    fn derivatives(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> CostDerivatives<NX, NU> {
        let mut d = CostDerivatives::zeros();
        self.residual.add_cost_derivatives(k, x, u, &self.activation, 1.0, &mut d);
        d
    }

    fn add_derivatives(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        self.residual.add_cost_derivatives(k, x, u, &self.activation, weight, into);
    }
}

/// r = x − x_ref: state regularisation, or a terminal target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateResidual<const NX: usize> {
    /// The reference state.
    pub reference: SVector<f64, NX>,
}

impl<const NX: usize, const NU: usize> Residual<NX, NX, NU> for StateResidual<NX> {
    fn residual(&self, _k: usize, x: &SVector<f64, NX>, _u: &SVector<f64, NU>) -> SVector<f64, NX> {
        x - self.reference
    }

    fn jacobians(
        &self,
        _k: usize,
        x: &SVector<f64, NX>,
        _u: &SVector<f64, NU>,
    ) -> (SVector<f64, NX>, SMatrix<f64, NX, NX>, SMatrix<f64, NX, NU>) {
        (x - self.reference, SMatrix::identity(), SMatrix::zeros())
    }

    /// R_x = I, R_u = 0: l_x = a_r and l_xx = a_rr, a diagonal, added without the products.
    fn add_cost_derivatives(
        &self,
        _k: usize,
        x: &SVector<f64, NX>,
        _u: &SVector<f64, NU>,
        activation: &Activation<NX>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        let evaluated = activation.evaluate(&(x - self.reference));
        add_diagonal(&mut into.value, &mut into.lx, &mut into.lxx, weight, evaluated);
    }
}

/// Adds `weight` times an activation's value a, gradient a_r and diagonal Hessian a_rr to a cost's value, gradient
/// and Hessian block: the derivatives of a residual whose Jacobian is the identity in that block.
fn add_diagonal<const N: usize>(
    value: &mut f64,
    gradient: &mut SVector<f64, N>,
    hessian: &mut SMatrix<f64, N, N>,
    weight: f64,
    (a, ar, arr): (f64, SVector<f64, N>, SVector<f64, N>),
) {
    *value += weight * a;
    gradient.axpy(weight, &ar, 1.0);
    for i in 0..N {
        hessian[(i, i)] += weight * arr[i];
    }
}

/// r = u − u_ref: control regularisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlResidual<const NU: usize> {
    /// The reference input.
    pub reference: SVector<f64, NU>,
}

impl<const NX: usize, const NU: usize> Residual<NU, NX, NU> for ControlResidual<NU> {
    fn residual(&self, _k: usize, _x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> SVector<f64, NU> {
        u - self.reference
    }

    fn jacobians(
        &self,
        _k: usize,
        _x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
    ) -> (SVector<f64, NU>, SMatrix<f64, NU, NX>, SMatrix<f64, NU, NU>) {
        (u - self.reference, SMatrix::zeros(), SMatrix::identity())
    }

    /// R_x = 0, R_u = I: l_u = a_r and l_uu = a_rr, a diagonal, added without the products.
    fn add_cost_derivatives(
        &self,
        _k: usize,
        _x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        activation: &Activation<NU>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        let evaluated = activation.evaluate(&(u - self.reference));
        add_diagonal(&mut into.value, &mut into.lu, &mut into.luu, weight, evaluated);
    }
}

/// The position p(q) ∈ ℝ³ of a frame and its Jacobian ∂p/∂q (3 × N), for [`FrameTranslation`].
///
/// For a `robot!`, `|q| { let (_, p) = arm.frame_placement(f, q)?; let j = arm.frame_jacobian(f, q)?; ... }` with
/// the upper three rows of its world-aligned frame Jacobian.
pub type FramePosition<const N: usize> = (Vector3<f64>, SMatrix<f64, 3, N>);

/// r = p(q) − p_target: a frame's translation towards a target, for a mechanical state x = (q, v) with `NX` = 2N.
///
/// `frame` gives the frame's position and its Jacobian from q; it is user code, typically a `robot!`'s
/// `frame_placement` and `frame_jacobian`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTranslation<F, const N: usize> {
    /// q ↦ (p(q), ∂p/∂q).
    pub frame: F,
    /// The target position.
    pub target: Vector3<f64>,
}

impl<F, const N: usize, const NX: usize, const NU: usize> Residual<3, NX, NU> for FrameTranslation<F, N>
where
    F: Fn(&SVector<f64, N>) -> FramePosition<N>,
{
    fn residual(&self, _k: usize, x: &SVector<f64, NX>, _u: &SVector<f64, NU>) -> Vector3<f64> {
        const { assert!(NX == 2 * N, "a mechanical state is (q, v)") };
        (self.frame)(&x.fixed_rows::<N>(0).into_owned()).0 - self.target
    }

    fn jacobians(
        &self,
        _k: usize,
        x: &SVector<f64, NX>,
        _u: &SVector<f64, NU>,
    ) -> (Vector3<f64>, SMatrix<f64, 3, NX>, SMatrix<f64, 3, NU>) {
        const { assert!(NX == 2 * N, "a mechanical state is (q, v)") };
        let (p, j) = (self.frame)(&x.fixed_rows::<N>(0).into_owned());
        let mut rx = SMatrix::<f64, 3, NX>::zeros();
        rx.fixed_view_mut::<3, N>(0, 0).copy_from(&j);
        (p - self.target, rx, SMatrix::zeros())
    }

    /// R_x = [J, 0], R_u = 0: only the q blocks of l_x and l_xx, Jᵀ a_r and Jᵀ a_rr J.
    fn add_cost_derivatives(
        &self,
        _k: usize,
        x: &SVector<f64, NX>,
        _u: &SVector<f64, NU>,
        activation: &Activation<3>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        const { assert!(NX == 2 * N, "a mechanical state is (q, v)") };
        let (p, j) = (self.frame)(&x.fixed_rows::<N>(0).into_owned());
        let (value, ar, arr) = activation.evaluate(&(p - self.target));
        into.value += weight * value;
        let mut wj = j;
        for i in 0..3 {
            wj.row_mut(i).scale_mut(arr[i]);
        }
        into.lx.fixed_rows_mut::<N>(0).gemv_tr(weight, &j, &ar, 1.0);
        into.lxx.fixed_view_mut::<N, N>(0, 0).gemm_tr(weight, &j, &wj, 1.0);
    }
}

/// The placement of a frame, its rotation R(q) (frame to world), origin p(q) and world-aligned Jacobian (rows 0–2
/// the origin's velocity, rows 3–5 the angular velocity), for [`FramePlacement`]; a `robot!`'s `frame_placement`
/// and `frame_jacobian` give exactly these.
pub type FramePose<const N: usize> = (Matrix3<f64>, Vector3<f64>, SMatrix<f64, 6, N>);

/// r = (p − p*, log(R*ᵀ R)) ∈ ℝ⁶: a frame's placement towards a target pose (R*, p*), for x = (q, v).
///
/// The rotation error is the rotation vector e of R*ᵀ R. Its Jacobian: a world angular velocity ω moves R by
/// Ṙ = ω^ R (ω^ the cross-product matrix), that is, in the frame, by Rᵀω, so ė = J_r⁻¹(e) Rᵀ ω with the inverse
/// right Jacobian of SO(3)
///
/// ```text
/// J_r⁻¹(e) = I + ½ e^ + (1/θ² − (1 + cos θ)/(2θ sin θ)) (e^)²,   θ = |e|.
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePlacement<F, const N: usize> {
    /// q ↦ (R(q), p(q), world-aligned Jacobian).
    pub frame: F,
    /// The target rotation R*.
    pub target_rotation: Matrix3<f64>,
    /// The target position p*.
    pub target_position: Vector3<f64>,
}

/// The rotation vector of a rotation matrix (the inverse of Rodrigues' formula), accurate near 0 and π.
#[must_use]
pub fn log3(r: &Matrix3<f64>) -> Vector3<f64> {
    let cos = ((r.trace() - 1.0) * 0.5).clamp(-1.0, 1.0);
    let axis = Vector3::new(r[(2, 1)] - r[(1, 2)], r[(0, 2)] - r[(2, 0)], r[(1, 0)] - r[(0, 1)]);
    // The angle from both its sine and cosine: acos alone loses half the digits near 0 and π.
    let theta = (axis.norm() * 0.5).atan2(cos);
    if theta < 1e-6 {
        // sin θ / θ → 1: e ≈ ½ vee(R − Rᵀ).
        return axis * 0.5;
    }
    if theta > std::f64::consts::PI - 1e-3 {
        // Near π the antisymmetric part vanishes; the axis comes from the symmetric part,
        // (R + Rᵀ)/2 − cos θ I = (1 − cos θ) n nᵀ, through its largest diagonal entry, with the sign of the
        // antisymmetric part.
        let b = (r + r.transpose()) * 0.5 - Matrix3::identity() * cos;
        let scale = 1.0 - cos;
        let i = (0..3).fold(0, |best, j| if b[(j, j)] > b[(best, best)] { j } else { best });
        let ni = (b[(i, i)] / scale).max(0.0).sqrt();
        let mut n = Vector3::new(b[(0, i)], b[(1, i)], b[(2, i)]) / (scale * ni);
        n[i] = ni;
        if n.dot(&axis) < 0.0 {
            n = -n;
        }
        return n * theta;
    }
    axis * (theta / (2.0 * theta.sin()))
}

/// The inverse right Jacobian of SO(3) at the rotation vector `e`.
fn right_jacobian_inverse(e: &Vector3<f64>) -> Matrix3<f64> {
    let theta = e.norm();
    let hat = e.cross_matrix();
    let coefficient = if theta < 1e-4 {
        // The series 1/12 + θ²/720 of the coefficient below.
        1.0 / 12.0 + theta * theta / 720.0
    } else {
        1.0 / (theta * theta) - (1.0 + theta.cos()) / (2.0 * theta * theta.sin())
    };
    Matrix3::identity() + hat * 0.5 + hat * hat * coefficient
}

impl<F, const N: usize, const NX: usize, const NU: usize> Residual<6, NX, NU> for FramePlacement<F, N>
where
    F: Fn(&SVector<f64, N>) -> FramePose<N>,
{
    fn residual(&self, _k: usize, x: &SVector<f64, NX>, _u: &SVector<f64, NU>) -> SVector<f64, 6> {
        const { assert!(NX == 2 * N, "a mechanical state is (q, v)") };
        let (r, p, _) = (self.frame)(&x.fixed_rows::<N>(0).into_owned());
        let mut out = SVector::<f64, 6>::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&(p - self.target_position));
        out.fixed_rows_mut::<3>(3).copy_from(&log3(&(self.target_rotation.transpose() * r)));
        out
    }

    fn jacobians(
        &self,
        _k: usize,
        x: &SVector<f64, NX>,
        _u: &SVector<f64, NU>,
    ) -> (SVector<f64, 6>, SMatrix<f64, 6, NX>, SMatrix<f64, 6, NU>) {
        const { assert!(NX == 2 * N, "a mechanical state is (q, v)") };
        let (r, p, j) = (self.frame)(&x.fixed_rows::<N>(0).into_owned());
        let e = log3(&(self.target_rotation.transpose() * r));
        let mut out = SVector::<f64, 6>::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(&(p - self.target_position));
        out.fixed_rows_mut::<3>(3).copy_from(&e);
        let mut rx = SMatrix::<f64, 6, NX>::zeros();
        rx.fixed_view_mut::<3, N>(0, 0).copy_from(&j.fixed_rows::<3>(0));
        let angular = right_jacobian_inverse(&e) * r.transpose() * j.fixed_rows::<3>(3);
        rx.fixed_view_mut::<3, N>(3, 0).copy_from(&angular);
        (out, rx, SMatrix::zeros())
    }

    /// R_x = [J_e, 0], R_u = 0: only the q blocks of l_x and l_xx.
    fn add_cost_derivatives(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        activation: &Activation<6>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        let (r, rx, _) = <Self as Residual<6, NX, NU>>::jacobians(self, k, x, u);
        let (value, ar, arr) = activation.evaluate(&r);
        into.value += weight * value;
        let j = rx.fixed_columns::<N>(0);
        let mut wj = j.into_owned();
        for i in 0..6 {
            wj.row_mut(i).scale_mut(arr[i]);
        }
        into.lx.fixed_rows_mut::<N>(0).gemv_tr(weight, &j, &ar, 1.0);
        into.lxx.fixed_view_mut::<N, N>(0, 0).gemm_tr(weight, &j, &wj, 1.0);
    }
}

/// Σᵢ wᵢ lᵢ: named, weighted costs, evaluated in the order added.
pub struct CostSum<const NX: usize, const NU: usize> {
    terms: Vec<(&'static str, f64, Box<dyn Cost<NX, NU>>)>,
}

impl<const NX: usize, const NU: usize> Default for CostSum<NX, NU> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const NX: usize, const NU: usize> core::fmt::Debug for CostSum<NX, NU> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let terms: Vec<(&str, f64)> = self.terms.iter().map(|(name, weight, _)| (*name, *weight)).collect();
        f.debug_struct("CostSum").field("terms", &terms).finish()
    }
}

impl<const NX: usize, const NU: usize> CostSum<NX, NU> {
    /// The empty sum, zero.
    #[must_use]
    pub fn new() -> Self {
        Self { terms: Vec::new() }
    }

    /// The sum with `weight` × `cost` added under `name`.
    #[must_use]
    pub fn with(mut self, name: &'static str, weight: f64, cost: impl Cost<NX, NU> + 'static) -> Self {
        self.terms.push((name, weight, Box::new(cost)));
        self
    }

    /// The names and weights of the terms.
    pub fn terms(&self) -> impl Iterator<Item = (&'static str, f64)> + '_ {
        self.terms.iter().map(|(name, weight, _)| (*name, *weight))
    }

    /// The value of each term, unweighted, at (k, x, u).
    #[must_use]
    pub fn values(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> Vec<(&'static str, f64)> {
        self.terms.iter().map(|(name, _, cost)| (*name, cost.value(k, x, u))).collect()
    }
}

impl<const NX: usize, const NU: usize> Cost<NX, NU> for CostSum<NX, NU> {
    fn value(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> f64 {
        self.terms.iter().map(|(_, weight, cost)| weight * cost.value(k, x, u)).sum()
    }

    fn derivatives(&self, k: usize, x: &SVector<f64, NX>, u: &SVector<f64, NU>) -> CostDerivatives<NX, NU> {
        let mut total = CostDerivatives::zeros();
        self.add_derivatives(k, x, u, 1.0, &mut total);
        total
    }

    fn add_derivatives(
        &self,
        k: usize,
        x: &SVector<f64, NX>,
        u: &SVector<f64, NU>,
        weight: f64,
        into: &mut CostDerivatives<NX, NU>,
    ) {
        for (_, w, cost) in &self.terms {
            cost.add_derivatives(k, x, u, weight * w, into);
        }
    }
}
