//! The meaning of `robot!`'s sections: the description file read into a checked [`Tree`], or the tree written out,
//! and the gravity vector.
//!
//! Invariants: [`check`] returns a tree whenever one was read and has a moving joint (with errors beside it when a
//! section was wrong, so that the stub has the robot's sizes);
//! every problem it finds is an error at the token it concerns (a file's errors at its path, with their lines).

use proc_macro2::Span;
use syn::{Expr, ExprLit, Lit};

use super::sections::Section;
use super::tree::{self, Tree};
use super::{diagnostics, size};
use super::{rust_tree, urdf};
use crate::ctxt::Ctxt;
use crate::front::Options;
use crate::front::ast::{Declaration, Item, Let, SectionItem, SectionValue};
use crate::front::namespace::{Checker, Namespace, check_items};

/// The robot a declaration describes, checked.
pub(crate) struct Checked {
    /// The kinematic tree.
    pub(crate) tree: Tree,
    /// Where it came from as the user wrote it: the file's path, or "the declaration".
    pub(crate) written: String,
    /// The file's absolute path, for `include_bytes!`; `None` for a tree written in the declaration.
    pub(crate) path: Option<String>,
    /// The acceleration of gravity in the world frame.
    pub(crate) gravity: [f64; 3],
    /// Whether the declaration asks for the partial derivatives of the dynamics.
    pub(crate) derivatives: bool,
    /// The links whose origins are point contacts, in the declaration's order.
    pub(crate) contacts: Vec<String>,
}

impl Checked {
    /// Whether the robot's configuration and velocity differ in size (a floating base), so that it implements
    /// `Multibody<NQ, NV>` rather than `Lagrangian<N>`.
    pub(crate) fn floats(&self) -> bool {
        self.tree.floats()
    }
}

/// `true` or `false`, or the error that says what the section means.
fn flag(expr: &Expr, cx: &Ctxt, what: &str) -> Option<bool> {
    match expr {
        Expr::Lit(ExprLit { lit: Lit::Bool(b), .. }) => Some(b.value),
        other => {
            cx.error_spanned_by(other, what);
            None
        }
    }
}

/// The meaning of the sections: the file's path or the tree written out, and the gravity vector.
#[derive(Default)]
struct Model {
    path: Option<(String, Span)>,
    gravity: Option<[f64; 3]>,
    derivatives: bool,
    undamped: bool,
    floating: Option<Span>,
    contacts: Option<(Vec<(String, Span)>, Span)>,
    locked: Vec<(String, Span)>,
    links: Option<(Vec<tree::Link>, Span)>,
    joints: Option<(Vec<tree::Joint>, Span)>,
    build_memory: Option<f64>,
}

