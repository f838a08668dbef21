//! Robustness of generated systems: no generated function panics for any input, and every failure names its cause.
//!
//! Five two-coordinate systems (a double pendulum, a cart-pole, a spring pendulum written with `sqrt`, a particle
//! in polar coordinates with `ln` and a division, a particle in a rotating frame) and two one-coordinate ones (a
//! pendulum and a spring of huge negative stiffness) are fed arbitrary q, q̇, τ and arbitrary parameters: zero,
//! negative, NaN, ±∞, 1e300, 1e-300 and subnormals. Each property is one function with [`CASES`] cases and checks
//! every system; a panic anywhere fails it.

use crate::common;

use std::fmt::Debug;

use common::systems::{CartPole, DoublePendulumRelative};
use lagrange::controller::{ConstantInput, Controller};
use lagrange::error::{DynamicsError, IntegrationError};
use lagrange::integrate::{IntegrationFailure, Tolerances, Trajectory};
use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector, Vector1, Vector2};
use proptest::prelude::*;
use proptest::strategy::BoxedStrategy;
use proptest::test_runner::{RngSeed, TestCaseError};

/// The number of cases of every property.
const CASES: u32 = 256;

/// The configuration of every property: [`CASES`] cases from a fixed seed, so that every run checks the same
/// inputs, and no regression files (a failure prints its minimal input).
fn config() -> ProptestConfig {
    ProptestConfig {
        cases: CASES,
        rng_seed: RngSeed::Fixed(0x1a9_7a49e),
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

lagrangian! {
    /// A mass on a spring of rest length `l0` in the plane, in Cartesian coordinates: V has √(x² + y²).
    pub struct SpringPendulum {
        coordinates: [x, y],
        parameters: [m = 1.0, k = 10.0, l0 = 1.0, g = 9.81, b = 0.1],
        let r = sqrt(x.powi(2) + y.powi(2));
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: k / 2.0 * (r - l0).powi(2) + m * g * y,
        dissipation: b / 2.0 * dot(r).powi(2),
    }
}

lagrangian! {
    /// A particle in polar coordinates under −k/r + c·ln r: M = diag(m, m r²) is singular at r = 0.
    pub struct Polar {
        coordinates: [r, phi],
        parameters: [m = 1.0, k = 1.0, c = 0.1],
        kinetic: m / 2.0 * (dot(r).powi(2) + (r * dot(phi)).powi(2)),
        potential: -k / r + c * ln(r),
    }
}

lagrangian! {
    /// A particle on a spring in a plane rotating at `w`: gyroscopic and centrifugal terms.
    pub struct RotatingFrame {
        coordinates: [x, y],
        parameters: [m = 1.2, w = 0.8, k = 2.0],
        kinetic: m / 2.0 * ((dot(x) - w * y).powi(2) + (dot(y) + w * x).powi(2)),
        potential: k / 2.0 * (x.powi(2) + y.powi(2)),
    }
}

lagrangian! {
    /// A damped pendulum, to be given a tiny mass.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.1],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

lagrangian! {
    /// A mass on a spring of huge negative stiffness: x grows like e^(1414 t) and overflows.
    pub struct Repeller {
        coordinates: [x],
        parameters: [m = 1.0, k = 1e6],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: -k * x.powi(2),
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Inputs.
// ---------------------------------------------------------------------------------------------------------------

/// The values that break numerical code: zeros of both signs, infinities, NaN, the extremes and subnormals.
static SPECIAL: [f64; 17] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e300,
    -1e300,
    1e-300,
    -1e-300,
];

/// Any `f64`: mostly moderate, often one of [`SPECIAL`], sometimes from every class of floating-point number.
fn real() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![
        3 => -10.0..10.0,
        2 => prop::sample::select(&SPECIAL[..]),
        1 => prop::num::f64::ANY,
    ]
}

/// A physical parameter: positive and moderate.
fn positive() -> impl Strategy<Value = f64> + Clone {
    0.1..10.0
}

/// A parameter that makes a mass or a length degenerate: zero of either sign or negative.
fn degenerate() -> impl Strategy<Value = f64> + Clone {
    prop_oneof![Just(0.0), Just(-0.0), -10.0..-1e-3]
}

/// A vector of `D` values from `values`.
fn vector<const D: usize>(values: impl Strategy<Value = f64> + Clone) -> impl Strategy<Value = SVector<f64, D>> {
    prop::array::uniform::<_, D>(values).prop_map(SVector::from)
}

/// Equal as bit patterns, or both NaN.
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// [`same`] for every entry.
fn same_matrix<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> bool {
    a.iter().zip(b.iter()).all(|(x, y)| same(*x, *y))
}

/// The first non-finite component and its value.
fn first_non_finite<const D: usize>(x: &SVector<f64, D>) -> Option<(usize, f64)> {
    x.iter().position(|v| !v.is_finite()).map(|i| (i, x[i]))
}

/// The first non-finite component among the named arguments, in order.
fn first_non_finite_argument<const D: usize>(
    arguments: &[(&'static str, &SVector<f64, D>)],
) -> Option<(&'static str, usize, f64)> {
    arguments.iter().find_map(|(name, x)| first_non_finite(x).map(|(i, v)| (*name, i, v)))
}

/// What `lagrangian!` implements for a system with `N` coordinates and `NX = 2N` states.
trait Generated<const N: usize, const NX: usize>:
    Lagrangian<N, Scalar = f64> + FirstOrderSystem<NX, N, Scalar = f64> + Debug
{
}

impl<S, const N: usize, const NX: usize> Generated<N, NX> for S where
    S: Lagrangian<N, Scalar = f64> + FirstOrderSystem<NX, N, Scalar = f64> + Debug
{
}

/// A generated system under test, with the strategies for its parameters.
trait Subject<const N: usize, const NX: usize>: Generated<N, NX> + Sized + 'static {
    /// The system with arbitrary parameters.
    fn arbitrary() -> BoxedStrategy<Self>;
    /// The system with moderate positive masses, lengths and stiffnesses.
    fn physical() -> BoxedStrategy<Self>;
    /// The system with a mass matrix that is singular or indefinite at every configuration.
    fn degenerate() -> BoxedStrategy<Self>;
    /// Moves a configuration into the domain where the physical system is regular (the identity for most).
    fn regular(q: SVector<f64, N>) -> SVector<f64, N> {
        q
    }
}

impl Subject<2, 4> for DoublePendulumRelative {
    fn arbitrary() -> BoxedStrategy<Self> {
        (real(), real(), real(), real(), real(), real())
            .prop_map(|(m1, m2, l1, l2, g, b)| Self { m1, m2, l1, l2, g, b })
            .boxed()
    }
    fn physical() -> BoxedStrategy<Self> {
        (positive(), positive(), positive(), positive(), positive(), positive())
            .prop_map(|(m1, m2, l1, l2, g, b)| Self { m1, m2, l1, l2, g, b })
            .boxed()
    }
    fn degenerate() -> BoxedStrategy<Self> {
        // M₂₂ = m2·l2² ≤ 0 when m2 ≤ 0 or l2 = 0. (l1 = 0 is `massless_first_link_is_singular`.)
        (Self::physical(), degenerate(), any::<bool>())
            .prop_map(
                |(system, bad, mass)| {
                    if mass { Self { m2: bad, ..system } } else { Self { l2: bad.abs() * 0.0, ..system } }
                },
            )
            .boxed()
    }
}

impl Subject<2, 4> for CartPole {
    fn arbitrary() -> BoxedStrategy<Self> {
        (real(), real(), real(), real(), real()).prop_map(|(mc, mp, l, g, b)| Self { mc, mp, l, g, b }).boxed()
    }
    fn physical() -> BoxedStrategy<Self> {
        (positive(), positive(), positive(), positive(), positive())
            .prop_map(|(mc, mp, l, g, b)| Self { mc, mp, l, g, b })
            .boxed()
    }
    fn degenerate() -> BoxedStrategy<Self> {
        // M₂₂ = mp·l² ≤ 0 when mp ≤ 0 or l = 0; M₁₁ = mc + mp ≤ 0 when mc ≤ −mp.
        (Self::physical(), degenerate(), 0..3u8)
            .prop_map(|(system, bad, which)| match which {
                0 => Self { mp: bad, ..system },
                1 => Self { l: bad.abs() * 0.0, ..system },
                _ => Self { mc: bad - system.mp, ..system },
            })
            .boxed()
    }
}

impl Subject<2, 4> for SpringPendulum {
    fn arbitrary() -> BoxedStrategy<Self> {
        (real(), real(), real(), real(), real()).prop_map(|(m, k, l0, g, b)| Self { m, k, l0, g, b }).boxed()
    }
    fn physical() -> BoxedStrategy<Self> {
        (positive(), positive(), positive(), positive(), positive())
            .prop_map(|(m, k, l0, g, b)| Self { m, k, l0, g, b })
            .boxed()
    }
    fn degenerate() -> BoxedStrategy<Self> {
        (Self::physical(), degenerate()).prop_map(|(system, m)| Self { m, ..system }).boxed()
    }
}

impl Subject<2, 4> for Polar {
    fn arbitrary() -> BoxedStrategy<Self> {
        (real(), real(), real()).prop_map(|(m, k, c)| Self { m, k, c }).boxed()
    }
    fn physical() -> BoxedStrategy<Self> {
        (positive(), positive(), positive()).prop_map(|(m, k, c)| Self { m, k, c }).boxed()
    }
    fn degenerate() -> BoxedStrategy<Self> {
        (Self::physical(), degenerate()).prop_map(|(system, m)| Self { m, ..system }).boxed()
    }
    /// −k/r and ln r need r > 0, and M is singular at r = 0.
    fn regular(q: Vector2<f64>) -> Vector2<f64> {
        Vector2::new(q[0].abs() + 0.1, q[1])
    }
}

impl Subject<2, 4> for RotatingFrame {
    fn arbitrary() -> BoxedStrategy<Self> {
        (real(), real(), real()).prop_map(|(m, w, k)| Self { m, w, k }).boxed()
    }
    fn physical() -> BoxedStrategy<Self> {
        (positive(), positive(), positive()).prop_map(|(m, w, k)| Self { m, w, k }).boxed()
    }
    fn degenerate() -> BoxedStrategy<Self> {
        (Self::physical(), degenerate()).prop_map(|(system, m)| Self { m, ..system }).boxed()
    }
}

/// The five two-coordinate systems, each drawn from its `$kind` strategy (`arbitrary`, `physical`, `degenerate`).
macro_rules! systems {
    ($kind:ident) => {
        (
            DoublePendulumRelative::$kind(),
            CartPole::$kind(),
            SpringPendulum::$kind(),
            Polar::$kind(),
            RotatingFrame::$kind(),
        )
    };
}

/// Runs `$check(system, args...)?` for each of the five systems of the tuple `$systems`.
macro_rules! for_each {
    ($systems:expr, $check:ident($($arg:expr),* $(,)?)) => {{
        let (a, b, c, d, e) = &$systems;
        $check(a, $($arg),*)?;
        $check(b, $($arg),*)?;
        $check(c, $($arg),*)?;
        $check(d, $($arg),*)?;
        $check(e, $($arg),*)?;
    }};
}

// ---------------------------------------------------------------------------------------------------------------
// Evaluations.
// ---------------------------------------------------------------------------------------------------------------

/// Calls every method that returns plain values: none may panic, and M is symmetric bit for bit whatever the input
/// (NaN in gives NaN out, which these methods have no way to report).
fn plain_methods<S: Generated<N, NX>, const N: usize, const NX: usize>(
    system: &S,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    qdd: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let m = system.mass_matrix(q);
    prop_assert!(same_matrix(&m, &m.transpose()), "{system:?}: M = {m} is not symmetric");
    let (fused, _bias) = system.mass_matrix_and_bias(q, qd);
    prop_assert!(same_matrix(&m, &fused), "{system:?}: the fused M = {fused} differs from M = {m}");
    let _ = system.coriolis_matrix(q, qd);
    let _ = system.coriolis_vector(q, qd);
    let _ = system.gravity(q);
    let _ = system.dissipation_function(q, qd);
    let _ = system.dissipation_force(q, qd);
    let _ = system.kinetic_energy(q, qd);
    let _ = system.potential_energy(q);
    let _ = system.total_energy(q, qd);
    let _ = system.energy_function(q, qd);
    let _ = system.inverse_dynamics(q, qd, qdd);
    Ok(())
}

/// Checks one outcome of `forward_dynamics`: `Ok` only for finite arguments and with finite components;
/// `NonFiniteInput` naming the first non-finite argument component; `MassMatrixNotPositiveDefinite` and
/// `NonFiniteOutput` only for finite arguments, naming a pivot's coordinate or a non-finite result component.
fn classify<const N: usize>(
    coordinates: &[&'static str; N],
    arguments: &[(&'static str, &SVector<f64, N>)],
    result: &Result<SVector<f64, N>, DynamicsError>,
) -> Result<(), TestCaseError> {
    let bad = first_non_finite_argument(arguments);
    match (result, bad) {
        (Ok(qdd), None) => prop_assert!(first_non_finite(qdd).is_none(), "Ok({qdd}) is not finite"),
        (Err(DynamicsError::NonFiniteInput { argument, index, value }), Some((name, i, v))) => {
            prop_assert!(*argument == name && *index == i && same(*value, v), "{result:?}, expected `{name}[{i}]`");
        }
        (Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot, coordinate, value }), None) => {
            // The pivot may be zero, negative, NaN, infinite or positive but lost in rounding.
            let _ = value;
            prop_assert!(*pivot < N && *coordinate == coordinates[*pivot], "{result:?}");
        }
        (Err(DynamicsError::NonFiniteOutput { index, value }), None) => {
            prop_assert!(*index < N && !value.is_finite(), "{result:?}");
        }
        _ => return Err(TestCaseError::fail(format!("{result:?} with the non-finite argument {bad:?}"))),
    }
    if let Err(error) = result {
        prop_assert!(!error.to_string().is_empty());
    }
    Ok(())
}

/// `forward_dynamics` at (q, q̇, τ), classified by [`classify`].
fn forward_dynamics<S: Generated<N, NX>, const N: usize, const NX: usize>(
    system: &S,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let result = system.forward_dynamics(q, qd, tau);
    classify(&<S as Lagrangian<N>>::COORDINATES, &[("q", q), ("qd", qd), ("tau", tau)], &result)
        .map_err(|e| TestCaseError::fail(format!("{system:?}: {e}")))
}

/// `rhs` at (t, x, u): `NonFiniteInput` naming `x` or `u` for a non-finite argument, otherwise exactly
/// (q̇, `forward_dynamics`(q, q̇, u)) or its error.
fn rhs<S: Generated<N, NX>, const N: usize, const NX: usize>(
    system: &S,
    t: f64,
    x: &SVector<f64, NX>,
    u: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let result = system.rhs(t, x, u);
    let bad = first_non_finite(x).map(|(i, v)| ("x", i, v)).or_else(|| first_non_finite(u).map(|(i, v)| ("u", i, v)));
    if let Some((name, i, v)) = bad {
        prop_assert!(
            matches!(result, Err(DynamicsError::NonFiniteInput { argument, index, value })
                if argument == name && index == i && same(value, v)),
            "{system:?}: {result:?}, expected `{name}[{i}]`"
        );
        return Ok(());
    }
    let q = SVector::<f64, N>::from_fn(|i, _| x[i]);
    let qd = SVector::<f64, N>::from_fn(|i, _| x[N + i]);
    match (&result, system.forward_dynamics(&q, &qd, u)) {
        (Ok(xd), Ok(qdd)) => {
            let expected = SVector::<f64, NX>::from_fn(|i, _| if i < N { qd[i] } else { qdd[i - N] });
            prop_assert!(same_matrix(xd, &expected), "{system:?}: rhs {xd} is not (qd, qdd) = {expected}");
        }
        (Err(a), Err(b)) => prop_assert!(format!("{a:?}") == format!("{b:?}"), "{system:?}: {a:?} is not {b:?}"),
        (a, b) => return Err(TestCaseError::fail(format!("{system:?}: rhs gave {a:?}, forward_dynamics {b:?}"))),
    }
    Ok(())
}

/// With physical parameters and moderate arguments: every plain method is finite, `forward_dynamics` is `Ok`, and
/// `inverse_dynamics` maps its q̈ back to τ up to rounding.
fn well_posed<S: Subject<N, NX>, const N: usize, const NX: usize>(
    system: &S,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let q = &S::regular(*q);
    let (m, bias) = system.mass_matrix_and_bias(q, qd);
    let scalars = [
        system.dissipation_function(q, qd),
        system.kinetic_energy(q, qd),
        system.potential_energy(q),
        system.energy_function(q, qd),
    ];
    prop_assert!(m.iter().chain(&bias).chain(&scalars).all(|v| v.is_finite()), "{system:?}: {m} {bias} {scalars:?}");
    let qdd = system.forward_dynamics(q, qd, tau).map_err(|e| TestCaseError::fail(format!("{system:?}: {e:?}")))?;
    let residual = (system.inverse_dynamics(q, qd, &qdd) - tau).amax();
    let scale = m.amax() * qdd.amax() + bias.amax() + tau.amax();
    prop_assert!(residual <= 1e-12 * scale, "{system:?}: residual {residual:e} of scale {scale:e}");
    Ok(())
}

/// With a mass matrix singular or indefinite everywhere, `forward_dynamics` and `rhs` report
/// `MassMatrixNotPositiveDefinite` at a pivot whose coordinate they name.
fn not_positive_definite<S: Subject<N, NX>, const N: usize, const NX: usize>(
    system: &S,
    q: &SVector<f64, N>,
    qd: &SVector<f64, N>,
    tau: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let q = &S::regular(*q);
    let result = system.forward_dynamics(q, qd, tau);
    prop_assert!(
        matches!(result, Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot, coordinate, .. })
            if pivot < N && coordinate == <S as Lagrangian<N>>::COORDINATES[pivot]),
        "{system:?} at q = {q}: {result:?}, M = {}",
        system.mass_matrix(q)
    );
    let x = SVector::<f64, NX>::from_fn(|i, _| if i < N { q[i] } else { qd[i - N] });
    let from_rhs = system.rhs(0.0, &x, tau);
    prop_assert!(from_rhs.err() == result.err(), "{system:?}: rhs and forward_dynamics disagree");
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// The generated methods that return plain values never panic, for any arguments and parameters.
    #[test]
    fn plain_methods_never_panic(
        systems in systems!(arbitrary),
        q in vector::<2>(real()),
        qd in vector::<2>(real()),
        qdd in vector::<2>(real()),
    ) {
        for_each!(systems, plain_methods(&q, &qd, &qdd));
    }

    /// `forward_dynamics` is `Ok` and finite or names its cause, for any arguments and parameters.
    #[test]
    fn forward_dynamics_is_finite_or_names_its_cause(
        systems in systems!(arbitrary),
        q in vector::<2>(real()),
        qd in vector::<2>(real()),
        tau in vector::<2>(real()),
    ) {
        for_each!(systems, forward_dynamics(&q, &qd, &tau));
    }

    /// `rhs` names a non-finite `x` or `u`, and otherwise is exactly (q̇, q̈) of `forward_dynamics` or its error.
    #[test]
    fn rhs_is_forward_dynamics_in_phase_space(
        systems in systems!(arbitrary),
        t in real(),
        x in vector::<4>(real()),
        u in vector::<2>(real()),
    ) {
        for_each!(systems, rhs(t, &x, &u));
    }

    /// With physical parameters and moderate arguments, forward dynamics succeeds and inverse dynamics inverts it.
    #[test]
    fn physical_systems_have_finite_invertible_dynamics(
        systems in systems!(physical),
        q in vector::<2>(-3.0..3.0),
        qd in vector::<2>(-3.0..3.0),
        tau in vector::<2>(-10.0..10.0),
    ) {
        for_each!(systems, well_posed(&q, &qd, &tau));
    }

    /// Zero or negative masses and zero lengths give `MassMatrixNotPositiveDefinite`, never a number.
    #[test]
    fn degenerate_mass_matrices_are_reported(
        systems in systems!(degenerate),
        q in vector::<2>(-3.0..3.0),
        qd in vector::<2>(-3.0..3.0),
        tau in vector::<2>(-10.0..10.0),
    ) {
        for_each!(systems, not_positive_definite(&q, &qd, &tau));
    }

    /// A double pendulum with l1 = 0 has M = m2·l2²·[1 1; 1 1], singular though no entry is zero: reported, not
    /// solved to a rounding-error pivot.
    #[test]
    fn massless_first_link_is_singular(
        system in DoublePendulumRelative::physical(),
        q in vector::<2>(-3.0..3.0),
        qd in vector::<2>(-3.0..3.0),
        tau in vector::<2>(-10.0..10.0),
    ) {
        not_positive_definite(&DoublePendulumRelative { l1: 0.0, ..system }, &q, &qd, &tau)?;
    }

    /// The polar particle's M = diag(m, m r²) is singular at r = 0 for any mass: reported, not divided by.
    #[test]
    fn polar_mass_matrix_is_singular_at_the_origin(
        system in Polar::physical(),
        phi in -3.0..3.0f64,
        qd in vector::<2>(-3.0..3.0),
        tau in vector::<2>(-10.0..10.0),
    ) {
        let result = system.forward_dynamics(&Vector2::new(0.0, phi), &qd, &tau);
        prop_assert!(
            matches!(result, Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot: 1, coordinate: "phi", .. })),
            "{result:?}"
        );
    }
}

// ---------------------------------------------------------------------------------------------------------------
// Integrations.
// ---------------------------------------------------------------------------------------------------------------

/// A step size: mostly a sensible positive one, sometimes a special or negative value.
fn step() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (-3.0..0.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(&SPECIAL[..]),
        1 => -1.0..0.0,
    ]
}

