//! The messages of `robot!` about a description file: why it cannot be read, its errors by line, and what the
//! smooth dynamics leaves out.

use proc_macro2::Span;

use super::tree::{Tree, UrdfError};
use crate::ctxt::Ctxt;

/// The message for a file that cannot be read.
pub(crate) fn unreadable(written: &str, e: &std::io::Error) -> String {
    format!("cannot read `{written}`: {e}; the path is relative to the directory of the crate's Cargo.toml")
}

/// Every error of the file, each with its line, at the path's span.
pub(crate) fn file_errors(written: &str, errors: &[UrdfError], span: Span, cx: &Ctxt) {
    for e in errors {
        let at = if e.line > 0 { format!("{written}:{}: ", e.line) } else { format!("{written}: ") };
        cx.error(span, format!("{at}{}", e.message));
    }
}

/// A warning for each joint whose Coulomb friction the smooth dynamics ignores.
pub(crate) fn ignored_friction(tree: &Tree, written: &str, span: Span, cx: &Ctxt) {
    for joint in tree.joints.iter().filter(|j| j.friction != 0.0) {
        cx.warn(
            span,
            crate::ctxt::Warning::IgnoredFriction,
            format!(
                "{written}:{}: joint `{}` has Coulomb friction {}, which the smooth dynamics ignores; model it as an \
                 input force",
                joint.line, joint.name, joint.friction
            ),
        );
    }
}
