//! Simulation throughput of the batch module beside MuJoCo's (issue 28): µs per state-step of 1000-step episodes of
//! 2 ms, the Panda (`robot!`, from robots/panda/panda.urdf) and the double pendulum, semi-implicit Euler and RK4.
//!
//! `cargo bench --features bench,batch --bench batch -- [single] [parallel]`; benches/batch-vs-mujoco.sh runs it
//! beside scripts/mujoco-throughput.py, the single-thread part pinned to one core with `taskset`. The initial
//! states are MuJoCo's, read from tests/data/mujoco/*.json, and so are the figures of the ratio column (those of
//! the last recording: run the script first for a side-by-side figure).
//!
//! - `single`: a bare loop over the generated forward dynamics from one state (no batch, no checks of the
//!   state), then [`Rollout`] on one thread over the recorded states, scalar and with lanes
//!   ([`Rollout::run_lanes`], four states per call), then [`Batch`] with the runtime's `Rk4` (one trajectory per
//!   member), against MuJoCo's `rollout` on the calling thread;
//! - `parallel`: [`Rollout`] on one thread and on every core in the same process, the scaling between them, against
//!   MuJoCo's `rollout` with nthread = the cores; then the same with lanes.
//!
//! Every figure is the fastest of [`REPEATS`] runs of [`CHUNK`] episodes (the bare loop: from one state), in rayon
//! pools of one thread and of every core built before the timings; on one thread both by the thread's CPU time
//! and by the wall clock, on every core by the wall clock, as the MuJoCo script measures, and by the CPU time of the
//! whole process, whose ratio between one thread and every core is the batch's work efficiency: the scaling it
//! would reach with the cores to itself, which a shared machine does not give it.

use std::hint::black_box;
use std::path::Path;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use lagrange::batch::{Batch, OutputGrid, Progress, Rollout};
use lagrange::lanes::ForwardLanes;
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;
use rayon::{ThreadPool, ThreadPoolBuilder};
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
/// Each timed run covers `CHUNK` episodes, the chunks of the 64 states in turn, and a figure is the fastest of
/// `REPEATS` runs: short runs and many of them find the quiet moments of a shared machine, as
/// scripts/mujoco-throughput.py does with the same numbers.
const CHUNK: usize = 16;
const REPEATS: usize = 28;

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

/// µs per state-step of `run(chunk)`, which steps the [`CHUNK`] episodes of `chunk`: the fastest of [`REPEATS`]
/// runs over the chunks in turn by `clock`, after one warm-up run.
fn fastest<X>(chunks: &[X], clock: fn() -> Duration, mut run: impl FnMut(&X)) -> f64 {
    run(&chunks[0]);
    let best = (0..REPEATS)
        .map(|r| {
            let start = clock();
            run(&chunks[r % chunks.len()]);
            clock() - start
        })
        .min()
        .unwrap_or_default();
    best.as_secs_f64() * 1e6 / (CHUNK * STEPS) as f64
}

/// The calling thread's CPU time, which on a shared machine leaves out the time it waits for a core (Python's
/// `time.thread_time`, as the MuJoCo script measures its single thread).
#[allow(unsafe_code)]
fn thread_cpu() -> Duration {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through the pointer, which points at this live local.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0, "CLOCK_THREAD_CPUTIME_ID");
    Duration::new(now.tv_sec as u64, now.tv_nsec as u32)
}

/// The CPU time of every thread of the process together: the work a batch costs, whatever the cores it got.
#[allow(unsafe_code)]
fn process_cpu() -> Duration {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: as in `thread_cpu`.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0, "CLOCK_PROCESS_CPUTIME_ID");
    Duration::new(now.tv_sec as u64, now.tv_nsec as u32)
}