/// A tolerance: mostly a sensible positive one, sometimes a special value.
fn tolerance() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => (-10.0..-1.0f64).prop_map(|e| 10f64.powf(e)),
        1 => prop::sample::select(&SPECIAL[..]),
    ]
}

/// A method with a small step limit and sometimes invalid options.
#[derive(Clone, Copy, Debug)]
enum Method {
    Euler(Euler<f64>),
    Rk4(Rk4<f64>),
    DormandPrince(DormandPrince<f64>),
}

fn method() -> impl Strategy<Value = Method> {
    prop_oneof![
        (step(), 0..30usize).prop_map(|(h, n)| Method::Euler(Euler::new(h).with_max_steps(n))),
        (step(), 0..30usize).prop_map(|(h, n)| Method::Rk4(Rk4::new(h).with_max_steps(n))),
        (tolerance(), tolerance(), 0..30usize).prop_map(|(rtol, atol, max_steps)| Method::DormandPrince(
            DormandPrince::from(Tolerances::new(rtol, atol).with_max_steps(max_steps))
        )),
    ]
}

/// A time span: mostly moderate in either direction, sometimes special or empty.
fn span() -> impl Strategy<Value = (f64, f64)> {
    let time = || prop_oneof![6 => -3.0..3.0, 1 => prop::sample::select(&SPECIAL[..])];
    prop_oneof![6 => (time(), time()), 1 => time().prop_map(|t| (t, t))]
}

