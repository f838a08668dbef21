#!/usr/bin/env python3
"""Solves three optimal-control problems with Crocoddyl and records them into tests/data/crocoddyl/<name>.json.

Run it through scripts/crocoddyl-reference.sh, which makes the venv with the pinned crocoddyl 3.2.1 and pin 4.0.0
(with pinocchio 4.1.0, crocoddyl 3.2.1 silently loses gravity). The problems, defined identically on our side in
tests/optimal/optimal_crocoddyl.rs and examples/ocp_*.rs:

- `pendubot`: Crocoddyl 3.2.1's examples/double_pendulum_fwddyn.py verbatim: example-robot-data's double pendulum
  URDF, the first joint actuated (crocoddyl.utils.pendulum), its running cost 1e-4/dt * uReg + 1e-5/dt * xGoal and
  terminal cost 100 * xGoal, semi-implicit Euler (IntegratedActionModelEuler) with dt = 0.01, T = 100,
  x0 = (3.14, 0, 0, 0), FDDP from Crocoddyl's default guess (every state and control zero).
- `cart_pole`: a cart (prismatic x, 1 kg) with a point mass (0.1 kg at 0.5 m on a revolute joint about y, upright
  at theta = 0), a force on the cart only, bounded to [-5, 5] N; running 1e-2 * uReg + 1e-1 * xGoal, terminal
  1e3 * xGoal (xGoal: weights 1, 1, 0.1, 0.1 on x, theta and their rates towards upright at rest), semi-implicit
  Euler, dt = 0.02, T = 150, from hanging at rest; box-FDDP from the guess "hanging at rest, zero force", at most
  200 iterations.
- `panda`: robots/panda/panda.urdf (fingers fixed in the file), fully actuated, the frame panda_hand_tcp reaching a
  point: running 1 * translation + 1e-2 * xReg + 1e-4 * uReg, terminal 1e3 * translation + 1e-2 * xReg, semi-implicit
  Euler, dt = 0.01, T = 100, from the ready pose at rest; FDDP from xs = x0 everywhere and us = g(q0) everywhere.
  Pinocchio's ABA has no joint damping; our side adds the URDF's damping torque back (see the test).

For each it records the solver's cost, iterations (`solver.iter`, the index of the last iteration, and the number
of verbose log lines), the per-iteration costs and step lengths of CallbackLogger, the optimal xs and us, samples of
the forward dynamics (our model is checked against them first), and the time per iteration: the median over REPEATS
solves of (solve time / iterations), with `--timing-only` printing just that and the median CPU time per iteration.

Floats are written with Python's `repr`, the shortest decimal that reads back as the same f64.
"""

import json
import pathlib
import platform
import sys
import time

import example_robot_data
import numpy as np
import pinocchio as pin

import crocoddyl
from crocoddyl.utils.pendulum import ActuationModelDoublePendulum, CostModelDoublePendulum

ROOT = pathlib.Path(__file__).resolve().parents[1]
OUT = ROOT / "tests" / "data" / "crocoddyl"
REPEATS = 20
FORCE = 5.0
SEED = 25


class ActuationModelCart(crocoddyl.ActuationModelAbstract):
    """One input, the force on the first joint (the cart), as crocoddyl.utils.pendulum's actuation does."""

    def __init__(self, state):
        crocoddyl.ActuationModelAbstract.__init__(self, state, 1)

    def calc(self, data, x, u):
        data.tau[:] = data.dtau_du * u

    def calcDiff(self, data, x, u):
        pass

    def commands(self, data, x, tau):
        data.u[:] = tau[0]

    def torqueTransform(self, data, x, tau):
        pass

    def createData(self):
        data = crocoddyl.ActuationDataAbstract(self)
        data.dtau_du[0] = 1.0
        data.Mtau[0] = 1.0
        return data


