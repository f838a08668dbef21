//! Impacts derived from the mechanics: a contact φ(q) ≥ 0 with its Jacobian J(q), and the impact map that the
//! mass matrix of a [`Lagrangian`] system and a restitution coefficient determine.
//!
//! At an impact the contact impulse Λ changes the velocities instantaneously, the configuration q stays, and the
//! normal velocity J q̇ is reversed and scaled by the restitution coefficient e ∈ [0, 1]:
//!
//! ```text
//! M(q) (q̇⁺ − q̇⁻) = J(q)ᵀ Λ,        J(q) q̇⁺ = −e J(q) q̇⁻.
//! ```
//!
//! With Δq̇ = q̇⁺ − q̇⁻ this is the saddle-point system [[M, −Jᵀ], [J, 0]] (Δq̇, Λ) = (0, −(1 + e) J q̇⁻), solved by
//! [`saddle_point_solve`] (a Cholesky factorization of M and of the Schur complement J M⁻¹ Jᵀ). e = 0 is a plastic
//! impact (the contact velocity vanishes), e = 1 an elastic one. Every velocity w with J w = 0 keeps its momentum
//! component, wᵀM q̇⁺ = wᵀM q̇⁻, and the kinetic energy changes by
//! −(1 − e²)/2 · (J q̇⁻)ᵀ (J M⁻¹ Jᵀ)⁻¹ (J q̇⁻), a loss for every e ≤ 1.
//!
//! All `K` rows of a contact are active together (a simultaneous impact, such as a rigid foot landing flat): the
//! impact of several independent contacts of which only some close needs a complementarity problem, not solved
//! here. Give such contacts one [`Contact`] each.

use core::marker::PhantomData;

use nalgebra::{SMatrix, SVector};

use crate::error::{DynamicsError, IntegrationError};
use crate::hybrid::reset::ResetMap;
use crate::integrate::Event;
use crate::mechanics::constrained::saddle_point_solve;
use crate::mechanics::system::Lagrangian;
use crate::scalar::{Real, constant};

/// A unilateral contact φ(q) ≥ 0 of `K` rows on `N` coordinates, with its Jacobian J = ∂φ/∂q (`K` × `N`).
///
/// Write one by hand with [`contact`] from two closures, or implement the trait (a future `contacts:` section of
/// `lagrangian!` generates this implementation from a declared φ, with its symbolic Jacobian).
pub trait Contact<T: Real, const N: usize, const K: usize> {
    /// The gap φ(q): positive when separated, zero in contact.
    fn gap(&self, q: &SVector<T, N>) -> SVector<T, K>;

    /// The contact Jacobian J(q) = ∂φ/∂q.
    fn jacobian(&self, q: &SVector<T, N>) -> SMatrix<T, K, N>;
}

/// A [`Contact`] from a gap closure and a Jacobian closure; built by [`contact`].
#[derive(Clone, Copy, Debug)]
pub struct ContactFn<F, G> {
    gap: F,
    jacobian: G,
}

/// A contact with the gap φ(q) = `gap`(q) and the Jacobian J(q) = `jacobian`(q).
///
/// ```
/// use lagrange_runtime::hybrid::{Contact, contact};
/// use nalgebra::{Matrix1x2, Vector1, Vector2};
///
/// // A point (x, y) above the ground y = 0.
/// let ground = contact(|q: &Vector2<f64>| Vector1::new(q[1]), |_q: &Vector2<f64>| Matrix1x2::new(0.0, 1.0));
/// assert_eq!(ground.gap(&Vector2::new(3.0, 0.5))[0], 0.5);
/// ```
pub fn contact<T, F, G, const N: usize, const K: usize>(gap: F, jacobian: G) -> ContactFn<F, G>
where
    T: Real,
    F: Fn(&SVector<T, N>) -> SVector<T, K>,
    G: Fn(&SVector<T, N>) -> SMatrix<T, K, N>,
{
    ContactFn { gap, jacobian }
}

impl<T: Real, F, G, const N: usize, const K: usize> Contact<T, N, K> for ContactFn<F, G>
where
    F: Fn(&SVector<T, N>) -> SVector<T, K>,
    G: Fn(&SVector<T, N>) -> SMatrix<T, K, N>,
{
    fn gap(&self, q: &SVector<T, N>) -> SVector<T, K> {
        (self.gap)(q)
    }

    fn jacobian(&self, q: &SVector<T, N>) -> SMatrix<T, K, N> {
        (self.jacobian)(q)
    }
}

