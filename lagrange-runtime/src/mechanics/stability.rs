//! The linear stability of an equilibrium from the eigenvalues of its Jacobian A: the eigenvalues in `f64` and the
//! classification by their real parts.
//!
//! These are the numerical parts of [`Linearize::find_equilibrium`](crate::linearize::Linearize::find_equilibrium), which
//! classifies every rest point it finds; they take plain matrices and know nothing of the system.

use nalgebra::{Complex, DMatrix, SMatrix, SVector};

use crate::scalar::{Real, to_f64};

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

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Matrix2;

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
}
