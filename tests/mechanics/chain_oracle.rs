//! The generated planar chains of 1 to 10 links against the recursive Newton-Euler oracle (`PlanarChain`, written
//! from the physics: outward sweep of velocities and accelerations, inward sweep of forces, composite-rigid-body
//! mass matrix): M, C q̇ + g, the fused M and bias, inverse dynamics and q̈, with every mass and length distinct.

use crate::common;

use common::{Rng, rel_diff};
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;
use lagrange_test_support::PlanarChain;

lagrange::planar_chain! { pub struct Chain1 { links: 1 } }
lagrange::planar_chain! { pub struct Chain2 { links: 2 } }
lagrange::planar_chain! { pub struct Chain3 { links: 3 } }
lagrange::planar_chain! { pub struct Chain4 { links: 4 } }
lagrange::planar_chain! { pub struct Chain5 { links: 5 } }
lagrange::planar_chain! { pub struct Chain6 { links: 6 } }
lagrange::planar_chain! { pub struct Chain7 { links: 7 } }
lagrange::planar_chain! { pub struct Chain8 { links: 8 } }
lagrange::planar_chain! { pub struct Chain9 { links: 9 } }
lagrange::planar_chain! { pub struct Chain10 { links: 10 } }

/// States per chain.
const STATES: usize = 25;

/// Compares one generated chain with the oracle of the same masses and lengths at random states.
///
/// M, the bias and inverse dynamics are sums of O(n²) products of magnitude up to Σm·l², so they agree to a few
/// ε of that scale; q̈ solves with M, so its difference is bounded by cond(M)·ε, which stays below 1e4 for masses
/// and lengths within a factor of 4 of each other and the 1e-10 bound holds with room.
fn check<S: Lagrangian<N, Scalar = f64>, const N: usize>(system: &S, oracle: &PlanarChain<f64, N>, rng: &mut Rng) {
    let mut worst = [0.0f64; 5];
    for _ in 0..STATES {
        let q: SVector<f64, N> = rng.vector(-std::f64::consts::PI, std::f64::consts::PI);
        let qd: SVector<f64, N> = rng.vector(-2.0, 2.0);
        let qdd: SVector<f64, N> = rng.vector(-3.0, 3.0);
        let tau: SVector<f64, N> = rng.vector(-5.0, 5.0);
        let m = system.mass_matrix(&q);
        let bias = system.coriolis_vector(&q, &qd) + system.gravity(&q);
        let (fused_m, fused_bias) = system.mass_matrix_and_bias(&q, &qd);
        let (oracle_m, oracle_bias) = oracle.mass_matrix_and_bias(&q, &qd);
        let forward = system.forward_dynamics(&q, &qd, &tau).expect("a chain with positive masses is regular");
        let oracle_forward = oracle.forward_dynamics(&q, &qd, &tau).expect("the oracle solves");
        let diffs = [
            rel_diff(&m, &oracle_m).max(rel_diff(&fused_m, &oracle_m)),
            rel_diff(&bias, &oracle_bias).max(rel_diff(&fused_bias, &oracle_bias)),
            rel_diff(&(system.coriolis_matrix(&q, &qd) * qd), &system.coriolis_vector(&q, &qd)),
            rel_diff(&system.inverse_dynamics(&q, &qd, &qdd), &oracle.inverse_dynamics(&q, &qd, &qdd)),
            rel_diff(&forward, &oracle_forward),
        ];
        for (w, d) in worst.iter_mut().zip(diffs) {
            *w = w.max(d);
        }
    }
    let names = ["M", "C q̇ + g", "C·q̇ vs C q̇", "inverse dynamics", "q̈"];
    for (name, w) in names.iter().zip(worst) {
        assert!(w < 1e-10, "n = {N}: {name} differs from the Newton-Euler oracle by {w:e}");
    }
}

/// Declares the generated chain with random distinct masses and lengths, and the oracle with the same ones.
macro_rules! chain {
    ($rng:expr, $chain:ident, $n:literal, [$($m:ident),*], [$($l:ident),*]) => {{
        let masses: [f64; $n] = std::array::from_fn(|_| $rng.uniform(0.5, 2.0));
        let lengths: [f64; $n] = std::array::from_fn(|_| $rng.uniform(0.5, 2.0));
        let mut k = 0..;
        $(let $m = masses[k.next().unwrap()];)*
        let mut k = 0..;
        $(let $l = lengths[k.next().unwrap()];)*
        let system = $chain { $($m,)* $($l,)* g: 9.81 };
        (system, PlanarChain::<f64, $n>::new(masses, lengths, 9.81))
    }};
}

#[test]
fn every_chain_from_one_to_ten_links_matches_newton_euler() {
    let mut rng = Rng::new(0x6c61_6772_616e_6765);
    let (s, o) = chain!(rng, Chain1, 1, [m1], [l1]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain2, 2, [m1, m2], [l1, l2]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain3, 3, [m1, m2, m3], [l1, l2, l3]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain4, 4, [m1, m2, m3, m4], [l1, l2, l3, l4]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain5, 5, [m1, m2, m3, m4, m5], [l1, l2, l3, l4, l5]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain6, 6, [m1, m2, m3, m4, m5, m6], [l1, l2, l3, l4, l5, l6]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain7, 7, [m1, m2, m3, m4, m5, m6, m7], [l1, l2, l3, l4, l5, l6, l7]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain8, 8, [m1, m2, m3, m4, m5, m6, m7, m8], [l1, l2, l3, l4, l5, l6, l7, l8]);
    check(&s, &o, &mut rng);
    let (s, o) = chain!(rng, Chain9, 9, [m1, m2, m3, m4, m5, m6, m7, m8, m9], [l1, l2, l3, l4, l5, l6, l7, l8, l9]);
    check(&s, &o, &mut rng);
    let (s, o) =
        chain!(rng, Chain10, 10, [m1, m2, m3, m4, m5, m6, m7, m8, m9, m10], [l1, l2, l3, l4, l5, l6, l7, l8, l9, l10]);
    check(&s, &o, &mut rng);
}

/// The oracle is not the generated code in disguise: a chain whose masses differ from the oracle's by one part in
/// a million is caught, so the comparison above can fail.
#[test]
fn a_perturbed_mass_is_caught() {
    let mut rng = Rng::new(7);
    let (mut s, o) = chain!(rng, Chain3, 3, [m1, m2, m3], [l1, l2, l3]);
    s.m2 *= 1.0 + 1e-6;
    let q = SVector::<f64, 3>::new(0.3, -0.4, 1.1);
    assert!(rel_diff(&s.mass_matrix(&q), &o.mass_matrix(&q)) > 1e-8);
}