/// The velocities just after an impact and the impulse that produced them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactVelocity<T: Real, const N: usize, const K: usize> {
    /// The velocities q̇⁺ just after the impact.
    pub qd: SVector<T, N>,
    /// The contact impulse Λ; the generalized impulse is JᵀΛ.
    pub impulse: SVector<T, K>,
}

/// The impact of `system` on `contact` at `q` with the velocities `qd` before it and restitution `restitution`
/// (see the module documentation of `hybrid/impact.rs` for the equations).
///
/// # Errors
/// [`DynamicsError::NonFiniteInput`] for a non-finite argument, [`DynamicsError::MassMatrixNotPositiveDefinite`]
/// when M(q) is not, and [`DynamicsError::DependentConstraints`] when the contact Jacobian has lost rank.
pub fn impact_velocity<S, C, T, const N: usize, const K: usize>(
    system: &S,
    contact: &C,
    restitution: T,
    q: &SVector<T, N>,
    qd: &SVector<T, N>,
) -> Result<ImpactVelocity<T, N, K>, DynamicsError>
where
    T: Real,
    S: Lagrangian<N, Scalar = T>,
    C: Contact<T, N, K>,
{
    crate::linalg::check_finite("q", q)?;
    crate::linalg::check_finite("qd", qd)?;
    let (m, j) = (system.mass_matrix(q), contact.jacobian(q));
    let closing = j * qd * -(T::one() + restitution);
    let (change, impulse) = saddle_point_solve(&m, &j, &SVector::zeros(), &closing, &S::COORDINATES)?;
    let qd = qd + change;
    crate::linalg::check_output(&qd)?;
    Ok(ImpactVelocity { qd, impulse })
}

/// The impact map of a [`Lagrangian`] system on a contact with a restitution coefficient, as a [`ResetMap`] on the
/// phase-space state x = (q, q̇), and the guards of its contact rows.
///
/// ```
/// use lagrange_runtime::hybrid::{Impact, contact};
/// # use lagrange_runtime::{Lagrangian, nalgebra};
/// # use nalgebra::{Matrix1, Vector1};
/// # struct Ball;
/// # impl Lagrangian<1> for Ball {
/// #     type Scalar = f64;
/// #     const COORDINATES: [&'static str; 1] = ["y"];
/// #     fn mass_matrix(&self, _: &Vector1<f64>) -> Matrix1<f64> { Matrix1::new(2.0) }
/// #     fn coriolis_matrix(&self, _: &Vector1<f64>, _: &Vector1<f64>) -> Matrix1<f64> { Matrix1::zeros() }
/// #     fn coriolis_vector(&self, _: &Vector1<f64>, _: &Vector1<f64>) -> Vector1<f64> { Vector1::zeros() }
/// #     fn gravity(&self, _: &Vector1<f64>) -> Vector1<f64> { Vector1::new(19.62) }
/// #     fn dissipation_function(&self, _: &Vector1<f64>, _: &Vector1<f64>) -> f64 { 0.0 }
/// #     fn dissipation_force(&self, _: &Vector1<f64>, _: &Vector1<f64>) -> Vector1<f64> { Vector1::zeros() }
/// #     fn kinetic_energy(&self, _: &Vector1<f64>, v: &Vector1<f64>) -> f64 { v[0] * v[0] }
/// #     fn potential_energy(&self, q: &Vector1<f64>) -> f64 { 19.62 * q[0] }
/// #     fn energy_function(&self, q: &Vector1<f64>, v: &Vector1<f64>) -> f64 { v[0] * v[0] + 19.62 * q[0] }
/// #     fn mass_matrix_and_bias(&self, q: &Vector1<f64>, _: &Vector1<f64>) -> (Matrix1<f64>, Vector1<f64>) {
/// #         (self.mass_matrix(q), self.gravity(q))
/// #     }
/// # }
/// use lagrange_runtime::hybrid::ResetMap;
/// use nalgebra::{Vector2, Matrix1 as J};
///
/// let ground = contact(|q: &Vector1<f64>| *q, |_q: &Vector1<f64>| J::new(1.0));
/// let impact = Impact::new(&Ball, ground, 0.5).unwrap();
/// // Falling at 4 m/s onto the ground, rising at 2 m/s after it.
/// let after = impact.reset(0.0, &Vector2::new(0.0, -4.0)).unwrap();
/// assert!((after[1] - 2.0).abs() < 1e-15);
/// ```
pub struct Impact<'s, S, C, T: Real, const N: usize, const K: usize> {
    system: &'s S,
    contact: C,
    restitution: T,
    rows: PhantomData<[(); K]>,
    coordinates: PhantomData<[(); N]>,
}

