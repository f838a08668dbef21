//! The emitted code is generic over the scalar type: `f32` agrees with `f64`, and a dual number (our own, in
//! `support/dual.rs`, since no dual-number crate supports nalgebra 0.35) differentiates the generated code exactly.
//!
//! The dual-number tests are derivative checks of the generated code against itself along a different path: the
//! ε-part of V along e_k must be g_k, the ε-part of T along a velocity e_k must be (M q̇)_k, the ε-part of M along
//! q̇ is Ṁ, which must make Ṁ − 2C skew-symmetric, and the Christoffel symbols built from ∂M/∂q_k must rebuild C.
//! They fail if the compiler derives a wrong g or C, and they prove a user's `RealField` type compiles and runs
//! through the generated code, the Cholesky solve and an integrator.

use crate::common;
use crate::dual;

use common::systems::DoublePendulumRelative;
use dual::Dual;
use lagrange::error::IntegrationError;
use lagrange::prelude::*;
use lagrange::scalar::Real;
use nalgebra::{SMatrix, SVector};

lagrangian! {
    /// A simple pendulum of mass `m` on a massless rod of length `l`, with viscous damping `b` at the pivot.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81, b = 0.1],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * (1.0 - cos(theta)),
        dissipation: b / 2.0 * dot(theta).powi(2),
    }
}

/// States drawn per system and test.
const STATES: usize = 8;

/// SplitMix64: a small deterministic generator for test states.
struct Rng(u64);

impl Rng {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * ((z >> 11) as f64 / (1u64 << 53) as f64)
    }

    fn vector<const N: usize>(&mut self, lo: f64, hi: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| self.uniform(lo, hi))
    }
}

/// The largest difference between `got` and `want`, relative to the size of `want` but at least 1, so that
/// components near zero are compared absolutely.
fn diff<const R: usize, const C: usize>(got: &SMatrix<f64, R, C>, want: &SMatrix<f64, R, C>) -> f64 {
    (got - want).amax() / want.amax().max(1.0)
}

#[track_caller]
fn assert_close<const R: usize, const C: usize>(
    what: &str,
    got: &SMatrix<f64, R, C>,
    want: &SMatrix<f64, R, C>,
    tol: f64,
) {
    let d = diff(got, want);
    assert!(d <= tol, "{what}: difference {d:e} > {tol:e}\n got: {got}\nwant: {want}");
}

/// A pendulum with parameters away from the defaults, in any scalar type.
fn pendulum<T: Real>() -> Pendulum<T> {
    let c = nalgebra::convert::<f64, T>;
    Pendulum { m: c(1.3), l: c(0.8), g: c(9.81), b: c(0.25) }
}

/// A double pendulum with parameters away from the defaults, in any scalar type.
fn double_pendulum<T: Real>() -> DoublePendulumRelative<T> {
    let c = nalgebra::convert::<f64, T>;
    DoublePendulumRelative { m1: c(1.2), m2: c(0.7), l1: c(0.9), l2: c(1.4), g: c(9.81), b: c(0.0) }
}

// ---------------------------------------------------------------------------------------------------------------
// f32

/// Compares M, C, g, R's force and q̈ of an `f32` system with its `f64` twin at random states.
fn check_f32<A, B, const N: usize>(name: &str, seed: u64, single: &A, double: &B)
where
    A: Lagrangian<N, Scalar = f32>,
    B: Lagrangian<N, Scalar = f64>,
{
    let mut rng = Rng(seed);
    for _ in 0..STATES {
        let (q, qd, tau) = (rng.vector::<N>(-2.5, 2.5), rng.vector::<N>(-2.0, 2.0), rng.vector::<N>(-1.0, 1.0));
        let (q32, qd32, tau32) = (q.cast::<f32>(), qd.cast::<f32>(), tau.cast::<f32>());
        let tol = 1e-5;
        assert_close(&format!("{name} M"), &single.mass_matrix(&q32).cast(), &double.mass_matrix(&q), tol);
        assert_close(
            &format!("{name} C"),
            &single.coriolis_matrix(&q32, &qd32).cast(),
            &double.coriolis_matrix(&q, &qd),
            tol,
        );
        assert_close(&format!("{name} g"), &single.gravity(&q32).cast(), &double.gravity(&q), tol);
        assert_close(
            &format!("{name} −∂R/∂q̇"),
            &single.dissipation_force(&q32, &qd32).cast(),
            &double.dissipation_force(&q, &qd),
            tol,
        );
        assert_close(
            &format!("{name} T + V"),
            &scalar(f64::from(single.total_energy(&q32, &qd32))),
            &scalar(double.total_energy(&q, &qd)),
            tol,
        );
        let got = single.forward_dynamics(&q32, &qd32, &tau32).expect("M is positive definite in f32");
        let want = double.forward_dynamics(&q, &qd, &tau).expect("M is positive definite");
        assert_close(&format!("{name} q̈"), &got.cast(), &want, tol);
    }
}

