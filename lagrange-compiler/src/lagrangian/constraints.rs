//! Constraints: holonomic φ(q, t) = 0 and Pfaffian A(q, t) q̇ + b(q, t) = 0, brought to the velocity level.
//!
//! Every constraint becomes a velocity constraint ψ(q, q̇, t) = J(q, t) q̇ + j(q, t) = 0: for a holonomic one
//! ψ = dφ/dt (so J = ∂φ/∂q and j = ∂φ/∂t), for a Pfaffian one ψ is the declared expression. Along a motion
//! dψ/dt = J q̈ + γ = 0 with the velocity-product term γ = Σ_k ∂ψ/∂q_k q̇_k + ∂ψ/∂t, which is the total time
//! derivative of ψ with q̇ held fixed. The Baumgarte term with rate ω is s = 2ωψ + ω²φ for a holonomic row and
//! s = ωψ for a Pfaffian one, so that the forward dynamics enforce J q̈ = −γ − s (see the runtime's `constrained`).
//!
//! Invariants of the result: the holonomic rows come first, in declaration order, then the Pfaffian ones; J does not
//! depend on the velocities; there are fewer constraints than coordinates.

use super::mechanics::split_kinetic;
use crate::symbolic::{Coeff, Pool, Series, SymError, Var};

/// The constraints of a system in normal form.
pub(crate) struct Constraints {
    /// The number of holonomic constraints, the first rows.
    pub holonomic: usize,
    /// φ of the holonomic rows, zero in the Pfaffian rows.
    pub position: Vec<Series>,
    /// ψ, the constraints at the velocity level.
    pub velocity: Vec<Series>,
    /// J = ∂ψ/∂q̇, by rows (`k` × `n`).
    pub jacobian: Vec<Vec<Series>>,
    /// γ, the velocity-product term: dψ/dt = J q̈ + γ.
    pub bias: Vec<Series>,
    /// The Baumgarte rate ω, when declared.
    pub rate: Option<Series>,
    /// The Baumgarte term s (zero without a rate).
    pub stabilization: Vec<Series>,
}

/// Why the declared constraints do not define constraints.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum ConstraintError {
    /// Holonomic constraint `k` depends on no coordinate.
    NoCoordinate(usize),
    /// Velocity constraint `k` depends on no velocity.
    NoVelocity(usize),
    /// Velocity constraint `k` is not linear in the velocities.
    NotLinear(usize),
    /// There are at least as many constraints as coordinates.
    TooMany {
        /// The number of constraints.
        constraints: usize,
    },
    /// The derivation would exceed the size limit of the symbolic engine.
    Symbolic(SymError),
}

impl From<SymError> for ConstraintError {
    fn from(e: SymError) -> ConstraintError {
        ConstraintError::Symbolic(e)
    }
}

/// Derives the constraints of a system with `n` coordinates from the lowered `holonomic` φ and `pfaffian` ψ, with
/// the Baumgarte `rate`.
///
/// # Errors
/// Every reason the constraints are not admissible, all at once.
pub(super) fn derive(
    pool: &mut Pool,
    n: usize,
    holonomic: &[Series],
    pfaffian: &[Series],
    rate: Option<&Series>,
) -> Result<Constraints, Vec<ConstraintError>> {
    let count = crate::symbolic::saturating_index(n);
    let mut errors = Vec::new();
    let k = holonomic.len() + pfaffian.len();
    if k >= n {
        errors.push(ConstraintError::TooMany { constraints: k });
    }
    let is_coordinate = |v: Var| matches!(v, Var::Coord(_));
    for (i, phi) in holonomic.iter().enumerate() {
        if !pool.depends_on_any(phi, is_coordinate) {
            errors.push(ConstraintError::NoCoordinate(i));
        }
    }
    for (i, psi) in pfaffian.iter().enumerate() {
        match split_kinetic(pool, psi) {
            Ok([quadratic, linear, _]) if quadratic.is_zero() => {
                if linear.is_zero() {
                    errors.push(ConstraintError::NoVelocity(holonomic.len() + i));
                }
            }
            _ => errors.push(ConstraintError::NotLinear(holonomic.len() + i)),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    derive_checked(pool, count, holonomic, pfaffian, rate).map_err(|e| vec![e.into()])
}

fn derive_checked(
    pool: &mut Pool,
    count: u16,
    holonomic: &[Series],
    pfaffian: &[Series],
    rate: Option<&Series>,
) -> Result<Constraints, SymError> {
    let n = usize::from(count);
    let mut position = holonomic.to_vec();
    position.resize(holonomic.len() + pfaffian.len(), Series::zero());
    let mut velocity = Vec::with_capacity(position.len());
    for phi in holonomic {
        velocity.push(pool.time_derivative(phi, count)?);
    }
    velocity.extend(pfaffian.iter().cloned());
    let mut jacobian = Vec::with_capacity(velocity.len());
    let mut bias = Vec::with_capacity(velocity.len());
    for psi in &velocity {
        let row: Vec<Series> = (0..n).map(|i| pool.diff(psi, Var::vel(i))).collect::<Result<_, _>>()?;
        jacobian.push(row);
        // With q̇ held fixed, the total time derivative of ψ is everything of dψ/dt but J q̈.
        bias.push(pool.time_derivative(psi, count)?);
    }
    let mut stabilization = vec![Series::zero(); velocity.len()];
    if let Some(omega) = rate {
        let two_omega = pool.scale(omega, Coeff::int(2));
        let omega_squared = pool.mul(omega, omega)?;
        for (row, s) in stabilization.iter_mut().enumerate() {
            *s = if row < holonomic.len() {
                let damping = pool.mul(&two_omega, &velocity[row])?;
                let stiffness = pool.mul(&omega_squared, &position[row])?;
                pool.add(&damping, &stiffness)
            } else {
                pool.mul(omega, &velocity[row])?
            };
        }
    }
    Ok(Constraints {
        holonomic: holonomic.len(),
        position,
        velocity,
        jacobian,
        bias,
        rate: rate.cloned(),
        stabilization,
    })
}
