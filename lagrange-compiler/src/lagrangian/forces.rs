//! The generalized forces: the declared `forces` and `power` and the inputs, split into Q = Q₀ + B u.
//!
//! A declaration gives generalized forces in two ways, which add up:
//!
//! - `forces: [Q1, ..., Qn]`, one expression per coordinate in (q, q̇, t, u);
//! - `power: P`, the power of the applied forces, P = Σ F·v over the points where they act. It must be linear in the
//!   velocities, P = Q(q, t, u)·q̇, and the generalized forces are Q_i = ∂P/∂q̇_i: the principle of virtual work,
//!   the natural way to write a force whose direction depends on q (a thruster on a rotating body).
//!
//! With `inputs: [u1, ...]`, Q must be affine in the inputs: B = ∂Q/∂u does not depend on u. Without an `inputs`
//! section the system has one input per coordinate, a generalized force τ added to the declared ones, so B = I.
//!
//! Invariants of the result: `total` is `unactuated + input_matrix · u` exactly; every declared input appears in
//! some column of B.

use super::mechanics::split_kinetic;
use crate::symbolic::{Pool, Series, SymError, Var};

/// The declared sources of generalized forces, lowered.
pub(super) struct Sources<'a> {
    /// The `forces` list, one per coordinate.
    pub forces: Option<&'a [Series]>,
    /// The `power` expression.
    pub power: Option<&'a Series>,
    /// The number of declared inputs, or `None` without an `inputs` section.
    pub inputs: Option<usize>,
}

/// The generalized forces of a system.
pub(crate) struct Forces {
    /// The number of inputs NU: the declared inputs, or one per coordinate.
    pub inputs: usize,
    /// Whether the inputs are declared (`inputs: [...]`); otherwise they are the generalized forces τ.
    pub declared_inputs: bool,
    /// Whether any `forces` or `power` is declared.
    pub applied: bool,
    /// Q(q, q̇, t, u), with the inputs as `Var::Input`.
    pub total: Vec<Series>,
    /// Q₀(q, q̇, t), the force at zero input.
    pub unactuated: Vec<Series>,
    /// B = ∂Q/∂u, by rows (`n` × `inputs`).
    pub input_matrix: Vec<Vec<Series>>,
}

/// Where a generalized force came from, for error messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Source {
    /// Entry `i` of `forces`.
    Entry(usize),
    /// The `power` expression.
    Power,
}

/// Why the declared forces do not define generalized forces.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum ForceError {
    /// The power is not linear in the velocities (a square, a product of two, a velocity under a function).
    PowerNotLinear,
    /// The power has terms free of velocities, which do no virtual work.
    PowerStatic,
    /// A generalized force is not affine in the inputs.
    NotAffine(Source),
    /// A declared input appears in no generalized force.
    UnusedInput(usize),
    /// The derivation would exceed the size limit of the symbolic engine.
    Symbolic(SymError),
}

impl From<SymError> for ForceError {
    fn from(e: SymError) -> ForceError {
        ForceError::Symbolic(e)
    }
}

/// The generalized forces of a system with `n` coordinates.
///
/// # Errors
/// Every reason the sources do not define affine generalized forces, all at once.
pub(super) fn derive(pool: &mut Pool, n: usize, sources: &Sources<'_>) -> Result<Forces, Vec<ForceError>> {
    let mut errors = Vec::new();
    let mut parts: Vec<(Source, Vec<Series>)> = Vec::new();
    if let Some(forces) = sources.forces {
        for (i, f) in forces.iter().enumerate() {
            let mut entry = vec![Series::zero(); n];
            entry[i] = f.clone();
            parts.push((Source::Entry(i), entry));
        }
    }
    if let Some(power) = sources.power {
        match power_forces(pool, n, power) {
            Ok(q) => parts.push((Source::Power, q)),
            Err(e) => errors.push(e),
        }
    }
    let applied = sources.forces.is_some() || sources.power.is_some();
    let declared_inputs = sources.inputs.is_some();
    let inputs = sources.inputs.unwrap_or(n);
    let input = |pool: &mut Pool, k: usize| pool.var(Var::input(k));

    // B = ∂Q/∂u from each source, so that a non-affine input is blamed on the entry that has it.
    let mut input_matrix = vec![vec![Series::zero(); inputs]; n];
    let mut total = vec![Series::zero(); n];
    for (source, q) in &parts {
        let mut affine = true;
        for i in 0..n {
            if q[i].is_zero() {
                continue;
            }
            total[i] = pool.add(&total[i], &q[i]);
            for k in 0..inputs {
                let b = pool.diff(&q[i], Var::input(k)).map_err(|e| vec![e.into()])?;
                affine &= !pool.depends_on_any(&b, |v| matches!(v, Var::Input(_)));
                input_matrix[i][k] = pool.add(&input_matrix[i][k], &b);
            }
        }
        if !affine {
            errors.push(ForceError::NotAffine(*source));
        }
    }
    // A source that failed contributes nothing, so its inputs would look unused: report only the failure.
    if declared_inputs && errors.is_empty() {
        for k in 0..inputs {
            if input_matrix.iter().all(|row| row[k].is_zero()) {
                errors.push(ForceError::UnusedInput(k));
            }
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    // Q₀ = Q − B u, exact since Q is affine in u.
    let mut unactuated = total.clone();
    for i in 0..n {
        for k in 0..inputs {
            let u = input(pool, k);
            let bu = pool.mul(&input_matrix[i][k], &u).map_err(|e| vec![e.into()])?;
            unactuated[i] = pool.sub(&unactuated[i], &bu);
        }
    }
    if !declared_inputs {
        // The inputs are generalized forces τ added to the declared ones: B = I.
        for i in 0..n {
            let tau = input(pool, i);
            total[i] = pool.add(&total[i], &tau);
            input_matrix[i][i] = Pool::constant(crate::symbolic::Coeff::ONE);
        }
    }
    Ok(Forces { inputs, declared_inputs, applied, total, unactuated, input_matrix })
}

/// Q_i = ∂P/∂q̇_i for a power P linear in the velocities.
fn power_forces(pool: &mut Pool, n: usize, power: &Series) -> Result<Vec<Series>, ForceError> {
    let [quadratic, linear, constant] = split_kinetic(pool, power).map_err(|_| ForceError::PowerNotLinear)?;
    if !quadratic.is_zero() {
        return Err(ForceError::PowerNotLinear);
    }
    if !constant.is_zero() {
        return Err(ForceError::PowerStatic);
    }
    (0..n).map(|i| pool.diff(&linear, Var::vel(i)).map_err(ForceError::from)).collect()
}
