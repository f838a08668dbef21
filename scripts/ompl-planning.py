#!/usr/bin/env python3
"""OMPL 2.0.1 (ompl.control) on the three planning problems of examples/plan_problems.rs, defined identically.

For each problem and each of OMPL's RRT and KPIECE1 (its bindings cannot construct SST), 20 seeds with a budget of 10 s each, one run at a time,
each in a fresh process (OMPL's seed can be set only once per process). Records the problems' definitions, an
edge integrated by the same RK4 step, and per planner the success rate, the median time to the first solution
(both stop there), the median path duration and the median tree size into
tests/data/ompl/planning.json. Run it through scripts/ompl-planning.sh, which installs OMPL in a venv.

The dynamics are integrated by one classical RK4 step per OMPL propagation step, as lagrange's Rk4 does at the
same step; angles are wrapped into [-pi, pi) after each step. Validity (bounds and obstacles) is checked at every
propagation step by OMPL's propagateWhileValid, as lagrange checks every step.
"""

import json
import math
import multiprocessing
import statistics
import sys
import time

SEEDS = int(__import__("os").environ.get("OMPL_SEEDS", "20"))
TIME_LIMIT = float(__import__("os").environ.get("OMPL_TIME", "10"))
# OMPL 2.0.1's Python bindings declare SST without a constructor, so it cannot be run from Python.
PLANNERS = ["RRT", "KPIECE1"]


def wrap(a):
    """The angle a wrapped into [-pi, pi)."""
    if -math.pi <= a < math.pi:
        return a
    w = math.fmod(a + math.pi, 2.0 * math.pi)
    if w < 0.0:
        w += 2.0 * math.pi
    w -= math.pi
    return -math.pi if w >= math.pi else w


# The problems, as data: what tests/planning.rs compares with examples/plan_problems.rs.
CAR = {
    "states": ["x", "y", "theta"],
    "inputs": ["us", "phi"],
    "parameters": {"l": 0.5},
    "lower": [0.0, 0.0, -math.pi],
    "upper": [10.0, 10.0, math.pi],
    "angles": [2],
    "weights": [1.0, 1.0, 0.5],
    "controls_lower": [-1.0, -0.6],
    "controls_upper": [1.0, 0.6],
    "step": 0.1,
    "min_steps": 1,
    "max_steps": 10,
    "start": [1.0, 1.0, 0.0],
    "goal": {"kind": "position", "centre": [9.0, 9.0, math.pi / 2], "radius": 0.5},
    "obstacles": [
        {"box": {"min": [2.0, 0.0], "max": [3.0, 7.0]}},
        {"box": {"min": [4.5, 3.0], "max": [5.5, 10.0]}},
        {"box": {"min": [7.0, 5.0], "max": [8.0, 6.0]}},
        {"box": {"min": [0.5, 4.0], "max": [1.5, 5.0]}},
        {"box": {"min": [6.5, 1.0], "max": [7.5, 2.0]}},
    ],
}
PENDULUM = {
    "states": ["th", "dot(th)"],
    "inputs": ["tau_th"],
    "parameters": {"m": 1.0, "l": 1.0, "g": 9.81},
    "lower": [-math.pi, -8.0],
    "upper": [math.pi, 8.0],
    "angles": [0],
    "weights": [1.0, 0.5],
    "controls_lower": [-2.0],
    "controls_upper": [2.0],
    "step": 0.05,
    "min_steps": 1,
    "max_steps": 10,
    "start": [0.0, 0.0],
    "goal": {"kind": "region", "centre": [math.pi, 0.0], "radius": 0.3},
    "obstacles": [],
}
UNICYCLE = {
    "states": ["x", "y", "theta"],
    "inputs": ["v", "omega"],
    "parameters": {},
    "lower": [0.0, 0.0, -math.pi],
    "upper": [10.0, 10.0, math.pi],
    "angles": [2],
    "weights": [1.0, 1.0, 0.2],
    "controls_lower": [-1.0, -1.5],
    "controls_upper": [1.0, 1.5],
    "step": 0.1,
    "min_steps": 1,
    "max_steps": 10,
    "start": [1.0, 1.0, 0.0],
    "goal": {"kind": "region", "centre": [9.0, 9.0, 0.0], "radius": 0.5},
    "obstacles": [
        {"disc": {"centre": [3.0, 3.0], "radius": 1.2}},
        {"disc": {"centre": [6.5, 7.0], "radius": 1.5}},
        {"disc": {"centre": [2.5, 7.5], "radius": 1.0}},
        {"rotated_box": {"centre": [5.5, 4.0], "half_extents": [2.0, 0.3], "angle": 0.6}},
        {"polygon": {"vertices": [[7.0, 1.0], [9.0, 2.0], [8.0, 3.5]]}},
    ],
}
PROBLEMS = {"car": CAR, "pendulum": PENDULUM, "unicycle": UNICYCLE}


