//! The Hamiltonian of a control system with a running and a terminal cost: H = L + λᵀ f and the derivatives
//! Pontryagin's principle needs, ∂H/∂x (the costate's dynamics λ̇ = −∂H/∂x), ∂H/∂u and ∂²H/∂u² (the minimiser
//! in u), and ∂φ/∂x (the costate's final value).
//!
//! The costate λᵢ is the engine's [`Var::Vel`]`(i)`: a control system has no velocities (its lowering rejects `dot`),
//! so the variable is free, and emission loads it from the `costate` argument ([`costate`]).
//!
//! Invariants: every output is in normal form; the running cost, the Hamiltonian and its derivatives depend on the
//! states, the costates, the inputs and the parameters only; the terminal cost and its gradient on the states and
//! the parameters; the Hessian is symmetric (its entries are derivatives of one series in either order, which the
//! normal form makes equal) and free of the costates when f is affine in u.

use crate::symbolic::{Pool, Series, SymError, Var};

/// The optimal-control problem's derived quantities, in normal form.
pub(super) struct Optimal {
    /// The running cost L(x, u) (zero when only a terminal cost is declared).
    pub running: Series,
    /// The terminal cost φ(x) (zero when none is declared).
    pub terminal: Series,
    /// H = L + Σᵢ λᵢ fᵢ, for the documentation.
    pub hamiltonian: Series,
    /// ∂H/∂xⱼ, one per state.
    pub state_gradient: Vec<Series>,
    /// ∂H/∂uₖ, one per input.
    pub input_gradient: Vec<Series>,
    /// ∂²H/∂uⱼ∂uₖ, row-major.
    pub input_hessian: Vec<Vec<Series>>,
    /// ∂φ/∂xⱼ, one per state.
    pub terminal_gradient: Vec<Series>,
    /// The lower and upper bound of each input, `None` for an unbounded side.
    pub bounds: Vec<(Option<Series>, Option<Series>)>,
}

/// The variable of the costate λᵢ.
pub(super) fn costate(i: usize) -> Var {
    Var::vel(i)
}

/// Derives the Hamiltonian of the dynamics `f` with the running cost `running` and the terminal cost `terminal`,
/// for `nu` inputs; `bounds` (one pair per input) is carried as it is, unbounded when `None`.
///
/// # Errors
/// [`SymError`] on expression swell.
pub(super) fn derive(
    pool: &mut Pool,
    f: &[Series],
    running: Series,
    terminal: Series,
    bounds: Option<Vec<(Option<Series>, Option<Series>)>>,
    nu: usize,
) -> Result<Optimal, SymError> {
    let mut hamiltonian = running.clone();
    for (i, fi) in f.iter().enumerate() {
        let lambda = pool.var(costate(i));
        let term = pool.mul(&lambda, fi)?;
        hamiltonian = pool.add(&hamiltonian, &term);
    }
    let state_gradient = (0..f.len()).map(|j| pool.diff(&hamiltonian, Var::coord(j))).collect::<Result<Vec<_>, _>>()?;
    let input_gradient = (0..nu).map(|k| pool.diff(&hamiltonian, Var::input(k))).collect::<Result<Vec<_>, _>>()?;
    let input_hessian = input_gradient
        .iter()
        .map(|g| (0..nu).map(|k| pool.diff(g, Var::input(k))).collect::<Result<Vec<_>, _>>())
        .collect::<Result<Vec<_>, _>>()?;
    let terminal_gradient = (0..f.len()).map(|j| pool.diff(&terminal, Var::coord(j))).collect::<Result<Vec<_>, _>>()?;
    Ok(Optimal {
        running,
        terminal,
        hamiltonian,
        state_gradient,
        input_gradient,
        input_hessian,
        terminal_gradient,
        bounds: bounds.unwrap_or_else(|| vec![(None, None); nu]),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::Coeff;

    /// ẋ = a x + b u with L = x² + 3u², φ = 5x²: the derivatives by hand, side by side.
    #[test]
    fn scalar_linear_quadratic() {
        let mut pool = Pool::new();
        let (x, u) = (pool.var(Var::coord(0)), pool.var(Var::input(0)));
        let (a, b) = (pool.var(Var::Param(0)), pool.var(Var::Param(1)));
        let ax = pool.mul(&a, &x).unwrap();
        let bu = pool.mul(&b, &u).unwrap();
        let f = pool.add(&ax, &bu);
        let xx = pool.mul(&x, &x).unwrap();
        let uu = pool.mul(&u, &u).unwrap();
        let running = pool.add_scaled(&xx, &uu, Coeff::int(3));
        let terminal = pool.scale(&xx, Coeff::int(5));
        let d = derive(&mut pool, &[f], running, terminal, None, 1).unwrap();
        let lambda = pool.var(costate(0));
        // ∂H/∂x = 2x + aλ, ∂H/∂u = 6u + bλ, ∂²H/∂u² = 6, ∂φ/∂x = 10x.
        let al = pool.mul(&a, &lambda).unwrap();
        let bl = pool.mul(&b, &lambda).unwrap();
        let two_x = pool.scale(&x, Coeff::int(2));
        let six_u = pool.scale(&u, Coeff::int(6));
        assert_eq!(d.state_gradient, vec![pool.add(&two_x, &al)]);
        assert_eq!(d.input_gradient, vec![pool.add(&six_u, &bl)]);
        assert_eq!(d.input_hessian[0][0].as_constant(), Some(Coeff::int(6)));
        assert_eq!(d.terminal_gradient, vec![pool.scale(&x, Coeff::int(10))]);
        assert_eq!(d.bounds.len(), 1);
    }
}
