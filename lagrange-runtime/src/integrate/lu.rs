//! LU factorization with partial pivoting for fixed sizes, real or complex, without allocation: the linear
//! solves of Newton's method in the implicit methods.
//!
//! nalgebra's own LU needs its sizes as type-level numbers, which a const generic `N` of a generic function is not;
//! this one works for any `SMatrix<T, N, N>` whose entries are a [`ComplexField`].

use nalgebra::{ComplexField, SMatrix, SVector};

/// The factors P A = L U of a square matrix: L unit lower triangular and U upper triangular, stored together.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Lu<T, const N: usize> {
    factors: SMatrix<T, N, N>,
    /// Row `k` of the factored matrix is row `pivots[k]`… applied as successive swaps of rows k and pivots[k].
    pivots: [usize; N],
}

impl<T: ComplexField + Copy, const N: usize> Lu<T, N> {
    /// Factors `matrix` by Gaussian elimination with partial pivoting (the largest modulus in each column).
    ///
    /// Returns `None` when a pivot is zero or not finite: the matrix is singular, or has non-finite entries.
    pub(crate) fn factor(matrix: SMatrix<T, N, N>) -> Option<Self> {
        let mut a = matrix;
        let mut pivots = [0; N];
        for k in 0..N {
            let mut best = k;
            let mut size = a[(k, k)].modulus();
            for i in (k + 1)..N {
                let candidate = a[(i, k)].modulus();
                if candidate > size {
                    (best, size) = (i, candidate);
                }
            }
            // NaN fails the comparison, so a non-finite column is rejected with a zero one.
            if !(size > nalgebra::zero::<T::RealField>() && a[(best, k)].is_finite()) {
                return None;
            }
            pivots[k] = best;
            if best != k {
                a.swap_rows(k, best);
            }
            let pivot = a[(k, k)];
            for i in (k + 1)..N {
                let factor = a[(i, k)] / pivot;
                a[(i, k)] = factor;
                for j in (k + 1)..N {
                    let update = factor * a[(k, j)];
                    a[(i, j)] -= update;
                }
            }
        }
        Some(Self { factors: a, pivots })
    }

    /// Solves A x = b with the factors.
    pub(crate) fn solve(&self, b: &SVector<T, N>) -> SVector<T, N> {
        let mut x = *b;
        for k in 0..N {
            x.swap_rows(k, self.pivots[k]);
        }
        for i in 0..N {
            for k in 0..i {
                let update = self.factors[(i, k)] * x[k];
                x[i] -= update;
            }
        }
        for i in (0..N).rev() {
            for k in (i + 1)..N {
                let update = self.factors[(i, k)] * x[k];
                x[i] -= update;
            }
            x[i] /= self.factors[(i, i)];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Complex, Matrix3, Vector3};

    #[test]
    fn solves_real_and_complex_systems_and_rejects_singular_ones() {
        // The zero in the corner forces a row exchange.
        let a = Matrix3::new(0.0, 2.0, 1.0, 3.0, -1.0, 4.0, 1.0, 5.0, -2.0);
        let x = Vector3::new(1.0, -2.0, 0.5);
        let got = Lu::factor(a).unwrap().solve(&(a * x));
        assert!((got - x).amax() < 1e-14, "{got}");

        let c = a.map(|v| Complex::new(v, 0.5 * v - 1.0));
        let z = Vector3::new(Complex::new(1.0, 1.0), Complex::new(-0.5, 2.0), Complex::new(0.0, -1.0));
        let got = Lu::factor(c).unwrap().solve(&(c * z));
        assert!((got - z).camax() < 1e-14, "{got}");

        let singular = Matrix3::new(1.0, 2.0, 3.0, 2.0, 4.0, 6.0, 0.0, 1.0, 1.0);
        assert!(Lu::factor(singular).is_none());
        assert!(Lu::factor(Matrix3::new(f64::NAN, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)).is_none());
    }
}