def car_f(x, u):
    l = CAR["parameters"]["l"]
    return [u[0] * math.cos(x[2]), u[0] * math.sin(x[2]), u[0] / l * math.tan(u[1])]


def pendulum_f(x, u):
    p = PENDULUM["parameters"]
    # m l^2 thdd + m g l sin th = tau
    return [x[1], (u[0] - p["m"] * p["g"] * p["l"] * math.sin(x[0])) / (p["m"] * p["l"] ** 2)]


def unicycle_f(x, u):
    return [u[0] * math.cos(x[2]), u[0] * math.sin(x[2]), u[1]]


DYNAMICS = {"car": car_f, "pendulum": pendulum_f, "unicycle": unicycle_f}


def rk4_step(f, x, u, h):
    """One classical RK4 step of size h under the constant control u."""
    k1 = f(x, u)
    k2 = f([a + 0.5 * h * k for a, k in zip(x, k1)], u)
    k3 = f([a + 0.5 * h * k for a, k in zip(x, k2)], u)
    k4 = f([a + h * k for a, k in zip(x, k3)], u)
    return [a + h / 6.0 * (p + 2.0 * q + 2.0 * r + s) for a, p, q, r, s in zip(x, k1, k2, k3, k4)]


def inside(obstacle, p):
    """Whether the point p lies in the obstacle or on its boundary."""
    (kind, o), = obstacle.items()
    if kind == "box":
        return o["min"][0] <= p[0] <= o["max"][0] and o["min"][1] <= p[1] <= o["max"][1]
    if kind == "disc":
        return (p[0] - o["centre"][0]) ** 2 + (p[1] - o["centre"][1]) ** 2 <= o["radius"] ** 2
    if kind == "rotated_box":
        s, c = math.sin(o["angle"]), math.cos(o["angle"])
        dx, dy = p[0] - o["centre"][0], p[1] - o["centre"][1]
        return abs(c * dx + s * dy) <= o["half_extents"][0] and abs(-s * dx + c * dy) <= o["half_extents"][1]
    if kind == "polygon":
        v = o["vertices"]
        area = sum(v[k][0] * v[(k + 1) % len(v)][1] - v[(k + 1) % len(v)][0] * v[k][1] for k in range(len(v)))
        sign = 1.0 if area > 0 else -1.0
        for k in range(len(v)):
            a, b = v[k], v[(k + 1) % len(v)]
            if sign * ((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])) < 0.0:
                return False
        return True
    raise ValueError(kind)


def goal_distance(d, x):
    """The goal's distance as lagrange defines it: the position's for the car, the weighted one otherwise."""
    g = d["goal"]
    c = g["centre"]
    if g["kind"] == "position":
        return math.hypot(x[0] - c[0], x[1] - c[1])
    total = 0.0
    for i, (a, b) in enumerate(zip(x, c)):
        diff = wrap(a - b) if i in d["angles"] else a - b
        total += (d["weights"][i] * diff) ** 2
    return math.sqrt(total)


