//! The derivation of a control system: Jacobians, the control-affine split and the iterated Lie brackets.
//!
//! With f(x, u) in normal form over the states x (`Var::Coord`) and the inputs u (`Var::Input`):
//!
//! - the Jacobians are A = ∂f/∂x and B = ∂f/∂u;
//! - f is control-affine when B does not depend on u (the normal form of ∂²f/∂u∂u is zero); then the input fields
//!   are the columns gₖ = ∂f/∂uₖ and the drift is f₀ = f − Σₖ gₖ uₖ, which is free of u;
//! - the brackets are a Philip Hall basis ([`hall_basis`]) over the generators f₀ (when it is not identically zero),
//!   g₁, …, gₘ, each computed as [X, Y] = (∂Y/∂x) X − (∂X/∂x) Y from its two parts.
//!
//! Invariants: every output is in normal form, so brackets that vanish identically are the zero series; the drift,
//! the fields and the brackets do not depend on the inputs; the basis lists the generators first and then the
//! brackets by non-decreasing length. Errors name the state whose dynamics are not affine and the inputs at fault.

use crate::symbolic::{Pool, Series, SymError, Var};

use super::sections::MAX_BRACKETS;

/// Everything derived from the dynamics, in normal form.
pub(super) struct Derived {
    /// The number of states.
    pub nx: usize,
    /// The number of inputs.
    pub nu: usize,
    /// f(x, u), one series per state.
    pub dynamics: Vec<Series>,
    /// ∂f/∂x, row-major: `state_jacobian[i][j] = ∂fᵢ/∂xⱼ`.
    pub state_jacobian: Vec<Vec<Series>>,
    /// ∂f/∂u, row-major: `input_jacobian[i][k] = ∂fᵢ/∂uₖ`.
    pub input_jacobian: Vec<Vec<Series>>,
    /// The control-affine structure, when f is affine in u.
    pub affine: Option<Affine>,
}

/// f(x, u) = f₀(x) + Σₖ gₖ(x) uₖ.
pub(super) struct Affine {
    /// The drift f₀.
    pub drift: Vec<Series>,
    /// The input fields, `fields[k]` = gₖ.
    pub fields: Vec<Vec<Series>>,
    /// The brackets, when the declaration asks for them.
    pub brackets: Option<Vec<Bracket>>,
}

/// One element of the bracket basis.
pub(super) struct Bracket {
    /// Its name, such as `g1`, `f` or `[g1, [g1, g2]]`.
    pub name: String,
    /// Its length: 1 for a generator.
    pub length: usize,
    /// The vector field, one series per state.
    pub field: Vec<Series>,
}

/// An element of a Hall basis.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum HallElement {
    /// The generator of this index.
    Generator(usize),
    /// The bracket of the elements at these indices of the basis, the left one smaller.
    Bracket(usize, usize),
}

/// The Philip Hall basis of the free Lie algebra on `generators` generators, up to brackets of length
/// `max_length`, with each element's length.
///
/// The elements are ordered by length, and within a length by creation. The generators are in the basis, and a
/// bracket `[a, b]` of basis elements is in it when `a < b` and either `b` is a generator or `b = [c, d]` with
/// `c ≤ a`. Its size per length is Witt's formula: for two generators 2, 1, 2, 3, 6, 9, …
#[must_use]
pub(super) fn hall_basis(generators: usize, max_length: usize) -> Vec<(HallElement, usize)> {
    let mut basis: Vec<(HallElement, usize)> = (0..generators).map(|g| (HallElement::Generator(g), 1)).collect();
    if generators == 0 {
        return basis;
    }
    for length in 2..=max_length {
        let before = basis.len();
        for b in 0..before {
            for a in 0..b {
                if basis[a].1 + basis[b].1 != length {
                    continue;
                }
                let admissible = match basis[b].0 {
                    HallElement::Generator(_) => true,
                    HallElement::Bracket(c, _) => c <= a,
                };
                if admissible {
                    basis.push((HallElement::Bracket(a, b), length));
                }
            }
        }
        // Within one length, order by the left part, then the right, as the elements are usually listed.
        basis[before..].sort_by_key(|(e, _)| match e {
            HallElement::Bracket(a, b) => (*a, *b),
            HallElement::Generator(g) => (*g, 0),
        });
    }
    basis
}

