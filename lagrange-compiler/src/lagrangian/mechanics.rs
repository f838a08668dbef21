//! The Euler-Lagrange derivation: from T, V and R to M, C, g, the bias force and the energies, all in normal form.
//!
//! With L = T − V and T = T₂ + T₁ + T₀ split by degree in q̇, the equations d/dt(∂L/∂q̇) − ∂L/∂q + ∂R/∂q̇ = τ take
//! the form M(q) q̈ + C(q, q̇) q̇ + g(q) + ∂R/∂q̇ = τ with
//!
//! - M = ∂²T₂/∂q̇∂q̇;
//! - C_ij = Σ_k Γ_ijk q̇_k + G_ij, with the Christoffel symbols of the first kind
//!   Γ_ijk = ½(∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) and the gyroscopic matrix of T₁ = a(q)·q̇,
//!   G_ij = ∂a_i/∂q_j − ∂a_j/∂q_i (skew-symmetric, so Ṁ − 2C stays skew-symmetric);
//! - g = ∂(V − T₀)/∂q, the gradient of the effective potential.
//!
//! When the energies depend on time `t` explicitly, d/dt(∂L/∂q̇) also has the term ∂²L/∂q̇∂t = ∂M/∂t q̇ + ∂a/∂t
//! (`explicit_time`), which joins the bias force; C and C q̇ are the same functions of (q, q̇) at frozen t as without
//! time, so Ṁ − 2C (with Ṁ the change of M along q̇) stays skew-symmetric.
//!
//! Invariants: every output is canonical; `coriolis_vector` is computed as d/dt(∂T₂/∂q̇)|_(q̈=0, t frozen) − ∂T₂/∂q + G q̇,
//! independently of `coriolis`, and the two agree exactly (`Σ_j C_ij q̇_j` has the same normal form), which the tests
//! assert. Errors name the physical reason and which coordinate is at fault.

use crate::symbolic::{Atom, Pool, Series, SymError, Var};

/// The energies of a declaration in normal form.
pub(super) struct Energies {
    /// The kinetic energy T(q, q̇).
    pub kinetic: Series,
    /// The potential energy V(q).
    pub potential: Series,
    /// The Rayleigh dissipation function R(q, q̇), zero when absent.
    pub dissipation: Series,
}

/// Everything derived from the energies, in normal form.
pub(crate) struct Derived {
    /// The number of coordinates.
    pub n: usize,
    /// The kinetic energy T.
    pub kinetic: Series,
    /// The potential energy V.
    pub potential: Series,
    /// The dissipation function R.
    pub dissipation: Series,
    /// The parts of T of degree 2, 1 and 0 in q̇.
    pub kinetic_parts: [Series; 3],
    /// The mass matrix, row-major, symmetric.
    pub mass: Vec<Vec<Series>>,
    /// The Coriolis matrix, row-major.
    pub coriolis: Vec<Vec<Series>>,
    /// C(q, q̇) q̇.
    pub coriolis_vector: Vec<Series>,
    /// g(q) = ∂(V − T₀)/∂q.
    pub gravity: Vec<Series>,
    /// ∂R/∂q̇.
    pub dissipation_gradient: Vec<Series>,
    /// ∂²L/∂q̇∂t = ∂M/∂t q̇ + ∂a/∂t, zero unless the kinetic energy depends on time.
    pub explicit_time: Vec<Series>,
    /// C q̇ + ∂²L/∂q̇∂t + g + ∂R/∂q̇.
    pub bias: Vec<Series>,
    /// Whether T, V or R depends on time explicitly.
    pub time_varying: bool,
    /// The energy function h = T₂ − T₀ + V.
    pub energy_function: Series,
}

/// Why the energies do not define a mechanical system.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(super) enum PhysicsError {
    /// T is not a polynomial in the velocities (a velocity under a function, a root or a division).
    KineticNotPolynomial,
    /// T has a term of this degree (3 or more) in the velocities.
    KineticDegree(i32),
    /// T has no part quadratic in the velocities, so M is zero.
    NoQuadraticPart,
    /// The quadratic part of T does not involve this coordinate's velocity: M is singular for every q.
    NoKineticEnergy(usize),
    /// A derived quantity has a coefficient that is infinite or NaN.
    NonFinite(&'static str),
    /// The derivation would exceed the size limit of the symbolic engine.
    Symbolic(SymError),
}

impl From<SymError> for PhysicsError {
    fn from(e: SymError) -> PhysicsError {
        PhysicsError::Symbolic(e)
    }
}

