//! The sections of `robot!`: the description file, gravity, or a tree written out as links and joints.

use std::fmt;

use crate::front::{ValueKind, Vocabulary};

/// A section of `robot!`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Section {
    /// `urdf: "path/to/robot.urdf"`, the description file.
    Urdf,
    /// `gravity: [0.0, 0.0, -9.81]`, the acceleration of gravity in the world frame.
    Gravity,
    /// `links: [Link { ... }, ...]`, the links of a tree written in the declaration.
    Links,
    /// `joints: [Joint { ... }, ...]`, the joints of a tree written in the declaration.
    Joints,
    /// `derivatives: true`, the opt-in to the dynamics' partial derivatives (`Linearize`).
    Derivatives,
    /// `damping: false`, the file's joint damping left out (as Pinocchio's algorithms leave it out).
    Damping,
    /// `base: floating`, a free-flying root (a legged robot, a drone), or `base: fixed`, the default.
    Base,
    /// `contacts: [left_foot, right_foot]`, the links whose origins touch the ground as point contacts.
    Contacts,
    /// `locked: [finger_joint1, finger_joint2]`, joints held at their zero position (fixed), such as a gripper's
    /// mimic fingers.
    Locked,
    /// `build_memory: 16`, the memory in GB a build may use: a robot whose estimated build needs more is refused
    /// (6 by default).
    BuildMemory,
}

impl Vocabulary for Section {
    const MACRO: &'static str = "robot!";
    const ALL: &'static [Section] = &[
        Section::Urdf,
        Section::Gravity,
        Section::Links,
        Section::Joints,
        Section::Derivatives,
        Section::Damping,
        Section::Base,
        Section::Contacts,
        Section::Locked,
        Section::BuildMemory,
    ];
    const BODY_EXAMPLE: &'static str = "urdf: \"robots/arm.urdf\"";
    const ITEM_EXAMPLE: &'static str = "`urdf: \"robots/arm.urdf\"`";

    fn keyword(self) -> &'static str {
        match self {
            Section::Urdf => "urdf",
            Section::Gravity => "gravity",
            Section::Links => "links",
            Section::Joints => "joints",
            Section::Derivatives => "derivatives",
            Section::Damping => "damping",
            Section::Base => "base",
            Section::Contacts => "contacts",
            Section::Locked => "locked",
            Section::BuildMemory => "build_memory",
        }
    }

    fn value_kind(self) -> ValueKind {
        match self {
            Section::Urdf
            | Section::Gravity
            | Section::Derivatives
            | Section::Damping
            | Section::Base
            | Section::BuildMemory => ValueKind::Expr,
            Section::Links | Section::Joints | Section::Contacts | Section::Locked => ValueKind::Exprs,
        }
    }

    fn is_required(self) -> bool {
        self == Section::Urdf
    }

    fn supplied_by(self) -> Option<Section> {
        (self == Section::Urdf).then_some(Section::Joints)
    }

    fn meaning(self) -> &'static str {
        match self {
            Section::Urdf => "the robot description file",
            Section::Gravity => "the acceleration of gravity",
            Section::Links => "the links",
            Section::Joints => "the joints",
            Section::Derivatives => "the partial derivatives of the dynamics",
            Section::Damping => "whether the joints' damping is kept",
            Section::Base => "whether the base floats",
            Section::Contacts => "the point contacts",
            Section::Locked => "the locked joints",
            Section::BuildMemory => "the memory a build may use",
        }
    }

    fn meaning_is_plural(self) -> bool {
        matches!(self, Section::Links | Section::Joints | Section::Contacts | Section::Locked)
    }

    fn example(self) -> &'static str {
        match self {
            Section::Urdf => "urdf: \"robots/arm.urdf\",",
            Section::Gravity => "gravity: [0.0, 0.0, -9.81],",
            Section::Links => "links: [Link { name: base }, Link { name: upper, mass: 1.0, center: [0.0, 0.0, 0.1] }],",
            Section::Derivatives => "derivatives: true,",
            Section::Damping => "damping: false,",
            Section::Base => "base: floating,",
            Section::Contacts => "contacts: [FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT],",
            Section::Locked => "locked: [panda_finger_joint1, panda_finger_joint2],",
            Section::BuildMemory => "build_memory: 16,",
            Section::Joints => {
                "joints: [Joint { name: shoulder, kind: revolute, parent: base, child: upper, axis: [0.0, 0.0, 1.0] }],"
            }
        }
    }
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}