#[test]
fn f32_agrees_with_f64() {
    check_f32("pendulum (defaults)", 11, &Pendulum::<f32>::default(), &Pendulum::<f64>::default());
    check_f32("pendulum", 12, &pendulum::<f32>(), &pendulum::<f64>());
    check_f32(
        "double pendulum (defaults)",
        13,
        &DoublePendulumRelative::<f32>::default(),
        &DoublePendulumRelative::<f64>::default(),
    );
    check_f32("double pendulum", 14, &double_pendulum::<f32>(), &double_pendulum::<f64>());
}

#[test]
fn f32_rk4_integrates_and_tracks_f64() {
    let (single, double) = (DoublePendulumRelative::<f32>::default(), DoublePendulumRelative::<f64>::default());
    let x0 = DoublePendulumRelative::<f64>::state(SVector::from([0.8, -0.5]), SVector::from([0.3, 0.0]));
    let run32 = Rk4::new(1e-3f32).integrate_free(&single, (0.0, 1.0), x0.cast::<f32>()).expect("f32 RK4 runs");
    let run64 = Rk4::new(1e-3f64).integrate_free(&double, (0.0, 1.0), x0).expect("f64 RK4 runs");
    assert_eq!(run32.len(), run64.len());
    let (t, x32) = run32.last().expect("a trajectory has its initial point");
    assert_eq!(t, 1.0f32);
    let x64 = run64.final_state().expect("a trajectory has its initial point");
    // A thousand steps of f32 rounding on a non-chaotic second of motion.
    assert_close("f32 RK4 final state", &x32.cast(), x64, 1e-4);
    // RK4's own energy error at h = 1e-3 is far below f32 rounding, so energy is conserved to f32 precision.
    let energy = |x: &SVector<f32, 4>| {
        let (q, qd) = DoublePendulumRelative::<f32>::split_state(x);
        f64::from(single.total_energy(&q, &qd))
    };
    let (e0, e1) = (energy(&x0.cast()), energy(x32));
    assert!((e1 - e0).abs() <= 1e-5 * e0.abs().max(1.0), "f32 energy drift {e0} -> {e1}");
}

/// Every adaptive method rejects, before its first evaluation, tolerances that `f32` cannot resolve.
#[test]
fn f32_tolerances_below_precision_are_rejected_by_every_adaptive_method() {
    let system = DoublePendulumRelative::<f32>::default();
    let x0 = DoublePendulumRelative::<f32>::state(SVector::from([0.8, -0.5]), SVector::from([0.3, 0.0]));
    let (rtol, atol) = (1e-10f32, 1e-10f32);
    let failures = [
        ("Dormand-Prince", DormandPrince::with_tolerances(rtol, atol).integrate_free(&system, (0.0, 1.0), x0)),
        ("Radau IIA", Radau5::with_tolerances(rtol, atol).integrate_free(&system, (0.0, 1.0), x0)),
        ("AutoSwitch", AutoSwitch::with_tolerances(rtol, atol).integrate_free(&system, (0.0, 1.0), x0)),
    ];
    for (name, result) in failures {
        let failure = result.expect_err(name);
        assert_eq!(
            failure.error,
            IntegrationError::ToleranceBelowPrecision {
                rtol: f64::from(rtol),
                atol: f64::from(atol),
                epsilon: f64::from(f32::EPSILON),
                scale: 0.8f32.into(),
            },
            "{name}"
        );
        assert_eq!(failure.error.time(), None, "{name}");
        assert!(failure.partial.is_empty(), "{name}: nothing is integrated");
        assert_eq!(failure.partial.stats.rhs_evaluations, 0, "{name}");
    }
    // The same tolerances in f64, and f32's own ε as rtol, are within reach and integrate.
    let x64 = x0.cast::<f64>();
    let double = DoublePendulumRelative::<f64>::default();
    let run = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&double, (0.0, 1.0), x64);
    assert_eq!(run.expect("f64 resolves 1e-10").last().map(|(t, _)| t), Some(1.0));
    let loose = DormandPrince::with_tolerances(f32::EPSILON, 1e-6).integrate_free(&system, (0.0, 1.0), x0);
    assert_eq!(loose.expect("rtol = ε is within f32's reach").last().map(|(t, _)| t), Some(1.0));
}

