//! lagrange-expand: finds the lagrange declarations of a Rust file and lays open what each one generates.
//!
//! For every invocation of one of lagrange's macros ([`MACROS`]) anywhere in a file (at item level, in functions,
//! in modules, in `impl` blocks) it shows the derived equations (as text, or as LaTeX), the generated Rust formatted
//! with prettyplease and the operation counts of every generated function; a declaration that does not compile is
//! shown as its error messages with their line and column. The binary `lagrange-expand` is a thin shell over
//! [`inspect`].

use std::fmt::Write;

use lagrange_compiler::Equations;
use proc_macro2::{Span, TokenStream, TokenTree};
use syn::visit::Visit;

/// How the tool expands one of lagrange's macros.
#[derive(Clone, Copy, Debug)]
pub enum Expander {
    /// A macro whose input stands for a `lagrangian!` declaration (given by the function), run through
    /// [`lagrange_compiler::report`]: its equations come as text and LaTeX.
    Lagrangian(fn(TokenStream) -> syn::Result<TokenStream>),
    /// Any other macro, by its expansion function: the errors are its `compile_error!`s, the equations the first
    /// `text` block of the generated struct's docs (there is no LaTeX), the counts its `OPERATION_COUNTS`.
    Expansion(fn(TokenStream, &lagrange_compiler::Options) -> TokenStream),
}

/// Every function-like macro that lagrange-macro exports, and how each is expanded.
pub const MACROS: [(&str, Expander); 4] = [
    ("lagrangian", Expander::Lagrangian(Ok)),
    ("planar_chain", Expander::Lagrangian(lagrange_compiler::chain_input)),
    ("control_system", Expander::Expansion(lagrange_compiler::control_system_with)),
    ("robot", Expander::Expansion(lagrange_compiler::robot_with)),
];

/// The size of one generated function.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Count {
    /// The function's name.
    pub function: String,
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Function calls, a `sin`/`cos` pair of one angle counted as one `sin_cos`.
    pub calls: usize,
}

impl Count {
    /// Arithmetic operations plus function calls.
    #[must_use]
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.neg + self.calls
    }
}

/// What one declaration generates.
#[derive(Clone, Debug)]
pub struct Expanded {
    /// The derived equations as text, one a line.
    pub equations: String,
    /// The derived equations as a LaTeX `align*` environment, for the macros that have them.
    pub latex: Option<String>,
    /// The generated code.
    pub tokens: TokenStream,
    /// The operation counts of every generated function.
    pub counts: Vec<Count>,
}

/// A position in a source file: a 1-based line and a 1-based column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub struct Position {
    /// The line, from 1.
    pub line: usize,
    /// The column in characters, from 1.
    pub column: usize,
}

impl Position {
    fn of(span: Span) -> Position {
        let start = span.start();
        Position { line: start.line, column: start.column + 1 }
    }
}

/// One invocation of a lagrange macro in a file.
#[derive(Clone, Debug)]
pub struct Invocation {
    /// The macro's name, such as `lagrangian`.
    pub macro_name: &'static str,
    /// Where the invocation's path starts.
    pub position: Position,
    /// The tokens inside the macro's delimiters.
    pub tokens: TokenStream,
}

impl Invocation {
    /// The name of the declared struct, when the tokens have one: the identifier after `struct`.
    #[must_use]
    pub fn struct_name(&self) -> Option<String> {
        let mut after_struct = false;
        for tree in self.tokens.clone() {
            match tree {
                TokenTree::Ident(ident) if after_struct => return Some(ident.to_string()),
                TokenTree::Ident(ident) => after_struct = ident == "struct",
                _ => after_struct = false,
            }
        }
        None
    }

    /// Runs the compiler on the declaration.
    ///
    /// # Errors
    /// Every compile error of the declaration, with its position (the invocation's, when an error has none of its
    /// own in the file).
    pub fn expand(&self) -> Result<Expanded, Vec<Diagnostic>> {
        self.expand_in(None)
    }

