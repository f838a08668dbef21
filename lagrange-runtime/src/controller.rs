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
