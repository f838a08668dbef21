//! Constrained mechanical systems: holonomic constraints φ(q, t) = 0 and Pfaffian constraints A(q, t) q̇ + b = 0,
//! enforced with Lagrange multipliers, and the fixed-size saddle-point solve behind them.
//!
//! Every constraint is handled at the velocity level as ψ(q, q̇, t) = J(q, t) q̇ + j(q, t) = 0: for a holonomic
//! constraint ψ = dφ/dt and J = ∂φ/∂q; for a Pfaffian one ψ is the declared expression and J = ∂ψ/∂q̇. Along a motion
//! dψ/dt = J q̈ + γ(q, q̇, t) = 0, where the velocity-product term γ collects everything of dψ/dt but the
//! accelerations. The equations of motion with multipliers λ,
//!
//! ```text
//! M q̈ + b = Q + Jᵀλ,        J q̈ = −γ − s,
//! ```
//!
//! form the saddle-point system [[M, −Jᵀ], [J, 0]] (q̈, λ) = (Q − b, −γ − s), solved by [`saddle_point_solve`].
//! Jᵀλ is the constraint force; an ideal constraint does no work, λ·ψ = 0. The stabilisation term s is Baumgarte's:
//! with rate ω (the declaration's `baumgarte` section, zero without one) a holonomic row obeys
//! φ̈ + 2ωφ̇ + ω²φ = 0, so s = 2ωψ + ω²φ, and a Pfaffian row ψ̇ + ωψ = 0, so s = ωψ: a drift of the integrated
//! motion away from the constraints decays like e^(−ωt) instead of growing.

use nalgebra::{SMatrix, SVector};

use crate::error::{DynamicsError, SolveError};
use crate::linalg::{
    NotPositiveDefinite, backward_substitute, cholesky_factor, cholesky_factor_with, forward_substitute,
};
use crate::mechanics::actuated::Actuated;
use crate::scalar::{Real, constant, epsilon, to_f64};

/// The solution of the constrained equations of motion at one state: the accelerations and the multipliers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstrainedAcceleration<T: Real, const N: usize, const K: usize> {
    /// The accelerations q̈.
    pub qdd: SVector<T, N>,
    /// The Lagrange multipliers λ, one per constraint; the constraint force is Jᵀλ.
    pub lambda: SVector<T, K>,
}

