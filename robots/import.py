#!/usr/bin/env python3
"""Copies the robots' URDF files out of the `example-robot-data` wheel into robots/, without their meshes.

Run it with the Python of the venv that `scripts/pinocchio-reference.sh` makes (it needs `example-robot-data` and,
for the checks, `pin`):

    /work/venv-robots/bin/python robots/import.py

Each file is the package's text with whole elements cut out (`<visual>`, `<collision>`, `<material>`,
`<transmission>`, `<gazebo>`, see STRIP below); every other byte, and so every number, is the package's. Pinocchio
then loads the original and the stripped file and the script checks that the two models are identical (joint
placements, axes, limits, damping, every inertia), so the stripping provably changed nothing the dynamics sees.

The Panda gets two files: `panda_with_fingers.urdf`, the package's arm with its two prismatic finger joints (one a
`<mimic>` of the other), and `panda.urdf`, the 7-joint arm with the two finger joints turned into fixed joints (the
fingers locked closed, at q = 0). The second is checked against Pinocchio's `buildReducedModel` of the first with
the fingers locked at 0.
"""

import pathlib
import re
import shutil
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin

HERE = pathlib.Path(__file__).resolve().parent
# Pinocchio lives in cmeel.prefix/lib/pythonX.Y/site-packages/pinocchio inside the venv's site-packages.
PREFIX = pathlib.Path(pin.__file__).resolve().parents[4]
SITE = PREFIX.parent
ROBOTS = PREFIX / "share" / "example-robot-data" / "robots"
PACKAGE_LICENSE = next(SITE.glob("example_robot_data-*.dist-info")) / "licenses" / "LICENSE"

# (name, package directory, URDF inside it)
SOURCES = [
    ("panda", "panda_description", "urdf/panda.urdf"),
    ("ur5", "ur_description", "urdf/ur5_robot.urdf"),
    ("kinova", "kinova_description", "robots/kinova.urdf"),
    # The legged robots of the floating-base issue: their bases float (`base: floating` in `robot!`, Pinocchio's
    # JointModelFreeFlyer), which the URDF itself does not say.
    ("solo12", "solo_description", "robots/solo12.urdf"),
    ("anymal", "anymal_b_simple_description", "robots/anymal.urdf"),
    # The humanoid of the floating-base issue, 43 joints with its hands. TALOS is not shipped: its URDF's header
    # puts it under CC BY-NC-ND 3.0, whose "no derivatives" forbids the stripped copy made here.
    ("g1", "g1_description", "urdf/g1_29dof_with_hand_rev_1_0.urdf"),
]

# Elements cut out whole, with everything inside them. None holds kinematics or inertia: `visual` and `collision`
# are geometry for drawing and contact (their meshes are not committed), `material` colours the visuals,
# `transmission` and `gazebo` configure ROS controllers and the Gazebo simulator.
STRIP = ["visual", "collision", "material", "transmission", "gazebo"]


def strip(text):
    """The URDF text with the STRIP elements and the blank lines they leave removed."""
    # Comments on the lines just before a cut element describe it (`<!-- screw mount -->` over a collision box)
    # and go with it; every other comment stays.
    comments = r"(?:[ \t]*<!--(?:(?!-->).)*-->[ \t]*\n)*"
    for tag in STRIP:
        # Self-closing first (`<material name="x"/>`), then the element with its content, non-greedy; none of
        # these elements nests inside itself in the files we import.
        text = re.sub(comments + r"[ \t]*<%s\b[^>]*/>[ \t]*\n" % tag, "", text, flags=re.S)
        text = re.sub(comments + r"[ \t]*<%s\b[^>]*>.*?</%s>[ \t]*\n" % (tag, tag), "", text, flags=re.S)
    return re.sub(r"\n[ \t]*\n", "\n", text)


def same_xml(original, stripped):
    """Whether the stripped text is the original's element tree less the STRIP elements, attribute for attribute.

    This check reads the XML itself, so it also covers what Pinocchio ignores (limits of fixed joints,
    `safety_controller`, the Panda's extra `dynamics` attributes).
    """
    def prune(element):
        for child in list(element):
            if child.tag in STRIP:
                element.remove(child)
            else:
                prune(child)
        return element

    def canonical(element):
        return (element.tag, sorted(element.attrib.items()), (element.text or "").strip(),
                [canonical(child) for child in element])

    return canonical(prune(ET.fromstring(original))) == canonical(ET.fromstring(stripped))


