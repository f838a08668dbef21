//! `forward_dynamics_derivatives`, which the macro emits as one body over the forward dynamics' own solve, of
//! systems whose input is the generalized force (`lagrangian!` without inputs, `planar_chain!`) and of systems with
//! declared inputs and forces: against central differences of the generated forward dynamics (or of `rhs`),
//! against the same derivatives assembled here from the residual's Jacobians with nalgebra's LU inverse (no code
//! shared with the emitted solve), and its errors against the forward dynamics' own.

use crate::common::{Rng, assert_close};
use lagrange::actuated::Actuated;
use lagrange::error::DynamicsError;
use lagrange::linearize::Linearize;
use lagrange::prelude::*;
use nalgebra::{SMatrix, SVector};

lagrangian! {
    /// The textbook's double pendulum, with damping so that ∂q̈/∂q̇ is not zero at rest.
    pub struct DampedDoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 0.8, l1 = 1.0, l2 = 0.7, g = 9.81, c = 0.3],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
        dissipation: c / 2.0 * (dot(th1).powi(2) + dot(th2).powi(2)),
    }
}

lagrange::planar_chain! { pub struct Chain5 { links: 5 } }

/// Checks the fused derivatives of one system at random states.
fn check<S, const N: usize, const NX: usize>(system: &S, seed: u64)
where
    S: Lagrangian<N, Scalar = f64> + Linearize<N, NX, N, Scalar = f64>,
{
    let mut rng = Rng::new(seed);
    for _ in 0..20 {
        let (q, qd, tau): (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) =
            (rng.vector(-2.0, 2.0), rng.vector(-2.0, 2.0), rng.vector(-3.0, 3.0));
        // With u = τ the residual's ∂r/∂u is −I, so the third matrix checked is M⁻¹.
        let forward =
            |_, q: &SVector<f64, N>, qd: &SVector<f64, N>, tau: &SVector<f64, N>| system.forward_dynamics(q, qd, tau);
        check_point(system, &forward, 0.0, [q, qd], tau);
    }
    // Where the forward dynamics fails, the derivatives fail with its error.
    let mut q = SVector::<f64, N>::zeros();
    q[N - 1] = f64::NAN;
    let (qd, tau) = (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros());
    // Compared as text, since the error carries the NaN, which equals nothing.
    let want = format!("{:?}", system.forward_dynamics(&q, &qd, &tau).unwrap_err());
    assert_eq!(format!("{:?}", system.forward_dynamics_derivatives(0.0, &q, &qd, &tau).unwrap_err()), want);
    assert!(want.contains("NonFiniteInput"), "{want}");
}

lagrangian! {
    /// A cart-pole pushed on the cart, with viscous friction on the cart and the pole (in the forces, not the
    /// dissipation), so that ∂Q/∂q̇ enters the derivatives.
    pub struct PushedCartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.3, l = 0.6, g = 9.81, b = 0.4, c = 0.05],
        let px = x + l * sin(theta);
        let pz = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(pz).powi(2)),
        potential: mp * g * pz,
        forces: [f - b * dot(x), -c * dot(theta)],
    }
}

lagrangian! {
    /// Three links driven by two inputs through a configuration-dependent input matrix (a tendon whose moment arm
    /// changes with the elbow), with cubic drag on the first joint and damping: B(q), ∂Q/∂q and ∂Q/∂q̇ all vary.
    pub struct TendonArm {
        coordinates: [a, b, c],
        inputs: [u1, u2],
        parameters: [m = 0.7, l = 0.5, g = 9.81, r = 0.05, k = 0.02],
        let x1 = l * sin(a);
        let y1 = -l * cos(a);
        let x2 = x1 + l * sin(a + b);
        let y2 = y1 - l * cos(a + b);
        let x3 = x2 + l * sin(a + b + c);
        let y3 = y2 - l * cos(a + b + c);
        kinetic: m / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2) + dot(x2).powi(2) + dot(y2).powi(2)
            + dot(x3).powi(2) + dot(y3).powi(2)),
        potential: m * g * (y1 + y2 + y3),
        dissipation: k / 2.0 * (dot(b).powi(2) + dot(c).powi(2)),
        forces: [u1 - 0.3 * dot(a).powi(3), r * (1.0 + cos(b)) * u2, r * sin(b) * u1 + u2 * cos(c)],
    }
}

lagrangian! {
    /// A pendulum under cubic air drag: forces and no inputs, so u is empty.
    pub struct DraggedPendulum {
        coordinates: [th],
        parameters: [m = 1.2, l = 0.8, g = 9.81, k = 0.3],
        kinetic: m / 2.0 * (l * dot(th)).powi(2),
        potential: -m * g * l * cos(th),
        forces: [-k * dot(th).powi(3)],
    }
}

lagrangian! {
    /// Kapitza's pendulum: its pivot driven as y = a cos(ω t), so M, b and their derivatives read the time, with a
    /// torque u at the pivot and viscous damping.
    pub struct Kapitza {
        coordinates: [theta],
        inputs: [u],
        parameters: [m = 1.0, l = 0.5, g = 9.81, a = 0.02, w = 20.0, c = 0.05],
        let x = l * sin(theta);
        let y = a * cos(w * t) - l * cos(theta);
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        dissipation: c / 2.0 * dot(theta).powi(2),
        forces: [u],
    }
}