/// With rtol = 0 the absolute tolerance alone must resolve the initial state: 10⁻⁶ does at |x| = 0.8 in `f32`,
/// not at |x| = 100, where the spacing of `f32` is 7.6·10⁻⁶.
#[test]
fn f32_absolute_tolerance_is_judged_at_the_initial_state() {
    let system = DoublePendulumRelative::<f32>::default();
    let method = DormandPrince::with_tolerances(0.0f32, 1e-6);
    let near = DoublePendulumRelative::<f32>::state(SVector::from([0.8, -0.5]), SVector::from([0.3, 0.0]));
    assert!(method.integrate_free(&system, (0.0, 0.1), near).is_ok());
    let far = DoublePendulumRelative::<f32>::state(SVector::from([0.8, -0.5]), SVector::from([100.0, 0.0]));
    let error = method.integrate_free(&system, (0.0, 0.1), far).expect_err("1e-6 is below f32's spacing at 100").error;
    assert!(matches!(error, IntegrationError::ToleranceBelowPrecision { scale: 100.0, .. }), "{error}");
}

// ---------------------------------------------------------------------------------------------------------------
// Dual numbers

/// A constant dual vector.
fn constant<const N: usize>(v: &SVector<f64, N>) -> SVector<Dual, N> {
    v.map(Dual::constant)
}

/// The dual vector `v + ε·direction`.
fn seeded<const N: usize>(v: &SVector<f64, N>, direction: &SVector<f64, N>) -> SVector<Dual, N> {
    v.zip_map(direction, Dual::new)
}

/// The real parts.
fn re<const R: usize, const C: usize>(m: &SMatrix<Dual, R, C>) -> SMatrix<f64, R, C> {
    m.map(|x| x.re)
}

/// The ε-parts.
fn eps<const R: usize, const C: usize>(m: &SMatrix<Dual, R, C>) -> SMatrix<f64, R, C> {
    m.map(|x| x.eps)
}

/// The k-th unit vector.
fn unit<const N: usize>(k: usize) -> SVector<f64, N> {
    SVector::from_fn(|i, _| if i == k { 1.0 } else { 0.0 })
}

/// A 1×1 matrix, to compare scalars with [`assert_close`].
fn scalar(x: f64) -> SMatrix<f64, 1, 1> {
    SMatrix::<f64, 1, 1>::new(x)
}