def pendubot():
    pendulum = example_robot_data.load("double_pendulum")
    model = pendulum.model
    state = crocoddyl.StateMultibody(model)
    actuation = ActuationModelDoublePendulum(state, actLink=1)
    nu = actuation.nu
    running = crocoddyl.CostModelSum(state, nu)
    terminal = crocoddyl.CostModelSum(state, nu)
    u_reg = crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(state, nu))
    x_pend = CostModelDoublePendulum(state, crocoddyl.ActivationModelWeightedQuad(np.array([1.0] * 4 + [0.1] * 2)), nu)
    dt = 1e-2
    running.addCost("uReg", u_reg, 1e-4 / dt)
    running.addCost("xGoal", x_pend, 1e-5 / dt)
    terminal.addCost("xGoal", x_pend, 100.0)
    running_model = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, running), dt
    )
    terminal_model = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, terminal), dt
    )
    T = 100
    x0 = np.array([3.14, 0.0, 0.0, 0.0])
    problem = crocoddyl.ShootingProblem(x0, [running_model] * T, terminal_model)

    def solve(solver):
        return solver.solve()

    def samples(rng):
        data = pin.Data(model)
        out = []
        for _ in range(8):
            q = rng.uniform(-np.pi, np.pi, 2)
            v = rng.uniform(-5.0, 5.0, 2)
            u = rng.uniform(-2.0, 2.0, 1)
            a = pin.aba(model, data, q, v, np.array([u[0], 0.0]))
            out.append({"q": list(q), "v": list(v), "u": list(u), "a": list(a)})
        return out

    inertias = [
        {"mass": model.inertias[i].mass, "lever": list(model.inertias[i].lever), "inertia": model.inertias[i].inertia.tolist()}
        for i in range(1, model.njoints)
    ]
    placements = [{"translation": list(model.jointPlacements[i].translation)} for i in range(1, model.njoints)]
    definition = {
        "urdf": "example-robot-data double_pendulum_description/urdf/double_pendulum.urdf",
        "gravity": list(model.gravity.linear),
        "inertias": inertias,
        "joint_placements": placements,
        "dt": dt,
        "T": T,
        "x0": list(x0),
    }
    return problem, crocoddyl.SolverFDDP, solve, samples, definition


def cart_pole():
    model = pin.Model()
    mc, mp, l = 1.0, 0.1, 0.5
    cart = model.addJoint(0, pin.JointModelPX(), pin.SE3.Identity(), "cart")
    model.appendBodyToJoint(cart, pin.Inertia(mc, np.zeros(3), np.zeros((3, 3))), pin.SE3.Identity())
    pole = model.addJoint(cart, pin.JointModelRY(), pin.SE3.Identity(), "pole")
    model.appendBodyToJoint(pole, pin.Inertia(mp, np.array([0.0, 0.0, l]), np.zeros((3, 3))), pin.SE3.Identity())
    model.gravity.linear = np.array([0.0, 0.0, -9.81])
    state = crocoddyl.StateMultibody(model)
    actuation = ActuationModelCart(state)
    nu = actuation.nu
    dt, T = 0.02, 150
    target = np.zeros(4)
    x_weights = np.array([1.0, 1.0, 0.1, 0.1])

    def costs(running):
        total = crocoddyl.CostModelSum(state, nu)
        x_goal = crocoddyl.CostModelResidual(
            state, crocoddyl.ActivationModelWeightedQuad(x_weights), crocoddyl.ResidualModelState(state, target, nu)
        )
        if running:
            total.addCost("uReg", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(state, nu)), 1e-2)
            total.addCost("xGoal", x_goal, 1e-1)
        else:
            total.addCost("xGoal", x_goal, 1e3)
        return total

    running_model = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs(True)), dt
    )
    terminal_model = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs(False)), dt
    )
    running_model.u_lb = np.array([-FORCE])
    running_model.u_ub = np.array([FORCE])
    assert running_model.has_control_limits
    x0 = np.array([0.0, np.pi, 0.0, 0.0])
    problem = crocoddyl.ShootingProblem(x0, [running_model] * T, terminal_model)

    def solve(solver):
        return solver.solve([x0] * (T + 1), [np.zeros(1)] * T, 200, False)

    def samples(rng):
        data = pin.Data(model)
        out = []
        for _ in range(8):
            q = np.array([rng.uniform(-1.0, 1.0), rng.uniform(-np.pi, np.pi)])
            v = rng.uniform(-5.0, 5.0, 2)
            u = rng.uniform(-FORCE, FORCE, 1)
            a = pin.aba(model, data, q, v, np.array([u[0], 0.0]))
            out.append({"q": list(q), "v": list(v), "u": list(u), "a": list(a)})
        return out

    definition = {"mc": mc, "mp": mp, "l": l, "g": 9.81, "force": FORCE, "dt": dt, "T": T, "x0": list(x0),
                  "x_weights": list(x_weights), "weights": {"uReg": 1e-2, "xGoal": 1e-1, "terminal_xGoal": 1e3}}
    return problem, crocoddyl.SolverBoxFDDP, solve, samples, definition


