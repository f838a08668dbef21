//! Simulation throughput of the batch module beside MuJoCo's (issue 28): µs per state-step of 1000-step episodes of
//! 2 ms, the Panda (`robot!`, from robots/panda/panda.urdf) and the double pendulum, semi-implicit Euler and RK4.
//!
//! `cargo bench --features bench,batch --bench batch -- [single] [parallel]`; benches/batch-vs-mujoco.sh runs it
//! beside scripts/mujoco-throughput.py, the single-thread part pinned to one core with `taskset`. The initial
//! states are MuJoCo's, read from tests/data/mujoco/*.json, and so are the figures of the ratio column (those of
//! the last recording: run the script first for a side-by-side figure).
//!
//! - `single`: a bare loop over the generated forward dynamics from one state (no batch, no checks of the
//!   state), then [`Rollout`] on one thread over the 64 states, then [`Batch`] with the runtime's `Rk4` (one
//!   trajectory per member), against MuJoCo's `rollout` on the calling thread;
//! - `parallel`: [`Rollout`] on one thread and on every core in the same process, the scaling between them, against
//!   MuJoCo's `rollout` with nthread = the cores.
//!
//! Every figure is the fastest of [`REPEATS`] runs over the 64 episodes (the bare loop: 64 episodes from one state).

use std::hint::black_box;
use std::path::Path;
use std::time::{Duration, Instant};

use lagrange::batch::{Batch, OutputGrid, Progress, Rollout};
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;
use serde_json::Value;

robot! {
    /// The Franka Emika Panda, seven joints, fingers fixed.
    pub struct Panda { urdf: "robots/panda/panda.urdf" }
}

lagrangian! {
    /// The double pendulum of the MuJoCo comparison: unit point masses, `th2` relative to link 1.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

const STEPS: usize = 1000;
const STEP: f64 = 0.002;
const REPEATS: usize = 7;

/// MuJoCo's recording of one model: its initial states and figures.
struct Recording {
    document: Value,
}

impl Recording {
    fn load(model: &str) -> Self {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/mujoco/{model}.json"));
        let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        Self { document: serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display())) }
    }

    fn initial<const N: usize, const NX: usize>(&self) -> Vec<SVector<f64, NX>> {
        assert_eq!(2 * N, NX, "the phase-space state is (q, v)");
        let throughput = &self.document["throughput"];
        let rows = |key: &str| -> Vec<Vec<f64>> {
            let rows = throughput[key].as_array().expect("initial states");
            rows.iter().map(|r| r.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()).collect()
        };
        let (q, v) = (rows("initial_q"), rows("initial_v"));
        q.iter().zip(&v).map(|(q, v)| SVector::from_iterator(q.iter().chain(v.iter()).copied().take(NX))).collect()
    }

    /// MuJoCo's µs per state-step by one way of stepping, `None` when not recorded.
    fn mujoco(&self, integrator: &str, way: &str) -> Option<f64> {
        self.document["throughput"]["figures"][integrator][way].as_f64()
    }

    fn version(&self) -> &str {
        self.document["mujoco_version"].as_str().unwrap_or("?")
    }
}

/// The fastest of [`REPEATS`] runs of `run`, after one warm-up run.
fn fastest(mut run: impl FnMut()) -> Duration {
    run();
    (0..REPEATS)
        .map(|_| {
            let start = Instant::now();
            run();
            start.elapsed()
        })
        .min()
        .unwrap_or_default()
}

fn per_state_step(elapsed: Duration, episodes: usize) -> f64 {
    elapsed.as_secs_f64() * 1e6 / (episodes * STEPS) as f64
}

/// One line of the table: our figure, MuJoCo's and the ratio.
fn row(model: &str, method: &str, way: &str, us: f64, mujoco: Option<f64>) {
    match mujoco {
        Some(m) => println!("| {model} | {method} | {way} | {us:.3} | {m:.3} | {:.2} |", us / m),
        None => println!("| {model} | {method} | {way} | {us:.3} | | |"),
    }
}

/// One semi-implicit Euler episode in a bare loop: the generated forward dynamics and the update, nothing else.
fn bare_euler<S: Lagrangian<N, Scalar = f64>, const N: usize>(
    system: &S,
    mut q: SVector<f64, N>,
    mut v: SVector<f64, N>,
) -> SVector<f64, N> {
    let tau = SVector::zeros();
    for _ in 0..STEPS {
        let a = system.forward_dynamics(&q, &v, &tau).unwrap();
        v += a * STEP;
        q += v * STEP;
    }
    q
}