def lock_fingers(text):
    """The Panda without its finger joints' freedom: both prismatic finger joints become fixed joints."""
    def fix(match):
        joint = match.group(0)
        joint = joint.replace('type="prismatic"', 'type="fixed"')
        # A fixed joint has no axis, limit, mimic or dynamics: drop them so no reader can take them for data.
        for tag in ("axis", "limit", "mimic", "dynamics"):
            joint = re.sub(r"[ \t]*<%s\b[^>]*/>[ \t]*\n" % tag, "", joint)
        return joint

    locked, count = re.subn(r'<joint name="panda_finger_joint[12]" type="prismatic">.*?</joint>', fix, text,
                            flags=re.S)
    assert count == 2, count
    return locked


def same_model(a, b):
    """Whether two Pinocchio models hold the same joints, placements, limits and inertias, bit for bit."""
    if [a.names[i] for i in range(a.njoints)] != [b.names[i] for i in range(b.njoints)]:
        return False
    for i in range(a.njoints):
        if a.joints[i].shortname() != b.joints[i].shortname():
            return False
        if not np.array_equal(a.jointPlacements[i].homogeneous, b.jointPlacements[i].homogeneous):
            return False
        ia, ib = a.inertias[i], b.inertias[i]
        if not (ia.mass == ib.mass and np.array_equal(ia.lever, ib.lever) and np.array_equal(ia.inertia, ib.inertia)):
            return False
    for field in ("lowerPositionLimit", "upperPositionLimit", "velocityLimit", "effortLimit", "damping",
                  "friction"):
        if not np.array_equal(getattr(a, field), getattr(b, field)):
            return False
    frames_a = [(f.name, f.parentJoint, f.placement.homogeneous.tobytes(), f.inertia.mass) for f in a.frames]
    frames_b = [(f.name, f.parentJoint, f.placement.homogeneous.tobytes(), f.inertia.mass) for f in b.frames]
    return frames_a == frames_b


def close_model(a, b, tol):
    """Whether two models agree in the mass matrix and the gravity torque at a few states, to `tol` relative."""
    rng = np.random.default_rng(1)
    da, db = a.createData(), b.createData()
    for _ in range(5):
        # The Panda's joints are all revolute, so q is a vector of angles drawn within the limits.
        q = rng.uniform(a.lowerPositionLimit, a.upperPositionLimit)
        ma, mb = pin.crba(a, da, q), pin.crba(b, db, q)
        ga, gb = pin.computeGeneralizedGravity(a, da, q), pin.computeGeneralizedGravity(b, db, q)
        if np.abs(np.triu(ma) - np.triu(mb)).max() > tol * np.abs(ma).max():
            return False
        if np.abs(ga - gb).max() > tol * np.abs(ga).max():
            return False
    return True


def main():
    for name, directory, urdf in SOURCES:
        source = ROBOTS / directory / urdf
        target_dir = HERE / name
        target_dir.mkdir(exist_ok=True)
        stripped = strip(source.read_text())
        files = {}
        if name == "panda":
            files["panda_with_fingers.urdf"] = stripped
            files["panda.urdf"] = lock_fingers(stripped)
        else:
            files[name + ".urdf"] = stripped
        for file, text in files.items():
            (target_dir / file).write_text(text)
        # The package's own licence for the robot where it ships one, else the package's licence.
        licence = ROBOTS / directory / "LICENSE"
        shutil.copyfile(licence if licence.exists() else PACKAGE_LICENSE, target_dir / "LICENSE")
        shutil.copyfile(ROBOTS / directory / "README.md", target_dir / "UPSTREAM.md")

        if not same_xml(source.read_text(), stripped):
            sys.exit(f"{name}: the stripped file is not the package's XML less the cut elements")
        original = pin.buildModelFromUrdf(str(source))
        first = pin.buildModelFromUrdf(str(target_dir / next(iter(files))))
        if not same_model(original, first):
            sys.exit(f"{name}: the stripped file differs from the package's in Pinocchio's model")
        if name == "panda":
            locked = pin.buildModelFromUrdf(str(target_dir / "panda.urdf"))
            fingers = [original.getJointId(j) for j in ("panda_finger_joint1", "panda_finger_joint2")]
            reduced = pin.buildReducedModel(original, fingers, pin.neutral(original))
            if locked.nq != 7 or not close_model(locked, reduced, 1e-14):
                sys.exit("panda: the locked-finger file differs from Pinocchio's reduced model")
        for file in files:
            size = (target_dir / file).stat().st_size
            print(f"{name}/{file}: {size} bytes (package: {source.stat().st_size}), identical model")


if __name__ == "__main__":
    main()