impl Method {
    /// Whether the documentation says this method rejects the span or its options.
    fn valid(&self, (t0, t1): (f64, f64)) -> bool {
        let positive = |h: f64| h > 0.0 && h.is_finite();
        t0.is_finite()
            && t1.is_finite()
            && match *self {
                Method::Euler(euler) => positive(euler.step),
                Method::Rk4(rk4) => positive(rk4.step),
                Method::DormandPrince(dp) => {
                    dp.tolerances.rtol >= 0.0 && dp.tolerances.rtol.is_finite() && positive(dp.tolerances.atol)
                }
            }
    }

    /// Whether the tolerances, if any, are within `f64`'s precision at `x0`, as
    /// [`IntegrationError::ToleranceBelowPrecision`] defines it: atol + rtol·s ≥ ε·s for s = ‖x₀‖∞.
    fn resolvable<const NX: usize>(&self, x0: &SVector<f64, NX>) -> bool {
        match *self {
            Method::Euler(_) | Method::Rk4(_) => true,
            Method::DormandPrince(dp) => {
                let scale = x0.amax();
                (dp.tolerances.atol + dp.tolerances.rtol * scale).partial_cmp(&(f64::EPSILON * scale))
                    != Some(std::cmp::Ordering::Less)
            }
        }
    }

