//! Parsing a `control_system!` declaration with syn, recovering after an error so that independent mistakes are
//! reported together.
//!
//! Invariants: as for `lagrangian!` ([`crate::parse`], whose header, list, name, parameter and `let` parsers and
//! whose recovery are reused), every syntax error is recorded with the span of the offending tokens; after an error
//! in one item, parsing resumes at the next item, and a recognised section whose value did not parse is kept as
//! [`SectionValue::Invalid`] so it is not also reported missing.

use proc_macro2::{TokenStream, TokenTree};
use syn::parse::{ParseStream, Parser};
use syn::{Attribute, Expr, Ident, LitInt, Token};

use super::ast::{Declaration, Item, PlayerGroup, SectionItem, SectionValue};
use super::symbol::{LAGRANGIAN_SECTIONS, Section};
use crate::ast::NameDecl;
use crate::ctxt::{Ctxt, closest, name_list};
use crate::parse::{
    at_item_start, parse_body, parse_header, parse_let, parse_list, parse_name, parse_param, recover, skip_rest,
};

/// Parses the input of `control_system!`. Returns `None` only when not even the struct header could be read.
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
                format!("expected the body of `{name}` in braces: `struct {name} {{ states: [...], ... }}`"),
            );
            skip_rest(input);
            return Some(decl);
        }
    };
    parse_items(&body, &mut decl, cx);
    if !input.is_empty() {
        let rest: TokenStream = input.parse().unwrap_or_default();
        cx.error_spanned_by(
            rest,
            "unexpected tokens after the declaration: `control_system!` takes exactly one struct",
        );
    }
    Some(decl)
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
            SectionValue::Length(lit) => lit.span(),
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

/// Parses `keyword: value`. An unknown keyword is recorded and its value skipped, returning `Ok(None)`; a known
/// keyword whose value does not parse gives [`SectionValue::Invalid`] after recording the error.
fn parse_section(input: ParseStream<'_>, decl: &mut Declaration, cx: &Ctxt) -> syn::Result<Option<SectionItem>> {
    let keyword: Ident = input
        .parse()
        .map_err(|e| syn::Error::new(e.span(), "expected a section such as `dynamics: [...]` or a `let` binding"))?;
    let word = keyword.to_string();
    let Some(section) = Section::from_keyword(&word) else {
        let keywords = Section::ALL.map(Section::keyword);
        let guess = closest(&word, keywords);
        let hint = match (guess, LAGRANGIAN_SECTIONS.iter().find(|(w, _)| *w == word)) {
            (_, Some((_, instead))) => format!(": {instead}"),
            (Some(s), None) => format!("; did you mean `{s}`?"),
            (None, None) => format!("; the sections are {}", name_list(&keywords)),
        };
        cx.error(keyword.span(), format!("unknown section `{word}`{hint}"));
        let meant = guess.and_then(Section::from_keyword).or(match word.as_str() {
            "coordinates" => Some(Section::States),
            "kinetic" | "potential" => Some(Section::Dynamics),
            _ => None,
        });
        decl.unknown_sections.push((keyword, meant));
        recover(input);
        return Ok(None);
    };
    input.parse::<Token![:]>().map_err(|e| syn::Error::new(e.span(), format!("expected `:` after `{word}`")))?;
    let value = match section {
        Section::States => parse_list(input, &word, parse_name).map(|(names, span)| SectionValue::Names(names, span)),
        Section::Inputs => parse_list(input, &word, parse_input).map(|(items, span)| inputs_value(items, span, cx)),
        Section::Parameters => parse_list(input, &word, parse_param).map(|(params, _)| SectionValue::Params(params)),
        Section::Dynamics => {
            parse_list(input, &word, <Expr as syn::parse::Parse>::parse).map(|(e, span)| SectionValue::Exprs(e, span))
        }
        Section::Brackets => parse_length(input),
    };
    let value = value.unwrap_or_else(|e| {
        cx.push(e);
        recover(input);
        SectionValue::Invalid
    });
    Ok(Some(SectionItem { keyword, section, value }))
}

/// Parses the value of `brackets:`, an integer literal.
fn parse_length(input: ParseStream<'_>) -> syn::Result<SectionValue> {
    if input.peek(syn::LitInt) {
        return input.parse::<LitInt>().map(SectionValue::Length);
    }
    let message = "expected the longest bracket length as an integer literal, such as `brackets: 2`";
    match input.parse::<Expr>() {
        Ok(e) => Err(syn::Error::new_spanned(&e, message)),
        Err(e) => Err(syn::Error::new(e.span(), message)),
    }
}

/// One entry of the `inputs` list: an input `u`, or a player's group `player: [u1, u2]`.
enum InputEntry {
    Name(NameDecl),
    /// A group and the attributes written before it, which are an error (reported with the context).
    Group(Vec<Attribute>, PlayerGroup),
}

/// Parses one entry of the `inputs` list.
fn parse_input(input: ParseStream<'_>) -> syn::Result<InputEntry> {
    let attrs = input.call(Attribute::parse_outer)?;
    let name: Ident = input.parse()?;
    if !input.peek(Token![:]) {
        return Ok(InputEntry::Name(NameDecl { attrs, name }));
    }
    input.parse::<Token![:]>()?;
    let (inputs, span) = parse_list(input, &name.to_string(), parse_name)?;
    Ok(InputEntry::Group(attrs, PlayerGroup { name, inputs, span, implicit: false }))
}

/// The value of the `inputs` section: plain names, or the players' groups when any entry is a group, in which
/// case a bare name is reported and kept as a group of its own.
fn inputs_value(entries: Vec<InputEntry>, span: proc_macro2::Span, cx: &Ctxt) -> SectionValue {
    let grouped = entries.iter().find_map(|e| match e {
        InputEntry::Group(_, g) => Some(g.name.to_string()),
        InputEntry::Name(_) => None,
    });
    let Some(example) = grouped else {
        // No groups: plain inputs, unchanged.
        let names = entries.into_iter().filter_map(|e| if let InputEntry::Name(n) = e { Some(n) } else { None });
        return SectionValue::Names(names.collect(), span);
    };
    let groups = entries
        .into_iter()
        .map(|entry| match entry {
            InputEntry::Group(attrs, group) => {
                if let Some(attr) = attrs.first() {
                    cx.error_spanned_by(
                        attr,
                        format!("attributes go on the inputs of player `{}`, not on the player", group.name),
                    );
                }
                group
            }
            InputEntry::Name(n) => {
                cx.error(
                    n.name.span(),
                    format!(
                        "input `{0}` belongs to no player: when the inputs are grouped by player, every input is in \
                         a group, such as `{example}: [{0}]`",
                        n.name
                    ),
                );
                PlayerGroup { name: n.name.clone(), span: n.name.span(), inputs: vec![n], implicit: true }
            }
        })
        .collect();
    SectionValue::Players(groups, span)
}