/// Why the brackets cannot be derived.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum LieError {
    /// The derivative of state `state` is not affine in these inputs (each appears non-linearly).
    NotAffine {
        /// The index of the state.
        state: usize,
        /// The inputs that appear non-linearly in it.
        inputs: Vec<usize>,
    },
    /// The basis would have this many elements, more than [`MAX_BRACKETS`].
    TooManyBrackets(usize),
    /// The derivation would exceed the size limit of the symbolic engine.
    Symbolic(SymError),
}

impl From<SymError> for LieError {
    fn from(e: SymError) -> LieError {
        LieError::Symbolic(e)
    }
}

fn state(i: usize) -> Var {
    Var::coord(i)
}

fn input(k: usize) -> Var {
    Var::input(k)
}

/// The inputs `k` for which ∂s/∂uₖ still depends on an input: those that enter `s` non-linearly.
///
/// # Errors
/// [`SymError::TooLarge`] on expression swell.
pub(super) fn nonlinear_inputs(pool: &mut Pool, s: &Series, nu: usize) -> Result<Vec<usize>, SymError> {
    let mut out = Vec::new();
    for k in 0..nu {
        let d = pool.diff(s, input(k))?;
        if pool.depends_on_any(&d, |v| matches!(v, Var::Input(_))) {
            out.push(k);
        }
    }
    Ok(out)
}

/// Derives the Jacobians, the affine structure and, when `brackets` is given, the brackets up to that length.
///
/// # Errors
/// Every reason the requested derivation is impossible: with `brackets`, each state whose dynamics are not affine
/// in the inputs.
pub(super) fn derive(
    pool: &mut Pool,
    nu: usize,
    dynamics: Vec<Series>,
    brackets: Option<usize>,
) -> Result<Derived, Vec<LieError>> {
    derive_inner(pool, nu, dynamics, brackets).map_err(|e| match e {
        Failure::Many(errors) => errors,
        Failure::One(e) => vec![e],
    })
}

enum Failure {
    One(LieError),
    Many(Vec<LieError>),
}

impl From<SymError> for Failure {
    fn from(e: SymError) -> Failure {
        Failure::One(LieError::Symbolic(e))
    }
}

fn jacobian(pool: &mut Pool, field: &[Series], vars: &[Var]) -> Result<Vec<Vec<Series>>, SymError> {
    field.iter().map(|fi| vars.iter().map(|&v| pool.diff(fi, v)).collect()).collect()
}

fn derive_inner(
    pool: &mut Pool,
    nu: usize,
    dynamics: Vec<Series>,
    brackets: Option<usize>,
) -> Result<Derived, Failure> {
    let nx = dynamics.len();
    let states: Vec<Var> = (0..nx).map(state).collect();
    let inputs: Vec<Var> = (0..nu).map(input).collect();
    let state_jacobian = jacobian(pool, &dynamics, &states)?;
    let input_jacobian = jacobian(pool, &dynamics, &inputs)?;
    let is_input = |v: Var| matches!(v, Var::Input(_));
    let affine_everywhere = input_jacobian.iter().flatten().all(|b| !pool.depends_on_any(b, is_input));
    let affine = if affine_everywhere {
        let fields: Vec<Vec<Series>> =
            (0..nu).map(|k| (0..nx).map(|i| input_jacobian[i][k].clone()).collect()).collect();
        let mut drift = Vec::with_capacity(nx);
        for i in 0..nx {
            let mut terms = vec![dynamics[i].clone()];
            for (k, field) in fields.iter().enumerate() {
                let u = pool.var(input(k));
                let product = pool.mul(&field[i], &u)?;
                terms.push(pool.neg(&product));
            }
            drift.push(pool.sum(&terms));
        }
        // With ∂f/∂u free of u, f − Σ gₖ uₖ is free of u; a rest here would be a gap in the normal form.
        if drift.iter().any(|d| pool.depends_on_any(d, is_input)) {
            None
        } else {
            Some(Affine { drift, fields, brackets: None })
        }
    } else {
        None
    };
    let mut derived = Derived { nx, nu, dynamics, state_jacobian, input_jacobian, affine };
    let Some(length) = brackets else {
        return Ok(derived);
    };
    let Some(affine) = &mut derived.affine else {
        let mut errors = Vec::new();
        for (i, f) in derived.dynamics.iter().enumerate() {
            let inputs = nonlinear_inputs(pool, f, nu)?;
            if !inputs.is_empty() {
                errors.push(LieError::NotAffine { state: i, inputs });
            }
        }
        return Err(Failure::Many(errors));
    };
    affine.brackets = Some(lie_brackets(pool, &states, affine, length)?);
    Ok(derived)
}

