//! The generated functions of the reference systems timed by interleaved minimum-of-many runs, for comparing two
//! versions of lagrange built from the same declarations: `benches/interleaved.sh BASE` builds this program against
//! BASE and against the working tree and runs the two alternately.
//!
//! Each round calls every function 2,000 times and keeps, per function, the fastest round; a run prints one line per
//! function, its name and ns per call. On a shared machine the fastest of many short rounds moves far less than
//! criterion's mean (2 % between runs here, against up to 50 %), which is what a before/after ratio needs.
#![allow(dead_code, unused_imports, missing_docs)]
use lagrange::nalgebra::{SVector, Vector2, Vector3};
use lagrange::prelude::*;
use std::hint::black_box;
#[path = "../../support/rigid_bodies.rs"]
mod rigid_bodies;
#[path = "../../../tests/common/systems.rs"]
mod systems;
use rigid_bodies::*;

lagrange::planar_chain! { pub struct Chain4 { links: 4 } }
lagrange::planar_chain! { pub struct Chain5 { links: 5 } }
lagrange::planar_chain! { pub struct Chain6 { links: 6 } }
lagrange::planar_chain! { pub struct Chain7 { links: 7 } }
lagrange::planar_chain! { pub struct Chain8 { links: 8 } }
lagrange::planar_chain! { pub struct Chain9 { links: 9 } }
lagrange::planar_chain! { pub struct Chain10 { links: 10 } }
robot! { pub struct Panda { urdf: "robots/panda/panda.urdf" } }
robot! { pub struct Ur5 { urdf: "robots/ur5/ur5.urdf" } }

fn st<const N: usize>() -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
    (
        SVector::from_fn(|i, _| 0.3 + 0.37 * i as f64),
        SVector::from_fn(|i, _| 0.5 - 0.11 * i as f64),
        SVector::from_fn(|i, _| 0.1 * (i as f64 - 2.0)),
    )
}

/// M, C and g of a chain, named `chain<N> …`, the sizes the chains' target is stated for.
fn chain_functions<S: Lagrangian<N, Scalar = f64> + Clone + 'static, const N: usize>(
    system: &S,
) -> Vec<(&'static str, Box<dyn Fn()>)> {
    let (q, qd, _) = st::<N>();
    let name = |f: &str| -> &'static str { Box::leak(format!("chain{N} {f}").into_boxed_str()) };
    let (m, c, g) = (system.clone(), system.clone(), system.clone());
    vec![
        (
            name("mass matrix"),
            Box::new(move || {
                black_box(m.mass_matrix(black_box(&q)));
            }),
        ),
        (
            name("Coriolis matrix"),
            Box::new(move || {
                black_box(c.coriolis_matrix(black_box(&q), black_box(&qd)));
            }),
        ),
        (
            name("gravity"),
            Box::new(move || {
                black_box(g.gravity(black_box(&q)));
            }),
        ),
    ]
}

