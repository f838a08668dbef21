#!/usr/bin/env python3
"""Records MuJoCo's mass matrix and simulation throughput for the Panda and the double pendulum, the peer of
lagrange's batch simulation (issue 28), into tests/data/mujoco/<name>.json.

Run it through scripts/mujoco-throughput.sh, which makes the venv. For each model it:

1. builds the MuJoCo model: the Panda from the committed robots/panda/panda.urdf (fingers already fixed, MuJoCo's
   URDF importer fuses the fixed joints), with joint damping, armature and friction loss set to zero and the
   constraint solver, contacts and joint limits disabled, so that MuJoCo integrates the same unconstrained rigid-body
   dynamics M(q) q̈ + b(q, q̇) = τ as lagrange; the double pendulum (two hinges, unit point masses at unit lengths,
   the second angle relative to the first) from an MJCF string, its point masses given an inertia of 1e-9 kg m²
   (MuJoCo needs one);
2. records M (mj_fullM after mj_forward) and q̈ under τ = 0 at a few seeded states, the check that both sides
   simulate the same system (tests/batch/mujoco.rs compares them with lagrange's);
3. times 1000-step episodes of 2 ms, in µs per state-step: `mj_step` from one state called in a Python loop and
   `rollout` on the calling thread (MuJoCo's own C++ loop over mj_step, no Python per step), both with the process
   pinned to one core (os.sched_setaffinity), with the semi-implicit Euler integrator (MuJoCo's default) and with
   RK4; then `rollout` with nthread = the cores over EPISODES seeded initial states, which are recorded so that
   benches/batch.rs rolls out the very same ones. Every figure is the fastest of REPEATS runs of CHUNK episodes; on
   one thread by the thread's CPU time (and by the wall clock, the *_wall_us figures), on every core by the wall
   clock.

Floats are written with Python's `repr`, the shortest decimal that reads back as the same f64.
"""

import json
import os
import pathlib
import platform
import sys
import time

import mujoco
import numpy as np
from mujoco import rollout

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "mujoco"
SEED = 28
CHECK_STATES = 5
EPISODES = 64
STEPS = 1000
TIMESTEP = 0.002
# Each timed run covers CHUNK episodes (16 000 steps, 10 to 50 ms), the chunks of the EPISODES states in turn, and a
# figure is the fastest of REPEATS runs: short runs and many of them find the quiet moments of a shared machine,
# as benches/batch.rs does with the same numbers.
CHUNK = 16
REPEATS = 28

# The Panda's "ready" pose, the centre of its drawn states.
PANDA_READY = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]

DOUBLE_PENDULUM = """
<mujoco model="double_pendulum">
  <option timestep="0.002" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="upper">
      <joint name="th1" type="hinge" axis="0 -1 0"/>
      <inertial pos="0 0 -1" mass="1" diaginertia="1e-9 1e-9 1e-9"/>
      <body name="lower" pos="0 0 -1">
        <joint name="th2" type="hinge" axis="0 -1 0"/>
        <inertial pos="0 0 -1" mass="1" diaginertia="1e-9 1e-9 1e-9"/>
      </body>
    </body>
  </worldbody>
</mujoco>
"""

DISABLED = ["mjDSBL_CONSTRAINT", "mjDSBL_CONTACT", "mjDSBL_LIMIT"]


def prepare(model):
    """Zero damping, armature and friction loss; no constraint solver, contacts or limits; 2 ms steps."""
    model.dof_damping[:] = 0.0
    model.dof_armature[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    for flag in DISABLED:
        model.opt.disableflags |= int(getattr(mujoco.mjtDisableBit, flag))
    model.opt.timestep = TIMESTEP
    return model


def panda():
    return prepare(mujoco.MjModel.from_xml_path(str(ROOT / "robots" / "panda" / "panda.urdf")))


def double_pendulum():
    return prepare(mujoco.MjModel.from_xml_string(DOUBLE_PENDULUM))


def check_states(model, rng, centre):
    """CHECK_STATES states around `centre`: M and q̈ (τ = 0) at each."""
    data = mujoco.MjData(model)
    states = []
    for _ in range(CHECK_STATES):
        q = np.asarray(centre) + rng.uniform(-1.0, 1.0, model.nq)
        v = rng.uniform(-1.0, 1.0, model.nv)
        data.qpos[:], data.qvel[:], data.qfrc_applied[:] = q, v, 0.0
        mujoco.mj_forward(model, data)
        m = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, m)
        states.append({"q": q.tolist(), "v": v.tolist(), "M": m.tolist(), "qacc": data.qacc.tolist()})
    return states


def initial_states(model, rng, centre):
    """EPISODES states near `centre`: q within ±0.3 rad, q̇ within ±0.5 rad/s."""
    q = np.asarray(centre) + rng.uniform(-0.3, 0.3, (EPISODES, model.nq))
    v = rng.uniform(-0.5, 0.5, (EPISODES, model.nv))
    return q, v


def full_states(model, q, v):
    """MuJoCo's full physics state of each (q, v)."""
    data = mujoco.MjData(model)
    spec = mujoco.mjtState.mjSTATE_FULLPHYSICS
    out = np.zeros((len(q), mujoco.mj_stateSize(model, spec)))
    for i, (qi, vi) in enumerate(zip(q, v)):
        mujoco.mj_resetData(model, data)
        data.qpos[:], data.qvel[:] = qi, vi
        mujoco.mj_getState(model, data, out[i], spec)
    return out


