//! The partial derivatives `robot!` generates with `derivatives: true` (issue 23), timed the way Pinocchio's harness
//! times `computeRNEADerivatives` and `computeABADerivatives` (`benches/pinocchio/bench.cpp`), at the same recorded
//! states: ∂ID is `residual_jacobians` (∂τ/∂q, ∂τ/∂q̇ and M), ∂FD is `forward_dynamics_derivatives` (q̈, ∂q̈/∂q,
//! ∂q̈/∂q̇ and M⁻¹ through the forward dynamics' own LDLᵀ factorization, what `computeABADerivatives` returns), and
//! `linearize` assembles A and B from it. Forward dynamics is timed beside them, the unit of the target for
//! small systems (the double pendulum, planar chains of 4 and 10 links, and the cart-pole with its declared input),
//! and the Coriolis matrix, against `computeCoriolisMatrix` (issue 28).
//!
//! Solo-12 on a floating base (`MultibodyDerivatives`) beside them: ∂ID is `inverse_dynamics_derivatives`, ∂FD
//! `forward_dynamics_derivatives`, in the tangent space as Pinocchio's, timed against the harness's `solo12+ff`.
//!
//! `cargo bench --features bench --bench derivatives`; `benches/derivatives-vs-pinocchio.sh` runs Pinocchio's side
//! in the same go. The figures are in BENCHMARKS.md.

use std::hint::black_box;

use lagrange::linearize::Linearize;
use lagrange::multibody::MultibodyDerivatives;
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

/// The cart-pole of the optimal-control examples, pushed on the cart through its one input.
#[path = "../examples/ocp_problems.rs"]
mod ocp_problems;
#[path = "../tests/common/pinocchio.rs"]
mod pinocchio;
#[path = "support/repeats.rs"]
mod repeats;
use repeats::repeats;

robot! {
    /// The Franka Emika Panda.
    pub struct Panda { urdf: "robots/panda/panda.urdf", derivatives: true }
}

robot! {
    /// The UR5.
    pub struct Ur5 { urdf: "robots/ur5/ur5.urdf", derivatives: true }
}

robot! {
    /// The Kinova Jaco 2.
    pub struct Kinova { urdf: "robots/kinova/kinova.urdf", derivatives: true }
}

robot! {
    /// Solo-12 on a floating base.
    pub struct Solo12 { urdf: "robots/solo12/solo12.urdf", base: floating, derivatives: true }
}

lagrange::planar_chain! {
    /// A planar chain of four links, for the target on chains.
    pub struct Chain4 { links: 4 }
}

lagrange::planar_chain! {
    /// A planar chain of ten links.
    pub struct Chain10 { links: 10 }
}

