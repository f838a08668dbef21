//! Reset maps x⁺ = Δ(t, x⁻): what a hybrid transition does to the state when its guard fires.

use nalgebra::SVector;

use crate::error::DynamicsError;
use crate::scalar::Real;

/// A reset map x⁺ = Δ(t, x⁻), applied to the state located on a guard.
///
/// Closures `Fn(T, &SVector<T, NX>) -> SVector<T, NX>` are infallible reset maps; a reset that can fail (the
/// impact map of [`Impact`](super::Impact), which factors a mass matrix) implements the trait itself.
pub trait ResetMap<T: Real, const NX: usize> {
    /// The state just after the jump, from the time `t` and the state `x` just before it.
    ///
    /// # Errors
    /// When the map is undefined at `x`, for example a mass matrix that is not positive definite.
    fn reset(&self, t: T, x: &SVector<T, NX>) -> Result<SVector<T, NX>, DynamicsError>;
}

impl<T: Real, const NX: usize, F> ResetMap<T, NX> for F
where
    F: Fn(T, &SVector<T, NX>) -> SVector<T, NX>,
{
    #[inline]
    fn reset(&self, t: T, x: &SVector<T, NX>) -> Result<SVector<T, NX>, DynamicsError> {
        Ok(self(t, x))
    }
}

/// The identity reset, x⁺ = x⁻: a pure mode switch.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Identity;

impl<T: Real, const NX: usize> ResetMap<T, NX> for Identity {
    #[inline]
    fn reset(&self, _t: T, x: &SVector<T, NX>) -> Result<SVector<T, NX>, DynamicsError> {
        Ok(*x)
    }
}
