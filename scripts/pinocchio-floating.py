"""Records Pinocchio 4.1's dynamics of the floating-base robots (issue 24) into tests/data/pinocchio/<name>.json.

The robots are the legged ones of robots/ (Solo-12, ANYmal B, the humanoid Unitree G1 with its hands, 43 joints) with Pinocchio's free-flyer root,
`buildModelFromUrdf(path, JointModelFreeFlyer())`. Conventions, which lagrange's `base: floating` shares:

- q = (x, y, z, qx, qy, qz, qw, joints...): the base's position in the world, then its orientation as a unit
  quaternion, scalar last; v = (vx, vy, vz, wx, wy, wz, joints...): the base's linear and angular velocity, both
  expressed in the base frame (Pinocchio's LOCAL convention for the free-flyer);
- the joints in Pinocchio's order (its `names`); lagrange's order is the file's, depth first, and the test maps the
  two by name (both are recorded);
- frame Jacobians and classical accelerations LOCAL_WORLD_ALIGNED: linear rows first, then angular;
- the centroidal momentum matrix Ag and momentum hg = Ag v of `ccrba`, about the centre of mass in world axes, linear
  rows first;
- V = -sum m g.c, Pinocchio's computePotentialEnergy, zero at the world origin.

For each robot, five states: q with a random unit quaternion and joint angles within the limits, v, a and tau from
a seeded standard normal. Run through scripts/pinocchio-floating.sh, which pins the versions.
"""

import json
import pathlib
import platform

import numpy as np
import pinocchio as pin

ROOT = pathlib.Path(__file__).resolve().parent.parent
ROBOTS = {"solo12": "robots/solo12/solo12.urdf", "anymal": "robots/anymal/anymal.urdf", "g1": "robots/g1/g1.urdf"}
# The point contacts of the contact dynamics: each robot's four feet.
FEET = {
    "solo12": ["FL_FOOT", "FR_FOOT", "HL_FOOT", "HR_FOOT"],
    "anymal": ["LF_FOOT", "RF_FOOT", "LH_FOOT", "RH_FOOT"],
    "g1": ["left_ankle_roll_link", "right_ankle_roll_link"],
}
SEED = 24
STATES = 5


def floats(array):
    """Nested lists of Python floats (rows first)."""
    return np.asarray(array, dtype=float).tolist()


def symmetric(m):
    """The upper triangle mirrored, as crba and the others fill only it."""
    return np.triu(m) + np.triu(m, 1).T