/// The Hall basis over the drift (when nonzero) and the input fields, derived symbolically.
fn lie_brackets(pool: &mut Pool, states: &[Var], affine: &Affine, length: usize) -> Result<Vec<Bracket>, Failure> {
    let mut generators: Vec<(String, Vec<Series>)> = Vec::new();
    if affine.drift.iter().any(|d| !d.is_zero()) {
        generators.push(("f".to_owned(), affine.drift.clone()));
    }
    for (k, g) in affine.fields.iter().enumerate() {
        generators.push((format!("g{}", k + 1), g.clone()));
    }
    let basis = hall_basis(generators.len(), length);
    if basis.len() > MAX_BRACKETS {
        return Err(Failure::One(LieError::TooManyBrackets(basis.len())));
    }
    let mut out: Vec<Bracket> = Vec::with_capacity(basis.len());
    let mut jacobians: Vec<Option<Vec<Vec<Series>>>> = vec![None; basis.len()];
    for (index, &(element, length)) in basis.iter().enumerate() {
        let bracket = match element {
            HallElement::Generator(g) => {
                let (name, field) = generators[g].clone();
                Bracket { name, length, field }
            }
            HallElement::Bracket(a, b) => {
                for e in [a, b] {
                    if jacobians[e].is_none() {
                        jacobians[e] = Some(jacobian(pool, &out[e].field, states)?);
                    }
                }
                let (da, db) = (jacobians[a].as_ref().expect("computed"), jacobians[b].as_ref().expect("computed"));
                let (x, y) = (&out[a].field, &out[b].field);
                let mut field = Vec::with_capacity(states.len());
                for i in 0..states.len() {
                    let mut terms = Vec::with_capacity(2 * states.len());
                    for j in 0..states.len() {
                        terms.push(pool.mul(&db[i][j], &x[j])?);
                        let product = pool.mul(&da[i][j], &y[j])?;
                        terms.push(pool.neg(&product));
                    }
                    field.push(pool.sum(&terms));
                }
                Bracket { name: format!("[{}, {}]", out[a].name, out[b].name), length, field }
            }
        };
        debug_assert_eq!(out.len(), index);
        out.push(bracket);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sizes(generators: usize, max_length: usize) -> Vec<usize> {
        let basis = hall_basis(generators, max_length);
        (1..=max_length).map(|l| basis.iter().filter(|(_, len)| *len == l).count()).collect()
    }

    #[test]
    fn hall_basis_has_the_size_of_witts_formula() {
        assert_eq!(sizes(2, 6), [2, 1, 2, 3, 6, 9]);
        assert_eq!(sizes(3, 4), [3, 3, 8, 18]);
        assert_eq!(sizes(1, 3), [1, 0, 0]);
    }

    #[test]
    fn hall_basis_of_two_generators_reads_as_in_the_textbooks() {
        let basis = hall_basis(2, 3);
        let names: Vec<String> = {
            let mut names: Vec<String> = Vec::new();
            for (e, _) in &basis {
                let name = match e {
                    HallElement::Generator(g) => format!("g{}", g + 1),
                    HallElement::Bracket(a, b) => format!("[{}, {}]", names[*a], names[*b]),
                };
                names.push(name);
            }
            names
        };
        assert_eq!(names, ["g1", "g2", "[g1, g2]", "[g1, [g1, g2]]", "[g2, [g1, g2]]"]);
    }
}
