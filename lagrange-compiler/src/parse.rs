//! Parsing a declaration with syn, recovering after an error so that independent mistakes are reported together.
//!
//! Invariants: every syntax error is recorded in the context with the span of the offending token; after an error
//! in one item, parsing resumes at the next top-level `,` or `;`, so the returned declaration holds every item
//! that parsed.

use proc_macro2::{TokenStream, TokenTree};
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::{Attribute, Expr, Ident, Token, Visibility, braced, bracketed};

use crate::ast::{Declaration, Item, Let, NameDecl, ParamDecl, SectionItem, SectionValue};
use crate::ctxt::{Ctxt, closest};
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

fn parse_inner(input: ParseStream<'_>, cx: &Ctxt) -> Option<Declaration> {
    let header = (|| -> syn::Result<_> {
        let attrs = input.call(Attribute::parse_outer)?;
        let vis: Visibility = input.parse()?;
        input.parse::<Token![struct]>().map_err(|e| {
            syn::Error::new(e.span(), "expected `struct`: a declaration reads `pub struct Name { ... }`")
        })?;
        let name: Ident = input.parse()?;
        if input.peek(Token![<]) {
            return Err(syn::Error::new(
                input.span(),
                "generic parameters are not accepted: the generated struct is generic over its scalar type already",
            ));
        }
        Ok((attrs, vis, name))
    })();
    let (attrs, vis, name) = match header {
        Ok(h) => h,
        Err(e) => {
            cx.push(e);
            skip_rest(input);
            return None;
        }
    };
    let body = match parse_body(input) {
        Ok(body) => body,
        Err(e) => {
            cx.error(
                e.span(),
                format!("expected the body of `{name}` in braces: `struct {name} {{ coordinates: [...], ... }}`"),
            );
            skip_rest(input);
            return Some(Declaration { attrs, vis, name, items: Vec::new() });
        }
    };
    let items = parse_items(&body, cx);
    if let Ok(tt) = input.parse::<TokenTree>() {
        cx.error(tt.span(), "unexpected tokens after the declaration: `lagrangian!` takes exactly one struct");
        skip_rest(input);
    }
    Some(Declaration { attrs, vis, name, items })
}

fn parse_body<'a>(input: ParseStream<'a>) -> syn::Result<syn::parse::ParseBuffer<'a>> {
    let content;
    braced!(content in input);
    Ok(content)
}

fn skip_rest(input: ParseStream<'_>) {
    while !input.is_empty() {
        if input.parse::<TokenTree>().is_err() {
            break;
        }
    }
}

/// Skips tokens up to and including the next top-level `terminator` (`,` or `;`).
fn skip_past(input: ParseStream<'_>, semicolon: bool) {
    while !input.is_empty() {
        let done = if semicolon { input.peek(Token![;]) } else { input.peek(Token![,]) };
        let _ = input.parse::<TokenTree>();
        if done {
            break;
        }
    }
}

fn parse_items(input: ParseStream<'_>, cx: &Ctxt) -> Vec<Item> {
    let mut items = Vec::new();
    while !input.is_empty() {
        if input.peek(Token![let]) {
            match parse_let(input) {
                Ok(item) => items.push(Item::Let(item)),
                Err(e) => {
                    cx.push(e);
                    skip_past(input, true);
                }
            }
            continue;
        }
        match parse_section(input, cx) {
            Ok(Some(item)) => items.push(Item::Section(item)),
            Ok(None) => {}
            Err(e) => {
                cx.push(e);
                skip_past(input, false);
                continue;
            }
        }
        if input.is_empty() {
            break;
        }
        if let Err(e) = input.parse::<Token![,]>() {
            cx.error(e.span(), "expected `,` after the section");
            skip_past(input, false);
        }
    }
    items
}

fn parse_let(input: ParseStream<'_>) -> syn::Result<Let> {
    input.parse::<Token![let]>()?;
    let name: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), "expected a name after `let`"))?;
    if input.peek(Token![:]) {
        return Err(syn::Error::new(
            input.span(),
            "a `let` binding takes no type: every binding is a scalar expression",
        ));
    }
    input.parse::<Token![=]>()?;
    let expr: Expr = input.parse()?;
    input
        .parse::<Token![;]>()
        .map_err(|e| syn::Error::new(e.span(), format!("expected `;` after `let {name} = ...`")))?;
    Ok(Let { name, expr })
}

/// Parses `keyword: value`. An unknown keyword is recorded and its value skipped, returning `Ok(None)`.
fn parse_section(input: ParseStream<'_>, cx: &Ctxt) -> syn::Result<Option<SectionItem>> {
    let keyword: Ident = input.parse().map_err(|e| {
        syn::Error::new(e.span(), "expected a section such as `kinetic: <expression>` or a `let` binding")
    })?;
    let word = keyword.to_string();
    let Some(section) = Section::from_keyword(&word) else {
        let keywords = Section::ALL.map(Section::keyword);
        let hint = match closest(&word, keywords) {
            Some(s) => format!("; did you mean `{s}`?"),
            None => format!("; the sections are {}", crate::ctxt::name_list(&keywords)),
        };
        cx.error(keyword.span(), format!("unknown section `{word}`{hint}"));
        skip_past_value(input);
        return Ok(None);
    };
    input.parse::<Token![:]>().map_err(|e| syn::Error::new(e.span(), format!("expected `:` after `{word}`")))?;
    let value = match section {
        Section::Coordinates => SectionValue::Names(parse_list(input, &word, parse_name)?),
        Section::Parameters => SectionValue::Params(parse_list(input, &word, parse_param)?),
        Section::Kinetic | Section::Potential | Section::Dissipation => SectionValue::Expr(Box::new(input.parse()?)),
    };
    Ok(Some(SectionItem { keyword, section, value }))
}

fn parse_name(input: ParseStream<'_>) -> syn::Result<NameDecl> {
    Ok(NameDecl { attrs: input.call(Attribute::parse_outer)?, name: input.parse()? })
}

fn parse_param(input: ParseStream<'_>) -> syn::Result<ParamDecl> {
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

/// Skips the value of an unknown section, up to (not including) the next top-level `,`.
fn skip_past_value(input: ParseStream<'_>) {
    while !input.is_empty() && !input.peek(Token![,]) {
        let _ = input.parse::<TokenTree>();
    }
}

fn parse_list<T>(
    input: ParseStream<'_>,
    word: &str,
    item: fn(ParseStream<'_>) -> syn::Result<T>,
) -> syn::Result<Vec<T>> {
    if !input.peek(syn::token::Bracket) {
        return Err(syn::Error::new(
            input.span(),
            format!("expected a list in brackets after `{word}:`, such as `[a, b]`"),
        ));
    }
    let content;
    bracketed!(content in input);
    let list = Punctuated::<T, Token![,]>::parse_terminated_with(&content, item)?;
    Ok(list.into_iter().collect())
}