/// ∂V/∂q_k = g_k (no T₀ in these systems), ∂T/∂q̇_k = (M q̇)_k, ∂R/∂q̇_k = −(dissipative force)_k and
/// T = ½ q̇ᵀ M q̇, with the derivatives from dual numbers and the right-hand sides from the `f64` code.
fn check_gradients<A, B, const N: usize>(name: &str, seed: u64, dual: &A, real: &B)
where
    A: Lagrangian<N, Scalar = Dual>,
    B: Lagrangian<N, Scalar = f64>,
{
    let mut rng = Rng(seed);
    for _ in 0..STATES {
        let (q, qd) = (rng.vector::<N>(-3.0, 3.0), rng.vector::<N>(-2.0, 2.0));
        let m = real.mass_matrix(&q);
        let g = real.gravity(&q);
        let force = real.dissipation_force(&q, &qd);
        assert_close(&format!("{name} M in Dual"), &re(&dual.mass_matrix(&constant(&q))), &m, 1e-15);
        assert_close(
            &format!("{name} T = ½ q̇ᵀ M q̇"),
            &scalar(real.kinetic_energy(&q, &qd)),
            &scalar(0.5 * qd.dot(&(m * qd))),
            1e-12,
        );
        let (mut dv, mut dt, mut dr) =
            (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros());
        for k in 0..N {
            let e = unit::<N>(k);
            let v = dual.potential_energy(&seeded(&q, &e));
            assert_eq!(v.re, real.potential_energy(&q), "{name}: V in Dual");
            dv[k] = v.eps;
            dt[k] = dual.kinetic_energy(&constant(&q), &seeded(&qd, &e)).eps;
            dr[k] = dual.dissipation_function(&constant(&q), &seeded(&qd, &e)).eps;
        }
        assert_close(&format!("{name} ∂V/∂q = g"), &dv, &g, 1e-12);
        assert_close(&format!("{name} ∂T/∂q̇ = M q̇"), &dt, &(m * qd), 1e-12);
        assert_close(&format!("{name} ∂R/∂q̇ = −force"), &dr, &(-force), 1e-12);
    }
}

#[test]
fn dual_gradients_of_the_energies() {
    check_gradients("pendulum", 21, &pendulum::<Dual>(), &pendulum::<f64>());
    check_gradients("double pendulum", 22, &double_pendulum::<Dual>(), &double_pendulum::<f64>());
    check_gradients(
        "double pendulum (defaults)",
        23,
        &DoublePendulumRelative::<Dual>::default(),
        &DoublePendulumRelative::<f64>::default(),
    );
}

/// Ṁ = ∂M/∂q · q̇ from one dual evaluation along q̇ makes Ṁ − 2C skew-symmetric, and the Christoffel symbols of
/// the first kind built from ∂M/∂q_k (one dual evaluation per k) rebuild C; C q̇ and the fused bias agree with C.
fn check_coriolis<A, B, const N: usize>(name: &str, seed: u64, dual: &A, real: &B)
where
    A: Lagrangian<N, Scalar = Dual>,
    B: Lagrangian<N, Scalar = f64>,
{
    let mut rng = Rng(seed);
    for _ in 0..STATES {
        let (q, qd) = (rng.vector::<N>(-3.0, 3.0), rng.vector::<N>(-2.0, 2.0));
        let c = real.coriolis_matrix(&q, &qd);
        let m_dot = eps(&dual.mass_matrix(&seeded(&q, &qd)));
        let n = m_dot - c * 2.0;
        let scale = m_dot.amax().max(c.amax()).max(1.0);
        let asymmetry = (n + n.transpose()).amax() / scale;
        assert!(asymmetry <= 1e-12, "{name}: Ṁ − 2C is not skew-symmetric ({asymmetry:e})\nṀ = {m_dot}C = {c}");

        // C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) q̇_k.
        let dm: [SMatrix<f64, N, N>; N] = std::array::from_fn(|k| eps(&dual.mass_matrix(&seeded(&q, &unit::<N>(k)))));
        let christoffel = SMatrix::<f64, N, N>::from_fn(|i, j| {
            (0..N).map(|k| 0.5 * (dm[k][(i, j)] + dm[j][(i, k)] - dm[i][(j, k)]) * qd[k]).sum()
        });
        assert_close(&format!("{name} C from Christoffel symbols"), &c, &christoffel, 1e-12);
        assert_close(&format!("{name} C q̇"), &real.coriolis_vector(&q, &qd), &(c * qd), 1e-12);
        let (m, bias) = real.mass_matrix_and_bias(&q, &qd);
        assert_close(&format!("{name} fused M"), &m, &real.mass_matrix(&q), 1e-12);
        let want = c * qd + real.gravity(&q) - real.dissipation_force(&q, &qd);
        assert_close(&format!("{name} bias"), &bias, &want, 1e-12);
    }
}