    /// The step limit, and the largest number of evaluations the method may make.
    fn limits(&self) -> (usize, usize) {
        match *self {
            Method::Euler(euler) => (euler.max_steps, euler.max_steps),
            Method::Rk4(rk4) => (rk4.max_steps, 4 * rk4.max_steps),
            Method::DormandPrince(dp) => (dp.tolerances.max_steps, 6 * dp.tolerances.max_steps + 2),
        }
    }

    fn integrate<S, C, const NX: usize, const NU: usize>(
        &self,
        system: &S,
        span: (f64, f64),
        x0: SVector<f64, NX>,
        controller: C,
    ) -> Result<Trajectory<f64, NX>, IntegrationFailure<f64, NX>>
    where
        S: FirstOrderSystem<NX, NU, Scalar = f64>,
        C: Controller<f64, NX, NU>,
    {
        match self {
            Method::Euler(euler) => euler.integrate(system, span, x0, controller),
            Method::Rk4(rk4) => rk4.integrate(system, span, x0, controller),
            Method::DormandPrince(dp) => dp.integrate(system, span, x0, controller),
        }
    }
}

/// Integrates `system` under the constant input `tau` and checks the outcome.
///
/// `Ok`: valid options, finite x₀, finite states from (t₀, x₀) to t₁ exactly, strictly monotone times. `Err`:
/// `InvalidArgument` exactly for invalid options, `NonFiniteState` at t₀ for a non-finite x₀,
/// `ToleranceBelowPrecision` for tolerances finer than `f64` resolves at x₀, all with nothing integrated; otherwise a time within the span not before the last point of a partial trajectory that starts at
/// (t₀, x₀), is finite and strictly monotone. A `NonFiniteInput` from the dynamics can only be a non-finite τ. The
/// work stays within the step limit.
fn integration<S: Generated<N, NX>, const N: usize, const NX: usize>(
    system: &S,
    method: &Method,
    span: (f64, f64),
    x0: &SVector<f64, NX>,
    tau: &SVector<f64, N>,
) -> Result<(), TestCaseError> {
    let result = method.integrate(system, span, *x0, ConstantInput(*tau));
    let context = || format!("{system:?} from {x0} over {span:?} under {tau}: {result:?}");
    let (t0, t1) = span;
    let dir = if t1 < t0 { -1.0 } else { 1.0 };
    let (trajectory, error) = match &result {
        Ok(trajectory) => (trajectory, None),
        Err(failure) => (&failure.partial, Some(&failure.error)),
    };
    let (max_steps, max_evaluations) = method.limits();
    let stats = trajectory.stats;
    prop_assert!(stats.accepted_steps + stats.rejected_steps <= max_steps, "{}", context());
    prop_assert!(stats.rhs_evaluations <= max_evaluations, "{}", context());
    prop_assert!(trajectory.states.iter().all(|x| first_non_finite(x).is_none()), "{}", context());
    prop_assert!(trajectory.times.windows(2).all(|w| (w[1] - w[0]) * dir > 0.0), "{}", context());
    if let Some((&first, x)) = trajectory.times.first().zip(trajectory.states.first()) {
        prop_assert!(first == t0 && same_matrix(x, x0), "{}", context());
    }
    let valid = method.valid(span);
    let x0_error = first_non_finite(x0);
    let Some(error) = error else {
        prop_assert!(valid && x0_error.is_none() && method.resolvable(x0), "{}", context());
        prop_assert!(trajectory.last().map(|(t, _)| t) == Some(t1), "{}", context());
        return Ok(());
    };
    if !valid {
        prop_assert!(matches!(error, IntegrationError::InvalidArgument { .. }), "{}", context());
        prop_assert!(trajectory.is_empty(), "{}", context());
        return Ok(());
    }
    if let Some((index, value)) = x0_error {
        prop_assert!(
            matches!(*error, IntegrationError::NonFiniteState { t, index: i, value: v }
                if t == t0 && i == index && same(v, value)),
            "{}",
            context()
        );
        prop_assert!(trajectory.is_empty(), "{}", context());
        return Ok(());
    }
    if !method.resolvable(x0) {
        prop_assert!(matches!(error, IntegrationError::ToleranceBelowPrecision { .. }), "{}", context());
        prop_assert!(trajectory.is_empty(), "{}", context());
        return Ok(());
    }
    let t = error.time().ok_or_else(|| TestCaseError::fail(context()))?;
    let (low, high) = if t0 <= t1 { (t0, t1) } else { (t1, t0) };
    prop_assert!(t >= low && t <= high, "{}", context());
    let last = trajectory.last().map(|(last, _)| last).ok_or_else(|| TestCaseError::fail(context()))?;
    prop_assert!((t - last) * dir >= 0.0, "{}", context());
    if let IntegrationError::Dynamics { source: DynamicsError::NonFiniteInput { argument, .. }, .. } = error {
        prop_assert!(*argument == "u" && first_non_finite(tau).is_some(), "{}", context());
    }
    Ok(())
}

