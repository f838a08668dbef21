//! The spans of an expression's first and last tokens, found by loops down its left and right spines: errors span
//! an expression without printing it, since printing recurses once per level of a tree that may be as deep as
//! memory allows ([`crate::stack`]).
//!
//! Invariants: no function here recurses; [`spanning`] gives the span syn would give the whole expression.

use proc_macro2::{Punct, Spacing, Span, TokenStream, TokenTree};
use syn::Expr;

/// The spans of the first and last tokens of an expression, found by walking its left and right spines in loops.
pub(crate) fn bounds(expr: &Expr) -> (Span, Span) {
    (first(expr), last(expr))
}

/// Two tokens with the spans of an expression's first and last tokens, which `syn::Error::new_spanned` (and so
/// `Ctxt::error_spanned_by`) turns into the same span as the whole expression, without printing it.
pub(crate) fn spanning(expr: &Expr) -> TokenStream {
    let (start, end) = bounds(expr);
    span_tokens(start, end)
}

/// Two tokens with these spans, for an error spanning from `start` to `end`.
pub(crate) fn span_tokens(start: Span, end: Span) -> TokenStream {
    let token = |span: Span| {
        let mut p = Punct::new('.', Spacing::Alone);
        p.set_span(span);
        TokenTree::Punct(p)
    };
    [token(start), token(end)].into_iter().collect()
}

/// The span of an expression's first token.
pub(crate) fn first(mut e: &Expr) -> Span {
    loop {
        e = match e {
            Expr::Binary(b) => &b.left,
            Expr::MethodCall(m) => &m.receiver,
            Expr::Call(c) => &c.func,
            Expr::Cast(c) => &c.expr,
            Expr::Field(f) => &f.base,
            Expr::Index(i) => &i.expr,
            Expr::Group(g) => &g.expr,
            Expr::Paren(p) => return p.paren_token.span.join(),
            Expr::Unary(u) => return token_span(&u.op),
            Expr::If(i) => return i.if_token.span,
            other => return token_span(other),
        };
    }
}

/// The span of an expression's last token.
pub(crate) fn last(mut e: &Expr) -> Span {
    loop {
        e = match e {
            Expr::Binary(b) => &b.right,
            Expr::Unary(u) => &u.expr,
            Expr::Group(g) => &g.expr,
            // A group is one token tree: its span is the whole group, as when the expression is printed.
            Expr::Paren(p) => return p.paren_token.span.join(),
            Expr::Call(c) => return c.paren_token.span.join(),
            Expr::MethodCall(m) => return m.paren_token.span.join(),
            Expr::Index(i) => return i.bracket_token.span.join(),
            Expr::If(i) => match &i.else_branch {
                Some((_, e)) => e,
                None => return i.then_branch.brace_token.span.join(),
            },
            Expr::Block(b) => return b.block.brace_token.span.join(),
            other => return last_token_span(other),
        };
    }
}

/// The span of the first token of a small syntax node (a literal, a path, an operator).
fn token_span(node: &dyn quote::ToTokens) -> Span {
    node.to_token_stream().into_iter().next().map_or_else(Span::call_site, |t| t.span())
}

/// The span of the last token of a small syntax node.
fn last_token_span(node: &dyn quote::ToTokens) -> Span {
    node.to_token_stream().into_iter().last().map_or_else(Span::call_site, |t| t.span())
}
