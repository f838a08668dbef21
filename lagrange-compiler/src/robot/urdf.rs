//! Reading a URDF robot description into a [`Tree`]: links with their inertials, joints with their origins, axes,
//! limits and damping.
//!
//! Invariants: every element the tree holds was read from the file with its line number; anything the file holds
//! that the dynamics does not support yet (planar joints, mimic joints, a link with two parents, a
//! loop, more than one root) is a [`UrdfError`] naming the element and its line, never a silent omission; numbers
//! are read as f64 exactly as written.

use super::tree::{Inertial, Joint, JointKind, Limits, Link, Pose, Tree, UrdfError};

fn error(doc: &roxmltree::Document<'_>, node: roxmltree::Node<'_, '_>, message: impl Into<String>) -> UrdfError {
    UrdfError { line: doc.text_pos_at(node.range().start).row, message: message.into() }
}

/// Reads a URDF document; every independent error is returned. A mimic joint is an error unless it is among
/// `locked` (the declaration's `locked` section, which holds it fixed).
///
/// # Errors
/// The XML's own error, or every unsupported or malformed element with its line.
pub(crate) fn read(text: &str, locked: &[&str]) -> Result<Tree, Vec<UrdfError>> {
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| vec![UrdfError { line: e.pos().row, message: format!("the file is not valid XML: {e}") }])?;
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(vec![error(
            &doc,
            root,
            format!("the root element is `<{}>`, not `<robot>`", root.tag_name().name()),
        )]);
    }
    let mut errors = Vec::new();
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in root.children().filter(roxmltree::Node::is_element) {
        match node.tag_name().name() {
            "link" => match link(&doc, node) {
                Ok(l) => links.push(l),
                Err(e) => errors.push(e),
            },
            "joint" => match joint(&doc, node, locked) {
                Ok(j) => joints.push(j),
                Err(e) => errors.push(e),
            },
            // Controller, simulator and colour settings, which the dynamics does not read.
            "transmission" | "gazebo" | "material" | "ros2_control" => {}
            other => errors.push(error(
                &doc,
                node,
                format!(
                    "`<{other}>` is not supported in a robot description yet (lagrange reads `<link>` and `<joint>`, \
                     and ignores `<transmission>`, `<gazebo>`, `<material>` and `<ros2_control>`)"
                ),
            )),
        }
    }
    if !errors.is_empty() {
        return Err(errors);
    }
    Tree::new(links, joints).map_err(|e| vec![e])
}

fn name(doc: &roxmltree::Document<'_>, node: roxmltree::Node<'_, '_>) -> Result<String, UrdfError> {
    node.attribute("name")
        .map(str::to_owned)
        .ok_or_else(|| error(doc, node, format!("this `<{}>` has no `name`", node.tag_name().name())))
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, tag: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|c| c.is_element() && c.tag_name().name() == tag)
}

/// Parses `count` numbers separated by whitespace.
fn numbers<const K: usize>(
    doc: &roxmltree::Document<'_>,
    node: roxmltree::Node<'_, '_>,
    attribute: &str,
    default: [f64; K],
) -> Result<[f64; K], UrdfError> {
    let Some(text) = node.attribute(attribute) else { return Ok(default) };
    let values: Vec<f64> = text
        .split_whitespace()
        .map(str::parse::<f64>)
        .collect::<Result<_, _>>()
        .map_err(|_| error(doc, node, format!("`{attribute}=\"{text}\"` is not {K} numbers")))?;
    let values: [f64; K] =
        values.try_into().map_err(|_| error(doc, node, format!("`{attribute}=\"{text}\"` is not {K} numbers")))?;
    if values.iter().any(|v| !v.is_finite()) {
        return Err(error(doc, node, format!("`{attribute}=\"{text}\"` is not finite")));
    }
    Ok(values)
}

fn scalar(
    doc: &roxmltree::Document<'_>,
    node: roxmltree::Node<'_, '_>,
    attribute: &str,
) -> Result<Option<f64>, UrdfError> {
    let Some(text) = node.attribute(attribute) else { return Ok(None) };
    match text.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(Some(v)),
        _ => Err(error(doc, node, format!("`{attribute}=\"{text}\"` is not a finite number"))),
    }
}

fn pose(doc: &roxmltree::Document<'_>, node: Option<roxmltree::Node<'_, '_>>) -> Result<Pose, UrdfError> {
    match node {
        None => Ok(Pose::default()),
        Some(origin) => {
            Ok(Pose { xyz: numbers(doc, origin, "xyz", [0.0; 3])?, rpy: numbers(doc, origin, "rpy", [0.0; 3])? })
        }
    }
}

