//! Small dense linear algebra for fixed sizes, without heap allocation: checks and a Cholesky solve.

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::scalar::{Real, constant, to_f64};

/// A Cholesky factorization met a pivot that is not positive: the matrix is not positive definite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite {
    /// The index of the failing pivot.
    pub pivot: usize,
    /// The value of the failing pivot: zero, negative, NaN, infinite, or positive but lost in rounding.
    pub value: f64,
}

impl NotPositiveDefinite {
    /// Turns this into a [`DynamicsError`], naming the pivot's coordinate from `coordinates`.
    #[must_use]
    pub fn into_error(self, coordinates: &[&'static str]) -> DynamicsError {
        DynamicsError::MassMatrixNotPositiveDefinite {
            pivot: self.pivot,
            coordinate: coordinates.get(self.pivot).copied().unwrap_or(""),
            value: self.value,
        }
    }
}

/// Solves `m x = b` for a symmetric positive definite `m` by an in-place Cholesky factorization m = L Lᵀ.
///
/// Only the lower triangle of `m` is read. The factorization works on a copy on the stack; nothing is allocated.
///
/// # Errors
/// [`NotPositiveDefinite`] when a pivot is not positive, NaN or infinite, or is no larger than 4·N·ε times its
/// diagonal entry, so a singular or indefinite matrix never yields silent garbage.
///
/// Pivot j is m_jj − Σₖ l_jk², whose rounding error is a few ε·m_jj per term: a smaller pivot cannot be told from
/// zero, and the matrix is singular to working precision. That is how a rank-deficient matrix whose entries are not
/// exact zeros is caught, such as the mass matrix a·[1 1; 1 1] of a double pendulum with a massless first link,
/// whose second pivot comes out as about ±ε·a rather than 0.
pub fn cholesky_solve<T: Real, const N: usize>(
    m: &SMatrix<T, N, N>,
    b: &SVector<T, N>,
) -> Result<SVector<T, N>, NotPositiveDefinite> {
    let l = cholesky_factor(m)?;
    let mut x = *b;
    forward_substitute(&l, &mut x);
    backward_substitute(&l, &mut x);
    Ok(x)
}

/// The lower Cholesky factor L of a symmetric positive definite matrix, M = L Lᵀ, with the pivot test of
/// [`cholesky_solve`]. Only the lower triangle is read, and only the lower triangle of the result is L: the strict
/// upper triangle keeps the entries of `m`, which the substitutions never read.
pub(crate) fn cholesky_factor<T: Real, const N: usize>(
    m: &SMatrix<T, N, N>,
) -> Result<SMatrix<T, N, N>, NotPositiveDefinite> {
    cholesky_factor_with(m, constant::<T>(4.0 * N as f64) * T::default_epsilon())
}

/// [`cholesky_factor`] with the pivot test `pivot > resolution · |m_jj|`.
pub(crate) fn cholesky_factor_with<T: Real, const N: usize>(
    m: &SMatrix<T, N, N>,
    resolution: T,
) -> Result<SMatrix<T, N, N>, NotPositiveDefinite> {
    let mut l = *m;
    for j in 0..N {
        let mut d = l[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        // `l[(j, j)]` still holds m_jj. NaN compares as unordered and an infinite m_jj gives an infinite bound, so
        // both are rejected with zero, negative and rounding-level pivots.
        if d.partial_cmp(&(resolution * l[(j, j)].abs())) != Some(core::cmp::Ordering::Greater) {
            return Err(NotPositiveDefinite { pivot: j, value: to_f64(d) });
        }
        let d = d.sqrt();
        l[(j, j)] = d;
        for i in (j + 1)..N {
            let mut s = l[(i, j)];
            for k in 0..j {
                s -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = s / d;
        }
    }
    Ok(l)
}

/// Solves L y = b in place, reading the lower triangle of `l`.
pub(crate) fn forward_substitute<T: Real, const N: usize>(l: &SMatrix<T, N, N>, b: &mut SVector<T, N>) {
    for i in 0..N {
        let mut s = b[i];
        for k in 0..i {
            s -= l[(i, k)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Solves Lᵀ x = b in place, reading the lower triangle of `l`.
pub(crate) fn backward_substitute<T: Real, const N: usize>(l: &SMatrix<T, N, N>, b: &mut SVector<T, N>) {
    for i in (0..N).rev() {
        let mut s = b[i];
        for k in (i + 1)..N {
            s -= l[(k, i)] * b[k];
        }
        b[i] = s / l[(i, i)];
    }
}

/// Reports the first non-finite component of `x` as a [`DynamicsError::NonFiniteInput`] of `argument`.
///
/// # Errors
/// When a component of `x` is NaN or infinite.
pub fn check_finite<T: Real, const D: usize>(argument: &'static str, x: &SVector<T, D>) -> Result<(), DynamicsError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(DynamicsError::NonFiniteInput { argument, index, value: to_f64(x[index]) }),
        None => Ok(()),
    }
}

/// Reports the first non-finite component of a computed result as a [`DynamicsError::NonFiniteOutput`].
///
/// # Errors
/// When a component of `x` is NaN or infinite.
pub fn check_output<T: Real, const D: usize>(x: &SVector<T, D>) -> Result<(), DynamicsError> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(DynamicsError::NonFiniteOutput { index, value: to_f64(x[index]) }),
        None => Ok(()),
    }
}

/// Whether every one of `values` is finite, tested with one branch: the tests are joined with `&`, not `&&`.
///
/// Generated forward dynamics tests its result with this, and with it the inputs that the compiler could not show
/// would make the result non-finite (`lagrange-compiler`'s `finiteness::uncovered`); [`forward_error`] sorts out
/// a failure.
#[inline(always)]
#[must_use]
pub fn all_finite<T: Real, const K: usize>(values: [T; K]) -> bool {
    values.iter().fold(true, |all, x| all & x.is_finite())
}

/// Checks pivot `pivot` of an LDLᵀ or Cholesky factorization: it must exceed 4·N·ε times its diagonal entry, the
/// same criterion as [`cholesky_solve`], so that a matrix singular to working precision is reported.
///
/// Generated forward dynamics calls this once per coordinate after its unrolled factorization.
///
/// # Errors
/// [`DynamicsError::MassMatrixNotPositiveDefinite`] naming the pivot's coordinate.
#[inline]
pub fn check_pivot<T: Real>(
    pivot: usize,
    coordinate: &'static str,
    value: T,
    diagonal: T,
    n: usize,
) -> Result<(), DynamicsError> {
    let resolution = constant::<T>(4.0 * n as f64) * T::default_epsilon();
    if value.partial_cmp(&(resolution * diagonal.abs())) == Some(core::cmp::Ordering::Greater) {
        Ok(())
    } else {
        Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot, coordinate, value: to_f64(value) })
    }
}

/// The error of a forward-dynamics evaluation whose pivot `pivot` failed its test: a non-finite input spoils the
/// pivots, so it is reported first; otherwise the mass matrix is not positive definite.
///
/// Generated code of more than two coordinates tests each pivot inline and calls this, out of line, only on
/// failure; its arguments are the three inputs and the pivot's data, so that the call site is a few instructions.
#[cold]
#[inline(never)]
#[must_use]
pub fn pivot_error<T: Real, const N: usize>(
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
    pivot: usize,
    coordinate: &'static str,
    value: T,
) -> DynamicsError {
    match check_forward_inputs(q, qd, tau) {
        Err(e) => e,
        Ok(()) => DynamicsError::MassMatrixNotPositiveDefinite { pivot, coordinate, value: to_f64(value) },
    }
}

/// The error of a forward-dynamics evaluation whose pivots passed but whose [`all_finite`] test failed: the first
/// non-finite input as a [`DynamicsError::NonFiniteInput`] (it spoils the result, so it is the cause to name), else
/// the first non-finite component of the result as a [`DynamicsError::NonFiniteOutput`].
#[cold]
#[inline(never)]
#[must_use]
pub fn non_finite_error<T: Real, const N: usize>(
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
    result: &SVector<T, N>,
) -> DynamicsError {
    match check_forward_inputs(q, qd, tau).and_then(|()| check_output(result)) {
        Err(e) => e,
        // Only a failed test calls this; a result that passes here too is reported by its first component.
        Ok(()) => DynamicsError::NonFiniteOutput { index: 0, value: to_f64(result[0]) },
    }
}

/// The inputs of forward dynamics checked in order, under the names of its arguments.
fn check_forward_inputs<T: Real, const N: usize>(
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
    tau: &SVector<T, N>,
) -> Result<(), DynamicsError> {
    check_finite("q", q)?;
    check_finite("qd", qd)?;
    check_finite("tau", tau)
}

/// What generated forward dynamics hands to [`forward_error`] when one of its tests failed: its inputs, the two
/// sides of every pivot test, and its result.
#[derive(Clone, Copy, Debug)]
pub struct ForwardFailure<'a, T: Real, const N: usize> {
    /// The coordinates.
    pub q: &'a SVector<T, N>,
    /// The velocities.
    pub qd: &'a SVector<T, N>,
    /// The generalized forces.
    pub tau: &'a SVector<T, N>,
    /// The left side of each pivot test: the pivot itself, or for Cramer's rule a product the pivot divides.
    pub pivots: [T; N],
    /// The right side of each pivot test before the resolution's factor: the diagonal entry it is relative to.
    pub diagonals: [T; N],
    /// For each test whose left side is not the pivot itself, the test whose left side divides it into the pivot.
    pub divisors: [Option<usize>; N],
    /// The coordinates' names, for the error.
    pub coordinates: &'a [&'static str; N],
    /// The result, tested last.
    pub result: &'a SVector<T, N>,
}

