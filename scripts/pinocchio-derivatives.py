"""Records Pinocchio's analytic derivatives of RNEA and ABA for the committed robots, the oracle of issue 23.

The floating-base robots (Solo-12 and ANYmal, Pinocchio's JointModelFreeFlyer root, as scripts/pinocchio-floating.py
loads them) are recorded at the states of their tests/data/pinocchio/<name>.json too, with computeCoriolisMatrix:
their derivatives by q are NV x NV, along q (+) dq = pinocchio.integrate(q, dq) (the free flyer's dq a twist in its
own frame), and every vector and matrix is in Pinocchio's order of the joints (its `names`, recorded as `joints`).

For every state of tests/data/pinocchio/<name>.json (the states the dynamics oracle drew: q, v, a and tau), records
computeRNEADerivatives(q, v, a) -> dtau/dq, dtau/dv (and M = dtau/da) and computeABADerivatives(q, v, tau) ->
dqdd/dq, dqdd/dv, Minv = dqdd/dtau into tests/data/pinocchio/<name>_derivatives.json. The derivatives are taken in
the tangent space, which for a continuous joint (q as cos, sin in Pinocchio) is the derivative by its angle, as the
generated code's coordinate is. Run through scripts/pinocchio-derivatives.sh, which pins Pinocchio 4.1.0.
"""

import json
import pathlib
import sys

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROBOTS = {"panda": "robots/panda/panda.urdf", "ur5": "robots/ur5/ur5_robot.urdf", "kinova": "robots/kinova/kinova.urdf"}
FLOATING = ("solo12", "anymal")


def floats(array):
    """Nested lists of Python floats (rows first)."""
    return np.asarray(array, dtype=float).tolist()


def record(name):
    recorded = json.loads((ROOT / "tests/data/pinocchio" / f"{name}.json").read_text())
    model = pin.buildModelFromUrdf(str(ROOT / recorded["urdf"]))
    model.gravity.linear = np.array(recorded["gravity"], dtype=float)
    data = model.createData()
    states = []
    for state in recorded["states"]:
        q = np.array(state["q_pinocchio"], dtype=float)
        v, a, tau = (np.array(state[k], dtype=float) for k in ("v", "a", "tau"))
        dtau_dq, dtau_dv, dtau_da = (m.copy() for m in pin.computeRNEADerivatives(model, data, q, v, a))
        dtau_da = np.triu(dtau_da) + np.triu(dtau_da, 1).T
        ddq_dq, ddq_dv, minv = (m.copy() for m in pin.computeABADerivatives(model, data, q, v, tau))
        minv = np.triu(minv) + np.triu(minv, 1).T
        qdd = pin.aba(model, data, q, v, tau).copy()
        states.append({"q": state["q"], "v": state["v"], "a": state["a"], "tau": state["tau"], "qdd": floats(qdd),
                       "dtau_dq": floats(dtau_dq), "dtau_dv": floats(dtau_dv), "M": floats(dtau_da),
                       "dqdd_dq": floats(ddq_dq), "dqdd_dv": floats(ddq_dv), "Minv": floats(minv)})
    return {
        "robot": name,
        "urdf": recorded["urdf"],
        "generator": "scripts/pinocchio-derivatives.py",
        "pinocchio_version": pin.__version__,
        "numpy_version": np.__version__,
        "gravity": recorded["gravity"],
        "quantities": {
            "dtau_dq, dtau_dv, M": "computeRNEADerivatives(q, v, a), M's upper triangle mirrored",
            "dqdd_dq, dqdd_dv, Minv": "computeABADerivatives(q, v, tau), Minv's upper triangle mirrored",
            "qdd": "aba(q, v, tau)",
        },
        "states": states,
    }


def record_floating(name):
    recorded = json.loads((ROOT / "tests/data/pinocchio" / f"{name}.json").read_text())
    model = pin.buildModelFromUrdf(str(ROOT / recorded["urdf"]), pin.JointModelFreeFlyer())
    model.gravity.linear = np.array(recorded["gravity"], dtype=float)
    assert [model.names[i] for i in range(2, model.njoints)] == recorded["joints"]
    data = model.createData()
    states = []
    for state in recorded["states"]:
        q, v, a, tau = (np.array(state[k], dtype=float) for k in ("q", "v", "a", "tau"))
        dtau_dq, dtau_dv, dtau_da = (m.copy() for m in pin.computeRNEADerivatives(model, data, q, v, a))
        dtau_da = np.triu(dtau_da) + np.triu(dtau_da, 1).T
        rnea = pin.rnea(model, data, q, v, a).copy()
        ddq_dq, ddq_dv, minv = (m.copy() for m in pin.computeABADerivatives(model, data, q, v, tau))
        minv = np.triu(minv) + np.triu(minv, 1).T
        qdd = pin.aba(model, data, q, v, tau).copy()
        coriolis = pin.computeCoriolisMatrix(model, data, q, v).copy()
        states.append({"q": state["q"], "v": state["v"], "a": state["a"], "tau": state["tau"], "rnea": floats(rnea),
                       "qdd": floats(qdd), "dtau_dq": floats(dtau_dq), "dtau_dv": floats(dtau_dv),
                       "M": floats(dtau_da), "dqdd_dq": floats(ddq_dq), "dqdd_dv": floats(ddq_dv),
                       "Minv": floats(minv), "C": floats(coriolis)})
    return {
        "robot": name,
        "urdf": recorded["urdf"],
        "generator": "scripts/pinocchio-derivatives.py",
        "pinocchio_version": pin.__version__,
        "numpy_version": np.__version__,
        "root": recorded["root"],
        "gravity": recorded["gravity"],
        "joints": recorded["joints"],
        "quantities": {
            "dtau_dq, dtau_dv, M": "computeRNEADerivatives(q, v, a), M's upper triangle mirrored; dtau_dq along "
                                   "integrate(q, dq), NV x NV",
            "dqdd_dq, dqdd_dv, Minv": "computeABADerivatives(q, v, tau), Minv's upper triangle mirrored",
            "rnea": "rnea(q, v, a)",
            "qdd": "aba(q, v, tau)",
            "C": "computeCoriolisMatrix(q, v)",
        },
        "states": states,
    }


def main():
    out = ROOT / "tests/data/pinocchio"
    for name in sys.argv[1:] or [*ROBOTS, *FLOATING]:
        recorded = record_floating(name) if name in FLOATING else record(name)
        text = json.dumps(recorded, indent=1, allow_nan=False) + "\n"
        (out / f"{name}_derivatives.json").write_text(text)
        print(f"  wrote tests/data/pinocchio/{name}_derivatives.json ({len(text)} bytes)")


if __name__ == "__main__":
    main()
