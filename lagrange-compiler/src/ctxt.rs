//! The error context: compile errors are collected, not returned one by one, so the user sees every bad line.

use std::cell::RefCell;
use std::fmt::Display;

use proc_macro2::Span;
use quote::ToTokens;

/// Collects errors during expansion; they are combined into one `syn::Error` by [`Ctxt::check`].
///
/// Dropping a context without calling `check` is a bug in the compiler (an error could be lost), caught by a debug
/// assertion.
#[derive(Default)]
pub struct Ctxt {
    errors: RefCell<Option<Vec<syn::Error>>>,
    warnings: RefCell<Vec<(Span, Warning, String)>>,
    /// The kinds of warning the declaration silences with `#[allow(lagrange::kind)]`.
    allowed: RefCell<Vec<Warning>>,
}

/// A kind of warning, which a declaration silences on its own with `#[allow(lagrange::name)]` on its struct.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Warning {
    /// A parameter no expression reads.
    UnusedParameter,
    /// A `let` no later expression reads.
    UnusedLet,
    /// A robot joint's Coulomb friction, which the smooth dynamics ignores.
    IgnoredFriction,
}

impl Warning {
    /// Every kind.
    pub const ALL: [Warning; 3] = [Warning::UnusedParameter, Warning::UnusedLet, Warning::IgnoredFriction];

    /// The kind's name, as `#[allow(lagrange::name)]` writes it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Warning::UnusedParameter => "unused_parameter",
            Warning::UnusedLet => "unused_let",
            Warning::IgnoredFriction => "ignored_friction",
        }
    }
}

impl Ctxt {
    /// A context with no errors.
    #[must_use]
    pub fn new() -> Ctxt {
        Ctxt {
            errors: RefCell::new(Some(Vec::new())),
            warnings: RefCell::new(Vec::new()),
            allowed: RefCell::new(Vec::new()),
        }
    }

    /// Records a warning of a kind at a span; it is emitted with the expansion when there is no error and the
    /// declaration does not silence its kind (see [`Ctxt::warnings`]).
    pub fn warn(&self, span: Span, kind: Warning, message: impl Display) {
        self.warnings.borrow_mut().push((span, kind, message.to_string()));
    }

    /// Silences a kind of warning for the rest of the expansion.
    pub fn allow(&self, kind: Warning) {
        self.allowed.borrow_mut().push(kind);
    }

    /// The recorded warnings as items that make rustc warn at their spans on stable Rust, which has no other way
    /// for a macro to warn with its own text: each is a use of a `#[deprecated]` constant named after the kind,
    /// whose note is the message and how to silence its kind, spanned at the offending token. rustc shows it as
    /// "use of deprecated constant `_::lagrange_unused_parameter`: parameter `k` is never used: …".
    pub fn warnings(&self) -> proc_macro2::TokenStream {
        let warnings = std::mem::take(&mut *self.warnings.borrow_mut());
        let allowed = self.allowed.borrow();
        let items = warnings.into_iter().filter(|(_, kind, _)| !allowed.contains(kind)).map(|(span, kind, message)| {
            let name = proc_macro2::Ident::new(&format!("lagrange_{}", kind.name()), span);
            let note = format!(
                "{message} (a lagrange warning, not a deprecation: silence this kind with \
                 `#[allow(lagrange::{})]` on the struct)",
                kind.name()
            );
            quote::quote_spanned! {span=>
                const _: () = {
                    #[deprecated(note = #note)]
                    #[allow(non_upper_case_globals)]
                    const #name: () = ();
                    #name
                };
            }
        });
        items.collect()
    }

    /// Records an error at a span.
    pub fn error(&self, span: Span, message: impl Display) {
        self.push(syn::Error::new(span, message));
    }

    /// Records an error spanning the tokens of a syntax node.
    pub fn error_spanned_by(&self, tokens: impl ToTokens, message: impl Display) {
        self.push(syn::Error::new_spanned(tokens.into_token_stream(), message));
    }

    /// Records an error produced by syn.
    pub fn push(&self, error: syn::Error) {
        self.errors.borrow_mut().as_mut().expect("context used after check").push(error);
    }

    /// Whether any error has been recorded so far.
    #[must_use]
    pub fn has_errors(&self) -> bool {
        self.errors.borrow().as_ref().is_some_and(|e| !e.is_empty())
    }

    /// Consumes the context, combining every recorded error into one.
    ///
    /// # Errors
    /// The combined error when any was recorded.
    pub fn check(self) -> Result<(), syn::Error> {
        let errors = self.errors.borrow_mut().take().expect("context checked twice");
        let mut iter = errors.into_iter();
        let Some(mut combined) = iter.next() else {
            return Ok(());
        };
        for e in iter {
            combined.combine(e);
        }
        Err(combined)
    }
}

impl Drop for Ctxt {
    fn drop(&mut self) {
        if !std::thread::panicking() {
            debug_assert!(self.errors.borrow().is_none(), "Ctxt dropped without check");
        }
    }
}

/// The closest of `candidates` to `word` by edit distance, when it is close enough to be a plausible typo.
#[must_use]
pub(crate) fn closest<'a>(word: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let limit = (word.chars().count() / 3).max(1);
    candidates
        .into_iter()
        .map(|c| (edit_distance(word, c), c))
        // A distance equal to the word's length means nothing is shared: `y` is not a typo of `x`.
        .filter(|(d, _)| *d <= limit && *d < word.chars().count())
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}

/// The Levenshtein distance between two strings.
#[must_use]
pub(crate) fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// Formats names as "`a`, `b` and `c`".
#[must_use]
pub(crate) fn name_list<S: AsRef<str>>(names: &[S]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("`{}`", n.as_ref())).collect();
    match quoted.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions() {
        assert_eq!(edit_distance("kinetc", "kinetic"), 1);
        assert_eq!(closest("kinetc", ["kinetic", "potential"]), Some("kinetic"));
        assert_eq!(closest("th3", ["th1", "th2", "m"]), Some("th1"));
        assert_eq!(closest("zzz", ["th1", "m"]), None);
        assert_eq!(closest("y", ["x", "m"]), None);
        assert_eq!(name_list(&["a", "b", "c"]), "`a`, `b` and `c`");
    }
}
