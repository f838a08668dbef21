//! The struct every declaration macro generates: the parameters as public fields, `Default` and `new()` when
//! every parameter has a default, and the stub of the same shape emitted next to errors.
//!
//! Invariants: the real struct and the stub have the same fields, generics and derives, so a struct literal or a
//! `Name::new()` elsewhere in the user's crate compiles against either; a system without parameters carries a
//! hidden `PhantomData` field for its scalar type.

extern crate proc_macro;

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::quote;
use syn::{Attribute, Visibility};

use super::float_literal;
use crate::front::namespace::{DERIVED, Param};
use crate::program::OpCount;

/// The parts of a declaration the struct is made of.
pub(crate) struct Shell<'a> {
    /// The declaration's attributes, doc comments included.
    pub(crate) attrs: &'a [Attribute],
    /// The struct's visibility.
    pub(crate) vis: &'a Visibility,
    /// The struct's name.
    pub(crate) name: &'a Ident,
    /// The parameters, the struct's fields.
    pub(crate) parameters: &'a [Param<'a>],
}

impl Shell<'_> {
    /// Whether every parameter has a default, so that the struct implements `Default` and has `new()`.
    fn all_defaults(&self) -> bool {
        self.parameters.iter().all(|p| p.default.is_some())
    }

    /// The hidden field of a struct without parameters, which still has a scalar type.
    fn phantom(&self) -> Option<TokenStream> {
        self.parameters.is_empty().then(|| quote!(#[doc(hidden)] pub __scalar: ::core::marker::PhantomData<T>,))
    }

    /// The generated struct with `doc` after the user's attributes, and `Default` and `new()` when every parameter
    /// has a default.
    pub(crate) fn emit(&self, krate: &TokenStream, doc: &str) -> TokenStream {
        let private = quote!(#krate::__private);
        let (attrs, vis, name) = (self.attrs, self.vis, self.name);
        let fields = self.parameters.iter().map(|p| {
            let field = &p.decl.name;
            let field_attrs = &p.decl.attrs;
            let about = match &p.default {
                Some((_, literal)) => format!("Parameter `{field}` (default `{literal}`)."),
                None => format!("Parameter `{field}`."),
            };
            let has_doc = field_attrs.iter().any(|a| a.path().is_ident("doc"));
            let about = if has_doc { format!("\n{about}") } else { about };
            quote!(#(#field_attrs)* #[doc = #about] pub #field: T,)
        });
        let phantom = self.phantom();
        let default_impl = self.all_defaults().then(|| {
            let inits = self.parameters.iter().map(|p| {
                let field = &p.decl.name;
                let value = float_literal(p.default.as_ref().map_or(0.0, |d| d.0));
                quote!(#field: #private::constant::<T>(#value),)
            });
            let phantom_init = self.parameters.is_empty().then(|| quote!(__scalar: ::core::marker::PhantomData,));
            self.default_and_new(&private, quote!({ Self { #(#inits)* #phantom_init } }), None)
        });
        let default_impl = default_impl.unwrap_or_else(|| self.no_new(&private));
        let doc = string_literal(doc);
        quote! {
            #(#attrs)*
            #[doc = #doc]
            // Textbooks name parameters `M`, `L`, `J`; the fields keep the names of the declaration.
            #[allow(non_snake_case)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            #vis struct #name<T = f64> {
                #(#fields)*
                #phantom
            }

            #default_impl
        }
    }

    /// The stub of the struct, with the same fields, derives, `Default` and `new()`, whose functions are never run.
    pub(crate) fn stub(&self, krate: &TokenStream) -> TokenStream {
        let private = quote!(#krate::__private);
        let (vis, name) = (self.vis, self.name);
        let docs = self.attrs.iter().filter(|a| a.path().is_ident("doc"));
        let fields = self.parameters.iter().map(|p| {
            let f = &p.decl.name;
            quote!(#[allow(missing_docs)] pub #f: T,)
        });
        let phantom = self.phantom();
        let derives = DERIVED.map(|d| Ident::new(d, Span::call_site()));
        let mut out = quote! {
            #(#docs)*
            #[allow(dead_code, non_snake_case)]
            #[derive(#(#derives),*)]
            #vis struct #name<T = f64> {
                #(#fields)*
                #phantom
            }
        };
        if self.all_defaults() {
            let never = quote!({ ::core::unimplemented!("this system failed to compile") });
            out.extend(self.default_and_new(&private, never.clone(), Some(never)));
        } else {
            out.extend(self.no_new(&private));
        }
        out
    }

    /// The `new()` of a system with a parameter without default: its bound holds for no type, so a call is an error
    /// that says why (the bound is higher-ranked so that rustc does not reject it where it is written).
    fn no_new(&self, private: &TokenStream) -> TokenStream {
        let name = self.name;
        quote! {
            impl #name<f64> {
                #[doc(hidden)]
                #[allow(clippy::new_without_default)]
                pub fn new() -> Self
                where
                    for<'__a> Self: #private::EveryParameterHasADefault,
                {
                    ::core::unreachable!("no type implements `EveryParameterHasADefault`")
                }
            }
        }
    }

    /// `Default` with the body `default`, and `new()` on `f64`, which returns the default unless a `stub` body is
    /// given: the one place these two signatures are written.
    fn default_and_new(&self, private: &TokenStream, default: TokenStream, stub: Option<TokenStream>) -> TokenStream {
        let name = self.name;
        let (allow, new_body) = match stub {
            Some(body) => (quote!(#[allow(dead_code, missing_docs)]), body),
            None => {
                let doc = format!(
                    "The system in `f64` with every parameter at its declared default; for another scalar type use \
                     `Default`, as in `{name}::<f32>::default()`."
                );
                (quote!(#[doc = #doc] #[must_use]), quote!({ <Self as #private::Default>::default() }))
            }
        };
        quote! {
            impl<T: #private::Real> #private::Default for #name<T> {
                /// The system with every parameter at its declared default.
                fn default() -> Self #default
            }

            impl #name<f64> {
                #allow
                pub fn new() -> Self #new_body
            }
        }
    }
}

/// The rustdoc table of the generated functions' sizes, one line per row.
pub(crate) fn count_table(counts: &[(&'static str, OpCount)]) -> Vec<String> {
    let mut doc =
        vec!["| function | + − | × | ÷ | negations | calls |".to_owned(), "|---|---:|---:|---:|---:|---:|".to_owned()];
    for (f, c) in counts {
        doc.push(format!("| `{f}` | {} | {} | {} | {} | {} |", c.add, c.mul, c.div, c.neg, c.calls));
    }
    doc
}

/// The string literal of `text`, the same token as `Literal::string(text)`.
///
/// Why it is fast: outside a compiler (the benchmarks, `lagrange-expand`, the tests) proc-macro2 escapes a string
/// one `char::escape_debug` at a time, and the struct's documentation holds every derived equation, tens of
/// kilobytes for a long chain. Here printable ASCII is copied as it is and every other character escaped exactly as
/// proc-macro2 escapes it, and the literal is read back by proc-macro2's lexer, a linear scan. Inside the compiler
/// the compiler's own `Literal::string` is used.
pub(crate) fn string_literal(text: &str) -> Literal {
    if proc_macro::is_available() {
        return Literal::string(text);
    }
    let mut repr = String::with_capacity(text.len() + 2);
    repr.push('"');
    let mut chars = text.chars();
    while let Some(ch) = chars.next() {
        match ch {
            '"' | '\\' => repr.extend(ch.escape_debug()),
            // Printable ASCII, the single quote included, which a string does not escape.
            ' '..='~' => repr.push(ch),
            // As proc-macro2: `\x00` where an octal digit follows, so that the escape cannot be misread.
            '\0' if chars.as_str().starts_with(|next: char| next.is_digit(8)) => repr.push_str("\\x00"),
            '\0' => repr.push_str("\\0"),
            _ => repr.extend(ch.escape_debug()),
        }
    }
    repr.push('"');
    repr.parse().unwrap_or_else(|_| Literal::string(text))
}

#[cfg(test)]
mod tests {
    use super::string_literal;

    /// The oracle is proc-macro2's own `Literal::string`: the same token, character for character.
    #[test]
    fn string_literals_are_proc_macro2s() {
        let texts = [
            "",
            "plain ASCII, with 'quotes', \"double quotes\" and a \\ backslash",
            "tabs\tand\nnew lines\r\n",
            "\0 then \x007 then \0a",
            "θ̇₁ = dot(th1), … (301 terms, 200 shown), ≤ ², \u{7f} \u{200b} \u{feff}",
            "\\begin{aligned}\nT &= \\tfrac{1}{2}\\,m\\,\\dot{x}^{2}\n\\end{aligned}",
        ];
        for text in texts {
            assert_eq!(string_literal(text).to_string(), proc_macro2::Literal::string(text).to_string(), "{text:?}");
        }
    }
}
