//! A robot's kinematic tree: links with inertials, joints between them, and the order of the moving joints.
//!
//! Invariants of a [`Tree`] built by [`Tree::new`]: link and joint names are unique; exactly one link (the root,
//! fixed to the world) is no joint's child; every other link has exactly one parent joint; there are no loops; the
//! joints are in depth-first order from the root, children in the order of the file, so a joint comes after every
//! joint between it and the root; the moving joints are numbered in that order, which is Pinocchio's for a chain.

use std::collections::HashMap;

/// An error in a robot description file or tree, at a line.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct UrdfError {
    /// The line in the file, from 1; 0 for the file as a whole.
    pub(crate) line: u32,
    /// What is wrong and how to fix it.
    pub(crate) message: String,
}

/// A placement `xyz` then roll-pitch-yaw `rpy` (R = Rz(yaw) Ry(pitch) Rx(roll)), as URDF writes origins.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Pose {
    /// The translation.
    pub(crate) xyz: [f64; 3],
    /// Roll, pitch, yaw.
    pub(crate) rpy: [f64; 3],
}

/// The mass properties of a link.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Inertial {
    /// The mass.
    pub(crate) mass: f64,
    /// The centre of mass and the axes of the inertia tensor in the link's frame.
    pub(crate) origin: Pose,
    /// `ixx, ixy, ixz, iyy, iyz, izz` about the centre of mass in the inertial axes.
    pub(crate) inertia: [f64; 6],
}

/// A link.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Link {
    /// Its name.
    pub(crate) name: String,
    /// Its line in the file.
    pub(crate) line: u32,
    /// Its mass properties; none for a massless frame.
    pub(crate) inertial: Option<Inertial>,
}

/// The kind of a joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JointKind {
    /// A rotation about the axis, within limits.
    Revolute,
    /// A rotation about the axis without limits.
    Continuous,
    /// A translation along the axis.
    Prismatic,
    /// No motion.
    Fixed,
    /// Free motion of the child in space: a position and a unit quaternion, moved by a twist in the child's frame
    /// (Pinocchio's free flyer). `base: floating` puts one between the world and the file's root link.
    Floating,
}

/// Joint limits as the file gives them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct Limits {
    /// The lower position limit.
    pub(crate) lower: Option<f64>,
    /// The upper position limit.
    pub(crate) upper: Option<f64>,
    /// The largest effort (torque or force).
    pub(crate) effort: Option<f64>,
    /// The largest speed.
    pub(crate) velocity: Option<f64>,
}

/// A joint.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct Joint {
    /// Its name.
    pub(crate) name: String,
    /// Its line in the file.
    pub(crate) line: u32,
    /// Its kind.
    pub(crate) kind: JointKind,
    /// The parent link's name.
    pub(crate) parent: String,
    /// The child link's name.
    pub(crate) child: String,
    /// The joint frame in the parent link's frame.
    pub(crate) origin: Pose,
    /// The unit axis in the joint frame.
    pub(crate) axis: [f64; 3],
    /// The limits.
    pub(crate) limits: Limits,
    /// Viscous damping, a torque (or force) −d q̇.
    pub(crate) damping: f64,
    /// Coulomb friction, which the smooth dynamics does not model.
    pub(crate) friction: f64,
}

impl Joint {
    /// Whether the joint has a coordinate.
    pub(crate) fn moves(&self) -> bool {
        self.kind != JointKind::Fixed
    }

    /// The number of its velocities: 6 for a floating joint, 1 for a scalar one, 0 for a fixed one.
    pub(crate) fn nv(&self) -> usize {
        match self.kind {
            JointKind::Fixed => 0,
            JointKind::Floating => 6,
            _ => 1,
        }
    }

    /// The number of its configuration coordinates: 7 for a floating joint, else as [`Joint::nv`].
    pub(crate) fn nq(&self) -> usize {
        if self.kind == JointKind::Floating { 7 } else { self.nv() }
    }
}