/// The wall clock, from the first call.
fn wall() -> Duration {
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed()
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

fn single<S, const N: usize, const NX: usize>(model: &str, system: &S, recording: &Recording, pool: &ThreadPool)
where
    S: ForwardLanes<N> + FirstOrderSystem<NX, N, Scalar = f64> + Sync,
{
    let initial = recording.initial::<N, NX>();
    let chunks: Vec<&[SVector<f64, NX>]> = initial.chunks(CHUNK).collect();
    let q0: SVector<f64, N> = initial[0].fixed_rows::<N>(0).into_owned();
    let v0: SVector<f64, N> = initial[0].fixed_rows::<N>(N).into_owned();
    // Each way of stepping by both clocks: the thread's CPU time, and the wall clock.
    let bare = |f: fn(&S, SVector<f64, N>, SVector<f64, N>) -> SVector<f64, N>| {
        let run = |_: &&[SVector<f64, NX>]| {
            for _ in 0..CHUNK {
                black_box(f(black_box(system), black_box(q0), black_box(v0)));
            }
        };
        [fastest(&chunks, thread_cpu, run), fastest(&chunks, wall, run)]
    };
    // The rollouts run on the pool's one thread, whose clock is read there.
    let on_pool = |run: &(dyn Fn(&[SVector<f64, NX>]) + Sync)| {
        pool.install(|| [fastest(&chunks, thread_cpu, |c| run(c)), fastest(&chunks, wall, |c| run(c))])
    };
    let rollout = |r: Rollout<f64>| {
        let r = r.with_progress(Progress::Hidden);
        on_pool(&|chunk| drop(black_box(r.run(system, black_box(chunk), None).unwrap())))
    };
    let lanes = |r: Rollout<f64>| {
        let r = r.with_progress(Progress::Hidden);
        on_pool(&|chunk| drop(black_box(r.run_lanes(system, black_box(chunk), None).unwrap())))
    };
    let rows = |method: &str, key: &str, way: &str, mujoco: &str, [cpu, wall]: [f64; 2]| {
        row(model, method, &format!("{way} (CPU)"), cpu, recording.mujoco(key, &format!("{mujoco}_us")));
        row(model, method, &format!("{way} (wall)"), wall, recording.mujoco(key, &format!("{mujoco}_wall_us")));
    };
    let (same, states) = ("rollout_one_thread_same_state", "rollout_one_thread");
    let euler = "semi-implicit Euler";
    rows(euler, "euler", "bare loop, one state", same, bare(bare_euler));
    rows(euler, "euler", "Rollout, 1 thread", states, rollout(Rollout::semi_implicit_euler(STEP, STEPS)));
    rows(euler, "euler", "Rollout with lanes, 1 thread", states, lanes(Rollout::semi_implicit_euler(STEP, STEPS)));
    rows("RK4", "rk4", "bare loop, one state", same, bare(bare_rk4));
    rows("RK4", "rk4", "Rollout, 1 thread", states, rollout(Rollout::rk4(STEP, STEPS)));
    rows("RK4", "rk4", "Rollout with lanes, 1 thread", states, lanes(Rollout::rk4(STEP, STEPS)));
    let batch = Batch::new(Rk4::new(STEP), OutputGrid::endpoints(0.0, STEP * STEPS as f64).unwrap())
        .with_progress(Progress::Hidden);
    let figures = on_pool(&|chunk| drop(black_box(batch.initial_states(system, black_box(chunk)).unwrap())));
    rows("RK4", "rk4", "Batch of Rk4, 1 thread, final states", states, figures);
}

fn parallel<S, const N: usize, const NX: usize>(model: &str, system: &S, recording: &Recording, pools: &[ThreadPool; 2])
where
    S: ForwardLanes<N> + Sync,
{
    let initial = recording.initial::<N, NX>();
    let chunks: Vec<&[SVector<f64, NX>]> = initial.chunks(CHUNK).collect();
    let cores = pools[1].current_num_threads();
    for (method, key, rollout) in [
        ("semi-implicit Euler", "euler", Rollout::semi_implicit_euler(STEP, STEPS)),
        ("RK4", "rk4", Rollout::rk4(STEP, STEPS)),
    ] {
        let rollout = rollout.with_progress(Progress::Hidden);
        let time = |pool: &ThreadPool, clock: fn() -> Duration| {
            fastest(&chunks, clock, |chunk| {
                pool.install(|| drop(black_box(rollout.run(system, black_box(chunk), None).unwrap())))
            })
        };
        let (one, all) = (time(&pools[0], wall), time(&pools[1], wall));
        let (work_one, work_all) = (time(&pools[0], process_cpu), time(&pools[1], process_cpu));
        let one_mujoco = recording.mujoco(key, "rollout_one_thread_wall_us");
        row(model, method, "Rollout, 1 thread (wall, same process)", one, one_mujoco);
        row(
            model,
            method,
            &format!("Rollout, {cores} threads (wall)"),
            all,
            recording.mujoco(key, "rollout_all_cores_us"),
        );
        row(model, method, "Rollout, 1 thread (CPU of the process)", work_one, None);
        row(model, method, &format!("Rollout, {cores} threads (CPU of the process)"), work_all, None);
        println!(
            "| {model} | {method} | scaling, t(1) / ({cores} · t({cores})), wall | {:.2} | | |",
            one / (cores as f64 * all)
        );
        println!("| {model} | {method} | work efficiency, CPU(1) / CPU({cores}) | {:.2} | | |", work_one / work_all);
        let lanes = |pool: &ThreadPool, clock: fn() -> Duration| {
            fastest(&chunks, clock, |chunk| {
                pool.install(|| drop(black_box(rollout.run_lanes(system, black_box(chunk), None).unwrap())))
            })
        };
        let (one, all) = (lanes(&pools[0], wall), lanes(&pools[1], wall));
        row(model, method, "Rollout with lanes, 1 thread (wall, same process)", one, one_mujoco);
        row(
            model,
            method,
            &format!("Rollout with lanes, {cores} threads (wall)"),
            all,
            recording.mujoco(key, "rollout_all_cores_us"),
        );
        println!(
            "| {model} | {method} | lanes: scaling, t(1) / ({cores} · t({cores})), wall | {:.2} | | |",
            one / (cores as f64 * all)
        );
    }
}

fn main() {
    // `cargo bench` passes `--bench`; the parts are the other arguments, both when none is named.
    let args: Vec<String> = std::env::args().skip(1).filter(|a| !a.starts_with("--")).collect();
    let part = |name: &str| args.is_empty() || args.iter().any(|a| a == name);
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    // The pools are built once, outside the timings, as MuJoCo's `Rollout` object keeps its pool.
    let pool = |threads| ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
    let pools = [pool(1), pool(cores)];
    let panda = Recording::load("panda");
    let pendulum = Recording::load("double_pendulum");
    println!(
        "# lagrange batch throughput, µs per state-step; MuJoCo {} as recorded in tests/data/mujoco/",
        panda.version()
    );
    println!("| model | method | way | lagrange | MuJoCo | ratio |");
    println!("|---|---|---|---:|---:|---:|");
    if part("single") {
        single::<_, 7, 14>("Panda", &Panda::new(), &panda, &pools[0]);
        single::<_, 2, 4>("double pendulum", &DoublePendulum::new(), &pendulum, &pools[0]);
    }
    if part("parallel") {
        parallel::<_, 7, 14>("Panda", &Panda::new(), &panda, &pools);
        parallel::<_, 2, 4>("double pendulum", &DoublePendulum::new(), &pendulum, &pools);
    }
}