/// The error of a forward-dynamics evaluation one of whose tests failed, in order of cause: a non-finite input
/// (it spoils everything after it), then the first pivot that is not positive to working precision, then a
/// non-finite component of the result.
///
/// Generated code joins every test into one branch and calls this, out of line, only on failure, so that the fast
/// path is one branch and the call site a few instructions, which keeps small forward dynamics inlinable.
#[cold]
#[inline(never)]
#[must_use]
pub fn forward_error<T: Real, const N: usize>(failure: ForwardFailure<'_, T, N>) -> DynamicsError {
    let ForwardFailure { q, qd, tau, pivots, diagonals, divisors, coordinates, result } = failure;
    if let Err(e) = check_forward_inputs(q, qd, tau) {
        return e;
    }
    let resolution = pivot_resolution::<T>(N);
    for k in 0..N {
        if pivots[k].partial_cmp(&(resolution * diagonals[k])) != Some(core::cmp::Ordering::Greater) {
            let value = match divisors[k] {
                Some(j) => pivots[k] / pivots[j],
                None => pivots[k],
            };
            return DynamicsError::MassMatrixNotPositiveDefinite {
                pivot: k,
                coordinate: coordinates[k],
                value: to_f64(value),
            };
        }
    }
    match check_output(result) {
        Err(e) => e,
        // Only a failed test calls this; a result that passes every test here too is reported as overflowing.
        Ok(()) => DynamicsError::NonFiniteOutput { index: 0, value: to_f64(result[0]) },
    }
}