proptest! {
    #![proptest_config(config())]

    /// Integrations of generated systems with any parameters, x₀, τ, span and options reach t₁ with finite states
    /// or fail with the cause and the trajectory up to it.
    #[test]
    fn integrations_reach_t1_or_fail_with_the_trajectory_so_far(
        systems in systems!(arbitrary),
        method in method(),
        span in span(),
        x0 in vector::<4>(real()),
        tau in vector::<2>(prop_oneof![4 => Just(0.0), 1 => real()]),
    ) {
        for_each!(systems, integration(&method, span, &x0, &tau));
    }

    /// Physical systems from moderate states integrate the same way; most runs reach t₁.
    #[test]
    fn physical_integrations_reach_t1_or_fail_with_the_trajectory_so_far(
        systems in systems!(physical),
        method in method(),
        span in span(),
        x0 in vector::<4>(-3.0..3.0),
        tau in vector::<2>(-10.0..10.0),
    ) {
        for_each!(systems, integration(&method, span, &x0, &tau));
    }

    /// A huge negative stiffness (V = −k x², k ~ 1e6) overflows: every method fails cleanly, and Dormand-Prince
    /// with sensible tolerances never reports reaching t₁ = 1.
    #[test]
    fn exploding_spring_fails_cleanly(
        k in 1e6..1e7f64,
        method in method(),
        x0 in vector::<2>(-3.0..3.0).prop_filter("moving", |x| x.amax() > 1e-3),
        tolerances in (1e-10..1e-3f64, 1e-12..1e-6f64),
    ) {
        let system = Repeller { m: 1.0, k };
        integration(&system, &method, (0.0, 1.0), &x0, &Vector1::zeros())?;
        let dp = DormandPrince::from(Tolerances::new(tolerances.0, tolerances.1).with_max_steps(300));
        let failure = dp.integrate_free(&system, (0.0, 1.0), x0).err().ok_or_else(|| {
            TestCaseError::fail("e^(1414 t) reached t = 1 without overflowing")
        })?;
        prop_assert!(failure.error.time().is_some_and(|t| (0.0..1.0).contains(&t)), "{failure:?}");
    }

    /// A pendulum of tiny mass (down to subnormal) has M = m l² near or below the smallest `f64`: forward dynamics
    /// is finite, overflows, or reports M, and every integration fails cleanly or reaches t₁.
    #[test]
    fn tiny_mass_pendulum_fails_cleanly(
        m in prop_oneof![
            Just(1e-300),
            Just(5e-324),
            Just(f64::MIN_POSITIVE),
            (-320.0..-290.0f64).prop_map(|e| 10f64.powf(e)),
        ],
        l in prop_oneof![0.1..10.0, Just(1e-10), Just(1e-200)],
        g in 0.0..10.0f64,
        b in 0.0..1.0f64,
        method in method(),
        x0 in vector::<2>(-3.0..3.0),
        tau in vector::<1>(-1.0..1.0),
    ) {
        let system = Pendulum { m, l, g, b };
        let q = Vector1::new(x0[0]);
        let qd = Vector1::new(x0[1]);
        let result = system.forward_dynamics(&q, &qd, &tau);
        classify(&["theta"], &[("q", &q), ("qd", &qd), ("tau", &tau)], &result)?;
        integration(&system, &method, (0.0, 2.0), &x0, &tau)?;
    }
}
