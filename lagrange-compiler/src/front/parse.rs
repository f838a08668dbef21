//! Parsing a declaration with syn, recovering after an error so that independent mistakes are reported together.
//!
//! Invariants: every syntax error is recorded in the context with the span of the offending tokens; after an error
//! in one item, parsing resumes at the next item (a top-level `,` or `;`, or the start of a section `name:` or of a
//! `let`), so the returned declaration holds every item that parsed, and a recognised section whose value did not
//! parse is kept as [`SectionValue::Invalid`] so it is not also reported missing. The parser knows a macro only
//! through its [`Vocabulary`].

use proc_macro2::{Span, TokenStream, TokenTree};
use syn::parse::{ParseStream, Parser};
use syn::punctuated::Punctuated;
use syn::{Attribute, Expr, Ident, LitInt, Token, Visibility, braced, bracketed};

use super::ast::{Declaration, Item, Let, NameDecl, ParamDecl, PlayerGroup, SectionItem, SectionValue};
use super::{ValueKind, Vocabulary, depth};
use crate::ctxt::{Ctxt, closest, name_list};

/// Parses the input of a declaration macro. Returns `None` only when not even the struct header could be read.
pub(crate) fn parse_declaration<S: Vocabulary>(input: TokenStream, cx: &Ctxt) -> Option<Declaration<S>> {
    let parser = |input: ParseStream<'_>| Ok(parse_inner(input, cx));
    match parser.parse2(input) {
        Ok(decl) => decl,
        Err(e) => {
            cx.push(e);
            None
        }
    }
}

/// Parses `#[attrs] pub struct Name`, rejecting generic parameters.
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