#[test]
fn dual_mass_matrix_derivative_and_coriolis() {
    check_coriolis("pendulum", 31, &pendulum::<Dual>(), &pendulum::<f64>());
    check_coriolis("double pendulum", 32, &double_pendulum::<Dual>(), &double_pendulum::<f64>());
    check_coriolis(
        "double pendulum (defaults)",
        33,
        &DoublePendulumRelative::<Dual>::default(),
        &DoublePendulumRelative::<f64>::default(),
    );
}

/// The ε-part of q̈ for a system whose parameter carries ε against a central difference in that parameter.
fn check_sensitivity<A, B, const N: usize>(name: &str, seed: u64, dual: &A, perturbed: impl Fn(f64) -> B)
where
    A: Lagrangian<N, Scalar = Dual>,
    B: Lagrangian<N, Scalar = f64>,
{
    let h = 1e-5;
    let (plus, minus) = (perturbed(h), perturbed(-h));
    let mut rng = Rng(seed);
    for _ in 0..STATES {
        let (q, qd, tau) = (rng.vector::<N>(-2.5, 2.5), rng.vector::<N>(-2.0, 2.0), rng.vector::<N>(-1.0, 1.0));
        let got =
            dual.forward_dynamics(&constant(&q), &constant(&qd), &constant(&tau)).expect("M is positive definite");
        let value = perturbed(0.0).forward_dynamics(&q, &qd, &tau).expect("M is positive definite");
        assert_close(&format!("{name} q̈ in Dual"), &re(&got), &value, 1e-13);
        let fd = (plus.forward_dynamics(&q, &qd, &tau).expect("M is positive definite")
            - minus.forward_dynamics(&q, &qd, &tau).expect("M is positive definite"))
            / (2.0 * h);
        assert_close(&format!("{name} ∂q̈/∂parameter"), &eps(&got), &fd, 1e-6);
    }
}

#[test]
fn dual_parameter_sensitivity_of_forward_dynamics() {
    let defaults = DoublePendulumRelative::<Dual>::default();
    check_sensitivity(
        "double pendulum, m2",
        41,
        &DoublePendulumRelative { m2: Dual::new(1.0, 1.0), ..defaults },
        |h| DoublePendulumRelative { m2: 1.0 + h, ..DoublePendulumRelative::<f64>::default() },
    );
    let base = double_pendulum::<f64>();
    check_sensitivity(
        "double pendulum, l1",
        42,
        &DoublePendulumRelative { l1: Dual::new(base.l1, 1.0), ..double_pendulum() },
        |h| DoublePendulumRelative { l1: base.l1 + h, ..base },
    );
    let base = pendulum::<f64>();
    check_sensitivity("pendulum, b", 43, &Pendulum { b: Dual::new(base.b, 1.0), ..pendulum() }, |h| Pendulum {
        b: base.b + h,
        ..base
    });
}

#[test]
fn dual_rk4_sensitivity_of_a_trajectory() {
    // A fixed-step RK4 is a smooth map of m2, so its ε-part is the exact derivative of the discrete trajectory.
    let x0 = SVector::<f64, 4>::from([0.8, -0.5, 0.3, 0.0]);
    let dual = DoublePendulumRelative { m2: Dual::new(1.0, 1.0), ..DoublePendulumRelative::default() };
    let run =
        Rk4::new(Dual::constant(1e-2)).integrate_free(&dual, (Dual::constant(0.0), Dual::constant(1.0)), constant(&x0));
    let run = run.expect("RK4 runs in Dual");
    let (t, x) = run.last().expect("a trajectory has its initial point");
    assert_eq!((t.re, t.eps), (1.0, 0.0));
    let final_state = |m2: f64| {
        let system = DoublePendulumRelative { m2, ..DoublePendulumRelative::default() };
        let run = Rk4::new(1e-2).integrate_free(&system, (0.0, 1.0), x0).expect("RK4 runs");
        *run.final_state().expect("a trajectory has its initial point")
    };
    let h = 1e-5;
    assert_close("RK4 in Dual", &re(x), &final_state(1.0), 1e-13);
    assert_close("RK4 ∂x(1)/∂m2", &eps(x), &((final_state(1.0 + h) - final_state(1.0 - h)) / (2.0 * h)), 1e-6);
}