def fastest(run, clock=time.perf_counter):
    """µs per state-step of `run(chunk)`, which steps CHUNK episodes of the states' chunk `chunk`: the fastest of
    REPEATS calls over the chunks in turn, after one warm-up call, by `clock`."""
    run(0)
    best = float("inf")
    for repeat in range(REPEATS):
        chunk = repeat % (EPISODES // CHUNK)
        start = clock()
        run(chunk)
        best = min(best, clock() - start)
    return best * 1e6 / (CHUNK * STEPS)


def single_thread(run):
    """`fastest` of `run` by the calling thread's CPU time and by the wall clock. On a shared machine the CPU time
    leaves out the time the thread waits for a core; the wall clock is what a user waits."""
    return fastest(run, time.thread_time), fastest(run, time.perf_counter)


def throughput(model, q, v):
    """µs per state-step of each way of stepping, for Euler and RK4."""
    cores = os.cpu_count()
    everything = os.sched_getaffinity(0)
    figures = {}
    states = full_states(model, q, v)
    for name, integrator in [("euler", mujoco.mjtIntegrator.mjINT_EULER), ("rk4", mujoco.mjtIntegrator.mjINT_RK4)]:
        model.opt.integrator = int(integrator)
        data = mujoco.MjData(model)

        def python_loop(_chunk):
            for _ in range(CHUNK):
                mujoco.mj_resetData(model, data)
                data.qpos[:], data.qvel[:] = q[0], v[0]
                for _ in range(STEPS):
                    mujoco.mj_step(model, data)

        def chunk_of(chunk):
            return states[chunk * CHUNK : (chunk + 1) * CHUNK]

        # One thread: the process pinned to the first core it may use. `rollout` with nthread = 0 runs on the
        # calling thread, so its CPU time is that thread's.
        os.sched_setaffinity(0, {min(everything)})
        try:
            loop = single_thread(python_loop)
            same = np.repeat(states[:1], CHUNK, axis=0)
            with rollout.Rollout(nthread=0) as r:
                one = single_thread(lambda _chunk: r.rollout(model, data, same, nstep=STEPS))
                one_states = single_thread(lambda chunk: r.rollout(model, data, chunk_of(chunk), nstep=STEPS))
        finally:
            os.sched_setaffinity(0, everything)
        datas = [mujoco.MjData(model) for _ in range(cores)]
        with rollout.Rollout(nthread=cores) as r:
            threaded = fastest(lambda chunk: r.rollout(model, datas, chunk_of(chunk), nstep=STEPS))
        figures[name] = {
            "mj_step_python_loop_us": loop[0],
            "rollout_one_thread_same_state_us": one[0],
            "rollout_one_thread_us": one_states[0],
            "mj_step_python_loop_wall_us": loop[1],
            "rollout_one_thread_same_state_wall_us": one[1],
            "rollout_one_thread_wall_us": one_states[1],
            "rollout_all_cores_us": threaded,
        }
    model.opt.integrator = int(mujoco.mjtIntegrator.mjINT_EULER)
    return figures


def record(name, model, centre, rng, source):
    checks = check_states(model, rng, centre)
    q, v = initial_states(model, rng, centre)
    figures = throughput(model, q, v)
    cpu = "unknown"
    try:
        cpu = next(line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name"))
    except (OSError, StopIteration):
        pass
    document = {
        "model": name,
        "source": source,
        "generator": "scripts/mujoco-throughput.py",
        "mujoco_version": mujoco.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "seed": SEED,
        "nq": model.nq,
        "nv": model.nv,
        "gravity": model.opt.gravity.tolist(),
        "zeroed": ["dof_damping", "dof_armature", "dof_frictionloss"],
        "disabled": DISABLED,
        "layout": "matrices are lists of rows; q, v in MuJoCo's joint order (the URDF's chain order); qacc is "
        "mj_forward's joint acceleration under zero applied force",
        "states": checks,
        "throughput": {
            "unit": "microseconds per state-step, the fastest of %d runs of %d episodes; one thread: the thread's CPU "
            "time, and the wall clock in the *_wall_us figures; all cores: the wall clock" % (REPEATS, CHUNK),
            "steps": STEPS,
            "timestep": TIMESTEP,
            "episodes": EPISODES,
            "cores": os.cpu_count(),
            "cpu": cpu,
            "load_average": list(os.getloadavg()),
            "measured": time.strftime("%Y-%m-%dT%H:%MZ", time.gmtime()),
            "initial_q": q.tolist(),
            "initial_v": v.tolist(),
            "figures": figures,
        },
    }
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{name}.json").write_text(json.dumps(document, indent=1) + "\n")
    print(f"{name}: MuJoCo {mujoco.__version__}, µs per state-step", file=sys.stderr)
    for integrator, row in figures.items():
        print(f"  {integrator}: " + ", ".join(f"{k} {v:.3f}" for k, v in row.items()), file=sys.stderr)


def main():
    # One generator per model, so that recording one alone draws the same states.
    only = set(sys.argv[1:])
    if not only or "panda" in only:
        rng = np.random.default_rng([SEED, 0])
        record("panda", panda(), PANDA_READY, rng, "robots/panda/panda.urdf")
    if not only or "double_pendulum" in only:
        rng = np.random.default_rng([SEED, 1])
        record("double_pendulum", double_pendulum(), [0.7, -1.3], rng, "the MJCF in scripts/mujoco-throughput.py")


if __name__ == "__main__":
    main()
