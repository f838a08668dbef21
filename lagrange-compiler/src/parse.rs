//! Parsing a declaration with syn, recovering after an error so that independent mistakes are reported together.
//!
//! Invariants: every syntax error is recorded in the context with the span of the offending tokens; after an error
//! in one item, parsing resumes at the next item (a top-level `,` or `;`, or the start of a section `name:` or of a
//! `let`), so the returned declaration holds every item that parsed, and a recognised section whose value did not
//! parse is kept as [`SectionValue::Invalid`] so it is not also reported missing.

use proc_macro2::{Span, TokenStream, TokenTree};
use quote::ToTokens;
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::{Attribute, Expr, Ident, Token, Visibility, braced, bracketed};

use crate::ast::{Declaration, Item, Let, NameDecl, ParamDecl, SectionItem, SectionValue};
use crate::ctxt::{Ctxt, closest, name_list};
use crate::symbol::Section;

/// Parses the input of `lagrangian!`. Returns `None` only when not even the struct header could be read.
pub fn parse_declaration(input: TokenStream, cx: &Ctxt) -> Option<Declaration> {
    let parser = |input: ParseStream<'_>| Ok(parse_inner(input, cx));
    match parser.parse2(input) {
        Ok(decl) => decl,
        Err(e) => {
            cx.push(e);
            None
        }
    }
}

pub(crate) fn parse_header(input: ParseStream<'_>) -> syn::Result<(Vec<Attribute>, Visibility, Ident)> {
    let attrs = input.call(Attribute::parse_outer)?;
    let vis: Visibility = input.parse()?;
    input
        .parse::<Token![struct]>()
        .map_err(|e| syn::Error::new(e.span(), "expected `struct`: a declaration reads `pub struct Name { ... }`"))?;
    let name: Ident = input.parse()?;
    if input.peek(Token![<]) {
        let generics: syn::Generics = input.parse()?;
        return Err(syn::Error::new_spanned(
            generics,
            "generic parameters are not accepted: the generated struct is generic over its scalar type already",
        ));
    }
    Ok((attrs, vis, name))
}

fn parse_inner(input: ParseStream<'_>, cx: &Ctxt) -> Option<Declaration> {
    let (attrs, vis, name) = match parse_header(input) {
        Ok(h) => h,
        Err(e) => {
            cx.push(e);
            skip_rest(input);
            return None;
        }
    };
    let mut decl = Declaration { attrs, vis, name, items: Vec::new(), unknown_sections: Vec::new() };
    let body = match parse_body(input) {
        Ok(body) => body,
        Err(e) => {
            let name = &decl.name;
            cx.error(
                e.span(),
                format!("expected the body of `{name}` in braces: `struct {name} {{ coordinates: [...], ... }}`"),
            );
            skip_rest(input);
            return Some(decl);
        }
    };
    parse_items(&body, &mut decl, cx);
    if !input.is_empty() {
        let rest: TokenStream = input.parse().unwrap_or_default();
        cx.error_spanned_by(rest, "unexpected tokens after the declaration: `lagrangian!` takes exactly one struct");
    }
    Some(decl)
}

pub(crate) fn parse_body<'a>(input: ParseStream<'a>) -> syn::Result<syn::parse::ParseBuffer<'a>> {
    let content;
    braced!(content in input);
    Ok(content)
}

pub(crate) fn skip_rest(input: ParseStream<'_>) {
    while !input.is_empty() {
        if input.parse::<TokenTree>().is_err() {
            break;
        }
    }
}

/// Whether the input is at the start of an item: `let` or a section keyword followed by a single `:`.
pub(crate) fn at_item_start(input: ParseStream<'_>) -> bool {
    input.peek(Token![let]) || (input.peek(Ident) && input.peek2(Token![:]) && !input.peek2(Token![::]))
}

/// Skips tokens to the next item: past a top-level `,` or `;`, or up to the start of a section or `let`.
pub(crate) fn recover(input: ParseStream<'_>) {
    while !input.is_empty() {
        if input.peek(Token![,]) || input.peek(Token![;]) {
            let _ = input.parse::<TokenTree>();
            return;
        }
        if at_item_start(input) {
            return;
        }
        if input.parse::<TokenTree>().is_err() {
            return;
        }
    }
}

/// The span of the last token of a syntax node, where a missing `,` or `;` belongs.
pub(crate) fn end_span(node: &dyn ToTokens) -> Span {
    node.to_token_stream().into_iter().last().map_or_else(Span::call_site, |t| t.span())
}

