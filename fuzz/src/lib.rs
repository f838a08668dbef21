//! The oracle shared by the fuzz targets: expand a declaration, then check that the output is Rust.
//!
//! `lagrange_compiler::lagrangian` must never panic, and whatever it returns (`compile_error!`s, a stub, or the full
//! expansion) must be a non-empty sequence of items. The output is checked twice: as the token stream the compiler
//! would receive, and re-lexed from its printed text, which is what `cargo expand` and error messages show.

use proc_macro2::TokenStream;

/// Expands `input` and panics unless the output is a valid, non-empty Rust file.
///
/// A panic inside the expander itself is reported by libFuzzer as a crash, like the panics here.
pub fn check_expansion(input: TokenStream) {
    let output = lagrange_compiler::lagrangian(input.clone());
    let file = match syn::parse2::<syn::File>(output.clone()) {
        Ok(file) => file,
        Err(e) => panic!("the expansion is not valid Rust: {e}\ninput: {input}\noutput: {output}"),
    };
    assert!(!file.items.is_empty(), "the expansion is empty: neither items nor a `compile_error!`\ninput: {input}");
    let text = output.to_string();
    if let Err(e) = syn::parse_file(&text) {
        panic!("the printed expansion does not parse back: {e}\ninput: {input}\noutput: {text}");
    }
}

/// Wraps line-oriented section contents into a `lagrangian!` declaration whose skeleton is always well formed.
///
/// The lines of `text` are, in order: the coordinates, the parameters (blank: no `parameters` section), the kinetic
/// energy, the potential energy, the dissipation function (blank or missing: none), then one `let` binding per line
/// written without `let` and `;` (`x = l * sin(th)`). Returns `None` when a line does not lex on its own (an
/// unbalanced delimiter or an unterminated literal), so every field stays inside its own section. Missing lines are
/// empty, which leaves the required sections empty: those inputs exercise the checker, not the derivation.
pub fn declaration(text: &str) -> Option<TokenStream> {
    let mut lines = text.split('\n');
    let mut field = || -> Option<TokenStream> { lines.next().unwrap_or("").parse().ok() };
    let coordinates = field()?;
    let parameters = field()?;
    let kinetic = field()?;
    let potential = field()?;
    let dissipation = field()?;
    let lets = lines.map(|line| line.parse::<TokenStream>().ok()).collect::<Option<Vec<_>>>()?;
    let parameters = (!parameters.is_empty()).then(|| quote::quote!(parameters: [#parameters],));
    let dissipation = (!dissipation.is_empty()).then(|| quote::quote!(dissipation: #dissipation,));
    Some(quote::quote! {
        /// A fuzzed system.
        pub struct Fuzzed {
            coordinates: [#coordinates],
            #parameters
            #(let #lets;)*
            kinetic: #kinetic,
            potential: #potential,
            #dissipation
        }
    })
}