impl<'a> Checker<'a, Section> for Model {
    fn section(&mut self, ns: &mut Namespace<'a, '_, Section>, item: &'a SectionItem<Section>) {
        if let SectionValue::Exprs(exprs, _) = &item.value {
            let span = item.keyword.span();
            if item.section == Section::Contacts {
                self.contacts = Some((contact_names(exprs, ns.cx()), span));
                return;
            }
            if item.section == Section::Locked {
                self.locked = names(
                    exprs,
                    ns.cx(),
                    "a locked joint is the name of a joint of the file: `locked: [finger_joint1]`",
                );
                return;
            }
            match item.section {
                Section::Links => self.links = Some((rust_tree::links(exprs, ns.cx()), span)),
                _ => self.joints = Some((rust_tree::joints(exprs, ns.cx()), span)),
            }
            return;
        }
        let SectionValue::Expr(expr) = &item.value else { return };
        match item.section {
            Section::Urdf => match &**expr {
                Expr::Lit(ExprLit { lit: Lit::Str(s), .. }) => self.path = Some((s.value(), s.span())),
                other => ns.cx().error_spanned_by(
                    other,
                    "`urdf` is the path of the description file as a string, relative to the crate's manifest \
                     directory: `urdf: \"robots/arm.urdf\"`",
                ),
            },
            Section::Gravity => match constant_vector(expr) {
                Some(g) => self.gravity = Some(g),
                None => ns.cx().error_spanned_by(
                    &**expr,
                    "`gravity` is a vector of three numbers, the acceleration of gravity in the world frame: \
                     `gravity: [0.0, 0.0, -9.81]`",
                ),
            },
            Section::Derivatives => {
                let what = "`derivatives` is `true` or `false`: `derivatives: true` generates the partial derivatives \
                            of the dynamics (`Linearize`, or `MultibodyDerivatives` with `base: floating`)";
                self.derivatives = flag(expr, ns.cx(), what).unwrap_or(false);
            }
            Section::Base => match &**expr {
                Expr::Path(p) if p.path.is_ident("floating") => self.floating = Some(item.keyword.span()),
                Expr::Path(p) if p.path.is_ident("fixed") => {}
                other => ns.cx().error_spanned_by(
                    other,
                    "`base` is `floating` or `fixed`: `base: floating` lets the file's root link fly free (a \
                     position and a unit quaternion, Pinocchio's free flyer), `base: fixed` (the default) bolts it \
                     to the world",
                ),
            },
            Section::Damping => {
                let what = "`damping` is `true` or `false`: `damping: false` leaves out the file's joint damping, as \
                            Pinocchio's algorithms do";
                self.undamped = !flag(expr, ns.cx(), what).unwrap_or(true);
            }
            Section::BuildMemory => match crate::front::namespace::number_literal(expr) {
                Some((gb, _)) if gb.is_finite() && gb > 0.0 => self.build_memory = Some(gb),
                _ => ns.cx().error_spanned_by(
                    &**expr,
                    "`build_memory` is the memory in GB a build may use, a positive number: `build_memory: 16` lets \
                     `robot!` expand a robot whose build it estimates to need up to 16 GB (6 by default)",
                ),
            },
            Section::Links | Section::Joints | Section::Contacts | Section::Locked => {}
        }
    }

    fn binding(&mut self, binding: &'a Let) {
        let _ = binding;
    }
}

/// The links a `contacts` section names, each an identifier or a string (for names that are not identifiers).
fn contact_names(exprs: &[Expr], cx: &Ctxt) -> Vec<(String, Span)> {
    names(
        exprs,
        cx,
        "a contact is the name of a link, whose origin touches the ground: `contacts: [FL_FOOT, FR_FOOT]`, or a \
         string for a name that is not an identifier",
    )
}

/// The names a list section writes, each an identifier or a string; anything else is an error saying `what`.
fn names(exprs: &[Expr], cx: &Ctxt, what: &str) -> Vec<(String, Span)> {
    exprs
        .iter()
        .filter_map(|e| match e {
            Expr::Path(p) if p.path.get_ident().is_some() => p.path.get_ident().map(|i| (i.to_string(), i.span())),
            Expr::Lit(ExprLit { lit: Lit::Str(s), .. }) => Some((s.value(), s.span())),
            other => {
                cx.error_spanned_by(other, what);
                None
            }
        })
        .collect()
}

/// `[a, b, c]` of number literals, optionally negated.
fn constant_vector(expr: &Expr) -> Option<[f64; 3]> {
    let Expr::Array(a) = expr else { return None };
    let values: Vec<f64> =
        a.elems.iter().map(|e| crate::front::namespace::number_literal(e).map(|(v, _)| v)).collect::<Option<_>>()?;
    values.try_into().ok()
}