/// A checked kinematic tree.
#[derive(Clone, Debug)]
pub(crate) struct Tree {
    /// The links, in the order of the file.
    pub(crate) links: Vec<Link>,
    /// The joints, in depth-first order from the root.
    pub(crate) joints: Vec<Joint>,
    /// The root link's index.
    pub(crate) root: usize,
    /// For each link, the index of its parent joint (`None` for the root).
    pub(crate) parent_joint: Vec<Option<usize>>,
    /// For each joint that moves, the index of its first velocity in v (for a scalar joint, its coordinate's index
    /// among the velocities).
    pub(crate) coordinate: Vec<Option<usize>>,
    /// For each joint that moves, the index of its first configuration coordinate in q.
    pub(crate) configuration: Vec<Option<usize>>,
}

impl Tree {
    /// Checks the links and joints and orders the joints depth-first.
    ///
    /// # Errors
    /// Repeated names, unknown links, a link with two parents, several roots or none, and loops, at their lines.
    pub(crate) fn new(links: Vec<Link>, joints: Vec<Joint>) -> Result<Tree, UrdfError> {
        let index = by_name(&links);
        if index.len() != links.len() {
            let mut seen = HashMap::new();
            for l in &links {
                if seen.insert(l.name.as_str(), l.line).is_some() {
                    return Err(UrdfError { line: l.line, message: format!("link `{}` is declared twice", l.name) });
                }
            }
        }
        let mut joint_names = HashMap::new();
        let mut parent_joint = vec![None; links.len()];
        for (k, j) in joints.iter().enumerate() {
            if joint_names.insert(j.name.as_str(), k).is_some() {
                return Err(UrdfError { line: j.line, message: format!("joint `{}` is declared twice", j.name) });
            }
            for link in [&j.parent, &j.child] {
                if !index.contains_key(link.as_str()) {
                    return Err(UrdfError {
                        line: j.line,
                        message: format!("joint `{}` names the link `{link}`, which is not declared", j.name),
                    });
                }
            }
            let c = index[j.child.as_str()];
            if let Some(other) = parent_joint[c] {
                let other: &Joint = &joints[other];
                return Err(UrdfError {
                    line: j.line,
                    message: format!(
                        "link `{}` is the child of joints `{}` and `{}`: closed chains are not supported yet",
                        j.child, other.name, j.name
                    ),
                });
            }
            parent_joint[c] = Some(k);
        }
        let roots: Vec<usize> = (0..links.len()).filter(|&l| parent_joint[l].is_none()).collect();
        let root = match roots.as_slice() {
            [r] => *r,
            [] => {
                return Err(UrdfError {
                    line: 0,
                    message: "every link has a parent joint: the tree has a loop".into(),
                });
            }
            [a, b, ..] => {
                return Err(UrdfError {
                    line: links[*b].line,
                    message: format!(
                        "links `{}` and `{}` both have no parent joint: a robot has one root link fixed to the world",
                        links[*a].name, links[*b].name
                    ),
                });
            }
        };
        let joints = depth_first(&joints, &index, root);
        if joints.len() != parent_joint.iter().filter(|p| p.is_some()).count() {
            return Err(UrdfError { line: 0, message: "some joints are not reachable from the root link".into() });
        }
        let mut parent_joint = vec![None; links.len()];
        for (k, j) in joints.iter().enumerate() {
            parent_joint[index[j.child.as_str()]] = Some(k);
        }
        let number = |size: fn(&Joint) -> usize| -> Vec<Option<usize>> {
            let mut next = 0;
            joints
                .iter()
                .map(|j| {
                    j.moves().then(|| {
                        next += size(j);
                        next - size(j)
                    })
                })
                .collect()
        };
        let (coordinate, configuration) = (number(Joint::nv), number(Joint::nq));
        Ok(Tree { links, joints, root, parent_joint, coordinate, configuration })
    }