lagrangian! {
    /// A cart-pole whose cart is pushed by a prescribed force f₀ cos(ω t) on top of the input: time only in Q.
    pub struct ShakenCartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.3, l = 0.6, g = 9.81, f0 = 0.7, w = 3.0],
        let px = x + l * sin(theta);
        let pz = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(pz).powi(2)),
        potential: mp * g * pz,
        forces: [f + f0 * cos(w * t), 0.0],
    }
}

/// The oracles every system shares at one point (t, q, q̇, u): q̈ of `forward` (the forward dynamics, under the
/// generalized force where there are inputs, or `rhs`), the residual's Jacobians at that q̈ solved with nalgebra's LU inverse,
/// and central differences of `forward` in q, q̇ and u. The differences are compared as the block row
/// [∂q̈/∂q, ∂q̈/∂q̇] of A at its own scale: a difference's rounding error is relative to q̈, not to an entry that is
/// small at this state (a cubic drag's −3kq̇²/(ml²) at a slow q̇).
fn check_point<S, F, const N: usize, const NX: usize, const NU: usize>(
    system: &S,
    forward: &F,
    t: f64,
    [q, qd]: [SVector<f64, N>; 2],
    u: SVector<f64, NU>,
) where
    S: Linearize<N, NX, NU, Scalar = f64>,
    F: Fn(f64, &SVector<f64, N>, &SVector<f64, N>, &SVector<f64, NU>) -> Result<SVector<f64, N>, DynamicsError>,
{
    let got = system.forward_dynamics_derivatives(t, &q, &qd, &u).unwrap();
    let qdd = forward(t, &q, &qd, &u).unwrap();
    assert_close("q̈", &got.qdd, &qdd, 1e-14);
    let jacobians = system.residual_jacobians(t, &q, &qd, &qdd, &u);
    let dynamic = nalgebra::DMatrix::from_column_slice(N, N, jacobians.mass.as_slice());
    let inverse = SMatrix::<f64, N, N>::from_column_slice(dynamic.lu().try_inverse().unwrap().as_slice());
    assert_close("∂q̈/∂q", &got.position, &(-inverse * jacobians.position), 1e-12);
    assert_close("∂q̈/∂q̇", &got.velocity, &(-inverse * jacobians.velocity), 1e-12);
    assert_close("∂q̈/∂u", &got.input, &(-inverse * jacobians.input), 1e-12);
    let h = 1e-6;
    let at = |q: SVector<f64, N>, qd: SVector<f64, N>, u: SVector<f64, NU>| forward(t, &q, &qd, &u).unwrap();
    let (mut a, mut b) = (SMatrix::<f64, N, NX>::zeros(), SMatrix::<f64, N, NU>::zeros());
    for k in 0..N {
        let e = SVector::<f64, N>::from_fn(|i, _| if i == k { h } else { 0.0 });
        a.set_column(k, &((at(q + e, qd, u) - at(q - e, qd, u)) / (2.0 * h)));
        a.set_column(N + k, &((at(q, qd + e, u) - at(q, qd - e, u)) / (2.0 * h)));
    }
    for k in 0..NU {
        let e = SVector::<f64, NU>::from_fn(|i, _| if i == k { h } else { 0.0 });
        b.set_column(k, &((at(q, qd, u + e) - at(q, qd, u - e)) / (2.0 * h)));
    }
    let mut lower = SMatrix::<f64, N, NX>::zeros();
    lower.fixed_view_mut::<N, N>(0, 0).copy_from(&got.position);
    lower.fixed_view_mut::<N, N>(0, N).copy_from(&got.velocity);
    assert_close("[∂q̈/∂q, ∂q̈/∂q̇] by differences", &lower, &a, 1e-7);
    assert_close("∂q̈/∂u by differences", &got.input, &b, 1e-7);
}

/// Checks the fused derivatives of a time-varying system at random states and times, against `rhs`, which
/// integrators call, its central differences and the residual's Jacobians solved by nalgebra.
fn check_time_varying<S, const N: usize, const NX: usize, const NU: usize>(system: &S, seed: u64)
where
    S: Linearize<N, NX, NU, Scalar = f64>,
{
    let mut rng = Rng::new(seed);
    let state = |q: &SVector<f64, N>, qd: &SVector<f64, N>| {
        SVector::<f64, NX>::from_fn(|i, _| if i < N { q[i] } else { qd[i - N] })
    };
    let forward = |t: f64, q: &SVector<f64, N>, qd: &SVector<f64, N>, u: &SVector<f64, NU>| {
        system.rhs(t, &state(q, qd), u).map(|x| x.fixed_rows::<N>(N).into_owned())
    };
    for _ in 0..20 {
        let t = rng.vector::<1>(0.0, 5.0)[0];
        let (q, qd, u): (SVector<f64, N>, SVector<f64, N>, SVector<f64, NU>) =
            (rng.vector(-2.0, 2.0), rng.vector(-2.0, 2.0), rng.vector(-3.0, 3.0));
        check_point(system, &forward, t, [q, qd], u);
    }
    // A NaN angle is an error (rhs names it as a component of x, the derivatives as one of q); a NaN time spoils
    // the forward dynamics the same way in both, so the errors are equal.
    let (mut q, qd, u) = (SVector::<f64, N>::zeros(), SVector::<f64, N>::zeros(), SVector::<f64, NU>::zeros());
    q[N - 1] = f64::NAN;
    assert!(system.forward_dynamics_derivatives(1.0, &q, &qd, &u).is_err());
    let zero = SVector::<f64, N>::zeros();
    let want = format!("{:?}", forward(f64::NAN, &zero, &qd, &u).unwrap_err());
    assert_eq!(format!("{:?}", system.forward_dynamics_derivatives(f64::NAN, &zero, &qd, &u).unwrap_err()), want);
}