    /// Runs the compiler on the declaration, with relative paths in it (a robot's description file) resolved
    /// against `manifest_dir`, the directory of the crate's `Cargo.toml` (the current directory for `None`).
    ///
    /// # Errors
    /// As [`expand`](Self::expand).
    pub fn expand_in(&self, manifest_dir: Option<&std::path::Path>) -> Result<Expanded, Vec<Diagnostic>> {
        let expander = MACROS.iter().find(|(name, _)| *name == self.macro_name).map(|(_, e)| *e);
        let place = |span: Span| {
            let at = Position::of(span);
            // Errors on generated tokens (those of `planar_chain!`) have no place in the file.
            if at < self.position { self.position } else { at }
        };
        match expander.unwrap_or(Expander::Lagrangian(Ok)) {
            Expander::Lagrangian(declaration) => {
                let report = declaration(self.tokens.clone()).and_then(lagrange_compiler::report);
                let report = report.map_err(|errors| {
                    errors
                        .into_iter()
                        .map(|e| Diagnostic { position: place(e.span()), message: e.to_string() })
                        .collect::<Vec<_>>()
                })?;
                Ok(from_report(report.equations, report.tokens, &report.counts))
            }
            Expander::Expansion(expand) => {
                let options = lagrange_compiler::Options {
                    manifest_dir: Some(manifest_dir.map_or_else(|| ".".into(), std::path::Path::to_path_buf)),
                    ..lagrange_compiler::Options::default()
                };
                let tokens = expand(self.tokens.clone(), &options);
                let mut errors = Vec::new();
                compile_errors(tokens.clone(), &mut errors);
                if !errors.is_empty() {
                    return Err(errors
                        .into_iter()
                        .map(|(span, message)| Diagnostic { position: place(span), message })
                        .collect());
                }
                let file = syn::parse2::<syn::File>(tokens.clone()).map_err(|e| {
                    vec![Diagnostic { position: self.position, message: format!("the expansion does not parse: {e}") }]
                })?;
                Ok(Expanded { equations: doc_text_block(&file), latex: None, tokens, counts: operation_counts(&file) })
            }
        }
    }
}

fn from_report(equations: Equations, tokens: TokenStream, counts: &[(&str, lagrange_compiler::OpCount)]) -> Expanded {
    let counts = counts
        .iter()
        .map(|(f, c)| Count {
            function: (*f).to_owned(),
            add: c.add,
            mul: c.mul,
            div: c.div,
            neg: c.neg,
            calls: c.calls,
        })
        .collect();
    Expanded { equations: equations.to_string(), latex: Some(equations.to_latex()), tokens, counts }
}

/// The messages of the `compile_error!("…")` invocations in an expansion, with the spans of their literals.
fn compile_errors(tokens: TokenStream, out: &mut Vec<(Span, String)>) {
    let trees: Vec<TokenTree> = tokens.into_iter().collect();
    for (i, tree) in trees.iter().enumerate() {
        match tree {
            TokenTree::Ident(ident) if ident == "compile_error" => {
                let body = match (trees.get(i + 1), trees.get(i + 2)) {
                    (Some(TokenTree::Punct(bang)), Some(TokenTree::Group(group))) if bang.as_char() == '!' => group,
                    _ => continue,
                };
                if let Ok(message) = syn::parse2::<syn::LitStr>(body.stream()) {
                    out.push((message.span(), message.value()));
                }
            }
            TokenTree::Group(group) => compile_errors(group.stream(), out),
            _ => {}
        }
    }
}

/// The first `text` block of the docs of the first struct of a file.
fn doc_text_block(file: &syn::File) -> String {
    let Some(item) = file.items.iter().find_map(|item| match item {
        syn::Item::Struct(s) => Some(s),
        _ => None,
    }) else {
        return String::new();
    };
    let lines = item.attrs.iter().filter_map(|a| match &a.meta {
        syn::Meta::NameValue(nv) if nv.path.is_ident("doc") => match &nv.value {
            syn::Expr::Lit(syn::ExprLit { lit: syn::Lit::Str(s), .. }) => Some(s.value()),
            _ => None,
        },
        _ => None,
    });
    let block: Vec<String> =
        lines.skip_while(|l| l.trim() != "```text").skip(1).take_while(|l| l.trim() != "```").collect();
    block.join("\n")
}

/// The entries of the `OPERATION_COUNTS` constant of a file's inherent impls.
fn operation_counts(file: &syn::File) -> Vec<Count> {
    let mut counts = Vec::new();
    for item in &file.items {
        let syn::Item::Impl(imp) = item else { continue };
        for entry in &imp.items {
            let syn::ImplItem::Const(c) = entry else { continue };
            let syn::Expr::Array(array) = &c.expr else { continue };
            if c.ident != "OPERATION_COUNTS" {
                continue;
            }
            for element in &array.elems {
                let syn::Expr::Struct(fields) = element else { continue };
                let mut count = Count::default();
                for field in &fields.fields {
                    let syn::Member::Named(name) = &field.member else { continue };
                    let syn::Expr::Lit(syn::ExprLit { lit, .. }) = &field.expr else { continue };
                    let number = match lit {
                        syn::Lit::Int(i) => i.base10_parse::<usize>().unwrap_or_default(),
                        syn::Lit::Str(s) => {
                            count.function = s.value();
                            continue;
                        }
                        _ => continue,
                    };
                    match name.to_string().as_str() {
                        "additions" => count.add = number,
                        "multiplications" => count.mul = number,
                        "divisions" => count.div = number,
                        "negations" => count.neg = number,
                        "calls" => count.calls = number,
                        _ => {}
                    }
                }
                counts.push(count);
            }
        }
    }
    counts
}

