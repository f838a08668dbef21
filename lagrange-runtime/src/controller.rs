//! Inputs for simulation: a controller supplies u(t, x) to the integrators at every stage.

use nalgebra::SVector;

use crate::scalar::Real;

/// A feedback law u = k(t, x) evaluated by the integrators at every stage of every step.
///
/// Closures `FnMut(T, &SVector<T, NX>) -> SVector<T, NU>` are controllers; [`ZeroInput`] is the unforced system.
pub trait Controller<T: Real, const NX: usize, const NU: usize> {
    /// The input at time `t` and state `x`.
    fn input(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, NU>;
}

impl<T: Real, const NX: usize, const NU: usize, F> Controller<T, NX, NU> for F
where
    F: FnMut(T, &SVector<T, NX>) -> SVector<T, NU>,
{
    #[inline]
    fn input(&mut self, t: T, x: &SVector<T, NX>) -> SVector<T, NU> {
        self(t, x)
    }
}

/// The controller that always returns u = 0: the unforced system.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ZeroInput;

impl<T: Real, const NX: usize, const NU: usize> Controller<T, NX, NU> for ZeroInput {
    #[inline]
    fn input(&mut self, _t: T, _x: &SVector<T, NX>) -> SVector<T, NU> {
        SVector::zeros()
    }
}

/// A constant input u, the same at every time and state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantInput<T: Real, const NU: usize>(pub SVector<T, NU>);

impl<T: Real, const NX: usize, const NU: usize> Controller<T, NX, NU> for ConstantInput<T, NU> {
    #[inline]
    fn input(&mut self, _t: T, _x: &SVector<T, NX>) -> SVector<T, NU> {
        self.0
    }
}

/// Passes a feedback law through unchanged, so that a closure's argument types are inferred.
///
/// An integrator takes any [`Controller`], and a closure passed there directly needs its argument types written out
/// (`|t: f64, x: &SVector<f64, 4>| ...`). Through `feedback` they are inferred:
///
/// ```
/// use lagrange_runtime::controller::feedback;
/// use nalgebra::{SVector, Vector1};
///
/// let mut law = feedback(|_t: f64, x: &SVector<f64, 2>| Vector1::new(-2.0 * x[0] - x[1]));
/// assert_eq!(law(0.0, &SVector::from([1.0, 0.5])), Vector1::new(-2.5));
/// ```
pub fn feedback<T: Real, F, const NX: usize, const NU: usize>(law: F) -> F
where
    F: FnMut(T, &SVector<T, NX>) -> SVector<T, NU>,
{
    law
}
