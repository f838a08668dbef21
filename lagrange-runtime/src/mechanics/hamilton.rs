//! The Hamiltonian picture of a mechanical system: momenta p = ∂L/∂q̇, the Hamiltonian H(q, p) and Hamilton's
//! equations, integrable as a first-order system in the canonical state z = (q, p).
//!
//! With T = ½ q̇ᵀM q̇ + a·q̇ + T₀ the momenta are p = M q̇ + a (p = M q̇ when T is quadratic in q̇), so the Legendre
//! transform inverts with one solve, q̇ = M⁻¹(p − a), and
//!
//! ```text
//! H(q, p, t) = p·q̇ − L = ½ (p − a)ᵀ M⁻¹ (p − a) − T₀ + V,
//! q̇ = ∂H/∂p = M⁻¹(p − a),      ṗ = −∂H/∂q + Q − ∂R/∂q̇ = ∂L/∂q + Q − ∂R/∂q̇,
//! ```
//!
//! the last by the identity ∂H/∂q|_p = −∂L/∂q|_q̇ of the Legendre transform, so no derivative of M⁻¹ is needed:
//! `lagrangian!` derives ∂L/∂q symbolically. H equals the energy function h; it is conserved when nothing drives
//! or damps the system and L does not depend on time.

use nalgebra::{SMatrix, SVector};

use crate::error::DynamicsError;
use crate::linalg;
use crate::mechanics::actuated::Actuated;
use crate::mechanics::system::FirstOrderSystem;

/// The rates (q̇, ṗ) of Hamilton's equations.
pub type CanonicalRates<T, const N: usize> = (SVector<T, N>, SVector<T, N>);