fn parse_inner<S: Vocabulary>(input: ParseStream<'_>, cx: &Ctxt) -> Option<Declaration<S>> {
    let (attrs, vis, name) = match parse_header(input) {
        Ok(h) => h,
        Err(e) => {
            cx.push(e);
            skip_rest(input);
            return None;
        }
    };
    let attrs = take_allowed_warnings(attrs, cx);
    let mut decl = Declaration { attrs, vis, name, items: Vec::new(), unknown_sections: Vec::new() };
    let body = match parse_body(input) {
        Ok(body) => body,
        Err(e) => {
            let name = &decl.name;
            cx.error(
                e.span(),
                format!("expected the body of `{name}` in braces: `struct {name} {{ {} }}`", S::BODY_EXAMPLE),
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
            format!("unexpected tokens after the declaration: `{}` takes exactly one struct", S::MACRO),
        );
    }
    Some(decl)
}

/// The struct's attributes without the kinds of lagrange warning it silences, `#[allow(lagrange::unused_let)]`,
/// which are recorded in `cx` instead: rustc knows no tool `lagrange`, so they must not reach the generated struct.
/// An unknown kind is an error at its name.
fn take_allowed_warnings(attrs: Vec<Attribute>, cx: &Ctxt) -> Vec<Attribute> {
    use crate::ctxt::Warning;
    let mut kept = Vec::with_capacity(attrs.len());
    for attr in attrs {
        let lints = attr
            .path()
            .is_ident("allow")
            .then(|| attr.parse_args_with(Punctuated::<syn::Path, Token![,]>::parse_terminated).ok())
            .flatten();
        let Some(lints) = lints else {
            kept.push(attr);
            continue;
        };
        let ours = |p: &syn::Path| p.segments.len() == 2 && p.segments[0].ident == "lagrange";
        if !lints.iter().any(ours) {
            kept.push(attr);
            continue;
        }
        let mut others = Vec::new();
        for lint in lints {
            if !ours(&lint) {
                others.push(lint);
                continue;
            }
            let name = &lint.segments[1].ident;
            match Warning::ALL.iter().find(|w| name == w.name()) {
                Some(kind) => cx.allow(*kind),
                None => {
                    let names: Vec<&str> = Warning::ALL.iter().map(|w| w.name()).collect();
                    let hint = closest(&name.to_string(), names.iter().copied())
                        .map(|b| format!("; did you mean `lagrange::{b}`?"))
                        .unwrap_or_default();
                    cx.error(
                        name.span(),
                        format!("unknown lagrange warning `{name}`{hint} (the warnings are {})", name_list(&names)),
                    );
                }
            }
        }
        if !others.is_empty() {
            let span = attr.pound_token.span;
            kept.push(syn::parse_quote_spanned!(span=> #[allow(#(#others),*)]));
        }
    }
    kept
}

/// The contents of the braces after the header.
pub(crate) fn parse_body<'a>(input: ParseStream<'a>) -> syn::Result<syn::parse::ParseBuffer<'a>> {
    let content;
    braced!(content in input);
    Ok(content)
}

/// Consumes the rest of the input.
pub(crate) fn skip_rest(input: ParseStream<'_>) {
    while !input.is_empty() {
        if input.parse::<TokenTree>().is_err() {
            break;
        }
    }
}

/// Whether the input is at the start of an item: `let` or a section keyword followed by a single `:`.
fn at_item_start(input: ParseStream<'_>) -> bool {
    input.peek(Token![let]) || (input.peek(Ident) && input.peek2(Token![:]) && !input.peek2(Token![::]))
}

/// Skips tokens to the next item: past a top-level `,` or `;`, or up to the start of a section or `let`.
fn recover(input: ParseStream<'_>) {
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

/// The span of the last token of an expression, where a missing `,` or `;` belongs.
fn end_span(expr: &Expr) -> Span {
    depth::last(expr)
}

/// The one item loop: sections and `let` bindings until the end of the body.
fn parse_items<S: Vocabulary>(input: ParseStream<'_>, decl: &mut Declaration<S>, cx: &Ctxt) {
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
            SectionValue::Length(lit) => lit.span(),
            // The closing bracket of a list is where a missing `,` belongs.
            SectionValue::Names(..)
            | SectionValue::Params(..)
            | SectionValue::Exprs(..)
            | SectionValue::Players(..) => section.close.unwrap_or_else(|| section.keyword.span()),
            // The error is reported and the input already skipped to the next item.
            SectionValue::Invalid => {
                decl.items.push(Item::Section(section));
                continue;
            }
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

fn parse_let(input: ParseStream<'_>, cx: &Ctxt) -> syn::Result<Let> {
    input.parse::<Token![let]>()?;
    let name: Ident = input.parse().map_err(|e| syn::Error::new(e.span(), "expected a name after `let`"))?;
    if input.peek(Token![:]) {
        return Err(syn::Error::new(
            input.span(),
            "a `let` binding takes no type: every binding is a scalar expression",
        ));
    }
    input.parse::<Token![=]>().map_err(|e| syn::Error::new(e.span(), format!("expected `=` after `let {name}`")))?;
    let expr = input.parse()?;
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
fn parse_section<S: Vocabulary>(
    input: ParseStream<'_>,
    decl: &mut Declaration<S>,
    cx: &Ctxt,
) -> syn::Result<Option<SectionItem<S>>> {
    let keyword: Ident = input.parse().map_err(|e| {
        syn::Error::new(e.span(), format!("expected a section such as {} or a `let` binding", S::ITEM_EXAMPLE))
    })?;
    let word = keyword.to_string();
    let Some(section) = S::from_keyword(&word) else {
        let keywords: Vec<&str> = S::ALL.iter().map(|s| s.keyword()).collect();
        let guess = closest(&word, keywords.iter().copied());
        let foreign = S::foreign(&word);
        let hint = match (guess, foreign) {
            (_, Some((instead, _))) => format!(": {instead}"),
            (Some(s), None) => format!("; did you mean `{s}`?"),
            (None, None) => format!("; the sections are {}", name_list(&keywords)),
        };
        cx.error(keyword.span(), format!("unknown section `{word}`{hint}"));
        let meant = guess.and_then(S::from_keyword).or(foreign.and_then(|(_, meant)| meant));
        decl.unknown_sections.push((keyword, meant));
        recover(input);
        return Ok(None);
    };
    if input.peek(Token![=]) && !input.peek(Token![==]) {
        // `kinetic = …` from assignment-minded languages: say how to write it, and read the value anyway, so the
        // section counts as present and no "missing section" follows.
        let eq: Token![=] = input.parse()?;
        cx.error(eq.span, format!("sections are written with a colon: `{word}: …`, not `{word} = …`"));
    } else {
        input.parse::<Token![:]>().map_err(|e| syn::Error::new(e.span(), format!("expected `:` after `{word}`")))?;
    }
    // The closing bracket of a list value, read ahead without consuming it.
    let close = input
        .peek(syn::token::Bracket)
        .then(|| input.fork().parse::<proc_macro2::Group>().ok())
        .flatten()
        .map(|g| g.span_close());
    let value = match section.value_kind() {
        ValueKind::Names => parse_list(input, &word, parse_name).map(|(names, span)| SectionValue::Names(names, span)),
        ValueKind::GroupedNames => {
            parse_list(input, &word, parse_input).map(|(items, span)| inputs_value(items, span, cx))
        }
        ValueKind::Params => parse_list(input, &word, parse_param).map(|(params, _)| SectionValue::Params(params)),
        ValueKind::Exprs => parse_list(input, &word, |i| i.parse::<Expr>())
            .map(|(exprs, span)| SectionValue::Exprs(exprs.into_iter().collect(), span)),
        ValueKind::Expr => input.parse().map(|e| SectionValue::Expr(Box::new(e))),
        ValueKind::Length => parse_length(input, section),
    };
    let value = value.unwrap_or_else(|e| {
        cx.push(e);
        recover(input);
        SectionValue::Invalid
    });
    Ok(Some(SectionItem { keyword, section, value, close }))
}

fn parse_name(input: ParseStream<'_>) -> syn::Result<NameDecl> {
    let _attrs = input.call(Attribute::parse_outer)?;
    Ok(NameDecl { name: input.parse()? })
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

fn parse_list<T>(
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

/// Parses an integer literal, such as the value of `brackets:`.
fn parse_length<S: Vocabulary>(input: ParseStream<'_>, section: S) -> syn::Result<SectionValue> {
    if input.peek(syn::LitInt) {
        return input.parse::<LitInt>().map(SectionValue::Length);
    }
    let message = format!(
        "expected {} as an integer literal, such as `{}`",
        section.meaning(),
        section.example().trim_end_matches(',')
    );
    match input.parse::<Expr>() {
        Ok(e) => Err(syn::Error::new_spanned(&e, message)),
        Err(e) => Err(syn::Error::new(e.span(), message)),
    }
}

/// One entry of a list of names that may be grouped: a name `u`, or a player's group `player: [u1, u2]`.
enum InputEntry {
    Name(NameDecl),
    /// A group and the attributes written before it, which are an error (reported with the context).
    Group(Vec<Attribute>, PlayerGroup),
}

/// Parses one entry of a list of names that may be grouped.
fn parse_input(input: ParseStream<'_>) -> syn::Result<InputEntry> {
    let attrs = input.call(Attribute::parse_outer)?;
    let name: Ident = input.parse()?;
    if !input.peek(Token![:]) {
        // As for every declared name, attributes are accepted and read by nothing yet.
        let _ = attrs;
        return Ok(InputEntry::Name(NameDecl { name }));
    }
    input.parse::<Token![:]>()?;
    let (inputs, span) = parse_list(input, &name.to_string(), parse_name)?;
    Ok(InputEntry::Group(attrs, PlayerGroup { name, inputs, span, implicit: false }))
}

/// The value of a list of names that may be grouped: plain names, or the players' groups when any entry is a
/// group, in which case a bare name is reported and kept as a group of its own.
fn inputs_value(entries: Vec<InputEntry>, span: Span, cx: &Ctxt) -> SectionValue {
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
    SectionValue::Players(groups)
}