/// The smallest admissible pivot of an `n` × `n` factorization relative to its diagonal entry, 4·n·ε.
#[inline(always)]
#[must_use]
pub fn pivot_resolution<T: Real>(n: usize) -> T {
    constant::<T>(4.0 * n as f64) * T::default_epsilon()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn solves_a_spd_system() {
        let m = Matrix3::new(4.0, 1.0, 0.5, 1.0, 3.0, 0.25, 0.5, 0.25, 2.0);
        let x = Vector3::new(1.0, -2.0, 0.5);
        let got = cholesky_solve(&m, &(m * x)).unwrap();
        assert!((got - x).norm() < 1e-14, "{got}");
    }

    #[test]
    fn rejects_singular_indefinite_and_nan() {
        let singular = Matrix3::new(1.0, 1.0, 0.0, 1.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(cholesky_solve(&singular, &Vector3::zeros()).unwrap_err().pivot, 1);
        let indefinite = Matrix3::new(1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0);
        let err = cholesky_solve(&indefinite, &Vector3::zeros()).unwrap_err();
        assert_eq!((err.pivot, err.value), (1, -1.0));
        let nan = Matrix3::new(f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(cholesky_solve(&nan, &Vector3::zeros()).unwrap_err().pivot, 0);
        let infinite = Matrix3::new(1.0, 0.0, 0.0, 0.0, f64::INFINITY, 0.0, 0.0, 0.0, 1.0);
        assert_eq!(cholesky_solve(&infinite, &Vector3::zeros()).unwrap_err().pivot, 1);
    }

    #[test]
    fn rejects_a_rank_deficient_matrix_lost_in_rounding() {
        // a·[1 1; 1 1]: the second pivot a − (a/√a)² is a rounding error, not always exactly 0.
        for a in [0.09931917246041991, 2.0, 3.0, 0.1, 1e-300, 1e300] {
            let m = nalgebra::Matrix2::new(a, a, a, a);
            let err = cholesky_solve(&m, &nalgebra::Vector2::new(1.0, 0.0)).unwrap_err();
            assert_eq!(err.pivot, 1, "a = {a}");
        }
        // A well-conditioned matrix of any scale is still solved.
        for scale in [1e-300, 1.0, 1e300] {
            let m = nalgebra::Matrix2::new(2.0, 1.0, 1.0, 2.0) * scale;
            assert!(cholesky_solve(&m, &nalgebra::Vector2::new(scale, 0.0)).is_ok(), "scale {scale}");
        }
    }
}
