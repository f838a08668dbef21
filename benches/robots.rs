//! `robot!`'s generated dynamics of the UR5, the Franka Panda and, on floating bases, Solo-12 and ANYmal, at the states Pinocchio's reference was recorded
//! at (`tests/data/pinocchio/`), so that `benches/pinocchio/run.sh` times Pinocchio's C++ on the same inputs.
//!
//! `cargo bench --features bench --bench robots`; the figures beside Pinocchio's are in BENCHMARKS.md.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

#[path = "../tests/common/pinocchio.rs"]
mod pinocchio;
#[path = "support/repeats.rs"]
mod repeats;
use repeats::repeats;

robot! {
    /// The Franka Emika Panda.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

robot! {
    /// The UR5.
    pub struct Ur5 { urdf: "robots/ur5/ur5.urdf" }
}

robot! {
    /// Solo-12 on a floating base, its feet as point contacts.
    pub struct Solo12 {
        urdf: "robots/solo12/solo12.urdf",
        base: floating,
        contacts: [FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT],
    }
}

robot! {
    /// ANYmal B on a floating base, its feet as point contacts, without damping as Pinocchio.
    pub struct Anymal {
        urdf: "robots/anymal/anymal.urdf",
        base: floating,
        damping: false,
        contacts: [LF_FOOT, RF_FOOT, LH_FOOT, RH_FOOT],
    }
}

robot! {
    /// The Unitree G1 humanoid with its hands on a floating base, its ankles as point contacts.
    pub struct G1 {
        urdf: "robots/g1/g1.urdf",
        base: floating,
        contacts: [left_ankle_roll_link, right_ankle_roll_link],
    }
}

/// The floating robots' recorded states (`tests/data/pinocchio/<robot>.json` of scripts/pinocchio-floating.py): q,
/// v, a, τ as recorded (Pinocchio's joint order, which for timing is as good a state as any).
fn floating_states<const NQ: usize, const NV: usize>(robot: &str) -> Vec<(SVector<f64, NQ>, [SVector<f64, NV>; 3])> {
    let file = format!("{}/tests/data/pinocchio/{robot}.json", env!("CARGO_MANIFEST_DIR"));
    let root: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&file).expect("the data")).expect("JSON");
    let numbers = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array().expect("numbers").iter().map(|x| x.as_f64().expect("a number")).collect()
    };
    root["states"]
        .as_array()
        .expect("states")
        .iter()
        .map(|s| {
            let v = |k: &str| SVector::<f64, NV>::from_column_slice(&numbers(&s[k]));
            (SVector::<f64, NQ>::from_column_slice(&numbers(&s["q"])), [v("v"), v("a"), v("tau")])
        })
        .collect()
}

fn floating_table<R, const NQ: usize, const NV: usize, const K: usize>(name: &str, robot: &R)
where
    R: lagrange::multibody::PointContacts<NQ, NV, K, Scalar = f64>,
{
    use lagrange::multibody::ContactSet;
    let states = floating_states::<NQ, NV>(name);
    let k = states.len();
    repeats(name, "forward dynamics", k, || {
        for (q, [v, _, tau]) in &states {
            black_box(robot.forward_dynamics(black_box(q), black_box(v), black_box(tau)).unwrap());
        }
    });
    repeats(name, "inverse dynamics", k, || {
        for (q, [v, a, _]) in &states {
            black_box(robot.inverse_dynamics(black_box(q), black_box(v), black_box(a)));
        }
    });
    repeats(name, "mass matrix", k, || {
        for (q, _) in &states {
            black_box(robot.mass_matrix(black_box(q)));
        }
    });
    repeats(name, "contact dynamics", k, || {
        for (q, [v, _, tau]) in &states {
            black_box(
                robot.contact_dynamics(black_box(q), black_box(v), black_box(tau), ContactSet::all(K / 3)).unwrap(),
            );
        }
    });
}

/// The recorded states: q, v, a, τ.
type States<const N: usize> = Vec<[SVector<f64, N>; 4]>;

fn states<const N: usize>(robot: &str) -> States<N> {
    let reference = pinocchio::load(robot).unwrap_or_else(|e| panic!("{e}"));
    let s = |v: &lagrange::nalgebra::DVector<f64>| SVector::<f64, N>::from_column_slice(v.as_slice());
    reference.states.iter().map(|st| [s(&st.q), s(&st.v), s(&st.a), s(&st.tau)]).collect()
}

fn bench_robot<const N: usize, R: Lagrangian<N, Scalar = f64>>(c: &mut Criterion, name: &str, robot: &R) {
    let states = states::<N>(name);
    let mut group = c.benchmark_group(name);
    // Each iteration runs every recorded state once, so the figure is per call times the number of states.
    let per = states.len();
    group.bench_function(format!("forward dynamics (×{per})"), |b| {
        b.iter(|| {
            for [q, v, _, tau] in &states {
                black_box(robot.forward_dynamics(black_box(q), black_box(v), black_box(tau)).unwrap());
            }
        })
    });
    group.bench_function(format!("inverse dynamics (×{per})"), |b| {
        b.iter(|| {
            for [q, v, a, _] in &states {
                black_box(robot.inverse_dynamics(black_box(q), black_box(v), black_box(a)));
            }
        })
    });
    group.bench_function(format!("mass matrix (×{per})"), |b| {
        b.iter(|| {
            for [q, ..] in &states {
                black_box(robot.mass_matrix(black_box(q)));
            }
        })
    });
    group.bench_function(format!("Coriolis matrix (×{per})"), |b| {
        b.iter(|| {
            for [q, v, ..] in &states {
                black_box(robot.coriolis_matrix(black_box(q), black_box(v)));
            }
        })
    });
    group.bench_function(format!("gravity (×{per})"), |b| {
        b.iter(|| {
            for [q, ..] in &states {
                black_box(robot.gravity(black_box(q)));
            }
        })
    });
    group.finish();
}

fn table<const N: usize, R: Lagrangian<N, Scalar = f64>>(name: &str, robot: &R) {
    let states = states::<N>(name);
    let k = states.len();
    repeats(name, "forward dynamics", k, || {
        for [q, v, _, tau] in &states {
            black_box(robot.forward_dynamics(black_box(q), black_box(v), black_box(tau)).unwrap());
        }
    });
    repeats(name, "inverse dynamics", k, || {
        for [q, v, a, _] in &states {
            black_box(robot.inverse_dynamics(black_box(q), black_box(v), black_box(a)));
        }
    });
    repeats(name, "mass matrix", k, || {
        for [q, ..] in &states {
            black_box(robot.mass_matrix(black_box(q)));
        }
    });
    repeats(name, "Coriolis matrix", k, || {
        for [q, v, ..] in &states {
            black_box(robot.coriolis_matrix(black_box(q), black_box(v)));
        }
    });
    repeats(name, "gravity", k, || {
        for [q, ..] in &states {
            black_box(robot.gravity(black_box(q)));
        }
    });
}

fn bench(c: &mut Criterion) {
    println!("robot!, ns per call (median and fastest of 31 repeats of about 10 ms, as benches/pinocchio/bench.cpp)");
    println!("{:<8} {:<18} {:>10} {:>10}", "robot", "function", "median", "min");
    table::<6, _>("ur5", &Ur5::new());
    table::<7, _>("panda", &Panda::new());
    floating_table("solo12", &Solo12::new());
    floating_table("anymal", &Anymal::new());
    floating_table("g1", &G1::new());
    bench_robot::<6, _>(c, "ur5", &Ur5::new());
    bench_robot::<7, _>(c, "panda", &Panda::new());
}

criterion_group!(benches, bench);
criterion_main!(benches);
