#!/usr/bin/env python3
"""Records Pinocchio's dynamics of the committed robots into tests/data/pinocchio/<name>.json, the oracle of issue 14.

Run it through scripts/pinocchio-reference.sh, which makes the venv with the pinned `pin` and `example-robot-data`.
For each robot under robots/ it loads the URDF with `pinocchio.buildModelFromUrdf` (fixed base), draws STATES fixed
random states from a seeded generator, and records per state: the mass matrix M (CRBA, both triangles), the Coriolis
matrix C (computeCoriolisMatrix), the gravity torque g (computeGeneralizedGravity), inverse dynamics RNEA(q, v, a),
forward dynamics ABA(q, v, tau), the Christoffel Coriolis matrix and the derivatives of M it is built from (both from
Pinocchio's analytical RNEA derivatives), and every link frame's placement in the world and its 6 x nv Jacobian in
the LOCAL_WORLD_ALIGNED frame, linear rows first.

Floats are written with Python's `repr`, the shortest decimal that reads back as the same f64, so nothing is rounded.
Coordinates: one angle (or displacement) per degree of freedom, in the order of the JSON's `joints`. Pinocchio stores
a continuous joint as (cos θ, sin θ); `q_pinocchio` is Pinocchio's own configuration vector, `q` holds the angles.
"""

import json
import pathlib
import platform
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parents[1]
ROBOTS = ["panda", "ur5", "kinova"]
STATES = 10
SEED = 14
# Joint accelerations are drawn in [-A_MAX, A_MAX] rad/s²; the torques of the forward-dynamics input are the
# inverse dynamics of a second, independent acceleration in the same range, so that they are of a physical size.
A_MAX = 5.0


def urdf_joints(path):
    """The URDF's joints by name: type, limits and dynamics as the file states them (None where absent)."""
    joints = {}
    for joint in ET.parse(path).getroot().iter("joint"):
        if joint.get("type") is None:
            continue
        limit, dynamics = joint.find("limit"), joint.find("dynamics")

        def number(element, key):
            return None if element is None or element.get(key) is None else float(element.get(key))

        axis = joint.find("axis")
        joints[joint.get("name")] = {
            "type": joint.get("type"),
            "parent": joint.find("parent").get("link"),
            "child": joint.find("child").get("link"),
            # URDF's default axis is x.
            "axis": [float(x) for x in (axis.get("xyz") if axis is not None else "1 0 0").split()],
            "lower": number(limit, "lower"),
            "upper": number(limit, "upper"),
            "effort": number(limit, "effort"),
            "velocity": number(limit, "velocity"),
            "damping": number(dynamics, "damping"),
            "friction": number(dynamics, "friction"),
        }
    return joints


def continuous(model, joint):
    """Whether Pinocchio holds this joint as an unbounded revolute joint, (cos θ, sin θ) in q."""
    return model.joints[joint].nq == 2 and model.joints[joint].nv == 1


def to_pinocchio(model, theta):
    """Pinocchio's configuration vector for one coordinate per degree of freedom."""
    q = np.zeros(model.nq)
    for j in range(1, model.njoints):
        iq, iv = model.joints[j].idx_q, model.joints[j].idx_v
        if continuous(model, j):
            q[iq], q[iq + 1] = np.cos(theta[iv]), np.sin(theta[iv])
        else:
            q[iq] = theta[iv]
    return q


def draw_state(model, joints, rng):
    """A random (q, v, a, tau-acceleration): q within the joint limits, v within the velocity limits."""
    theta, v = np.zeros(model.nv), np.zeros(model.nv)
    for j in range(1, model.njoints):
        iv, spec = model.joints[j].idx_v, joints[model.names[j]]
        if spec["type"] == "continuous" or spec["lower"] is None:
            lo, hi = -np.pi, np.pi
        else:
            # Limits wider than a full turn (the UR5's ±2π) are cut to the turn around their middle.
            mid = 0.5 * (spec["lower"] + spec["upper"])
            lo, hi = max(spec["lower"], mid - np.pi), min(spec["upper"], mid + np.pi)
        theta[iv] = rng.uniform(lo, hi)
        speed = spec["velocity"] if spec["velocity"] else 1.0
        v[iv] = rng.uniform(-speed, speed)
    a = rng.uniform(-A_MAX, A_MAX, model.nv)
    a_tau = rng.uniform(-A_MAX, A_MAX, model.nv)
    return theta, v, a, a_tau


