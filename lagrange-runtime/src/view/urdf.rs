//! What the viewer reads from a URDF file at run time: each link's parent and its visual boxes, cylinders and
//! spheres with their origins and colours. The dynamics come from `robot!`, which reads the same file at compile
//! time; this small reader only looks at the elements the dynamics ignore.

use super::ViewError;
use super::scene::{Geometry, Pose, Rgb};

/// One visual element of a link: its geometry, its placement in the link's frame and its colour, if the file gives
/// one inline (`<material><color rgba="…"/></material>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Visual {
    /// The box, cylinder or sphere.
    pub geometry: Geometry,
    /// The visual's origin in the link frame (`<origin xyz rpy>`).
    pub origin: Pose,
    /// The inline colour, if any.
    pub colour: Option<Rgb>,
}

/// A link of the file: its name, the link its joint hangs from, and its drawable visuals.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotLink {
    /// The link's name.
    pub name: String,
    /// The parent link's name; `None` for the root.
    pub parent: Option<String>,
    /// The boxes, cylinders and spheres (meshes are skipped; [`RobotModel::meshes_skipped`] counts them).
    pub visuals: Vec<Visual>,
}

/// The drawable structure of a robot: its links in the file's order, with parents and visuals.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotModel {
    /// The links, in the file's order (the order of `robot!`'s `FRAMES`).
    pub links: Vec<RobotLink>,
    /// How many `<mesh>` visuals were skipped: the viewer draws no meshes, only the link lines for them.
    pub meshes_skipped: usize,
}

/// One tag of the document: its name, attributes, whether it opens, closes or both, and its line.
struct Tag {
    name: String,
    attributes: Vec<(String, String)>,
    opens: bool,
    closes: bool,
    line: usize,
}

impl Tag {
    fn attribute(&self, key: &str) -> Option<&str> {
        self.attributes.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }
}

fn malformed(line: usize, message: impl Into<String>) -> ViewError {
    ViewError::Urdf { line, message: message.into() }
}

/// The tags of an XML document, skipping the declaration, comments and text.
fn tags(text: &str) -> Result<Vec<Tag>, ViewError> {
    let mut out = Vec::new();
    let mut rest = text;
    // The line of `rest`'s start, counted as the reader moves on (never from the start again).
    let mut line = 1;
    let advance = |rest: &mut &str, by: usize, line: &mut usize| {
        *line += rest[..by].matches('\n').count();
        *rest = &rest[by..];
    };
    while let Some(start) = rest.find('<') {
        advance(&mut rest, start, &mut line);
        let here = line;
        let skip = |rest: &str, close: &str| -> Result<usize, ViewError> {
            rest.find(close)
                .map(|i| i + close.len())
                .ok_or_else(|| malformed(here, format!("unterminated, no `{close}`")))
        };
        if rest.starts_with("<!--") {
            let end = skip(rest, "-->")?;
            advance(&mut rest, end, &mut line);
            continue;
        }
        if rest.starts_with("<?") || rest.starts_with("<!") {
            let end = skip(rest, ">")?;
            advance(&mut rest, end, &mut line);
            continue;
        }
        let end = skip(rest, ">")?;
        let tag = &rest[..end];
        advance(&mut rest, end, &mut line);
        let body = &tag[1..end - 1];
        let line = here;
        let (closes_only, body) = match body.strip_prefix('/') {
            Some(b) => (true, b),
            None => (false, body),
        };
        let (self_closing, body) = match body.strip_suffix('/') {
            Some(b) => (true, b),
            None => (false, body),
        };
        let name_end = body.find(|c: char| c.is_whitespace()).unwrap_or(body.len());
        let name = body[..name_end].to_owned();
        let mut attributes = Vec::new();
        let mut a = body[name_end..].trim_start();
        while !a.is_empty() {
            let eq = a.find('=').ok_or_else(|| malformed(line, format!("attribute without value in `<{name}>`")))?;
            let key = a[..eq].trim().to_owned();
            let value = a[eq + 1..].trim_start();
            let quote = value.chars().next().filter(|&c| c == '"' || c == '\'');
            let quote = quote.ok_or_else(|| malformed(line, format!("unquoted attribute `{key}` in `<{name}>`")))?;
            let close = value[1..].find(quote).ok_or_else(|| malformed(line, format!("unterminated `{key}`")))?;
            attributes.push((key, value[1..=close].to_owned()));
            a = value[close + 2..].trim_start();
        }
        out.push(Tag { name, attributes, opens: !closes_only, closes: closes_only || self_closing, line });
    }
    Ok(out)
}

fn numbers<const N: usize>(tag: &Tag, key: &str, default: [f64; N]) -> Result<[f64; N], ViewError> {
    let Some(text) = tag.attribute(key) else { return Ok(default) };
    let values: Vec<f64> = text
        .split_whitespace()
        .map(str::parse)
        .collect::<Result<_, _>>()
        .map_err(|_| malformed(tag.line, format!("`{key}=\"{text}\"` of `<{}>` is not {N} numbers", tag.name)))?;
    values
        .try_into()
        .map_err(|_| malformed(tag.line, format!("`{key}=\"{text}\"` of `<{}>` is not {N} numbers", tag.name)))
}

fn number(tag: &Tag, key: &str) -> Result<f64, ViewError> {
    let missing = || malformed(tag.line, format!("`<{}>` has no `{key}`", tag.name));
    let [v] = numbers(tag, key, [f64::NAN])?;
    if v.is_nan() { Err(missing()) } else { Ok(v) }
}

