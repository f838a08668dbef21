//! The derivations behind linearisation and the Hamiltonian: the residual of the equations of motion with its
//! partial derivatives, the momenta and ∂L/∂q.
//!
//! The residual r(q, q̇, q̈, t, u) = M q̈ + b − Q vanishes along every motion; its partial derivatives ∂r/∂q,
//! ∂r/∂q̇ and ∂r/∂u are taken symbolically here, and the runtime turns them into A = ∂f/∂x and B = ∂f/∂u with one
//! numeric solve with M, so M is never inverted symbolically. The accelerations are `Var::Acc`, the inputs
//! `Var::Input`. For the Hamiltonian picture: p = ∂L/∂q̇ = M q̇ + a with a = ∂T₁/∂q̇, L = T − V, ∂L/∂q, and the rate
//! of the momenta ṗ = ∂L/∂q − ∂R/∂q̇ + Q; for variational integrators, the partial derivatives ∂p/∂q, ∂ṗ/∂q and
//! ∂ṗ/∂q̇ that their Newton iteration needs.

use super::forces::Forces;
use super::mechanics::Derived;
use crate::symbolic::{Pool, Series, SymError, Var};

/// The partial derivatives of the residual of the equations of motion and the Hamiltonian quantities. The
/// residual r itself, the momenta p and L are emitted as calls to M, b, T and V, so they are not kept.
pub(crate) struct Analysis {
    /// ∂r/∂q, by rows.
    pub position: Vec<Vec<Series>>,
    /// ∂r/∂q̇, by rows.
    pub velocity: Vec<Vec<Series>>,
    /// ∂r/∂u = −B, by rows.
    pub input: Vec<Vec<Series>>,
    /// a = ∂T₁/∂q̇, the momenta at rest.
    pub momentum_offset: Vec<Series>,
    /// ṗ = ∂L/∂q − ∂R/∂q̇ + Q.
    pub canonical_force: Vec<Series>,
    /// ∂p/∂q at fixed q̇, by rows, for the Newton iteration of variational integrators.
    pub momentum_jacobian: Vec<Vec<Series>>,
    /// ∂ṗ/∂q of the canonical force, by rows.
    pub force_position: Vec<Vec<Series>>,
    /// ∂ṗ/∂q̇ of the canonical force, by rows.
    pub force_velocity: Vec<Vec<Series>>,
}

/// Derives the residual's Jacobians and the Hamiltonian quantities.
///
/// # Errors
/// [`SymError::TooLarge`] on expression swell.
pub(super) fn derive(pool: &mut Pool, derived: &Derived, forces: &Forces) -> Result<Analysis, SymError> {
    let n = derived.n;
    let mut residual = Vec::with_capacity(n);
    for i in 0..n {
        let mut terms = vec![derived.bias[i].clone(), pool.neg(&forces.total[i])];
        for j in 0..n {
            let acceleration = pool.var(Var::acc(j));
            terms.push(pool.mul(&derived.mass[i][j], &acceleration)?);
        }
        residual.push(pool.sum(&terms));
    }
    let jacobian =
        |pool: &mut Pool, var: &dyn Fn(usize) -> Var, columns: usize| -> Result<Vec<Vec<Series>>, SymError> {
            residual.iter().map(|r| (0..columns).map(|k| pool.diff(r, var(k))).collect()).collect()
        };
    let position = jacobian(pool, &Var::coord, n)?;
    let velocity = jacobian(pool, &Var::vel, n)?;
    let input = jacobian(pool, &Var::input, forces.inputs)?;

    let momenta: Vec<Series> = (0..n).map(|i| pool.diff(&derived.kinetic, Var::vel(i))).collect::<Result<_, _>>()?;
    let momentum_offset: Vec<Series> =
        (0..n).map(|i| pool.diff(&derived.kinetic_parts[1], Var::vel(i))).collect::<Result<_, _>>()?;
    let lagrangian = pool.sub(&derived.kinetic, &derived.potential);
    let mut canonical_force = Vec::with_capacity(n);
    for i in 0..n {
        let gradient = pool.diff(&lagrangian, Var::coord(i))?;
        canonical_force.push(pool.sum([&gradient, &pool.neg(&derived.dissipation_gradient[i]), &forces.total[i]]));
    }
    let partials = |pool: &mut Pool, rows: &[Series], var: fn(usize) -> Var| -> Result<Vec<Vec<Series>>, SymError> {
        rows.iter().map(|r| (0..n).map(|k| pool.diff(r, var(k))).collect()).collect()
    };
    let momentum_jacobian = partials(pool, &momenta, Var::coord)?;
    let force_position = partials(pool, &canonical_force, Var::coord)?;
    let force_velocity = partials(pool, &canonical_force, Var::vel)?;
    Ok(Analysis {
        position,
        velocity,
        input,
        momentum_offset,
        canonical_force,
        momentum_jacobian,
        force_position,
        force_velocity,
    })
}