/// The degree of a monomial in the velocities, or `None` when it is not polynomial in them.
fn velocity_degree(pool: &Pool, m: crate::symbolic::MonoId) -> Option<i32> {
    let mono = pool.mono(m);
    let mut degree = 0;
    for &(atom, e) in &*mono.factors {
        match pool.atom(atom) {
            Atom::Var(Var::Vel(_)) if e > 0 => degree += e,
            Atom::Var(Var::Vel(_)) => return None,
            Atom::Var(_) => {}
            _ if pool.atom_vars(atom).iter().any(|v| matches!(v, Var::Vel(_))) => return None,
            _ => {}
        }
    }
    if let Some(trig) = &mono.trig
        && trig.freq.iter().any(|(v, _)| matches!(v, Var::Vel(_)))
    {
        return None;
    }
    Some(degree)
}

/// Splits T into its parts of degree 2, 1 and 0 in q̇.
///
/// # Errors
/// When T is not a polynomial of degree at most 2 in q̇.
pub(super) fn split_kinetic(pool: &Pool, kinetic: &Series) -> Result<[Series; 3], PhysicsError> {
    let mut parts: [Vec<Series>; 3] = Default::default();
    let mut worst = 0;
    for &(m, c) in kinetic.terms() {
        let degree = velocity_degree(pool, m).ok_or(PhysicsError::KineticNotPolynomial)?;
        worst = worst.max(degree);
        if let Ok(d) = usize::try_from(degree)
            && d <= 2
        {
            parts[2 - d].push(Series::from_term(m, c));
        }
    }
    if worst > 2 {
        return Err(PhysicsError::KineticDegree(worst));
    }
    Ok(parts.map(|p| pool.sum(&p)))
}

/// Derives M, C, g and the rest from the energies of a system with `n` coordinates.
///
/// # Errors
/// Every physical reason the energies do not define a system, all at once.
pub(super) fn derive(pool: &mut Pool, n: usize, energies: Energies) -> Result<Derived, Vec<PhysicsError>> {
    let [t2, t1, t0] = split_kinetic(pool, &energies.kinetic).map_err(|e| vec![e])?;
    if t2.is_zero() {
        return Err(vec![PhysicsError::NoQuadraticPart]);
    }
    let missing: Vec<PhysicsError> =
        (0..n).filter(|&i| !pool.depends_on(&t2, vel(i))).map(PhysicsError::NoKineticEnergy).collect();
    if !missing.is_empty() {
        return Err(missing);
    }
    derive_checked(pool, n, energies, [t2, t1, t0]).map_err(|e| vec![e])
}

fn coord(i: usize) -> Var {
    Var::coord(i)
}

fn vel(i: usize) -> Var {
    Var::vel(i)
}