/// One RK4 episode in a bare loop.
fn bare_rk4<S: Lagrangian<N, Scalar = f64>, const N: usize>(
    system: &S,
    mut q: SVector<f64, N>,
    mut v: SVector<f64, N>,
) -> SVector<f64, N> {
    let tau = SVector::zeros();
    let (h, half) = (STEP, STEP / 2.0);
    for _ in 0..STEPS {
        let a1 = system.forward_dynamics(&q, &v, &tau).unwrap();
        let (q2, v2) = (q + v * half, v + a1 * half);
        let a2 = system.forward_dynamics(&q2, &v2, &tau).unwrap();
        let (q3, v3) = (q + v2 * half, v + a2 * half);
        let a3 = system.forward_dynamics(&q3, &v3, &tau).unwrap();
        let (q4, v4) = (q + v3 * h, v + a3 * h);
        let a4 = system.forward_dynamics(&q4, &v4, &tau).unwrap();
        q += (v + (v2 + v3) * 2.0 + v4) * (h / 6.0);
        v += (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0);
    }
    q
}

fn single<S, const N: usize, const NX: usize>(model: &str, system: &S, recording: &Recording)
where
    S: Lagrangian<N, Scalar = f64> + FirstOrderSystem<NX, N, Scalar = f64> + Sync,
{
    let initial = recording.initial::<N, NX>();
    let episodes = initial.len();
    let q0: SVector<f64, N> = initial[0].fixed_rows::<N>(0).into_owned();
    let v0: SVector<f64, N> = initial[0].fixed_rows::<N>(N).into_owned();
    let bare = |f: fn(&S, SVector<f64, N>, SVector<f64, N>) -> SVector<f64, N>| {
        per_state_step(
            fastest(|| {
                for _ in 0..episodes {
                    black_box(f(black_box(system), black_box(q0), black_box(v0)));
                }
            }),
            episodes,
        )
    };
    let rollout = |r: Rollout<f64>| {
        let r = r.with_threads(1).with_progress(Progress::Hidden);
        per_state_step(fastest(|| drop(black_box(r.run(system, black_box(&initial), None).unwrap()))), episodes)
    };
    for (method, key) in [("semi-implicit Euler", "euler"), ("RK4", "rk4")] {
        let same_state = recording.mujoco(key, "rollout_one_thread_same_state_us");
        let one_thread = recording.mujoco(key, "rollout_one_thread_us");
        if key == "euler" {
            row(model, method, "bare loop, one state", bare(bare_euler), same_state);
            row(model, method, "Rollout, 1 thread", rollout(Rollout::semi_implicit_euler(STEP, STEPS)), one_thread);
        } else {
            row(model, method, "bare loop, one state", bare(bare_rk4), same_state);
            row(model, method, "Rollout, 1 thread", rollout(Rollout::rk4(STEP, STEPS)), one_thread);
            let batch = Batch::new(Rk4::new(STEP), OutputGrid::endpoints(0.0, STEP * STEPS as f64).unwrap())
                .with_threads(1)
                .with_progress(Progress::Hidden);
            let us =
                per_state_step(fastest(|| drop(black_box(batch.initial_states(system, &initial).unwrap()))), episodes);
            row(model, method, "Batch of Rk4, 1 thread, final states", us, one_thread);
        }
    }
}

fn parallel<S, const N: usize, const NX: usize>(model: &str, system: &S, recording: &Recording, cores: usize)
where
    S: Lagrangian<N, Scalar = f64> + Sync,
{
    let initial = recording.initial::<N, NX>();
    let episodes = initial.len();
    for (method, key, rollout) in [
        ("semi-implicit Euler", "euler", Rollout::semi_implicit_euler(STEP, STEPS)),
        ("RK4", "rk4", Rollout::rk4(STEP, STEPS)),
    ] {
        let time = |threads: usize| {
            let r = rollout.with_threads(threads).with_progress(Progress::Hidden);
            per_state_step(fastest(|| drop(black_box(r.run(system, black_box(&initial), None).unwrap()))), episodes)
        };
        let (one, all) = (time(1), time(cores));
        row(model, method, "Rollout, 1 thread (same process)", one, recording.mujoco(key, "rollout_one_thread_us"));
        row(model, method, &format!("Rollout, {cores} threads"), all, recording.mujoco(key, "rollout_all_cores_us"));
        println!(
            "| {model} | {method} | scaling, t(1) / ({cores} · t({cores})) | {:.2} | | |",
            one / (cores as f64 * all)
        );
    }
}

fn main() {
    // `cargo bench` passes `--bench`; the parts are the other arguments, both when none is named.
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let part = |name: &str| args.is_empty() || args.iter().any(|a| a == name);
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let panda = Recording::load("panda");
    let pendulum = Recording::load("double_pendulum");
    println!(
        "# lagrange batch throughput, µs per state-step; MuJoCo {} as recorded in tests/data/mujoco/",
        panda.version()
    );
    println!("| model | method | way | lagrange | MuJoCo | ratio |");
    println!("|---|---|---|---:|---:|---:|");
    if part("single") {
        single::<_, 7, 14>("Panda", &Panda::new(), &panda);
        single::<_, 2, 4>("double pendulum", &DoublePendulum::new(), &pendulum);
    }
    if part("parallel") {
        parallel::<_, 7, 14>("Panda", &Panda::new(), &panda, cores);
        parallel::<_, 2, 4>("double pendulum", &DoublePendulum::new(), &pendulum, cores);
    }
}
