//! The Panda's generated forward dynamics and its semi-implicit Euler and RK4 steps in a bare loop, timed in a
//! user's crate: ns per call of the thread's CPU time, the fastest of 32 repeats of a loop over 16 states; then
//! the runtime's `Rollout` from the same 16 states, 250 steps of 2 ms, scalar and on lanes (`run_lanes`, whose AVX2
//! code the runtime chooses at run time), in ns per state-step by the process's CPU time.

use std::hint::black_box;
use std::time::Duration;

use lagrange::batch::{Progress, Rollout};
use lagrange::nalgebra::SVector;
use lagrange::prelude::*;

robot! {
    /// The Franka Emika Panda, fingers fixed.
    pub struct Panda { urdf: "../../robots/panda/panda.urdf" }
}

type V7 = SVector<f64, 7>;

/// 16 states around the ready pose, from a fixed linear congruential sequence.
fn states() -> Vec<(V7, V7, V7)> {
    let mut seed = 28u64;
    let mut next = move || {
        seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    };
    let ready = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    (0..16)
        .map(|_| {
            let q = V7::from_fn(|i, _| ready[i] + 0.3 * next());
            let v = V7::from_fn(|_, _| 0.5 * next());
            let tau = V7::from_fn(|_, _| 5.0 * next());
            (q, v, tau)
        })
        .collect()
}

/// The CPU time of the whole process: the rollouts run on rayon's threads (one, with `RAYON_NUM_THREADS=1` as
/// `run.sh` sets it), not on the calling thread.
#[allow(unsafe_code)]
fn process_cpu() -> Duration {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: as in `thread_cpu`.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0);
    Duration::new(now.tv_sec as u64, now.tv_nsec as u32)
}

/// The calling thread's CPU time.
#[allow(unsafe_code)]
fn thread_cpu() -> Duration {
    let mut now = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through the pointer, which points at this live local.
    let status = unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut now) };
    assert_eq!(status, 0);
    Duration::new(now.tv_sec as u64, now.tv_nsec as u32)
}

/// ns per call of `f` over `states`, by the thread's CPU time: the fastest of 32 repeats of `rounds` passes.
fn time(states: &[(V7, V7, V7)], rounds: usize, mut f: impl FnMut(&V7, &V7, &V7) -> V7) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..32 {
        let start = thread_cpu();
        for _ in 0..rounds {
            for (q, v, tau) in states {
                black_box(f(black_box(q), black_box(v), black_box(tau)));
            }
        }
        best = best.min((thread_cpu() - start).as_secs_f64() * 1e9 / (rounds * states.len()) as f64);
    }
    best
}

fn main() {
    let panda = Panda::new();
    let states = states();
    let h = 0.002;
    let fd = time(&states, 200, |q, v, tau| panda.forward_dynamics(q, v, tau).unwrap());
    let id = time(&states, 200, |q, v, a| panda.inverse_dynamics(q, v, a));
    // One state-step: 1 (Euler) or 4 (RK4) evaluations and the update, as benches/batch.rs's bare loops.
    let euler = time(&states, 200, |q, v, tau| {
        let a = panda.forward_dynamics(q, v, tau).unwrap();
        let v = v + a * h;
        q + v * h
    });
    let rk4 = time(&states, 50, |q, v, tau| {
        let f = |q: &V7, v: &V7| panda.forward_dynamics(q, v, tau).unwrap();
        let a1 = f(q, v);
        let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
        let a2 = f(&q2, &v2);
        let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
        let a3 = f(&q3, &v3);
        let (q4, v4) = (q + v3 * h, v + a3 * h);
        let a4 = f(&q4, &v4);
        // The new q plus the velocity's increment: one vector that depends on every stage, for `black_box`.
        q + (v + (v2 + v3) * 2.0 + v4) * (h / 6.0) + (a1 + (a2 + a3) * 2.0 + a4) * (h / 6.0)
    });
    let initial: Vec<SVector<f64, 14>> = states.iter().map(|(q, v, _)| Panda::state(*q, *v)).collect();
    let steps = 250;
    let rollout = |r: Rollout<f64>, lanes: bool| {
        let r = r.with_progress(Progress::Hidden);
        let mut best = f64::INFINITY;
        for _ in 0..32 {
            let start = process_cpu();
            let e = if lanes { r.run_lanes(&panda, &initial, None) } else { r.run(&panda, &initial, None) };
            black_box(e.unwrap());
            best = best.min((process_cpu() - start).as_secs_f64() * 1e9 / (steps * initial.len()) as f64);
        }
        best
    };
    let (euler_rollout, euler_lanes) = (
        rollout(Rollout::semi_implicit_euler(h, steps), false),
        rollout(Rollout::semi_implicit_euler(h, steps), true),
    );
    let (rk4_rollout, rk4_lanes) = (rollout(Rollout::rk4(h, steps), false), rollout(Rollout::rk4(h, steps), true));
    println!(
        "forward dynamics {fd:.0} ns, inverse dynamics {id:.0} ns, Euler step {euler:.0} ns, RK4 step {rk4:.0} ns, \
         Rollout Euler {euler_rollout:.0} ns, lanes {euler_lanes:.0} ns, Rollout RK4 {rk4_rollout:.0} ns, \
         lanes {rk4_lanes:.0} ns"
    );
}