def run_one(args):
    """One seeded run in its own process; returns its measurements."""
    name, planner_name, seed, time_limit = args
    from ompl import base as ob
    from ompl import control as oc
    from ompl import util as ou

    ou.setLogLevel(ou.LOG_NONE)
    ou.RNG.setSeed(seed + 1)  # OMPL rejects seed 0
    d = PROBLEMS[name]
    f = DYNAMICS[name]
    n = len(d["states"])
    space = ob.RealVectorStateSpace(n)
    bounds = ob.RealVectorBounds(n)
    for i in range(n):
        bounds.setLow(i, d["lower"][i])
        bounds.setHigh(i, d["upper"][i])
    space.setBounds(bounds)
    # KPIECE1's grid on the plane (x, y) for the vehicles, on (th, thd) for the pendulum.
    space.registerDefaultProjection(ob.RealVectorOrthogonalProjectionEvaluator(space, [0, 1]))
    m = len(d["inputs"])
    cspace = oc.RealVectorControlSpace(space, m)
    cbounds = ob.RealVectorBounds(m)
    for i in range(m):
        cbounds.setLow(i, d["controls_lower"][i])
        cbounds.setHigh(i, d["controls_upper"][i])
    cspace.setBounds(cbounds)
    ss = oc.SimpleSetup(cspace)

    def valid(s):
        x = [s[i] for i in range(n)]
        for i in range(n):
            if i not in d["angles"] and not (d["lower"][i] <= x[i] <= d["upper"][i]):
                return False
        return not any(inside(o, x) for o in d["obstacles"])

    angles = d["angles"]

    def propagate(start, control, duration, result):
        x = rk4_step(f, [start[i] for i in range(n)], [control[i] for i in range(m)], duration)
        for i in range(n):
            result[i] = wrap(x[i]) if i in angles else x[i]

    ss.setStateValidityChecker(valid)
    ss.setStatePropagator(propagate)
    si = ss.getSpaceInformation()
    si.setPropagationStepSize(d["step"])
    si.setMinMaxControlDuration(d["min_steps"], d["max_steps"])

    class Goal(ob.GoalSampleableRegion):
        def __init__(self, si):
            super().__init__(si)
            self.setThreshold(d["goal"]["radius"])

        def distanceGoal(self, s):
            return goal_distance(d, [s[i] for i in range(n)])

        def sampleGoal(self, s):
            for i in range(n):
                s[i] = d["goal"]["centre"][i]

        def maxSampleCount(self):
            return 1

    start = space.allocState()
    for i in range(n):
        start[i] = d["start"][i]
    ss.setStartState(start)
    goal = Goal(si)
    ss.setGoal(goal)
    planner = {"RRT": oc.RRT, "KPIECE1": oc.KPIECE1}[planner_name](si)
    ss.setPlanner(planner)
    ss.setup()
    began = time.perf_counter()
    ss.solve(time_limit)
    elapsed = time.perf_counter() - began
    solved = bool(ss.haveExactSolutionPath())
    duration = None
    if solved:
        path = ss.getSolutionPath()
        duration = sum(path.getControlDurations())
        end = path.getState(path.getStateCount() - 1)
        assert goal_distance(d, [end[i] for i in range(n)]) <= d["goal"]["radius"] + 1e-9
    data = ob.PlannerData(si)
    ss.getPlannerData(data)
    return {
        "seed": seed,
        "solved": solved,
        "time": ss.getLastPlanComputationTime() if solved else None,
        "wall_time": elapsed,
        "duration": duration,
        "tree_size": data.numVertices(),
    }


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def edge_check(name):
    """An edge from the start under the upper control bounds' half, 10 RK4 steps: the dynamics' fingerprint."""
    d = PROBLEMS[name]
    x = list(d["start"])
    u = [0.5 * (hi + lo) + 0.25 * (hi - lo) for lo, hi in zip(d["controls_lower"], d["controls_upper"])]
    for _ in range(10):
        x = rk4_step(DYNAMICS[name], x, u, d["step"])
        x = [wrap(v) if i in d["angles"] else v for i, v in enumerate(x)]
    return {"state": d["start"], "control": u, "steps": 10, "end": x}


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "tests/data/ompl/planning.json"
    import importlib.metadata

    result = {
        "ompl_version": importlib.metadata.version("ompl"),
        "seeds": SEEDS,
        "time_limit": TIME_LIMIT,
        "command": "scripts/ompl-planning.sh",
        "problems": {},
    }
    context = multiprocessing.get_context("spawn")
    for name, d in PROBLEMS.items():
        entry = {"definition": d, "edge_check": edge_check(name), "planners": {}}
        for planner in PLANNERS:
            runs = []
            for seed in range(SEEDS):
                # One process a run, one run at a time: OMPL's seed is fixed once per process.
                with context.Pool(1) as pool:
                    runs.append(pool.map(run_one, [(name, planner, seed, TIME_LIMIT)])[0])
                r = runs[-1]
                print(f"{name} {planner} seed {seed}: solved {r['solved']} time {r['time']} "
                      f"duration {r['duration']} tree {r['tree_size']}", flush=True)
            solved = [r for r in runs if r["solved"]]
            entry["planners"][planner] = {
                "runs": len(runs),
                "solved": len(solved),
                "success_rate": len(solved) / len(runs),
                "median_time": median([r["time"] for r in solved]),
                "median_duration": median([r["duration"] for r in solved]),
                "median_tree_size": median([r["tree_size"] for r in runs]),
                "per_seed": runs,
            }
        result["problems"][name] = entry
        with open(out, "w") as fh:
            json.dump(result, fh, indent=1)
            fh.write("\n")
    print(f"wrote {out}")


if __name__ == "__main__":
    main()