/// The rotation of URDF's roll-pitch-yaw angles: Rz(yaw) Ry(pitch) Rx(roll).
pub(crate) fn rpy(r: f64, p: f64, y: f64) -> [[f64; 3]; 3] {
    let (sr, cr) = r.sin_cos();
    let (sp, cp) = p.sin_cos();
    let (sy, cy) = y.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

impl RobotModel {
    /// Reads the links, their parents and their visuals from the text of a URDF file.
    ///
    /// # Errors
    /// [`ViewError::Urdf`] with the line for malformed XML, a visual geometry without its sizes, or a joint without
    /// its parent or child.
    pub fn parse(text: &str) -> Result<RobotModel, ViewError> {
        let mut links: Vec<RobotLink> = Vec::new();
        let mut meshes_skipped = 0;
        // Where the reader is: the enclosing elements' names, the link being read, the joint's parent and child.
        let mut stack: Vec<String> = Vec::new();
        let mut visual: Option<Visual> = None;
        let mut joint: (Option<String>, Option<String>, usize) = (None, None, 0);
        let mut joint_links: Vec<(String, String)> = Vec::new();
        for tag in tags(text)? {
            let inside = |name: &str| stack.last().is_some_and(|s| s == name);
            if tag.opens {
                match tag.name.as_str() {
                    "link" if inside("robot") => {
                        let name = tag.attribute("name").ok_or_else(|| malformed(tag.line, "a link without a name"))?;
                        links.push(RobotLink { name: name.to_owned(), parent: None, visuals: Vec::new() });
                    }
                    "visual" if inside("link") => {
                        visual = Some(Visual {
                            geometry: Geometry::Sphere { radius: 0.0 },
                            origin: Pose::IDENTITY,
                            colour: None,
                        });
                    }
                    "origin" if inside("visual") => {
                        let [x, y, z] = numbers(&tag, "xyz", [0.0; 3])?;
                        let [r, p, w] = numbers(&tag, "rpy", [0.0; 3])?;
                        if let Some(v) = visual.as_mut() {
                            v.origin = Pose { rotation: rpy(r, p, w), translation: [x, y, z] };
                        }
                    }
                    "box" | "cylinder" | "sphere" | "mesh" if inside("geometry") && visual.is_some() => {
                        let geometry = match tag.name.as_str() {
                            "box" => Some(Geometry::Cuboid { size: numbers(&tag, "size", [f64::NAN; 3])? }),
                            "cylinder" => Some(Geometry::Cylinder {
                                radius: number(&tag, "radius")?,
                                length: number(&tag, "length")?,
                            }),
                            "sphere" => Some(Geometry::Sphere { radius: number(&tag, "radius")? }),
                            _ => None,
                        };
                        match (geometry, visual.as_mut()) {
                            (Some(g), Some(v)) => v.geometry = g,
                            _ => meshes_skipped += 1,
                        }
                    }
                    "color" if inside("material") && stack.iter().any(|s| s == "visual") => {
                        let [r, g, b, _] = numbers(&tag, "rgba", [0.5, 0.5, 0.5, 1.0])?;
                        let byte = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
                        if let Some(v) = visual.as_mut() {
                            v.colour = Some(Rgb(byte(r), byte(g), byte(b)));
                        }
                    }
                    "joint" if inside("robot") => joint = (None, None, tag.line),
                    "parent" if inside("joint") => joint.0 = tag.attribute("link").map(str::to_owned),
                    "child" if inside("joint") => joint.1 = tag.attribute("link").map(str::to_owned),
                    _ => {}
                }
                if !tag.closes {
                    stack.push(tag.name.clone());
                }
            }
            if tag.closes {
                if tag.opens {
                    continue;
                }
                if stack.pop().as_deref() != Some(tag.name.as_str()) {
                    return Err(malformed(tag.line, format!("`</{}>` closes no open element", tag.name)));
                }
                match tag.name.as_str() {
                    "visual" => {
                        // A visual whose geometry was a mesh (or missing) keeps its placeholder radius 0: dropped.
                        if let Some(v) = visual.take().filter(|v| v.geometry != Geometry::Sphere { radius: 0.0 })
                            && let Some(link) = links.last_mut()
                        {
                            link.visuals.push(v);
                        }
                    }
                    "joint" => {
                        let (Some(parent), Some(child)) = (joint.0.take(), joint.1.take()) else {
                            return Err(malformed(joint.2, "a joint without its parent or child link"));
                        };
                        joint_links.push((parent, child));
                    }
                    _ => {}
                }
            }
        }
        if let Some(open) = stack.last() {
            return Err(malformed(1 + text.matches('\n').count(), format!("`<{open}>` is never closed")));
        }
        for (parent, child) in joint_links {
            if let Some(link) = links.iter_mut().find(|l| l.name == child) {
                link.parent = Some(parent);
            }
        }
        Ok(RobotModel { links, meshes_skipped })
    }

    /// The index of each link's parent among `frames` (a robot's `FRAMES`); `None` for the root or a parent not
    /// among them.
    #[must_use]
    pub fn parents(&self, frames: &[&str]) -> Vec<Option<usize>> {
        frames
            .iter()
            .map(|name| {
                let link = self.links.iter().find(|l| l.name == *name)?;
                let parent = link.parent.as_deref()?;
                frames.iter().position(|f| *f == parent)
            })
            .collect()
    }
}
