//! The struct every declaration macro generates: the parameters as public fields, `Default` and `new()` when
//! every parameter has a default, and the stub of the same shape emitted next to errors.
//!
//! Invariants: the real struct and the stub have the same fields, generics and derives, so a struct literal or a
//! `Name::new()` elsewhere in the user's crate compiles against either; a system without parameters carries a
//! hidden `PhantomData` field for its scalar type.

use proc_macro2::{Ident, Span, TokenStream};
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
        quote! {
            #(#attrs)*
            #[doc = #doc]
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
            #[allow(dead_code)]
            #[derive(#(#derives),*)]
            #vis struct #name<T = f64> {
                #(#fields)*
                #phantom
            }
        };
        if self.all_defaults() {
            let never = quote!({ ::core::unimplemented!("this system failed to compile") });
            out.extend(self.default_and_new(&private, never.clone(), Some(never)));
        }
        out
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