impl<S, C: core::fmt::Debug, T: Real, const N: usize, const K: usize> core::fmt::Debug for Impact<'_, S, C, T, N, K> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Impact")
            .field("contact", &self.contact)
            .field("restitution", &self.restitution)
            .finish_non_exhaustive()
    }
}

impl<'s, S, C, T, const N: usize, const K: usize> Impact<'s, S, C, T, N, K>
where
    T: Real,
    S: Lagrangian<N, Scalar = T>,
    C: Contact<T, N, K>,
{
    /// The impact of `system` on `contact` with the restitution coefficient `restitution`: 0 plastic, 1 elastic.
    ///
    /// # Errors
    /// [`IntegrationError::InvalidArgument`] when `restitution` is not in [0, 1].
    pub fn new(system: &'s S, contact: C, restitution: T) -> Result<Self, IntegrationError> {
        if !(restitution >= T::zero() && restitution <= T::one()) {
            return Err(IntegrationError::InvalidArgument { reason: "the restitution coefficient must lie in [0, 1]" });
        }
        Ok(Self { system, contact, restitution, rows: PhantomData, coordinates: PhantomData })
    }

    /// The restitution coefficient.
    pub fn restitution(&self) -> T {
        self.restitution
    }

    /// The contact.
    pub fn contact(&self) -> &C {
        &self.contact
    }

    /// The velocities just after an impact at `q` with the velocities `qd` before it.
    ///
    /// # Errors
    /// As [`impact_velocity`].
    pub fn velocity(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> Result<ImpactVelocity<T, N, K>, DynamicsError> {
        impact_velocity(self.system, &self.contact, self.restitution, q, qd)
    }

    /// The guard of contact row `row` on the phase-space state: φ_row(q) falling through zero.
    ///
    /// Chain [`Event::unilateral`] to have every integration check that the gap stays admissible, and
    /// [`Event::rate_bound`] with a bound on |J_row q̇| to rule out missed grazing crossings.
    ///
    /// A `row` that is not below `K` gives a guard that every integration rejects before its first step, with
    /// [`IntegrationError::InvalidEvent`] naming the row.
    pub fn guard<const NX: usize>(&self, row: usize) -> Event<'_, T, NX> {
        const { assert!(NX == 2 * N, "the phase-space state is (q, q̇)") };
        // An integration refuses an unusable row before evaluating it; evaluated by hand, it is NaN.
        let guard = Event::new(move |_t, x: &SVector<T, NX>| {
            let gap = self.contact.gap(&x.fixed_rows::<N>(0).into_owned());
            gap.get(row).copied().unwrap_or_else(|| constant(f64::NAN))
        })
        .falling()
        .named("contact");
        if row < K {
            guard
        } else {
            guard.invalid(format!("contact row {row} does not exist: the contact has {K} rows"))
        }
    }
}

impl<S, C, T, const N: usize, const K: usize, const NX: usize> ResetMap<T, NX> for Impact<'_, S, C, T, N, K>
where
    T: Real,
    S: Lagrangian<N, Scalar = T>,
    C: Contact<T, N, K>,
{
    fn reset(&self, _t: T, x: &SVector<T, NX>) -> Result<SVector<T, NX>, DynamicsError> {
        const { assert!(NX == 2 * N, "the phase-space state is (q, q̇)") };
        let (q, qd) = (x.fixed_rows::<N>(0).into_owned(), x.fixed_rows::<N>(N).into_owned());
        let after = self.velocity(&q, &qd)?;
        let mut x = *x;
        x.fixed_rows_mut::<N>(N).copy_from(&after.qd);
        Ok(x)
    }
}

/// A borrowed impact is a reset map too, so that one [`Impact`] gives both the guard and the reset of a transition.
impl<S, C, T, const N: usize, const K: usize, const NX: usize> ResetMap<T, NX> for &Impact<'_, S, C, T, N, K>
where
    T: Real,
    S: Lagrangian<N, Scalar = T>,
    C: Contact<T, N, K>,
{
    fn reset(&self, t: T, x: &SVector<T, NX>) -> Result<SVector<T, NX>, DynamicsError> {
        (**self).reset(t, x)
    }
}