fn derive_checked(pool: &mut Pool, n: usize, energies: Energies, parts: [Series; 3]) -> Result<Derived, PhysicsError> {
    let [t2, t1, t0] = &parts;
    let count = u16::try_from(n).map_err(|_| PhysicsError::Symbolic(SymError::TooLarge))?;
    let velocities: Vec<Series> = (0..n).map(|i| pool.var(vel(i))).collect();

    // Momenta of T₂, p_i = ∂T₂/∂q̇_i = Σ_j M_ij q̇_j, and the mass matrix from them.
    let momenta: Vec<Series> = (0..n).map(|i| pool.diff(t2, vel(i))).collect::<Result<_, _>>()?;
    let mut mass = vec![vec![Series::zero(); n]; n];
    for i in 0..n {
        for j in i..n {
            let m = pool.diff(&momenta[i], vel(j))?;
            mass[i][j] = m.clone();
            mass[j][i] = m;
        }
    }

    // ∂M_ij/∂q_k, for i ≤ j.
    let mut dm = vec![vec![vec![Series::zero(); n]; n]; n];
    for i in 0..n {
        for j in i..n {
            for k in 0..n {
                let d = pool.diff(&mass[i][j], coord(k))?;
                dm[i][j][k] = d.clone();
                dm[j][i][k] = d;
            }
        }
    }

    // The gyroscopic matrix G_ij = ∂a_i/∂q_j − ∂a_j/∂q_i of T₁ = Σ a_i q̇_i.
    let a: Vec<Series> = (0..n).map(|i| pool.diff(t1, vel(i))).collect::<Result<_, _>>()?;
    let mut gyro = vec![vec![Series::zero(); n]; n];
    for i in 0..n {
        for j in 0..n {
            if i != j {
                let (x, y) = (pool.diff(&a[i], coord(j))?, pool.diff(&a[j], coord(i))?);
                gyro[i][j] = pool.sub(&x, &y);
            }
        }
    }

    // C_ij = Σ_k ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk) q̇_k + G_ij.
    let half = crate::symbolic::Coeff::HALF;
    let mut coriolis = vec![vec![Series::zero(); n]; n];
    for i in 0..n {
        for j in 0..n {
            let mut terms = Vec::with_capacity(n + 1);
            for k in 0..n {
                let gamma = pool.add(&dm[i][j][k], &dm[i][k][j]);
                let gamma = pool.sub(&gamma, &dm[j][k][i]);
                if !gamma.is_zero() {
                    let product = pool.mul(&gamma, &velocities[k])?;
                    terms.push(pool.scale(&product, half));
                }
            }
            terms.push(gyro[i][j].clone());
            coriolis[i][j] = pool.sum(&terms);
        }
    }

    // C q̇ = d/dt(∂T₂/∂q̇)|_(q̈=0) − ∂T₂/∂q + G q̇, computed without the matrix. The total time derivative includes
    // ∂/∂t, which is not part of C q̇ but of the explicit-time term below.
    let mut coriolis_vector = Vec::with_capacity(n);
    for i in 0..n {
        let total = pool.time_derivative(&momenta[i], count)?;
        let explicit = pool.diff(&momenta[i], Var::Time)?;
        let transport = pool.sub(&total, &explicit);
        let force = pool.diff(t2, coord(i))?;
        let mut terms = vec![pool.sub(&transport, &force)];
        for j in 0..n {
            terms.push(pool.mul(&gyro[i][j], &velocities[j])?);
        }
        coriolis_vector.push(pool.sum(&terms));
    }

    let effective = pool.sub(&energies.potential, t0);
    let gravity: Vec<Series> = (0..n).map(|i| pool.diff(&effective, coord(i))).collect::<Result<_, _>>()?;
    let dissipation_gradient: Vec<Series> =
        (0..n).map(|i| pool.diff(&energies.dissipation, vel(i))).collect::<Result<_, _>>()?;
    // ∂²L/∂q̇∂t = ∂(M q̇ + a)/∂t, the explicit time rate of the momenta of T₂ + T₁.
    let mut explicit_time = Vec::with_capacity(n);
    for i in 0..n {
        let (quadratic, linear) = (pool.diff(&momenta[i], Var::Time)?, pool.diff(&a[i], Var::Time)?);
        explicit_time.push(pool.add(&quadratic, &linear));
    }
    let bias: Vec<Series> = (0..n)
        .map(|i| pool.sum([&coriolis_vector[i], &explicit_time[i], &gravity[i], &dissipation_gradient[i]]))
        .collect();
    let time_varying =
        [&energies.kinetic, &energies.potential, &energies.dissipation].iter().any(|e| pool.depends_on(e, Var::Time));
    let energy_function = pool.sum([t2, &pool.neg(t0), &energies.potential]);

    let derived = Derived {
        n,
        kinetic: energies.kinetic,
        potential: energies.potential,
        dissipation: energies.dissipation,
        kinetic_parts: parts.clone(),
        mass,
        coriolis,
        coriolis_vector,
        gravity,
        dissipation_gradient,
        explicit_time,
        bias,
        time_varying,
        energy_function,
    };
    for (what, series) in derived.all() {
        if series.terms().iter().any(|(_, c)| !c.is_finite()) {
            return Err(PhysicsError::NonFinite(what));
        }
    }
    Ok(derived)
}

impl Derived {
    /// Every derived series with the name of the quantity it belongs to.
    pub(crate) fn all(&self) -> impl Iterator<Item = (&'static str, &Series)> {
        let matrices = self
            .mass
            .iter()
            .flatten()
            .map(|s| ("mass matrix", s))
            .chain(self.coriolis.iter().flatten().map(|s| ("Coriolis matrix", s)));
        let vectors = self
            .gravity
            .iter()
            .map(|s| ("gravity vector", s))
            .chain(self.coriolis_vector.iter().map(|s| ("Coriolis vector", s)))
            .chain(self.dissipation_gradient.iter().map(|s| ("dissipation force", s)))
            .chain(self.explicit_time.iter().map(|s| ("explicit-time force", s)));
        let scalars = [
            ("kinetic energy", &self.kinetic),
            ("potential energy", &self.potential),
            ("dissipation function", &self.dissipation),
        ];
        matrices.chain(vectors).chain(scalars)
    }
}