fn main() {
    let dp = systems::DoublePendulum::new();
    let (q2, qd2, t2) = (Vector2::new(0.7, -1.3), Vector2::new(0.4, 2.1), Vector2::new(0.3, -0.2));
    let quad = QuadrotorEuler::new();
    let x = SVector::<f64, 12>::from_column_slice(&[0.1, -0.2, 1.0, 0.4, 0.2, -0.3, 0.5, 0.1, -0.2, 0.3, -0.4, 0.6]);
    let u = SVector::<f64, 4>::new(12.0, 0.01, -0.02, 0.005);
    let arm = SpatialArm::new();
    let (q3, qd3, t3) = (Vector3::new(0.3, -0.6, 1.1), Vector3::new(0.5, -0.4, 0.8), Vector3::new(1.0, -2.0, 0.5));
    let c4 = Chain4::new();
    let (q4, qd4, t4) = st::<4>();
    let c8 = Chain8::new();
    let (q8, qd8, t8) = st::<8>();
    let panda = Panda::new();
    let (q7, qd7, t7) = st::<7>();
    let ur5 = Ur5::new();
    let (q6, qd6, t6) = st::<6>();
    let mut cases: Vec<(&str, Box<dyn Fn()>)> = vec![
        (
            "double pendulum forward dynamics",
            Box::new(|| {
                black_box(dp.forward_dynamics(black_box(&q2), black_box(&qd2), black_box(&t2)).unwrap());
            }),
        ),
        (
            "double pendulum mass matrix",
            Box::new(|| {
                black_box(dp.mass_matrix(black_box(&q2)));
            }),
        ),
        (
            "double pendulum Coriolis matrix",
            Box::new(|| {
                black_box(dp.coriolis_matrix(black_box(&q2), black_box(&qd2)));
            }),
        ),
        (
            "double pendulum gravity",
            Box::new(|| {
                black_box(dp.gravity(black_box(&q2)));
            }),
        ),
        (
            "quadrotor rhs",
            Box::new(|| {
                black_box(quad.rhs(0.0, black_box(&x), black_box(&u)).unwrap());
            }),
        ),
        (
            "spatial arm forward dynamics",
            Box::new(|| {
                black_box(arm.forward_dynamics(black_box(&q3), black_box(&qd3), black_box(&t3)).unwrap());
            }),
        ),
        (
            "spatial arm inverse dynamics",
            Box::new(|| {
                black_box(arm.inverse_dynamics(black_box(&q3), black_box(&qd3), black_box(&t3)));
            }),
        ),
        (
            "chain4 forward dynamics",
            Box::new(|| {
                black_box(c4.forward_dynamics(black_box(&q4), black_box(&qd4), black_box(&t4)).unwrap());
            }),
        ),
        (
            "chain4 mass matrix",
            Box::new(|| {
                black_box(c4.mass_matrix(black_box(&q4)));
            }),
        ),
        (
            "chain4 Coriolis matrix",
            Box::new(|| {
                black_box(c4.coriolis_matrix(black_box(&q4), black_box(&qd4)));
            }),
        ),
        (
            "chain4 gravity",
            Box::new(|| {
                black_box(c4.gravity(black_box(&q4)));
            }),
        ),
        (
            "chain8 forward dynamics",
            Box::new(|| {
                black_box(c8.forward_dynamics(black_box(&q8), black_box(&qd8), black_box(&t8)).unwrap());
            }),
        ),
        (
            "chain8 mass matrix",
            Box::new(|| {
                black_box(c8.mass_matrix(black_box(&q8)));
            }),
        ),
        (
            "chain8 Coriolis matrix",
            Box::new(|| {
                black_box(c8.coriolis_matrix(black_box(&q8), black_box(&qd8)));
            }),
        ),
        (
            "chain8 gravity",
            Box::new(|| {
                black_box(c8.gravity(black_box(&q8)));
            }),
        ),
        (
            "chain8 M and bias",
            Box::new(|| {
                black_box(c8.mass_matrix_and_bias(black_box(&q8), black_box(&qd8)));
            }),
        ),
        (
            "panda forward dynamics",
            Box::new(|| {
                black_box(panda.forward_dynamics(black_box(&q7), black_box(&qd7), black_box(&t7)).unwrap());
            }),
        ),
        (
            "panda inverse dynamics",
            Box::new(|| {
                black_box(panda.inverse_dynamics(black_box(&q7), black_box(&qd7), black_box(&t7)));
            }),
        ),
        (
            "panda mass matrix",
            Box::new(|| {
                black_box(panda.mass_matrix(black_box(&q7)));
            }),
        ),
        (
            "panda gravity",
            Box::new(|| {
                black_box(panda.gravity(black_box(&q7)));
            }),
        ),
        (
            "panda Coriolis matrix",
            Box::new(|| {
                black_box(panda.coriolis_matrix(black_box(&q7), black_box(&qd7)));
            }),
        ),
        (
            "ur5 forward dynamics",
            Box::new(|| {
                black_box(ur5.forward_dynamics(black_box(&q6), black_box(&qd6), black_box(&t6)).unwrap());
            }),
        ),
        (
            "ur5 inverse dynamics",
            Box::new(|| {
                black_box(ur5.inverse_dynamics(black_box(&q6), black_box(&qd6), black_box(&t6)));
            }),
        ),
        (
            "ur5 mass matrix",
            Box::new(|| {
                black_box(ur5.mass_matrix(black_box(&q6)));
            }),
        ),
        (
            "ur5 gravity",
            Box::new(|| {
                black_box(ur5.gravity(black_box(&q6)));
            }),
        ),
        (
            "ur5 Coriolis matrix",
            Box::new(|| {
                black_box(ur5.coriolis_matrix(black_box(&q6), black_box(&qd6)));
            }),
        ),
    ];
    for extra in [
        chain_functions(&Chain5::new()),
        chain_functions(&Chain6::new()),
        chain_functions(&Chain7::new()),
        chain_functions(&Chain9::new()),
        chain_functions(&Chain10::new()),
    ] {
        cases.extend(extra);
    }
    // `CASE="<name>"` runs one function 2,000 times and nothing else, for `valgrind --tool=callgrind`.
    if let Ok(case) = std::env::var("CASE") {
        let (_, f) = cases.iter().find(|(n, _)| *n == case).expect("a case");
        for _ in 0..2000 {
            f();
        }
        return;
    }
    let rounds: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(60);
    let mut best = vec![f64::INFINITY; cases.len()];
    for _ in 0..rounds {
        for (k, (_, f)) in cases.iter_mut().enumerate() {
            let reps = 2000;
            let t = std::time::Instant::now();
            for _ in 0..reps {
                f();
            }
            best[k] = best[k].min(t.elapsed().as_secs_f64() / reps as f64 * 1e9);
        }
    }
    for ((name, _), b) in cases.iter().zip(&best) {
        println!("{name}\t{b:.2}");
    }
}
