//! `forward_dynamics_derivatives` of systems whose input is the generalized force (`lagrangian!` without inputs,
//! `planar_chain!`), which the macro emits as one body over the forward dynamics' own solve: against central
//! differences of the generated forward dynamics, against the same derivatives assembled here from the residual's
//! Jacobians with nalgebra's LU inverse (no code shared with the emitted solve), and its errors against the forward
//! dynamics' own.

use crate::common::{Rng, assert_close};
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
        let got = system.forward_dynamics_derivatives(0.0, &q, &qd, &tau).unwrap();
        let qdd = system.forward_dynamics(&q, &qd, &tau).unwrap();
        assert_close("q̈", &got.qdd, &qdd, 1e-14);
        // From the residual's Jacobians at that q̈, solved by nalgebra.
        let jacobians = system.residual_jacobians(0.0, &q, &qd, &qdd, &tau);
        let dynamic = nalgebra::DMatrix::from_column_slice(N, N, jacobians.mass.as_slice());
        let inverse = SMatrix::<f64, N, N>::from_column_slice(dynamic.lu().try_inverse().unwrap().as_slice());
        assert_close("∂q̈/∂q", &got.position, &(-inverse * jacobians.position), 1e-12);
        assert_close("∂q̈/∂q̇", &got.velocity, &(-inverse * jacobians.velocity), 1e-12);
        assert_close("M⁻¹", &got.input, &inverse, 1e-12);
        // Central differences of the forward dynamics.
        let h = 1e-6;
        let column = |f: &dyn Fn(f64) -> SVector<f64, N>| (f(h) - f(-h)) / (2.0 * h);
        let mut fd = [SMatrix::<f64, N, N>::zeros(); 3];
        for k in 0..N {
            let e = SVector::<f64, N>::from_fn(|i, _| if i == k { 1.0 } else { 0.0 });
            let at = |q: SVector<f64, N>, qd: SVector<f64, N>, tau: SVector<f64, N>| {
                system.forward_dynamics(&q, &qd, &tau).unwrap()
            };
            fd[0].set_column(k, &column(&|s| at(q + e * s, qd, tau)));
            fd[1].set_column(k, &column(&|s| at(q, qd + e * s, tau)));
            fd[2].set_column(k, &column(&|s| at(q, qd, tau + e * s)));
        }
        assert_close("∂q̈/∂q by differences", &got.position, &fd[0], 1e-7);
        assert_close("∂q̈/∂q̇ by differences", &got.velocity, &fd[1], 1e-7);
        assert_close("M⁻¹ by differences", &got.input, &fd[2], 1e-7);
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
    let counts = DampedDoublePendulum::OPERATION_COUNTS;
    let fused = counts.iter().find(|c| c.function == "forward_dynamics_derivatives");
    assert!(fused.is_some(), "{counts:?}");
}
