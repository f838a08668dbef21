//! A generator of planar n-link pendulum chains, so that a chain of any length is declared without writing it out.
//!
//! `planar_chain! { pub struct Chain8 { links: 8 } }` expands to the `lagrangian!` declaration of a chain of `links`
//! point masses `m1…mn` at the ends of massless links of lengths `l1…ln`, with revolute joints and absolute angles
//! `q1…qn` measured from the downward vertical, under gravity `g`. Every mass and length is its own parameter, with
//! default 1 (and `g = 9.81`). This is the reference workload of the benchmarks and of the recursive Newton-Euler
//! cross-checks.

use std::fmt;

use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::Ident;

use crate::ctxt::Ctxt;
use crate::front::ast::{Let, SectionItem, SectionValue};
use crate::front::namespace::{Checker, Namespace, check_items};
use crate::front::parse::parse_declaration;
use crate::front::{Options, ValueKind, Vocabulary};
use crate::lagrangian::lagrangian_with;

/// The largest chain the generator accepts; the derivation and the generated code grow as n² and n³.
pub const MAX_LINKS: usize = 64;

/// The one section of `planar_chain!`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
enum Section {
    /// `links: 8`, the number of links.
    Links,
}

impl Vocabulary for Section {
    const MACRO: &'static str = "planar_chain!";
    const ALL: &'static [Section] = &[Section::Links];
    const BODY_EXAMPLE: &'static str = "links: 8";
    const ITEM_EXAMPLE: &'static str = "`links: 8`";

    fn keyword(self) -> &'static str {
        "links"
    }

    fn value_kind(self) -> ValueKind {
        ValueKind::Length
    }

    fn is_required(self) -> bool {
        true
    }

    fn meaning(self) -> &'static str {
        "the number of links"
    }

    fn meaning_is_plural(self) -> bool {
        false
    }

    fn example(self) -> &'static str {
        "links: 8,"
    }
}

impl fmt::Display for Section {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.keyword())
    }
}

/// The meaning of `links`: a whole number from 1 to [`MAX_LINKS`].
#[derive(Default)]
struct Links(Option<usize>);

impl<'a> Checker<'a, Section> for Links {
    fn section(&mut self, ns: &mut Namespace<'a, '_, Section>, item: &'a SectionItem<Section>) {
        let SectionValue::Length(lit) = &item.value else { return };
        match lit.base10_parse::<usize>() {
            Ok(n) if (1..=MAX_LINKS).contains(&n) => self.0 = Some(n),
            _ => ns.cx().error(lit.span(), format!("`links` must be a whole number from 1 to {MAX_LINKS}")),
        }
    }

    fn binding(&mut self, binding: &'a Let) {
        // A chain is generated whole; there is nothing a binding could be used in.
        let _ = binding;
    }
}

/// The body of the `lagrangian!` declaration of an `n`-link chain, without the struct header.
#[must_use]
pub(crate) fn chain_body(n: usize) -> TokenStream {
    let q: Vec<Ident> = (1..=n).map(|i| format_ident!("q{}", i)).collect();
    let m: Vec<Ident> = (1..=n).map(|i| format_ident!("m{}", i)).collect();
    let l: Vec<Ident> = (1..=n).map(|i| format_ident!("l{}", i)).collect();
    let x: Vec<Ident> = (1..=n).map(|i| format_ident!("x{}", i)).collect();
    let y: Vec<Ident> = (1..=n).map(|i| format_ident!("y{}", i)).collect();
    let mut lets = TokenStream::new();
    for i in 0..n {
        let (xi, yi, li, qi) = (&x[i], &y[i], &l[i], &q[i]);
        if i == 0 {
            lets.extend(quote!(let #xi = #li * sin(#qi); let #yi = -#li * cos(#qi);));
        } else {
            let (xp, yp) = (&x[i - 1], &y[i - 1]);
            lets.extend(quote!(let #xi = #xp + #li * sin(#qi); let #yi = #yp - #li * cos(#qi);));
        }
    }
    quote! {
        coordinates: [#(#q),*],
        parameters: [#(#m = 1.0,)* #(#l = 1.0,)* g = 9.81],
        #lets
        kinetic: #(#m / 2.0 * (dot(#x).powi(2) + dot(#y).powi(2)))+*,
        potential: g * (#(#m * #y)+*),
    }
}

/// The whole `lagrangian!` input of an `n`-link chain named `name`.
#[must_use]
pub fn chain_declaration(name: &Ident, n: usize) -> TokenStream {
    let body = chain_body(n);
    let doc = format!(
        "A planar chain of {n} links with point masses at their ends and absolute angles from the downward vertical."
    );
    quote!(#[doc = #doc] pub struct #name { #body })
}

/// Expands `planar_chain! { pub struct Name { links: n } }`.
#[must_use]
pub fn planar_chain(input: TokenStream) -> TokenStream {
    planar_chain_with(input, &Options::default())
}

/// Expands `planar_chain!` with options.
#[must_use]
pub fn planar_chain_with(input: TokenStream, options: &Options) -> TokenStream {
    let mut declaration = None;
    let errors = crate::front::expand(input, |input, cx| {
        declaration = declaration_of(input, cx);
        TokenStream::new()
    });
    match declaration {
        Some(declaration) => lagrangian_with(declaration, options),
        None => errors,
    }
}

/// The `lagrangian!` declaration that `planar_chain! { ... }` stands for, or `None` after recording its errors.
fn declaration_of(input: TokenStream, cx: &Ctxt) -> Option<TokenStream> {
    let decl = parse_declaration::<Section>(input, cx)?;
    let mut links = Links::default();
    check_items(&decl, cx, &mut links);
    if let Some(binding) = decl.items.iter().find_map(|item| match item {
        crate::front::ast::Item::Let(l) => Some(l),
        crate::front::ast::Item::Section(_) => None,
    }) {
        cx.error(binding.name.span(), "`planar_chain!` takes only `links: <number>`: the chain is generated whole");
    }
    let n = links.0.filter(|_| !cx.has_errors())?;
    let (attrs, vis, name) = (&decl.attrs, &decl.vis, &decl.name);
    let body = chain_body(n);
    let doc = (!attrs.iter().any(|a| a.path().is_ident("doc"))).then(|| {
        let doc = format!(
            "A planar chain of {n} links with point masses `m1…m{n}` at the ends of links `l1…l{n}`, absolute angles \
             `q1…q{n}` from the downward vertical, and gravity `g`."
        );
        quote!(#[doc = #doc])
    });
    Some(quote!(#(#attrs)* #doc #vis struct #name { #body }))
}

/// The `lagrangian!` declaration that `planar_chain! { ... }` stands for, for tools that inspect it.
///
/// # Errors
/// When the input is not `struct Name { links: n }` with `n` from 1 to [`MAX_LINKS`].
pub fn chain_input(input: TokenStream) -> syn::Result<TokenStream> {
    let cx = Ctxt::new();
    let declaration = crate::stack::with_stack_for(input, |input| declaration_of(input, &cx));
    let declaration = declaration.unwrap_or_else(|e| {
        cx.push(e);
        None
    });
    cx.check()?;
    declaration.ok_or_else(|| syn::Error::new(proc_macro2::Span::call_site(), "the declaration could not be read"))
}