/// The Hamiltonian structure of a mechanical system with `N` coordinates, state size `NX` = 2N and `NU` inputs.
///
/// `lagrangian!` implements it for every declaration without constraints.
pub trait Hamiltonian<const N: usize, const NX: usize, const NU: usize>: Actuated<N, NX, NU> {
    /// The names of the canonical state's components: the coordinates, then their momenta `p_<coordinate>`.
    const CANONICAL_STATES: [&'static str; NX];

    /// The generalized momenta p = ∂L/∂q̇ = M q̇ + a.
    fn momenta(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
    ) -> SVector<Self::Scalar, N>;

    /// The affine map q̇ ↦ p: the mass matrix M(q, t) and the momentum at rest a(q, t) = ∂T₁/∂q̇.
    fn momentum_map(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
    ) -> (SMatrix<Self::Scalar, N, N>, SVector<Self::Scalar, N>);

    /// The Lagrangian L = T − V.
    fn lagrangian(&self, t: Self::Scalar, q: &SVector<Self::Scalar, N>, qd: &SVector<Self::Scalar, N>) -> Self::Scalar;

    /// The rate of the momenta, ṗ = ∂L/∂q − ∂R/∂q̇ + Q(q, q̇, t, u).
    fn canonical_force(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        qd: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> SVector<Self::Scalar, N>;

    /// The velocities of the momenta `p`, q̇ = M⁻¹(p − a), by a Cholesky solve.
    ///
    /// # Errors
    /// [`DynamicsError::MassMatrixNotPositiveDefinite`] when M is not positive definite at `q`.
    fn velocities(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        p: &SVector<Self::Scalar, N>,
    ) -> Result<SVector<Self::Scalar, N>, DynamicsError> {
        let (m, a) = self.momentum_map(t, q);
        linalg::cholesky_solve(&m, &(p - a)).map_err(|e| e.into_error(&[]))
    }

    /// The Hamiltonian H(q, p, t) = p·q̇ − L(q, q̇, t) with q̇ = [`velocities`](Self::velocities)(q, p).
    ///
    /// # Errors
    /// As [`velocities`](Self::velocities).
    fn hamiltonian(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        p: &SVector<Self::Scalar, N>,
    ) -> Result<Self::Scalar, DynamicsError> {
        let qd = self.velocities(t, q, p)?;
        Ok(p.dot(&qd) - self.lagrangian(t, q, &qd))
    }

    /// Hamilton's equations: (q̇, ṗ) at (q, p, t) under the input `u`.
    ///
    /// # Errors
    /// As [`velocities`](Self::velocities).
    fn hamilton_equations(
        &self,
        t: Self::Scalar,
        q: &SVector<Self::Scalar, N>,
        p: &SVector<Self::Scalar, N>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<CanonicalRates<Self::Scalar, N>, DynamicsError> {
        let qd = self.velocities(t, q, p)?;
        Ok((qd, self.canonical_force(t, q, &qd, u)))
    }
}

/// A mechanical system seen in the canonical state z = (q, p), integrable by every integrator: its
/// [`FirstOrderSystem`] is Hamilton's equations, with the same inputs as the system itself.
#[derive(Clone, Copy, Debug)]
pub struct HamiltonianFlow<'a, S, const N: usize> {
    /// The system.
    pub system: &'a S,
}

impl<'a, S, const N: usize> HamiltonianFlow<'a, S, N> {
    /// The Hamiltonian flow of `system`.
    #[must_use]
    pub fn new(system: &'a S) -> Self {
        HamiltonianFlow { system }
    }

    /// The canonical state z = (q, p) of the phase-space state x = (q, q̇) at time `t`.
    #[must_use]
    pub fn canonical_state<const NX: usize, const NU: usize>(
        &self,
        t: S::Scalar,
        x: &SVector<S::Scalar, NX>,
    ) -> SVector<S::Scalar, NX>
    where
        S: Hamiltonian<N, NX, NU>,
    {
        const { assert!(NX == 2 * N, "the canonical state is (q, p)") };
        let q = x.fixed_rows::<N>(0).into_owned();
        let p = self.system.momenta(t, &q, &x.fixed_rows::<N>(N).into_owned());
        let mut z = *x;
        z.fixed_rows_mut::<N>(N).copy_from(&p);
        z
    }

    /// The phase-space state x = (q, q̇) of the canonical state z = (q, p) at time `t`.
    ///
    /// # Errors
    /// As [`Hamiltonian::velocities`].
    pub fn phase_state<const NX: usize, const NU: usize>(
        &self,
        t: S::Scalar,
        z: &SVector<S::Scalar, NX>,
    ) -> Result<SVector<S::Scalar, NX>, DynamicsError>
    where
        S: Hamiltonian<N, NX, NU>,
    {
        const { assert!(NX == 2 * N, "the canonical state is (q, p)") };
        let q = z.fixed_rows::<N>(0).into_owned();
        let qd = self.system.velocities(t, &q, &z.fixed_rows::<N>(N).into_owned())?;
        let mut x = *z;
        x.fixed_rows_mut::<N>(N).copy_from(&qd);
        Ok(x)
    }
}

impl<S, const N: usize, const NX: usize, const NU: usize> FirstOrderSystem<NX, NU> for HamiltonianFlow<'_, S, N>
where
    S: Hamiltonian<N, NX, NU>,
{
    type Scalar = S::Scalar;
    const STATES: [&'static str; NX] = S::CANONICAL_STATES;
    const INPUTS: [&'static str; NU] = <S as FirstOrderSystem<NX, NU>>::INPUTS;

    fn rhs(
        &self,
        t: Self::Scalar,
        z: &SVector<Self::Scalar, NX>,
        u: &SVector<Self::Scalar, NU>,
    ) -> Result<SVector<Self::Scalar, NX>, DynamicsError> {
        const { assert!(NX == 2 * N, "the canonical state is (q, p)") };
        linalg::check_finite("z", z)?;
        linalg::check_finite("u", u)?;
        let q = z.fixed_rows::<N>(0).into_owned();
        let p = z.fixed_rows::<N>(N).into_owned();
        let (qd, pd) = self.system.hamilton_equations(t, &q, &p, u)?;
        let mut zd = SVector::<Self::Scalar, NX>::zeros();
        zd.fixed_rows_mut::<N>(0).copy_from(&qd);
        zd.fixed_rows_mut::<N>(N).copy_from(&pd);
        linalg::check_output(&zd)?;
        Ok(zd)
    }
}
