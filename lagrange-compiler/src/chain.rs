//! A generator of planar n-link pendulum chains, so that a chain of any length is declared without writing it out.
//!
//! `planar_chain! { pub struct Chain8 { links: 8 } }` expands to the `lagrangian!` declaration of a chain of `links`
//! point masses `m1…mn` at the ends of massless links of lengths `l1…ln`, with revolute joints and absolute angles
//! `q1…qn` measured from the downward vertical, under gravity `g`. Every mass and length is its own parameter, with
//! default 1 (and `g = 9.81`). This is the reference workload of the benchmarks and of the recursive Newton-Euler
//! cross-checks.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};
use syn::parse::{Parse, ParseStream};
use syn::{Attribute, Ident, LitInt, Token, Visibility, braced};

use crate::expand::{Options, lagrangian_with};

/// The largest chain the generator accepts; the derivation and the generated code grow as n² and n³.
pub const MAX_LINKS: usize = 64;

/// The parsed input of `planar_chain!`.
struct ChainInput {
    attrs: Vec<Attribute>,
    vis: Visibility,
    name: Ident,
    links: LitInt,
}

impl Parse for ChainInput {
    fn parse(input: ParseStream<'_>) -> syn::Result<Self> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis = input.parse()?;
        input.parse::<Token![struct]>()?;
        let name = input.parse()?;
        let content;
        braced!(content in input);
        let keyword: Ident = content.parse()?;
        if keyword != "links" {
            return Err(syn::Error::new(
                keyword.span(),
                format!("unknown key `{keyword}`; expected `links: <number>`"),
            ));
        }
        content.parse::<Token![:]>()?;
        let links = content.parse()?;
        let _ = content.parse::<Option<Token![,]>>()?;
        if !content.is_empty() {
            return Err(content.error("unexpected tokens: `planar_chain!` takes only `links: <number>`"));
        }
        Ok(ChainInput { attrs, vis, name, links })
    }
}

/// The body of the `lagrangian!` declaration of an `n`-link chain, without the struct header.
#[must_use]
pub fn chain_body(n: usize) -> TokenStream {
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
    match chain_input(input) {
        Ok(declaration) => lagrangian_with(declaration, options),
        Err(e) => e.to_compile_error(),
    }
}

/// The `lagrangian!` declaration that `planar_chain! { ... }` stands for, for tools that inspect it.
///
/// # Errors
/// When the input is not `struct Name { links: n }` with `n` from 1 to [`MAX_LINKS`].
pub fn chain_input(input: TokenStream) -> syn::Result<TokenStream> {
    let parsed = syn::parse2::<ChainInput>(input)?;
    let n = match parsed.links.base10_parse::<usize>() {
        Ok(n) if (1..=MAX_LINKS).contains(&n) => n,
        _ => {
            return Err(syn::Error::new(
                parsed.links.span(),
                format!("`links` must be a whole number from 1 to {MAX_LINKS}"),
            ));
        }
    };
    let ChainInput { attrs, vis, name, .. } = parsed;
    let body = chain_body(n);
    let doc = (!attrs.iter().any(|a| a.path().is_ident("doc"))).then(|| {
        let doc = format!(
            "A planar chain of {n} links with point masses `m1…m{n}` at the ends of links `l1…l{n}`, absolute angles \
             `q1…q{n}` from the downward vertical, and gravity `g`."
        );
        quote!(#[doc = #doc])
    });
    Ok(quote!(#(#attrs)* #doc #vis struct #name { #body }))
}
