//! Inputs and generalized forces: how the inputs u of a mechanical system enter its equations of motion.

use nalgebra::{SMatrix, SVector};

use crate::mechanics::system::FirstOrderSystem;

/// The generalized forces of a mechanical system with `N` coordinates, state x = (q, q̇) of size `NX` = 2N and
/// `NU` inputs.
///
/// Its equations of motion are M q̈ + b = Q with the generalized force affine in the inputs,
///
/// ```text
/// Q(q, q̇, t, u) = Q₀(q, q̇, t) + B(q, q̇, t) u
/// ```
///
/// where Q₀ is the [`unactuated_force`](Self::unactuated_force) and B the [`input_matrix`](Self::input_matrix).
/// A `lagrangian!` declaration without an `inputs` section has one input per coordinate, u = τ, so B = I and Q₀
/// holds the declared `forces` and `power` (zero when there are none). With `inputs: [...]`, B = ∂Q/∂u comes from the
/// declared forces: the cart-pole with a force on the cart only has B = (1, 0)ᵀ.
///
/// The [`FirstOrderSystem`] implementation integrates ẋ = (q̇, q̈) with τ = Q(q, q̇, t, u).
pub trait Actuated<const N: usize, const NX: usize, const NU: usize>: FirstOrderSystem<NX, NU> {
    /// The generalized force Q(q, q̇, t, u) = Q₀ + B u.
    fn generalized_force(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, N>;

    /// The input matrix B(q, q̇, t) = ∂Q/∂u, `N` × `NU`.
    fn input_matrix(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SMatrix<Self::Scalar, N, NU>;

    /// The generalized force at zero input, Q₀(q, q̇, t).
    fn unactuated_force(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N>;
}