/// The sections' meaning and the tree they describe, read from the file or from the declaration.
pub(crate) fn check(decl: &Declaration<Section>, options: &Options, cx: &Ctxt) -> Option<Checked> {
    let mut model = Model::default();
    check_items(decl, cx, &mut model);
    if let Some(binding) = decl.items.iter().find_map(|item| match item {
        Item::Let(l) => Some(l),
        Item::Section(_) => None,
    }) {
        cx.error(
            binding.name.span(),
            "`robot!` takes `urdf: \"...\"` and `gravity: [...]` only: the file describes the robot",
        );
    }
    let (tree, written, path, span) = match (model.path.clone(), model.joints.take()) {
        (Some((written, span)), None) => {
            if let Some((_, links)) = &model.links {
                cx.error(*links, "`links` and `joints` write the tree that `urdf` would read: use one or the other");
                return None;
            }
            let locked: Vec<&str> = model.locked.iter().map(|(n, _)| n.as_str()).collect();
            let (tree, path) = read_file(&written, span, &locked, options, cx)?;
            (tree, written, Some(path), span)
        }
        (None, Some((joints, span))) => {
            let Some((links, _)) = model.links.take() else {
                cx.error(span, "`joints` connect `links`: add `links: [Link { name: base }, ...]`");
                return None;
            };
            if cx.has_errors() {
                return None;
            }
            match Tree::new(links, joints) {
                Ok(tree) => (tree, "the declaration".to_owned(), None, span),
                Err(e) => {
                    cx.error(span, e.message);
                    return None;
                }
            }
        }
        (Some((_, span)), Some(_)) => {
            cx.error(span, "`urdf` reads the tree that `links` and `joints` write: use one or the other");
            return None;
        }
        (None, None) => return None,
    };
    let mut tree = tree;
    if !model.locked.is_empty() {
        let mut joints = tree.joints.clone();
        for (name, at) in &model.locked {
            match joints.iter_mut().find(|j| &j.name == name) {
                Some(j) => j.kind = tree::JointKind::Fixed,
                None => cx.error(*at, format!("`{name}` is no joint of {written}: only a joint can be locked")),
            }
        }
        tree = match Tree::new(tree.links.clone(), joints) {
            Ok(tree) => tree,
            Err(e) => {
                cx.error(span, e.message);
                return None;
            }
        };
    }
    if tree.dof() == 0 && model.floating.is_none() {
        cx.error(span, format!("{written}: the robot has no moving joint"));
        return None;
    }
    if let Some(base) = model.floating {
        tree = match tree.with_floating_base() {
            Ok(tree) => tree,
            Err(e) => {
                cx.error(if e.line == 0 { base } else { span }, format!("{written}: {}", e.message));
                return None;
            }
        };
    }
    let mut contacts = Vec::new();
    if let Some((named, keyword)) = model.contacts.take() {
        if model.floating.is_none() {
            cx.error(
                keyword,
                "`contacts` needs `base: floating`: the contact dynamics of a robot bolted to the world are its \
                 constrained dynamics; add `base: floating` for a legged robot",
            );
            return None;
        }
        for (name, at) in named {
            if name == tree::WORLD || !tree.links.iter().any(|l| l.name == name) {
                let links: Vec<String> =
                    tree.links.iter().filter(|l| l.name != tree::WORLD).map(|l| format!("`{}`", l.name)).collect();
                cx.error(
                    at,
                    format!(
                        "`{name}` is no link of {written}: a contact is a link (the links are {})",
                        links.join(", ")
                    ),
                );
            } else if contacts.contains(&name) {
                cx.error(at, format!("`{name}` is a contact twice"));
            }
            // Kept even when wrong, so that the stub next to the error has the declared number of contacts.
            contacts.push(name);
        }
    }
    if model.undamped {
        for joint in &mut tree.joints {
            joint.damping = 0.0;
        }
    }
    diagnostics::ignored_friction(&tree, &written, span, cx);
    let gravity = model.gravity.unwrap_or([0.0, 0.0, -9.81]);
    let derivatives = model.derivatives;
    // Refused before anything is derived, so that the refusal is immediate: the estimate counts the tree's pairs.
    let memory = model.build_memory.unwrap_or(size::DEFAULT_BUILD_MEMORY_GB);
    if let Some(message) = size::refusal(&tree, &written, derivatives, memory) {
        cx.error(span, message);
    }
    // The tree is returned even when a section was wrong, so that the stub next to the errors has its sizes.
    Some(Checked { tree, written, path, gravity, derivatives, contacts })
}

/// The tree of the file at `written`, relative to the crate's manifest directory, and the file's absolute path.
fn read_file(written: &str, span: Span, locked: &[&str], options: &Options, cx: &Ctxt) -> Option<(Tree, String)> {
    let base = options
        .manifest_dir
        .clone()
        .unwrap_or_else(|| std::env::var_os("CARGO_MANIFEST_DIR").map_or_else(|| ".".into(), std::path::PathBuf::from));
    let path = base.join(written);
    let text = match std::fs::read_to_string(&path) {
        Ok(text) => text,
        Err(e) => {
            cx.error(span, diagnostics::unreadable(written, &e));
            return None;
        }
    };
    match urdf::read(&text, locked) {
        Ok(tree) => Some((tree, path.display().to_string())),
        Err(errors) => {
            diagnostics::file_errors(written, &errors, span, cx);
            None
        }
    }
}