lagrangian! {
    /// The textbook's double pendulum.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

/// A state (q, q̇), the same as x, and an input u.
type InputPoint<const N: usize, const NX: usize, const NU: usize> =
    (SVector<f64, N>, SVector<f64, N>, SVector<f64, NX>, SVector<f64, NU>);

/// A system with declared inputs: its forward dynamics is `rhs` (τ = Q(q, q̇, u), then M q̈ = τ − b), timed beside
/// `forward_dynamics_derivatives`, which evaluates the same and the derivatives with respect to q, q̇ and u.
fn input_table<const N: usize, const NX: usize, const NU: usize, R>(
    name: &str,
    system: &R,
    states: &[[SVector<f64, N>; 4]],
) where
    R: Linearize<N, NX, NU, Scalar = f64>,
{
    let k = states.len();
    let points: Vec<InputPoint<N, NX, NU>> = states
        .iter()
        .map(|[q, v, _, tau]| {
            let x = SVector::from_fn(|i, _| if i < N { q[i] } else { v[i - N] });
            (*q, *v, x, SVector::from_fn(|i, _| tau[i % N]))
        })
        .collect();
    repeats(name, "forward dynamics", k, || {
        for (_, _, x, u) in &points {
            black_box(system.rhs(0.0, black_box(x), black_box(u)).unwrap());
        }
    });
    repeats(name, "d forward dynamics", k, || {
        for (q, v, _, u) in &points {
            black_box(system.forward_dynamics_derivatives(0.0, black_box(q), black_box(v), black_box(u)).unwrap());
        }
    });
}

fn table<const N: usize, const NX: usize, R>(name: &str, robot: &R, states: &[[SVector<f64, N>; 4]])
where
    R: Lagrangian<N, Scalar = f64> + Linearize<N, NX, N, Scalar = f64>,
{
    let k = states.len();
    let zero = SVector::<f64, N>::zeros();
    repeats(name, "forward dynamics", k, || {
        for [q, v, _, tau] in states {
            black_box(robot.forward_dynamics(black_box(q), black_box(v), black_box(tau)).unwrap());
        }
    });
    repeats(name, "coriolis matrix", k, || {
        for [q, v, _, _] in states {
            black_box(robot.coriolis_matrix(black_box(q), black_box(v)));
        }
    });
    repeats(name, "d inverse dynamics", k, || {
        for [q, v, a, _] in states {
            black_box(robot.residual_jacobians(0.0, black_box(q), black_box(v), black_box(a), &zero));
        }
    });
    let xs: Vec<(SVector<f64, NX>, SVector<f64, N>)> = states
        .iter()
        .map(|[q, v, _, tau]| (SVector::from_fn(|i, _| if i < N { q[i] } else { v[i - N] }), *tau))
        .collect();
    repeats(name, "d forward dynamics", k, || {
        for [q, v, _, tau] in states {
            black_box(robot.forward_dynamics_derivatives(0.0, black_box(q), black_box(v), black_box(tau)).unwrap());
        }
    });
    repeats(name, "linearize", k, || {
        for (x, tau) in &xs {
            black_box(robot.linearize(0.0, black_box(x), black_box(tau)).unwrap());
        }
    });
}

/// The floating robot's recorded states (`tests/data/pinocchio/<robot>.json`): q, v, a, τ as recorded (Pinocchio's
/// joint order, which for timing is as good a state as any).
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

fn floating_table<R, const NQ: usize, const NV: usize>(name: &str, robot: &R)
where
    R: MultibodyDerivatives<NQ, NV, Scalar = f64>,
{
    let states = floating_states::<NQ, NV>(name.trim_end_matches("+ff"));
    let k = states.len();
    repeats(name, "forward dynamics", k, || {
        for (q, [v, _, tau]) in &states {
            black_box(robot.forward_dynamics(black_box(q), black_box(v), black_box(tau)).unwrap());
        }
    });
    repeats(name, "coriolis matrix", k, || {
        for (q, [v, _, _]) in &states {
            black_box(robot.coriolis_matrix(black_box(q), black_box(v)));
        }
    });
    repeats(name, "d inverse dynamics", k, || {
        for (q, [v, a, _]) in &states {
            black_box(robot.inverse_dynamics_derivatives(black_box(q), black_box(v), black_box(a)));
        }
    });
    repeats(name, "d forward dynamics", k, || {
        for (q, [v, _, tau]) in &states {
            black_box(robot.forward_dynamics_derivatives(black_box(q), black_box(v), black_box(tau)).unwrap());
        }
    });
}

fn recorded<const N: usize>(robot: &str) -> Vec<[SVector<f64, N>; 4]> {
    let reference = pinocchio::load(robot).unwrap_or_else(|e| panic!("{e}"));
    let s = |v: &lagrange::nalgebra::DVector<f64>| SVector::<f64, N>::from_column_slice(v.as_slice());
    reference.states.iter().map(|st| [s(&st.q), s(&st.v), s(&st.a), s(&st.tau)]).collect()
}

/// Ten states (q, q̇, q̈, τ) of `N` coordinates spread by the golden ratio, angles within ±3 and rates within ±2.
fn states<const N: usize>() -> Vec<[SVector<f64, N>; 4]> {
    (0..10)
        .map(|k| {
            let f = |j: usize| ((k * 4 * N + j) as f64 * 0.618_033_988_75).fract() * 2.0 - 1.0;
            [0, 1, 2, 3].map(|j| SVector::<f64, N>::from_fn(|i, _| if j == 0 { 3.0 } else { 2.0 } * f(j * N + i)))
        })
        .collect()
}

fn main() {
    println!(
        "derivatives, ns per call (median and fastest of 31 repeats of about 10 ms, as benches/pinocchio/bench.cpp)"
    );
    println!("{:<8} {:<18} {:>10} {:>10}", "robot", "function", "median", "min");
    table::<7, 14, _>("panda", &Panda::new(), &recorded::<7>("panda"));
    table::<6, 12, _>("ur5", &Ur5::new(), &recorded::<6>("ur5"));
    table::<6, 12, _>("kinova", &Kinova::new(), &recorded::<6>("kinova"));
    table::<2, 4, _>("pendulum", &DoublePendulum::new(), &states::<2>());
    table::<4, 8, _>("chain4", &Chain4::new(), &states::<4>());
    table::<10, 20, _>("chain10", &Chain10::new(), &states::<10>());
    input_table::<2, 4, 1, _>("cartpole", &ocp_problems::CartPole::new(), &states::<2>());
    floating_table::<_, 19, 18>("solo12+ff", &Solo12::new());
}