/// A compile error of a declaration.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// Where it points.
    pub position: Position,
    /// The compiler's message.
    pub message: String,
}

/// Collects the invocations of [`MACROS`] while walking a file.
struct Finder {
    found: Vec<Invocation>,
}

impl<'ast> Visit<'ast> for Finder {
    fn visit_macro(&mut self, mac: &'ast syn::Macro) {
        let last = mac.path.segments.last().map(|s| s.ident.to_string());
        if let Some((name, _)) = MACROS.iter().find(|(name, _)| last.as_deref() == Some(*name)) {
            let position =
                mac.path.segments.first().map_or(Position { line: 0, column: 0 }, |s| Position::of(s.ident.span()));
            self.found.push(Invocation { macro_name: name, position, tokens: mac.tokens.clone() });
        }
        syn::visit::visit_macro(self, mac);
    }
}

/// Every invocation of a lagrange macro in a parsed file, in source order.
#[must_use]
pub fn find(file: &syn::File) -> Vec<Invocation> {
    let mut finder = Finder { found: Vec::new() };
    finder.visit_file(file);
    finder.found.sort_by_key(|i| i.position);
    finder.found
}

/// What [`inspect`] shows of each declaration.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// The equations in LaTeX (an `align*` environment) instead of text.
    pub latex: bool,
    /// Whether to show the generated code.
    pub code: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options { latex: false, code: true }
    }
}

/// What [`inspect`] found in a file.
#[derive(Clone, Debug, Default)]
pub struct Inspection {
    /// The text to print.
    pub output: String,
    /// The number of declarations found.
    pub declarations: usize,
    /// The number of declarations that did not compile.
    pub failed: usize,
}

/// The directory of the nearest `Cargo.toml` above the file `path`, which a build would resolve the declaration's
/// relative paths against.
fn manifest_dir(path: &str) -> Option<std::path::PathBuf> {
    let path = std::path::Path::new(path).canonicalize().ok()?;
    path.ancestors().skip(1).find(|dir| dir.join("Cargo.toml").is_file()).map(std::path::Path::to_path_buf)
}

/// Inspects the Rust source `source` of the file `path` (used in headers and error positions).
///
/// # Errors
/// When the source does not parse as a Rust file: the error with its position.
pub fn inspect(path: &str, source: &str, options: Options) -> Result<Inspection, Diagnostic> {
    let file =
        syn::parse_file(source).map_err(|e| Diagnostic { position: Position::of(e.span()), message: e.to_string() })?;
    let mut inspection = Inspection::default();
    for invocation in find(&file) {
        inspection.declarations += 1;
        let out = &mut inspection.output;
        let Position { line, column } = invocation.position;
        let name = invocation.struct_name().unwrap_or_else(|| "(unnamed)".to_owned());
        let _ = writeln!(out, "==== {name}: {}! at {path}:{line}:{column} ====\n", invocation.macro_name);
        match invocation.expand_in(manifest_dir(path).as_deref()) {
            Ok(report) => write_report(out, &report, options),
            Err(diagnostics) => {
                inspection.failed += 1;
                for d in diagnostics {
                    let Position { line, column } = d.position;
                    let _ = writeln!(out, "{path}:{line}:{column}: error: {}", d.message);
                }
                out.push('\n');
            }
        }
    }
    Ok(inspection)
}

fn write_report(out: &mut String, report: &Expanded, options: Options) {
    out.push_str("---- derived equations ----\n\n");
    match (&report.latex, options.latex) {
        (Some(latex), true) => {
            let _ = writeln!(out, "{latex}\n");
        }
        (None, true) => {
            let _ = writeln!(out, "(no LaTeX for this macro; as text:)\n{}\n", report.equations);
        }
        (_, false) => {
            let _ = writeln!(out, "{}\n", report.equations);
        }
    }
    if options.code {
        out.push_str("---- generated code ----\n\n");
        match syn::parse2::<syn::File>(report.tokens.clone()) {
            Ok(file) => out.push_str(&prettyplease::unparse(&file)),
            // Never expected: the compiler emits items. Show the tokens rather than nothing.
            Err(e) => {
                let _ = writeln!(out, "(the generated code does not parse as a file: {e})\n{}", report.tokens);
            }
        }
        out.push('\n');
    }
    out.push_str("---- operation counts ----\n\n");
    let _ = writeln!(
        out,
        "{:<24} {:>7} {:>7} {:>7} {:>9} {:>7} {:>7}",
        "function", "+ -", "*", "/", "negations", "calls", "total"
    );
    for c in &report.counts {
        let _ = writeln!(
            out,
            "{:<24} {:>7} {:>7} {:>7} {:>9} {:>7} {:>7}",
            c.function,
            c.add,
            c.mul,
            c.div,
            c.neg,
            c.calls,
            c.total()
        );
    }
    out.push('\n');
}