/// A mechanical system with `K` constraints on its `N` coordinates (state size `NX` = 2N, `NU` inputs).
///
/// The first [`HOLONOMIC`](Self::HOLONOMIC) constraints are holonomic, φ(q, t) = 0, and the rest Pfaffian
/// (velocity) constraints. The [`FirstOrderSystem`](crate::FirstOrderSystem) implementation integrates
/// [`constrained_dynamics`](Self::constrained_dynamics); the initial state must satisfy the constraints
/// ([`project_position`](Self::project_position) and [`project_velocity`](Self::project_velocity) make it so).
/// The [`Lagrangian`](crate::Lagrangian) (or [`TimeVaryingLagrangian`](crate::time_varying::TimeVaryingLagrangian)) of the same
/// system describes it without its constraints.
pub trait Constrained<const N: usize, const NX: usize, const NU: usize, const K: usize>: Actuated<N, NX, NU> {
    /// The constraints as derived, holonomic ones as φ and Pfaffian ones as ψ, in declaration order.
    const CONSTRAINTS: [&'static str; K];

    /// How many of the constraints, the first ones, are holonomic.
    const HOLONOMIC: usize;

    /// The mass matrix M(q, t) of the unconstrained system.
    fn inertia(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>) -> SMatrix<Self::Scalar, N, N>;

    /// φ(q, t) of the holonomic constraints, zero in the rows of the Pfaffian ones.
    fn constraint_residual(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>) -> SVector<Self::Scalar, K>;

    /// ψ(q, q̇, t) = J q̈ + j, the constraints at the velocity level.
    fn constraint_velocity(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, K>;

    /// The constraint Jacobian J(q, t) = ∂ψ/∂q̇ (= ∂φ/∂q in the holonomic rows), `K` × `N`.
    fn constraint_jacobian(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>) -> SMatrix<Self::Scalar, K, N>;

    /// The velocity-product term γ(q, q̇, t): dψ/dt = J q̈ + γ.
    fn constraint_bias(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, K>;

    /// The Baumgarte rate ω, zero when the declaration has no `baumgarte` section.
    fn stabilization_rate(&self) -> Self::Scalar;

    /// The constrained forward dynamics: q̈ and λ from the saddle-point system, with the Baumgarte term.
    ///
    /// # Errors
    /// [`DynamicsError::NonFiniteInput`] for a non-finite argument, [`DynamicsError::MassMatrixNotPositiveDefinite`]
    /// when M is not positive definite, [`DynamicsError::DependentConstraints`] when J has lost rank, and
    /// [`DynamicsError::NonFiniteOutput`] when the result overflows.
    fn constrained_dynamics(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<ConstrainedAcceleration<Self::Scalar, N, K>, DynamicsError>;

    /// The constraint force Jᵀλ that keeps the motion on the constraints.
    ///
    /// # Errors
    /// As [`constrained_dynamics`](Self::constrained_dynamics).
    fn constraint_force(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<SVector<Self::Scalar, N>, DynamicsError> {
        let solved = self.constrained_dynamics(t, q, qd, u)?;
        Ok(self.constraint_jacobian(t, q).transpose() * solved.lambda)
    }

    /// The velocities closest to `qd` in the kinetic-energy metric that satisfy ψ(q, q̇, t) = 0: the velocities
    /// just after an impulse that enforces the constraints, q̇ + M⁻¹Jᵀμ with J M⁻¹Jᵀ μ = −ψ.
    ///
    /// # Errors
    /// As [`saddle_point_solve`].
    fn project_velocity(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> Result<SVector<Self::Scalar, N>, DynamicsError> {
        let psi = self.constraint_velocity(t, q, qd);
        let (m, j) = (self.inertia(t, q), self.constraint_jacobian(t, q));
        let (change, _) = saddle_point_solve(&m, &j, &SVector::zeros(), &(-psi), &[])?;
        Ok(qd + change)
    }

    /// Coordinates near `q` that satisfy the holonomic constraints φ(q, t) = 0, by Gauss-Newton with minimum-norm
    /// steps Δq = −Jᵀ(J Jᵀ)⁻¹φ over the holonomic rows. The Pfaffian rows are left out: they restrict velocities only.
    ///
    /// # Errors
    /// [`SolveError::NotConverged`] after 50 iterations, [`SolveError::Singular`] when the holonomic constraints are
    /// dependent at an iterate.
    fn project_position(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
    ) -> Result<SVector<Self::Scalar, N>, SolveError> {
        const ITERATIONS: usize = 50;
        let mut q = *q;
        let mut residual = 0.0;
        for iteration in 0..ITERATIONS {
            let phi = self.constraint_residual(t, &q);
            let mut j = self.constraint_jacobian(t, &q);
            // The Pfaffian rows get a unit diagonal in J Jᵀ and a zero row in J, so that their multipliers are zero.
            let mut pfaffian = SMatrix::<Self::Scalar, K, K>::zeros();
            for k in Self::HOLONOMIC..K {
                j.row_mut(k).fill(nalgebra::zero::<Self::Scalar>());
                pfaffian[(k, k)] = nalgebra::one::<Self::Scalar>();
            }
            let s = j * j.transpose() + pfaffian;
            let mu = crate::linalg::cholesky_solve(&s, &phi).map_err(|_| SolveError::Singular { iteration })?;
            let step = j.transpose() * mu;
            q -= step;
            residual = to_f64(phi.norm());
            if !to_f64(step.norm()).is_finite() {
                return Err(SolveError::Singular { iteration });
            }
            // Gauss-Newton converges quadratically here, so a step at rounding level means the last iterate was
            // already as close as floating point allows.
            if step.norm()
                <= constant::<Self::Scalar>(16.0)
                    * epsilon::<Self::Scalar>()
                    * (q.norm() + nalgebra::one::<Self::Scalar>())
            {
                return Ok(q);
            }
        }
        Err(SolveError::NotConverged { iterations: ITERATIONS, residual })
    }
}

/// Solves the saddle-point system of constrained dynamics,
///
/// ```text
/// M x − Jᵀλ = f,    J x = c,
/// ```
///
/// for x and λ, with M symmetric and positive definite on the null space of J (`N` × `N`) and J of full row rank
/// (`K` × `N`). M itself may be singular in directions the constraints fix: a body whose attitude is a unit
/// quaternion gives the radial direction q̇ ∥ q no inertia, and a point on a rod none along the rod.
///
/// When a pivot of M's Cholesky factorisation falls below √ε of its diagonal entry, the system is solved as the
/// equivalent one with M̃ = M + JᵀWJ and f̃ = f + JᵀWc, which adds JᵀW(J x − c) = 0 to the first row, so x and λ
/// are unchanged; M̃ is positive definite exactly when the saddle-point system has a unique solution for a
/// positive semi-definite M. W is diagonal with w_k = (tr M / N) / |J_k|², which gives the direction of row k the
/// mean diagonal inertia of M, so M̃ is scaled as M is.
///
/// Then, by the Schur complement: with the Cholesky factor M̃ = L Lᵀ (M̃ = M when it was not augmented),
/// Y = L⁻¹Jᵀ and y = L⁻¹f̃, the multipliers solve (YᵀY) λ = c − Yᵀy, where YᵀY = J M̃⁻¹ Jᵀ is positive definite,
/// and x = L⁻ᵀ(y + Yλ). Everything is on the stack.
///
/// `coordinates` names the coordinates in the error of a mass matrix that is not positive definite.
///
/// # Errors
/// [`DynamicsError::MassMatrixNotPositiveDefinite`] when M is not positive semi-definite (an eigenvalue below
/// −√ε · tr M / N, whatever the constraints) or M̃ is not positive definite (M is not positive definite on the
/// motions the constraints allow), and [`DynamicsError::DependentConstraints`] when a pivot of J M̃⁻¹ Jᵀ is
/// not above 4(N + K)ε times its diagonal entry: the constraints are dependent (or J is zero) to working precision.
pub fn saddle_point_solve<T: Real, const N: usize, const K: usize>(
    m: &SMatrix<T, N, N>,
    j: &SMatrix<T, K, N>,
    f: &SVector<T, N>,
    c: &SVector<T, K>,
    coordinates: &[&'static str],
) -> Result<(SVector<T, N>, SVector<T, K>), DynamicsError> {
    // A mass matrix whose pivots all stay above √ε of their diagonal is solved as it is, which keeps the exact
    // structure of well-conditioned systems (a variational integrator's conserved momenta); any other is augmented.
    let (l, f) = match cholesky_factor_with(m, epsilon::<T>().sqrt()) {
        Ok(l) => (l, *f),
        Err(_) => {
            semi_definite(m).map_err(|e| e.into_error(coordinates))?;
            let (m, f) = augmented(m, j, f, c);
            (cholesky_factor(&m).map_err(|e| e.into_error(coordinates))?, f)
        }
    };
    let mut y_matrix = j.transpose();
    for k in 0..K {
        let mut column = y_matrix.column(k).into_owned();
        forward_substitute(&l, &mut column);
        y_matrix.set_column(k, &column);
    }
    let mut y = f;
    forward_substitute(&l, &mut y);
    let schur = y_matrix.transpose() * y_matrix;
    let rhs = c - y_matrix.transpose() * y;
    let factor = cholesky_factor_with(&schur, constant::<T>(4.0 * (N + K) as f64) * T::default_epsilon())
        .map_err(|e| DynamicsError::DependentConstraints { constraint: e.pivot, value: e.value })?;
    let mut lambda = rhs;
    forward_substitute(&factor, &mut lambda);
    backward_substitute(&factor, &mut lambda);
    let mut x = y + y_matrix * lambda;
    backward_substitute(&l, &mut x);
    Ok((x, lambda))
}

/// Checks that M is positive semi-definite to working precision before [`saddle_point_solve`] augments it: the
/// Cholesky factorisation of M + δI with δ = √ε · tr M / N must succeed. Augmenting alone would accept an
/// indefinite M whose negative directions the constraints happen to fix (a negative mass), since JᵀWJ can outweigh
/// them; an eigenvalue of M below −δ makes a pivot of M + δI non-positive, while a singular positive semi-definite
/// M (a quaternion's radial direction) keeps every pivot at least δ, far above rounding.
///
/// The error names the first non-positive pivot of M + δI, with its value.
fn semi_definite<T: Real, const N: usize>(m: &SMatrix<T, N, N>) -> Result<(), NotPositiveDefinite> {
    let shift = epsilon::<T>().sqrt() * m.trace() / constant::<T>(N as f64);
    let mut shifted = *m;
    for i in 0..N {
        shifted[(i, i)] += shift;
    }
    cholesky_factor_with(&shifted, nalgebra::zero::<T>()).map(|_| ())
}

/// M̃ = M + JᵀWJ and f̃ = f + JᵀWc of [`saddle_point_solve`], with W's weights from M's trace; a zero row of J
/// gets no weight, and is reported as dependent by the Schur complement.
fn augmented<T: Real, const N: usize, const K: usize>(
    m: &SMatrix<T, N, N>,
    j: &SMatrix<T, K, N>,
    f: &SVector<T, N>,
    c: &SVector<T, K>,
) -> (SMatrix<T, N, N>, SVector<T, N>) {
    let mean = m.trace() / constant::<T>(N as f64);
    let (mut m_tilde, mut f_tilde) = (*m, *f);
    for k in 0..K {
        let row = j.row(k);
        let squared = row.norm_squared();
        // Only a positive weight helps: a zero row, or a mass matrix with no positive trace, is left to the checks.
        if !(squared > nalgebra::zero::<T>() && mean > nalgebra::zero::<T>()) {
            continue;
        }
        let w = mean / squared;
        m_tilde += row.transpose() * row * w;
        f_tilde += row.transpose() * (c[k] * w);
    }
    (m_tilde, f_tilde)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix1x3, Matrix2x3, Matrix3, Vector1, Vector2, Vector3};

    /// The saddle-point solution satisfies both block equations, checked by multiplying back.
    #[test]
    fn solves_the_saddle_point_system() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0);
        let j = Matrix2x3::new(1.0, 2.0, 0.0, 0.0, 1.0, -1.0);
        let (f, c) = (Vector3::new(1.0, -2.0, 0.5), Vector2::new(0.3, -0.7));
        let (x, lambda) = saddle_point_solve(&m, &j, &f, &c, &[]).unwrap();
        assert!((m * x - j.transpose() * lambda - f).norm() < 1e-14);
        assert!((j * x - c).norm() < 1e-14);
    }

    /// A unit point mass on the line x + y + z = 1 under no force, started at rest: λ = c / (J M⁻¹ Jᵀ) = c / 3.
    #[test]
    fn one_constraint_by_hand() {
        let (m, j) = (Matrix3::<f64>::identity(), Matrix1x3::new(1.0, 1.0, 1.0));
        let (x, lambda) = saddle_point_solve(&m, &j, &Vector3::zeros(), &Vector1::new(3.0), &[]).unwrap();
        assert!((lambda[0] - 1.0).abs() < 1e-15 && (x - Vector3::new(1.0, 1.0, 1.0)).norm() < 1e-15);
    }

    #[test]
    fn rejects_dependent_constraints_and_a_singular_mass_matrix() {
        let j = Matrix2x3::new(1.0, 2.0, 0.0, 2.0, 4.0, 0.0);
        let err = saddle_point_solve(&Matrix3::identity(), &j, &Vector3::zeros(), &Vector2::zeros(), &[]).unwrap_err();
        assert!(matches!(err, DynamicsError::DependentConstraints { constraint: 1, .. }), "{err}");
        // y has no inertia and the constraint x = 0 does not fix it: the motion along y is undetermined.
        let singular = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let j = Matrix1x3::new(1.0, 0.0, 0.0);
        let err =
            saddle_point_solve(&singular, &j, &Vector3::zeros(), &Vector1::zeros(), &["x", "y", "z"]).unwrap_err();
        assert!(matches!(err, DynamicsError::MassMatrixNotPositiveDefinite { pivot: 1, coordinate: "y", .. }), "{err}");
    }

    /// An indefinite mass matrix is refused even where its negative direction is one the constraints fix, and
    /// augmenting alone would make it positive definite: M = diag(1, −0.1, 1) with y held (M̃ = diag(1, 0.53, 1)),
    /// and M = diag(1, 0, −0.1, 1), whose first failing pivot is the harmless zero, with y and z held.
    #[test]
    fn an_indefinite_mass_matrix_is_refused_even_where_the_constraints_fix_its_negative_direction() {
        let m = Matrix3::<f64>::new(1.0, 0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 1.0);
        let j = Matrix1x3::new(0.0, 1.0, 0.0);
        let err = saddle_point_solve(&m, &j, &Vector3::zeros(), &Vector1::zeros(), &["x", "y", "z"]).unwrap_err();
        assert!(matches!(err, DynamicsError::MassMatrixNotPositiveDefinite { pivot: 1, coordinate: "y", .. }), "{err}");
        let m = nalgebra::Matrix4::<f64>::from_diagonal(&nalgebra::Vector4::new(1.0, 0.0, -0.1, 1.0));
        let j = nalgebra::Matrix2x4::new(0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
        let names = ["w", "x", "y", "z"];
        let err = saddle_point_solve(&m, &j, &nalgebra::Vector4::zeros(), &Vector2::zeros(), &names).unwrap_err();
        assert!(matches!(err, DynamicsError::MassMatrixNotPositiveDefinite { pivot: 2, coordinate: "y", .. }), "{err}");
        // The same matrices with the negative entry made positive are solved: the refusal is the sign's doing.
        let m = nalgebra::Matrix4::<f64>::from_diagonal(&nalgebra::Vector4::new(1.0, 0.0, 0.1, 1.0));
        assert!(saddle_point_solve(&m, &j, &nalgebra::Vector4::zeros(), &Vector2::zeros(), &names).is_ok());
    }

    /// A mass matrix singular along a direction the constraints fix still gives the unique solution: M = diag(1, 0, 1)
    /// with y held by y = c, checked by multiplying back into the original system.
    #[test]
    fn a_mass_matrix_singular_where_the_constraints_fix_the_motion() {
        let m = Matrix3::<f64>::new(1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0);
        let j = Matrix1x3::new(0.0, 1.0, 0.0);
        let (f, c) = (Vector3::new(0.5, -2.0, 3.0), Vector1::new(0.25));
        let (x, lambda) = saddle_point_solve(&m, &j, &f, &c, &[]).unwrap();
        assert!((m * x - j.transpose() * lambda - f).norm() < 1e-15, "{x} {lambda}");
        assert!((x - Vector3::new(0.5, 0.25, 3.0)).norm() < 1e-15 && (lambda[0] - 2.0).abs() < 1e-15);
    }
}