#[test]
fn kapitzas_pendulum_whose_mass_matrix_and_bias_read_the_time() {
    check_time_varying(&Kapitza::new(), 36);
}

#[test]
fn a_cart_pole_shaken_by_a_prescribed_force() {
    check_time_varying(&ShakenCartPole::new(), 37);
}

/// Checks the fused derivatives of a system with declared inputs or forces at random states.
fn check_inputs<S, const N: usize, const NX: usize, const NU: usize>(system: &S, seed: u64)
where
    S: Lagrangian<N, Scalar = f64> + Linearize<N, NX, NU, Scalar = f64> + Actuated<N, NX, NU, Scalar = f64>,
{
    let mut rng = Rng::new(seed);
    let forward = |q: &SVector<f64, N>, qd: &SVector<f64, N>, u: &SVector<f64, NU>| {
        system.forward_dynamics(q, qd, &system.generalized_force(0.0, q, qd, u))
    };
    for _ in 0..20 {
        let (q, qd, u): (SVector<f64, N>, SVector<f64, N>, SVector<f64, NU>) =
            (rng.vector(-2.0, 2.0), rng.vector(-2.0, 2.0), rng.vector(-3.0, 3.0));
        // The state derivative of `rhs` is (q̇, q̈): the fused body and the integrators see the same q̈.
        let mut x = SVector::<f64, NX>::zeros();
        x.fixed_rows_mut::<N>(0).copy_from(&q);
        x.fixed_rows_mut::<N>(N).copy_from(&qd);
        let rhs = system.rhs(0.0, &x, &u).unwrap();
        let got = system.forward_dynamics_derivatives(0.0, &q, &qd, &u).unwrap();
        assert_close("rhs's q̈", &got.qdd, &rhs.fixed_rows::<N>(N).into_owned(), 1e-14);
        check_point(
            system,
            &|_, q: &SVector<f64, N>, qd: &SVector<f64, N>, u: &SVector<f64, NU>| forward(q, qd, u),
            0.0,
            [q, qd],
            u,
        );
    }
    // Where the forward dynamics fails, the derivatives fail with its error; a non-finite input is named as such.
    let mut q = SVector::<f64, N>::zeros();
    q[N - 1] = f64::NAN;
    let (qd, mut u) = (SVector::<f64, N>::zeros(), SVector::<f64, NU>::zeros());
    let want = format!("{:?}", forward(&q, &qd, &u).unwrap_err());
    assert_eq!(format!("{:?}", system.forward_dynamics_derivatives(0.0, &q, &qd, &u).unwrap_err()), want);
    assert!(want.contains("NonFiniteInput"), "{want}");
    if NU > 0 {
        u[NU - 1] = f64::INFINITY;
        let error = system.forward_dynamics_derivatives(0.0, &SVector::zeros(), &qd, &u).unwrap_err();
        assert!(
            matches!(error, DynamicsError::NonFiniteInput { argument: "u", index, .. } if index == NU - 1),
            "{error:?}"
        );
    }
}

#[test]
fn a_pendulum_under_cubic_drag_with_no_inputs() {
    check_inputs(&DraggedPendulum::new(), 35);
}

#[test]
fn a_pushed_cart_pole_with_friction_in_its_forces() {
    check_inputs(&PushedCartPole::new(), 33);
}

#[test]
fn three_links_driven_through_a_configuration_dependent_input_matrix() {
    check_inputs(&TendonArm::new(), 34);
}

#[test]
fn the_double_pendulum_by_cramer() {
    check(&DampedDoublePendulum::new(), 31);
}

#[test]
fn a_five_link_chain_by_ldl() {
    check(&Chain5::new(), 32);
}

#[test]
fn the_fused_body_is_emitted() {
    for counts in [
        &DampedDoublePendulum::OPERATION_COUNTS[..],
        &PushedCartPole::OPERATION_COUNTS[..],
        &TendonArm::OPERATION_COUNTS[..],
        &DraggedPendulum::OPERATION_COUNTS[..],
        &Kapitza::OPERATION_COUNTS[..],
        &ShakenCartPole::OPERATION_COUNTS[..],
    ] {
        let fused = counts.iter().find(|c| c.function == "forward_dynamics_derivatives");
        assert!(fused.is_some(), "{counts:?}");
    }
}