def record(name, path):
    model = pin.buildModelFromUrdf(str(ROOT / path), pin.JointModelFreeFlyer())
    data = model.createData()
    rng = np.random.default_rng([SEED, len(name)])
    bodies = [f for f in model.frames if f.type == pin.FrameType.BODY]
    states = []
    for _ in range(STATES):
        quat = rng.standard_normal(4)
        quat /= np.linalg.norm(quat)
        lower, upper = model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
        joints = rng.uniform(np.maximum(lower, -3.0), np.minimum(upper, 3.0))
        q = np.concatenate([rng.uniform(-1.0, 1.0, 3), quat, joints])
        v, a, tau = (rng.standard_normal(model.nv) for _ in range(3))
        v1 = rng.standard_normal(model.nv)
        mass = symmetric(pin.crba(model, data, q).copy())
        nle = pin.nonLinearEffects(model, data, q, v).copy()
        gravity = pin.computeGeneralizedGravity(model, data, q).copy()
        qdd = pin.aba(model, data, q, v, tau).copy()
        rnea = pin.rnea(model, data, q, v, a).copy()
        kinetic = pin.computeKineticEnergy(model, data, q, v)
        potential = pin.computePotentialEnergy(model, data, q)
        com = pin.centerOfMass(model, data, q).copy()
        jcom = pin.jacobianCenterOfMass(model, data, q).copy()
        ag = pin.ccrba(model, data, q, v).copy()
        hg = data.hg.vector.copy()
        # Frame quantities at (q, v) with zero acceleration: the placement, the Jacobian and J-dot v.
        pin.forwardKinematics(model, data, q, v, np.zeros(model.nv))
        pin.updateFramePlacements(model, data)
        pin.computeJointJacobians(model, data, q)
        frames = {}
        for frame in bodies:
            fid = model.getFrameId(frame.name)
            placement = data.oMf[fid]
            jacobian = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            bias = pin.getFrameClassicalAcceleration(model, data, fid, pin.LOCAL_WORLD_ALIGNED)
            frames[frame.name] = {"rotation": floats(placement.rotation), "translation": floats(placement.translation),
                                  "jacobian": floats(jacobian), "bias": floats(bias.vector)}
        # Contact dynamics with the four feet as point contacts: J stacks the feet's linear LOCAL_WORLD_ALIGNED
        # Jacobian rows, gamma their classical accelerations at a = 0; forwardDynamics solves
        # [M J^T; J 0] [a; -lambda] = [tau - b; -gamma], impulseDynamics [M J^T; J 0] [v+; -impulse] = [M v; 0].
        feet = [model.getFrameId(f) for f in FEET[name]]
        contact_j = np.vstack([frames[model.frames[f].name]["jacobian"][:3] for f in feet])
        gamma = np.concatenate([frames[model.frames[f].name]["bias"][:3] for f in feet])
        contact_qdd = pin.forwardDynamics(model, data, q, v, tau, contact_j, gamma, 0.0).copy()
        contact_lambda = data.lambda_c.copy()
        impulse_v = pin.impulseDynamics(model, data, q, v, contact_j, 0.0, 0.0).copy()
        impulse = data.impulse_c.copy()
        states.append({
            "q": floats(q), "v": floats(v), "a": floats(a), "tau": floats(tau), "v1": floats(v1),
            "M": floats(mass), "nle": floats(nle), "g": floats(gravity), "qdd": floats(qdd), "rnea": floats(rnea),
            "kinetic": float(kinetic), "potential": float(potential), "com": floats(com), "Jcom": floats(jcom),
            "Ag": floats(ag), "hg": floats(hg),
            "integrate": floats(pin.integrate(model, q, v1)),
            "difference": floats(pin.difference(model, q, pin.integrate(model, q, v1))),
            "frames": frames,
            "contact_qdd": floats(contact_qdd), "contact_lambda": floats(contact_lambda),
            "impulse_v": floats(impulse_v), "impulse": floats(impulse),
        })
    return {
        "robot": name,
        "urdf": path,
        "generator": "scripts/pinocchio-floating.py",
        "pinocchio_version": pin.__version__,
        "numpy_version": np.__version__,
        "python_version": platform.python_version(),
        "seed": [SEED, len(name)],
        "root": "JointModelFreeFlyer: q = (x, y, z, qx, qy, qz, qw, joints), v = (v_local, w_local, joints)",
        "nq": model.nq,
        "nv": model.nv,
        "gravity": floats(model.gravity.linear),
        "joints": [model.names[i] for i in range(2, model.njoints)],
        "quantities": {
            "M": "crba, upper triangle mirrored", "nle": "nonLinearEffects", "g": "computeGeneralizedGravity",
            "qdd": "aba(q, v, tau)", "rnea": "rnea(q, v, a)", "kinetic": "computeKineticEnergy",
            "potential": "computePotentialEnergy", "com": "centerOfMass", "Jcom": "jacobianCenterOfMass",
            "Ag, hg": "ccrba(q, v): about the centre of mass, world axes, linear rows first",
            "integrate": "integrate(q, v1)", "difference": "difference(q, integrate(q, v1)), equal to v1",
            "frames": "BODY frames: oMf rotation and translation, LOCAL_WORLD_ALIGNED Jacobian and classical "
                      "acceleration at a = 0 (linear first)",
            "contact_qdd, contact_lambda": "forwardDynamics(q, v, tau, J, gamma, 0) and lambda_c, the feet as point "
                                           "contacts (J: their linear LOCAL_WORLD_ALIGNED rows, gamma: their "
                                           "classical accelerations at a = 0)",
            "impulse_v, impulse": "impulseDynamics(q, v, J, 0, 0) and impulse_c: a plastic impact of the four feet",
        },
        "feet": FEET[name],
        "states": states,
    }


def main():
    out = ROOT / "tests/data/pinocchio"
    for name, path in ROBOTS.items():
        recorded = record(name, path)
        target = out / f"{name}.json"
        target.write_text(json.dumps(recorded, indent=1) + "\n")
        print(f"{target.relative_to(ROOT)}: nq {recorded['nq']}, nv {recorded['nv']}, joints {recorded['joints']}")


if __name__ == "__main__":
    main()