fn parse_items(input: ParseStream<'_>, decl: &mut Declaration, cx: &Ctxt) {
    while !input.is_empty() {
        if input.peek(Token![let]) {
            match parse_let(input, cx) {
                Ok(item) => decl.items.push(Item::Let(item)),
                Err(e) => {
                    cx.push(e);
                    recover(input);
                }
            }
            continue;
        }
        let section = match parse_section(input, decl, cx) {
            Ok(Some(item)) => item,
            Ok(None) => continue,
            Err(e) => {
                cx.push(e);
                recover(input);
                continue;
            }
        };
        let end = match &section.value {
            SectionValue::Expr(e) => end_span(e),
            // The error is reported and the input already skipped to the next item.
            SectionValue::Invalid => {
                decl.items.push(Item::Section(section));
                continue;
            }
            _ => section.keyword.span(),
        };
        let keyword = section.section;
        decl.items.push(Item::Section(section));
        if input.is_empty() {
            break;
        }
        if input.peek(Token![,]) {
            let _ = input.parse::<TokenTree>();
        } else if at_item_start(input) {
            cx.error(end, format!("expected `,` after the `{keyword}` section"));
        } else {
            cx.error(input.span(), format!("expected `,` after the `{keyword}` section, found this"));
            recover(input);
        }
    }
}

pub(crate) fn parse_let(input: ParseStream<'_>, cx: &Ctxt) -> syn::Result<Let> {
    input.parse::<Token![let]>()?;
    let name: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), "expected a name after `let`"))?;
    if input.peek(Token![:]) {
        return Err(syn::Error::new(
            input.span(),
            "a `let` binding takes no type: every binding is a scalar expression",
        ));
    }
    input.parse::<Token![=]>().map_err(|e| syn::Error::new(e.span(), format!("expected `=` after `let {name}`")))?;
    let expr: Expr = input.parse()?;
    if input.parse::<Token![;]>().is_err() {
        // Report at the end of the expression and go on: the next item is most likely intact.
        cx.error(end_span(&expr), format!("expected `;` after `let {name} = ...`"));
        if !at_item_start(input) {
            recover(input);
        }
    }
    Ok(Let { name, expr })
}

/// Parses `keyword: value`. An unknown keyword is recorded and its value skipped, returning `Ok(None)`; a known
/// keyword whose value does not parse gives [`SectionValue::Invalid`] after recording the error.
fn parse_section(input: ParseStream<'_>, decl: &mut Declaration, cx: &Ctxt) -> syn::Result<Option<SectionItem>> {
    let keyword: Ident = input.parse().map_err(|e| {
        syn::Error::new(e.span(), "expected a section such as `kinetic: <expression>` or a `let` binding")
    })?;
    let word = keyword.to_string();
    let Some(section) = Section::from_keyword(&word) else {
        let keywords = Section::ALL.map(Section::keyword);
        let guess = closest(&word, keywords);
        let hint = match guess {
            Some(s) => format!("; did you mean `{s}`?"),
            None => format!("; the sections are {}", name_list(&keywords)),
        };
        cx.error(keyword.span(), format!("unknown section `{word}`{hint}"));
        decl.unknown_sections.push((keyword, guess.and_then(Section::from_keyword)));
        recover(input);
        return Ok(None);
    };
    input.parse::<Token![:]>().map_err(|e| syn::Error::new(e.span(), format!("expected `:` after `{word}`")))?;
    let value = match section {
        Section::Coordinates | Section::Inputs => {
            parse_list(input, &word, parse_name).map(|(names, span)| SectionValue::Names(names, span))
        }
        Section::Parameters => parse_list(input, &word, parse_param).map(|(params, _)| SectionValue::Params(params)),
        Section::Forces | Section::Constraints | Section::VelocityConstraints => {
            parse_list(input, &word, |i| i.parse::<Expr>()).map(|(exprs, span)| SectionValue::Exprs(exprs, span))
        }
        Section::Kinetic | Section::Potential | Section::Dissipation | Section::Power | Section::Baumgarte => {
            input.parse().map(|e| SectionValue::Expr(Box::new(e)))
        }
    };
    let value = value.unwrap_or_else(|e| {
        cx.push(e);
        recover(input);
        SectionValue::Invalid
    });
    Ok(Some(SectionItem { keyword, section, value }))
}

pub(crate) fn parse_name(input: ParseStream<'_>) -> syn::Result<NameDecl> {
    Ok(NameDecl { attrs: input.call(Attribute::parse_outer)?, name: input.parse()? })
}

pub(crate) fn parse_param(input: ParseStream<'_>) -> syn::Result<ParamDecl> {
    let attrs = input.call(Attribute::parse_outer)?;
    let name: Ident = input.parse()?;
    let default = if input.peek(Token![=]) {
        input.parse::<Token![=]>()?;
        Some(input.parse::<Expr>()?)
    } else {
        None
    };
    Ok(ParamDecl { attrs, name, default })
}

pub(crate) fn parse_list<T>(
    input: ParseStream<'_>,
    word: &str,
    item: fn(ParseStream<'_>) -> syn::Result<T>,
) -> syn::Result<(Vec<T>, Span)> {
    if !input.peek(syn::token::Bracket) {
        return Err(syn::Error::new(
            input.span(),
            format!("expected a list in brackets after `{word}:`, such as `[a, b]`"),
        ));
    }
    let content;
    let bracket = bracketed!(content in input);
    let list = Punctuated::<T, Token![,]>::parse_terminated_with(&content, item)?;
    Ok((list.into_iter().collect(), bracket.span.join()))
}
