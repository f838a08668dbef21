//! `robot!`: a robot from its URDF description file, read at compile time.
//!
//! ```text
//! robot! {
//!     /// The Franka Emika Panda arm.
//!     pub struct Panda {
//!         urdf: "robots/panda/panda.urdf",   // relative to the declaring crate's manifest directory
//!         gravity: [0.0, 0.0, -9.81],        // optional; this is the default
//!     }
//! }
//! ```
//!
//! The pipeline, pass after pass:
//!
//! 1. the shared front end ([`crate::front`]) parses the declaration against this macro's [`Section`]s;
//! 2. [`urdf::read`] reads the file into a checked [`tree::Tree`], every unsupported element an error at its line;
//! 3. [`dynamics::dynamics`] evaluates forward kinematics, the composite-rigid-body mass matrix, the recursive
//!    Newton-Euler bias and gravity symbolically into one straight-line program, the fixed geometry folded;
//! 4. [`christoffel`] adds the Coriolis matrix from the mass matrix's derivatives;
//! 5. [`emit::emit`] writes the struct, `Lagrangian<N>`, `FirstOrderSystem<2N, N>`, limits and frames.
//!
//! The method is the recursive algorithms evaluated at compile time rather than the Euler-Lagrange recipe: a
//! spatial arm's Lagrangian expanded symbolically grows beyond what a build can afford (a six-joint arm's expansion
//! through `lagrangian!` is 90 MB of tokens), while the recursive algorithms stay linear in the links and every
//! constant of the file folds into the code.

mod christoffel;
mod dynamics;
mod emit;
mod rust_tree;
mod spatial;
mod tree;
mod urdf;

use std::fmt;

use proc_macro2::{Span, TokenStream};
use syn::{Expr, ExprLit, Lit};

use crate::ctxt::Ctxt;
use crate::front::ast::{Let, SectionItem, SectionValue};
use crate::front::namespace::{Checker, Namespace, check_items};
use crate::front::parse::parse_declaration;
use crate::front::{Options, ValueKind, Vocabulary};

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
}

impl Vocabulary for Section {
    const MACRO: &'static str = "robot!";
    const ALL: &'static [Section] = &[Section::Urdf, Section::Gravity, Section::Links, Section::Joints];
    const BODY_EXAMPLE: &'static str = "urdf: \"robots/arm.urdf\"";
    const ITEM_EXAMPLE: &'static str = "`urdf: \"robots/arm.urdf\"`";

    fn keyword(self) -> &'static str {
        match self {
            Section::Urdf => "urdf",
            Section::Gravity => "gravity",
            Section::Links => "links",
            Section::Joints => "joints",
        }
    }

    fn value_kind(self) -> ValueKind {
        match self {
            Section::Urdf | Section::Gravity => ValueKind::Expr,
            Section::Links | Section::Joints => ValueKind::Exprs,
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
        }
    }

    fn meaning_is_plural(self) -> bool {
        matches!(self, Section::Links | Section::Joints)
    }

    fn example(self) -> &'static str {
        match self {
            Section::Urdf => "urdf: \"robots/arm.urdf\",",
            Section::Gravity => "gravity: [0.0, 0.0, -9.81],",
            Section::Links => "links: [Link { name: base }, Link { name: upper, mass: 1.0, center: [0.0, 0.0, 0.1] }],",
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

/// The meaning of the sections: the file's path or the tree written out, and the gravity vector.
#[derive(Default)]
struct Model {
    path: Option<(String, Span)>,
    gravity: Option<[f64; 3]>,
    links: Option<(Vec<tree::Link>, Span)>,
    joints: Option<(Vec<tree::Joint>, Span)>,
}

impl<'a> Checker<'a, Section> for Model {
    fn section(&mut self, ns: &mut Namespace<'a, '_, Section>, item: &'a SectionItem<Section>) {
        if let SectionValue::Exprs(exprs, _) = &item.value {
            let span = item.keyword.span();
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
            Section::Links | Section::Joints => {}
        }
    }

    fn binding(&mut self, binding: &'a Let) {
        let _ = binding;
    }
}

/// `[a, b, c]` of number literals, optionally negated.
fn constant_vector(expr: &Expr) -> Option<[f64; 3]> {
    let Expr::Array(a) = expr else { return None };
    let values: Vec<f64> =
        a.elems.iter().map(|e| crate::front::namespace::number_literal(e).map(|(v, _)| v)).collect::<Option<_>>()?;
    values.try_into().ok()
}

/// Expands `robot! { pub struct Name { urdf: "path" } }`.
#[must_use]
pub fn robot(input: TokenStream) -> TokenStream {
    robot_with(input, &Options::default())
}

/// Expands `robot!` with options.
#[must_use]
pub fn robot_with(input: TokenStream, options: &Options) -> TokenStream {
    crate::front::expand(|cx| pipeline(input, options, cx).unwrap_or_default())
}

fn pipeline(input: TokenStream, options: &Options, cx: &Ctxt) -> Option<TokenStream> {
    let decl = parse_declaration::<Section>(input, cx)?;
    let mut model = Model::default();
    check_items(&decl, cx, &mut model);
    if let Some(binding) = decl.items.iter().find_map(|item| match item {
        crate::front::ast::Item::Let(l) => Some(l),
        crate::front::ast::Item::Section(_) => None,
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
            let base = options.manifest_dir.clone().unwrap_or_else(|| {
                std::env::var_os("CARGO_MANIFEST_DIR").map_or_else(|| ".".into(), std::path::PathBuf::from)
            });
            let path = base.join(&written);
            let text = match std::fs::read_to_string(&path) {
                Ok(text) => text,
                Err(e) => {
                    cx.error(
                        span,
                        format!(
                            "cannot read `{written}`: {e}; the path is relative to the directory of the crate's \
                             Cargo.toml"
                        ),
                    );
                    return None;
                }
            };
            match urdf::read(&text) {
                Ok(tree) => (tree, written, Some(path.display().to_string()), span),
                Err(errors) => {
                    for e in errors {
                        let at = if e.line > 0 { format!("{written}:{}: ", e.line) } else { format!("{written}: ") };
                        cx.error(span, format!("{at}{}", e.message));
                    }
                    return None;
                }
            }
        }
        (None, Some((joints, span))) => {
            let Some((links, _)) = model.links.take() else {
                cx.error(span, "`joints` connect `links`: add `links: [Link { name: base }, ...]`");
                return None;
            };
            if cx.has_errors() {
                return None;
            }
            match tree::Tree::new(links, joints) {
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
    let gravity = model.gravity.unwrap_or([0.0, 0.0, -9.81]);
    if tree.dof() == 0 {
        cx.error(span, format!("{written}: the robot has no moving joint"));
        return None;
    }
    for joint in tree.joints.iter().filter(|j| j.friction != 0.0) {
        cx.warn(
            span,
            format!(
                "{written}:{}: joint `{}` has Coulomb friction {}, which the smooth dynamics ignores; model it as an \
                 input force",
                joint.line, joint.name, joint.friction
            ),
        );
    }
    if cx.has_errors() {
        return None;
    }
    let dynamics = dynamics::dynamics(&tree, gravity);
    let declared = emit::Declared { attrs: &decl.attrs, vis: &decl.vis, name: &decl.name, path, written };
    let out = emit::emit(&tree, dynamics, &declared, &options.krate);
    if out.is_none() {
        cx.error(span, "internal error: the robot's program has an operation without a derivative");
    }
    out
}