def mass_matrix(model, data, q):
    """M(q) from CRBA, which fills the upper triangle only, with the lower one mirrored."""
    m = pin.crba(model, data, q).copy()
    return np.triu(m) + np.triu(m, 1).T


def mass_matrix_derivatives(model, data, q):
    """dM[k][i][j] = ∂M_ij/∂q_k from Pinocchio's analytical RNEA derivatives.

    With v = 0, RNEA(q, 0, e_j) = M(q) e_j + g(q), so ∂RNEA/∂q at a = e_j less ∂RNEA/∂q at a = 0 is ∂(M e_j)/∂q.
    """
    zero = np.zeros(model.nv)
    pin.computeRNEADerivatives(model, data, q, zero, zero)
    dg = data.dtau_dq.copy()
    dm = np.zeros((model.nv, model.nv, model.nv))
    for j in range(model.nv):
        e = np.zeros(model.nv)
        e[j] = 1.0
        pin.computeRNEADerivatives(model, data, q, zero, e)
        # dtau_dq[i, k] = ∂(M e_j)_i/∂q_k.
        dm[:, :, j] = (data.dtau_dq - dg).T
    return dm


def christoffel(dm, v):
    """C_ij = Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) v_k, the Christoffel Coriolis matrix."""
    n = len(v)
    c = np.zeros((n, n))
    for i in range(n):
        for j in range(n):
            c[i, j] = sum(0.5 * (dm[k, i, j] + dm[j, i, k] - dm[i, j, k]) * v[k] for k in range(n))
    return c


def finite_difference_check(model, data, theta, dm):
    """The largest error of dM against central differences of CRBA, relative to max |dM|; an independent check."""
    h = 1e-6
    worst = 0.0
    for k in range(model.nv):
        step = np.zeros(model.nv)
        step[k] = h
        plus = mass_matrix(model, data, to_pinocchio(model, theta + step))
        minus = mass_matrix(model, data, to_pinocchio(model, theta - step))
        worst = max(worst, np.abs((plus - minus) / (2 * h) - dm[k]).max())
    return worst / max(np.abs(dm).max(), 1e-300)


def floats(array):
    """Nested lists of Python floats (rows first), which json writes with the shortest exact repr."""
    return np.asarray(array, dtype=float).tolist()