def panda():
    model = pin.buildModelFromUrdf(str(ROOT / "robots" / "panda" / "panda.urdf"))
    state = crocoddyl.StateMultibody(model)
    actuation = crocoddyl.ActuationModelFull(state)
    nu = actuation.nu
    frame = model.getFrameId("panda_hand_tcp")
    target = np.array([0.4, 0.3, 0.4])
    q0 = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    x0 = np.concatenate([q0, np.zeros(7)])
    dt, T = 0.01, 100

    def costs(running):
        total = crocoddyl.CostModelSum(state, nu)
        reach = crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelFrameTranslation(state, frame, target, nu))
        x_reg = crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelState(state, x0, nu))
        if running:
            total.addCost("translation", reach, 1.0)
            total.addCost("xReg", x_reg, 1e-2)
            total.addCost("uReg", crocoddyl.CostModelResidual(state, crocoddyl.ResidualModelControl(state, nu)), 1e-4)
        else:
            total.addCost("translation", reach, 1e3)
            total.addCost("xReg", x_reg, 1e-2)
        return total

    running_model = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs(True)), dt
    )
    terminal_model = crocoddyl.IntegratedActionModelEuler(
        crocoddyl.DifferentialActionModelFreeFwdDynamics(state, actuation, costs(False)), dt
    )
    problem = crocoddyl.ShootingProblem(x0, [running_model] * T, terminal_model)
    g0 = pin.computeGeneralizedGravity(model, model.createData(), q0)

    def solve(solver):
        return solver.solve([x0] * (T + 1), [g0] * T, 100, False)

    def samples(rng):
        data = pin.Data(model)
        out = []
        for _ in range(4):
            q = q0 + rng.uniform(-0.5, 0.5, 7)
            v = rng.uniform(-1.0, 1.0, 7)
            u = rng.uniform(-10.0, 10.0, 7)
            a = pin.aba(model, data, q, v, u)
            pin.forwardKinematics(model, data, q)
            p = pin.updateFramePlacement(model, data, frame).translation
            out.append({"q": list(q), "v": list(v), "u": list(u), "a": list(a), "frame_translation": list(p)})
        return out

    definition = {"urdf": "robots/panda/panda.urdf", "frame": "panda_hand_tcp", "target": list(target),
                  "dt": dt, "T": T, "x0": list(x0), "u_guess": list(g0),
                  "weights": {"translation": 1.0, "xReg": 1e-2, "uReg": 1e-4, "terminal_translation": 1e3,
                              "terminal_xReg": 1e-2}}
    return problem, crocoddyl.SolverFDDP, solve, samples, definition


PROBLEMS = {"pendubot": pendubot, "cart_pole": cart_pole, "panda": panda}


def timing(problem, solver_type, solve):
    """The medians over REPEATS solves of (wall time / iterations) and (CPU time / iterations), iterations counted
    as the log lines (`iter` + 1)."""
    wall, cpu = [], []
    for _ in range(REPEATS):
        timed = solver_type(problem)
        start, cpu_start = time.perf_counter(), time.process_time()
        solve(timed)
        wall.append((time.perf_counter() - start) / (timed.iter + 1))
        cpu.append((time.process_time() - cpu_start) / (timed.iter + 1))
    return float(np.median(wall)), float(np.median(cpu))


def run(name, timing_only):
    problem, solver_type, solve, samples, definition = PROBLEMS[name]()
    solver = solver_type(problem)
    logger = crocoddyl.CallbackLogger()
    solver.setCallbacks([logger])
    converged = solve(solver)
    result = {
        "converged": bool(converged),
        "cost": solver.cost,
        "iter": solver.iter,
        "log_iterations": len(logger.costs),
        "log_costs": list(logger.costs),
        "log_steps": list(logger.steps),
        "stop": solver.stop,
    }
    seconds, cpu = timing(problem, solver_type, solve)
    # The CPU time beside the wall clock: the other work on a shared machine disturbs it far less. The pip wheels
    # of crocoddyl 3.2.1 are built without multithreading, so the solver runs on one thread, as ours does.
    print(f"{name}: crocoddyl {solver_type.__name__} cost {solver.cost!r}, iter {solver.iter}, "
          f"{seconds * 1e3:.4f} ms per iteration, CPU {cpu * 1e3:.4f} ms (medians of {REPEATS}, one thread)")
    if timing_only:
        return
    rng = np.random.default_rng(SEED)
    record = {
        "problem": name,
        "solver": solver_type.__name__,
        "definition": definition,
        "result": result,
        "time_per_iteration_s": seconds,
        "xs": [list(x) for x in solver.xs],
        "us": [list(u) for u in solver.us],
        "dynamics_samples": samples(rng),
        "versions": {"crocoddyl": crocoddyl.__version__, "pinocchio": pin.__version__,
                     "example_robot_data": getattr(example_robot_data, "__version__", "?"),
                     "numpy": np.__version__, "python": platform.python_version()},
    }
    OUT.mkdir(parents=True, exist_ok=True)
    (OUT / f"{name}.json").write_text(json.dumps(record, indent=1) + "\n")


def main():
    timing_only = "--timing-only" in sys.argv
    names = [a for a in sys.argv[1:] if not a.startswith("--")] or list(PROBLEMS)
    for name in names:
        run(name, timing_only)


if __name__ == "__main__":
    main()