    /// The number of velocities (degrees of freedom), nv.
    pub(crate) fn dof(&self) -> usize {
        self.joints.iter().map(Joint::nv).sum()
    }

    /// The number of configuration coordinates, nq: the degrees of freedom, and one more per quaternion.
    pub(crate) fn nq(&self) -> usize {
        self.joints.iter().map(Joint::nq).sum()
    }

    /// Whether some joint's configuration and velocity differ in size.
    pub(crate) fn floats(&self) -> bool {
        self.joints.iter().any(|j| j.kind == JointKind::Floating)
    }

    /// The tree on a floating base: a massless `world` link, and a floating joint `root_joint` (Pinocchio's name
    /// for its free flyer) from it to the root link, first in every order.
    ///
    /// # Errors
    /// A file that already has a link named `world` or a joint named `root_joint`.
    pub(crate) fn with_floating_base(self) -> Result<Tree, UrdfError> {
        let Tree { mut links, joints, root, .. } = self;
        if let Some(l) = links.iter().find(|l| l.name == WORLD) {
            return Err(UrdfError {
                line: l.line,
                message: format!(
                    "the file has a link named `{WORLD}`: `base: floating` adds that link, the world the base \
                     floats in; rename the file's link, or leave out `base: floating` if it is meant as the world"
                ),
            });
        }
        if let Some(j) = joints.iter().find(|j| j.name == ROOT_JOINT) {
            return Err(UrdfError {
                line: j.line,
                message: format!("the file has a joint named `{ROOT_JOINT}`, the floating joint `base: floating` adds"),
            });
        }
        let base = links[root].name.clone();
        links.push(Link { name: WORLD.to_owned(), line: 0, inertial: None });
        let mut all = Vec::with_capacity(joints.len() + 1);
        all.push(Joint {
            name: ROOT_JOINT.to_owned(),
            line: 0,
            kind: JointKind::Floating,
            parent: WORLD.to_owned(),
            child: base,
            origin: Pose::default(),
            axis: [1.0, 0.0, 0.0],
            limits: Limits::default(),
            damping: 0.0,
            friction: 0.0,
        });
        all.extend(joints);
        Tree::new(links, all)
    }

    /// The index of a link by name.
    pub(crate) fn link(&self, name: &str) -> usize {
        self.links.iter().position(|l| l.name == name).unwrap_or(self.root)
    }

    /// The moving joints on the path from the root to a link, nearest the root first.
    pub(crate) fn path(&self, link: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut at = link;
        while let Some(j) = self.parent_joint[at] {
            if self.joints[j].moves() {
                path.push(j);
            }
            at = self.link(&self.joints[j].parent);
        }
        path.reverse();
        path
    }
}

/// The name of the world link `base: floating` adds.
pub(crate) const WORLD: &str = "world";

/// The name of the floating joint `base: floating` adds, Pinocchio's for its free flyer.
pub(crate) const ROOT_JOINT: &str = "root_joint";

/// The joints in depth-first order from `root`, each link's children in the order of the file.
fn depth_first(joints: &[Joint], index: &HashMap<&str, usize>, root: usize) -> Vec<Joint> {
    let mut out = Vec::with_capacity(joints.len());
    let mut stack: Vec<usize> = Vec::new();
    let children = |link: usize| -> Vec<usize> {
        (0..joints.len()).filter(|&k| index[joints[k].parent.as_str()] == link).collect()
    };
    stack.extend(children(root).into_iter().rev());
    while let Some(k) = stack.pop() {
        out.push(joints[k].clone());
        stack.extend(children(index[joints[k].child.as_str()]).into_iter().rev());
        if out.len() > joints.len() {
            break;
        }
    }
    out
}

/// The links of a tree by name, for its checks.
fn by_name(links: &[Link]) -> HashMap<&str, usize> {
    links.iter().enumerate().map(|(k, l)| (l.name.as_str(), k)).collect()
}