def record(name):
    """The reference data of one robot as a JSON-ready dict, with a summary of its self-checks printed."""
    urdf = ROOT / "robots" / name / f"{name}.urdf"
    model = pin.buildModelFromUrdf(str(urdf))
    data = model.createData()
    spec = urdf_joints(urdf)
    rng = np.random.default_rng([SEED, ROBOTS.index(name)])

    joints = []
    for j in range(1, model.njoints):
        joint = dict(name=model.names[j], pinocchio_type=model.joints[j].shortname(), index=model.joints[j].idx_v)
        joint.update(spec[model.names[j]])
        joints.append(joint)
    bodies = [f for f in model.frames if f.type == pin.FrameType.BODY]

    states, worst = [], {"fd": 0.0, "cv": 0.0, "c_vs_christoffel": 0.0}
    for _ in range(STATES):
        theta, v, a, a_tau = draw_state(model, spec, rng)
        q = to_pinocchio(model, theta)
        tau = pin.rnea(model, data, q, v, a_tau).copy()
        m = mass_matrix(model, data, q)
        c = pin.computeCoriolisMatrix(model, data, q, v).copy()
        g = pin.computeGeneralizedGravity(model, data, q).copy()
        rnea = pin.rnea(model, data, q, v, a).copy()
        aba = pin.aba(model, data, q, v, tau).copy()
        dm = mass_matrix_derivatives(model, data, q)
        cc = christoffel(dm, v)
        nle = pin.nonLinearEffects(model, data, q, v) - g
        worst["fd"] = max(worst["fd"], finite_difference_check(model, data, theta, dm))
        scale = max(np.abs(nle).max(), 1e-300)
        worst["cv"] = max(worst["cv"], np.abs(c @ v - nle).max() / scale, np.abs(cc @ v - nle).max() / scale)
        worst["c_vs_christoffel"] = max(worst["c_vs_christoffel"], np.abs(c - cc).max() / max(np.abs(c).max(), 1e-300))

        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q)
        frames = []
        for frame in bodies:
            fid = model.getFrameId(frame.name, pin.FrameType.BODY)
            placement = data.oMf[fid]
            jacobian = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            frames.append({"name": frame.name, "rotation": floats(placement.rotation),
                           "translation": floats(placement.translation), "jacobian": floats(jacobian)})
        states.append({"q": floats(theta), "q_pinocchio": floats(q), "v": floats(v), "a": floats(a),
                       "tau": floats(tau), "M": floats(m), "C": floats(c), "C_christoffel": floats(cc),
                       "dM_dq": floats(dm), "g": floats(g), "rnea": floats(rnea), "aba": floats(aba),
                       "frames": frames})

    print(f"{name}: nq {model.nq}, nv {model.nv}, {len(bodies)} link frames; dM against central differences "
          f"{worst['fd']:.1e} rel; C q̇ and C_christoffel q̇ against nonLinearEffects − g {worst['cv']:.1e} rel; "
          f"Pinocchio's C against the Christoffel C {worst['c_vs_christoffel']:.1e} rel")
    if worst["fd"] > 1e-6 or worst["cv"] > 1e-12:
        sys.exit(f"{name}: a self-check failed")
    return {
        "robot": name,
        "urdf": f"robots/{name}/{name}.urdf",
        "generator": "scripts/pinocchio-reference.py",
        "pinocchio_version": pin.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "seed": [SEED, ROBOTS.index(name)],
        "nq_pinocchio": model.nq,
        "nv": model.nv,
        "gravity": floats(model.gravity.linear),
        "layout": "matrices are lists of rows; dM_dq[k][i][j] = ∂M_ij/∂q_k; q holds one angle or displacement per "
                  "degree of freedom in joint order, q_pinocchio is Pinocchio's configuration vector ((cos θ, sin θ) "
                  "for a continuous joint)",
        "states_drawn": "q uniform within the joint limits (limits wider than a turn cut to the turn around their "
                        "middle, continuous joints in [-π, π]), v uniform within ± the velocity limit, a uniform in "
                        f"[-{A_MAX}, {A_MAX}], tau = RNEA(q, v, a') for another such a'",
        "quantities": {
            "M": "crba, upper triangle mirrored",
            "C": "computeCoriolisMatrix",
            "C_christoffel": "Σ_k ½ (∂M_ij/∂q_k + ∂M_ik/∂q_j − ∂M_jk/∂q_i) v_k from dM_dq",
            "dM_dq": "computeRNEADerivatives at v = 0: ∂τ/∂q at a = e_j less ∂τ/∂q at a = 0",
            "g": "computeGeneralizedGravity",
            "rnea": "rnea(q, v, a)",
            "aba": "aba(q, v, tau)",
            "damping": "not in any quantity: Pinocchio's algorithms leave joint damping out; joints[].damping is "
                       "the file's value",
        },
        "frames": {
            "which": "every BODY frame (one per URDF link), in Pinocchio's frame order",
            "rotation": "world_R_link, rows first",
            "translation": "the link origin in the world",
            "jacobian": "getFrameJacobian LOCAL_WORLD_ALIGNED: rows 0-2 the linear velocity of the link origin, "
                        "rows 3-5 the angular velocity, both in world axes; 6 rows of nv",
        },
        "joints": joints,
        "states": states,
    }


def dump(value, indent=0):
    """JSON with objects broken over lines and arrays of numbers on one line, floats as `repr`."""
    pad = " " * indent
    if isinstance(value, dict):
        items = [f'{pad}  {json.dumps(key)}: {dump(item, indent + 2).lstrip()}' for key, item in value.items()]
        return pad + "{\n" + ",\n".join(items) + "\n" + pad + "}"
    if isinstance(value, list) and value and isinstance(value[0], dict):
        return pad + "[\n" + ",\n".join(dump(item, indent + 2) for item in value) + "\n" + pad + "]"
    return pad + json.dumps(value, ensure_ascii=False, allow_nan=False)


def main():
    out = ROOT / "tests" / "data" / "pinocchio"
    out.mkdir(parents=True, exist_ok=True)
    for name in sys.argv[1:] or ROBOTS:
        recorded = record(name)
        text = dump(recorded) + "\n"
        # The file must read back to the very same floats, compared exactly.
        if json.loads(text) != recorded:
            sys.exit(f"{name}: the JSON does not read back to the recorded values")
        (out / f"{name}.json").write_text(text)
        print(f"  wrote tests/data/pinocchio/{name}.json ({len(text)} bytes)")


if __name__ == "__main__":
    main()
