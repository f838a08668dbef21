//! Central finite differences: the default derivatives of the implicit methods where no exact ones are given.
//!
//! Column j of the Jacobian of f at x is (f(x + δⱼeⱼ) − f(x − δⱼeⱼ)) / (2δⱼ) with δⱼ = ε^(1/3)·max(|xⱼ|, 1), where ε
//! is the machine epsilon of the scalar type. The truncation error of the central difference is O(δ²) and its
//! rounding error O(ε/δ); the step ε^(1/3) balances the two, for a relative error of about ε^(2/3) (4·10⁻¹¹ for
//! `f64`, 2·10⁻⁵ for `f32`) where f is smooth on the scale of max(|xⱼ|, 1). The step actually taken is the
//! difference of the two representable arguments, so that rounding of xⱼ ± δⱼ does not bias the quotient.

use nalgebra::{SMatrix, SVector};

use crate::scalar::{Real, epsilon};

/// The step of a central difference in a variable of value `x`: ε^(1/3)·max(|x|, 1).
#[must_use]
pub fn central_step<T: Real>(x: T) -> T {
    epsilon::<T>().cbrt() * x.abs().max(T::one())
}

/// The Jacobian ∂f/∂x (`R` × `C`) of `f` at `x` by central differences, 2`C` evaluations of `f`.
///
/// # Errors
/// The first error of `f`.
pub fn central_jacobian<T, E, const R: usize, const C: usize>(
    x: &SVector<T, C>,
    mut f: impl FnMut(&SVector<T, C>) -> Result<SVector<T, R>, E>,
) -> Result<SMatrix<T, R, C>, E>
where
    T: Real,
{
    let mut jacobian = SMatrix::<T, R, C>::zeros();
    for j in 0..C {
        let step = central_step(x[j]);
        let (mut plus, mut minus) = (*x, *x);
        plus[j] += step;
        minus[j] -= step;
        let width = plus[j] - minus[j];
        let column = (f(&plus)? - f(&minus)?) / width;
        jacobian.set_column(j, &column);
    }
    Ok(jacobian)
}

/// [`central_jacobian`] of a function that cannot fail.
#[must_use]
pub fn central_jacobian_infallible<T: Real, const R: usize, const C: usize>(
    x: &SVector<T, C>,
    mut f: impl FnMut(&SVector<T, C>) -> SVector<T, R>,
) -> SMatrix<T, R, C> {
    match central_jacobian::<T, core::convert::Infallible, R, C>(x, |v| Ok(f(v))) {
        Ok(jacobian) => jacobian,
        Err(never) => match never {},
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    #[test]
    fn differences_a_smooth_map_to_the_expected_accuracy() {
        // f(x, y) = (sin x · y, x² + eʸ), ∂f/∂(x, y) = [[cos x · y, sin x], [2x, eʸ]].
        let f = |v: &Vector2<f64>| Vector2::new(v[0].sin() * v[1], v[0] * v[0] + v[1].exp());
        for at in [Vector2::new(0.3, -1.2), Vector2::new(40.0, 2.0), Vector2::new(0.0, 0.0)] {
            let got = central_jacobian_infallible(&at, f);
            let want = Matrix2::new(at[0].cos() * at[1], at[0].sin(), 2.0 * at[0], at[1].exp());
            let scale = want.amax().max(1.0);
            assert!((got - want).amax() < 1e-9 * scale, "at {at}: {got} vs {want}");
        }
        // The error of f propagates.
        let failing = central_jacobian::<f64, &str, 1, 2>(&Vector2::zeros(), |_| Err("no"));
        assert_eq!(failing, Err("no"));
    }
}