fn link(doc: &roxmltree::Document<'_>, node: roxmltree::Node<'_, '_>) -> Result<Link, UrdfError> {
    let name = name(doc, node)?;
    let line = doc.text_pos_at(node.range().start).row;
    let Some(inertial) = child(node, "inertial") else {
        return Ok(Link { name, line, inertial: None });
    };
    let mass = child(inertial, "mass")
        .ok_or_else(|| error(doc, inertial, format!("the inertial of link `{name}` has no `<mass>`")))?;
    let mass = scalar(doc, mass, "value")?
        .ok_or_else(|| error(doc, mass, format!("the `<mass>` of link `{name}` has no `value`")))?;
    if mass < 0.0 {
        return Err(error(doc, inertial, format!("link `{name}` has a negative mass {mass}")));
    }
    let tensor = child(inertial, "inertia")
        .ok_or_else(|| error(doc, inertial, format!("the inertial of link `{name}` has no `<inertia>`")))?;
    let mut entries = [0.0; 6];
    for (k, key) in ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"].iter().enumerate() {
        entries[k] = scalar(doc, tensor, key)?.unwrap_or(0.0);
    }
    let origin = pose(doc, child(inertial, "origin"))?;
    Ok(Link { name, line, inertial: Some(Inertial { mass, origin, inertia: entries }) })
}

fn joint(doc: &roxmltree::Document<'_>, node: roxmltree::Node<'_, '_>, locked: &[&str]) -> Result<Joint, UrdfError> {
    let name = name(doc, node)?;
    let line = doc.text_pos_at(node.range().start).row;
    let kind = match node.attribute("type") {
        Some("revolute") => JointKind::Revolute,
        Some("continuous") => JointKind::Continuous,
        Some("prismatic") => JointKind::Prismatic,
        Some("fixed") => JointKind::Fixed,
        Some("floating") => JointKind::Floating,
        Some("planar") => {
            return Err(error(
                doc,
                node,
                format!(
                    "joint `{name}` is `planar`: planar joints are not supported yet; write the joint as two \
                     prismatic joints and a revolute one through massless links, or use `planar_chain!`"
                ),
            ));
        }
        Some(other) => return Err(error(doc, node, format!("joint `{name}` has the unknown type `{other}`"))),
        None => return Err(error(doc, node, format!("joint `{name}` has no `type`"))),
    };
    if let Some(mimic) = child(node, "mimic").filter(|_| !locked.contains(&name.as_str())) {
        let of = mimic.attribute("joint").unwrap_or("another joint");
        return Err(error(
            doc,
            mimic,
            format!(
                "joint `{name}` mimics another joint (`{of}`): mimic joints are not supported yet; hold both at zero \
                 with `locked: [{name}, {of}]`"
            ),
        ));
    }
    let link_of = |tag: &str| -> Result<String, UrdfError> {
        child(node, tag)
            .and_then(|c| c.attribute("link"))
            .map(str::to_owned)
            .ok_or_else(|| error(doc, node, format!("joint `{name}` has no `<{tag} link=\"...\"/>`")))
    };
    let (parent, child_link) = (link_of("parent")?, link_of("child")?);
    let origin = pose(doc, child(node, "origin"))?;
    let axis = match child(node, "axis") {
        Some(a) => numbers(doc, a, "xyz", [1.0, 0.0, 0.0])?,
        None => [1.0, 0.0, 0.0],
    };
    let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    if kind != JointKind::Fixed && norm < 1e-12 {
        return Err(error(doc, node, format!("joint `{name}` has a zero axis")));
    }
    let axis = axis.map(|a| a / norm.max(f64::MIN_POSITIVE));
    let mut limits = Limits::default();
    if let Some(limit) = child(node, "limit") {
        limits.lower = scalar(doc, limit, "lower")?;
        limits.upper = scalar(doc, limit, "upper")?;
        limits.effort = scalar(doc, limit, "effort")?;
        limits.velocity = scalar(doc, limit, "velocity")?;
    }
    let (mut damping, mut friction) = (0.0, 0.0);
    if let Some(dynamics) = child(node, "dynamics") {
        damping = scalar(doc, dynamics, "damping")?.unwrap_or(0.0);
        friction = scalar(doc, dynamics, "friction")?.unwrap_or(0.0);
        if damping < 0.0 {
            return Err(error(doc, dynamics, format!("joint `{name}` has a negative damping {damping}")));
        }
    }
    Ok(Joint { name, line, kind, parent, child: child_link, origin, axis, limits, damping, friction })
}
