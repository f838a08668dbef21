//! Guards against inputs nested so deeply that a recursive pass would overflow the compiler's stack: a check of
//! the raw tokens before syn parses them (groups in groups, runs of prefix operators), and a check of each parsed
//! expression before any pass walks it. Both are loops with explicit stacks, never recursion.
//!
//! Invariants: after both checks, every expression a pass recurses into is at most [`MAX_DEPTH`] levels deep,
//! where a link of a `+`/`-` chain does not count (the lowering sums such chains in a loop, so a potential of
//! ten thousand terms is fine); the first and last tokens of any expression are found without printing it
//! ([`bounds`]), since printing recurses too.

use proc_macro2::{Punct, Spacing, Span, TokenStream, TokenTree};
use syn::{BinOp, Expr};

/// The deepest nesting of groups, prefix operators or subexpressions a declaration may have: far beyond what a
/// written or generated mechanical expression needs, far below what overflows the stack of a debug build.
pub(crate) const MAX_DEPTH: usize = 128;

/// The message of an input nested deeper than [`MAX_DEPTH`].
pub(crate) fn too_deep() -> String {
    format!(
        "this expression is nested more than {MAX_DEPTH} levels deep, more than lagrange can derive without risking \
         a stack overflow: name inner parts with `let` bindings"
    )
}

/// The first place in `tokens` nested deeper than [`MAX_DEPTH`]: a group, or a run of prefix operators.
pub(crate) fn too_deep_tokens(tokens: TokenStream) -> Option<Span> {
    // Each entry is a group's tokens still to visit, at its depth.
    let mut stack: Vec<(proc_macro2::token_stream::IntoIter, usize)> = vec![(tokens.into_iter(), 0)];
    let mut prefix_run = 0usize;
    while let Some((iter, depth)) = stack.last_mut() {
        let depth = *depth;
        let Some(tree) = iter.next() else {
            stack.pop();
            continue;
        };
        match tree {
            TokenTree::Group(g) => {
                prefix_run = 0;
                if depth + 1 > MAX_DEPTH {
                    return Some(g.span_open());
                }
                stack.push((g.stream().into_iter(), depth + 1));
            }
            TokenTree::Punct(p) if matches!(p.as_char(), '-' | '!' | '*' | '&') => {
                prefix_run += 1;
                if prefix_run > MAX_DEPTH {
                    return Some(p.span());
                }
            }
            _ => prefix_run = 0,
        }
    }
    None
}

/// The depth of an expression, not counting the links of `+`/`-` chains, or `None` once it exceeds [`MAX_DEPTH`].
pub(crate) fn depth(expr: &Expr) -> Option<usize> {
    let mut deepest = 0;
    let mut stack = vec![(expr, 0usize)];
    while let Some((e, d)) = stack.pop() {
        if d > MAX_DEPTH {
            return None;
        }
        deepest = deepest.max(d);
        match e {
            Expr::Binary(b) => {
                let link = usize::from(!matches!(b.op, BinOp::Add(_) | BinOp::Sub(_)));
                stack.push((&b.left, d + link));
                stack.push((&b.right, d + 1));
            }
            Expr::Unary(u) => stack.push((&u.expr, d + 1)),
            Expr::Paren(p) => stack.push((&p.expr, d + 1)),
            Expr::Group(g) => stack.push((&g.expr, d + 1)),
            Expr::Call(c) => {
                stack.push((&c.func, d + 1));
                stack.extend(c.args.iter().map(|a| (a, d + 1)));
            }
            Expr::MethodCall(m) => {
                stack.push((&m.receiver, d + 1));
                stack.extend(m.args.iter().map(|a| (a, d + 1)));
            }
            Expr::If(i) => {
                stack.push((&i.cond, d + 1));
                stack.extend(block_exprs(&i.then_branch).map(|e| (e, d + 1)));
                if let Some((_, e)) = &i.else_branch {
                    stack.push((e, d + 1));
                }
            }
            Expr::Block(b) => stack.extend(block_exprs(&b.block).map(|e| (e, d + 1))),
            Expr::Cast(c) => stack.push((&c.expr, d + 1)),
            Expr::Field(f) => stack.push((&f.base, d + 1)),
            Expr::Index(i) => {
                stack.push((&i.expr, d + 1));
                stack.push((&i.index, d + 1));
            }
            // Other syntax is rejected by the lowering at its first token, without walking into it.
            _ => {}
        }
    }
    Some(deepest)
}

/// The expressions of a block's statements (a branch of an `if`).
fn block_exprs(block: &syn::Block) -> impl Iterator<Item = &Expr> {
    block.stmts.iter().filter_map(|s| match s {
        syn::Stmt::Expr(e, _) => Some(e),
        _ => None,
    })
}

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
