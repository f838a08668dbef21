//! Small dense linear algebra for fixed sizes, without heap allocation: checks and a Cholesky solve.

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::scalar::{Real, to_f64};

/// A Cholesky factorization met a pivot that is not positive: the matrix is not positive definite.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NotPositiveDefinite {
    /// The index of the failing pivot.
    pub pivot: usize,
    /// The value of the failing pivot (zero, negative or NaN).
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
/// [`NotPositiveDefinite`] when a pivot is not positive (or NaN), so a singular or indefinite matrix never yields
/// silent garbage.
pub fn cholesky_solve<T: Real, const N: usize>(
    m: &SMatrix<T, N, N>,
    b: &SVector<T, N>,
) -> Result<SVector<T, N>, NotPositiveDefinite> {
    let mut l = *m;
    for j in 0..N {
        let mut d = l[(j, j)];
        for k in 0..j {
            d -= l[(j, k)] * l[(j, k)];
        }
        // A NaN pivot compares as unordered, so it is rejected with zero and negative pivots.
        if d.partial_cmp(&T::zero()) != Some(core::cmp::Ordering::Greater) {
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
    // Forward substitution L y = b, then back substitution Lᵀ x = y.
    let mut x = *b;
    for i in 0..N {
        let mut s = x[i];
        for k in 0..i {
            s -= l[(i, k)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    for i in (0..N).rev() {
        let mut s = x[i];
        for k in (i + 1)..N {
            s -= l[(k, i)] * x[k];
        }
        x[i] = s / l[(i, i)];
    }
    Ok(x)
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
    }
}
