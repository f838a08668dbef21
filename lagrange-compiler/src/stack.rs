//! Stack for the recursive passes: every expansion runs on a stack grown to fit its input, so that the nesting
//! of a declaration is limited by memory, not by a fixed depth.
//!
//! syn's parser recurses once per group and prefix operator, the drop, clone and printing of its syntax trees once
//! per level of the tree (a chain `a + b + c` is a left-deep tree), and the lowering, the symbolic engine and the
//! printers once per level of the expression or of its nested functions. None of these can be bounded by a small
//! constant depth without refusing what rustc accepts, so the stack is sized from an upper bound on the depth of
//! any syntax tree the input can produce ([`levels`]) before anything parses it, as rustc grows its own stack
//! (with the same crate).
//!
//! Invariants: [`levels`] is computed by a loop, without recursion; it bounds the depth of every expression tree
//! syn can build from the tokens; an input whose bound needs more stack than [`MAX_STACK`] is refused with an
//! error at its deepest token instead of running out of memory.

use proc_macro2::{Span, TokenStream, TokenTree};

/// The stack every expansion may use besides its nesting: the pipeline's own frames, at any depth of the caller.
const BASE: usize = 2 << 20;

/// The stack one level of nesting may take in the hungriest pass of an unoptimised build, with room: measured
/// below 8 KiB per level of parentheses, calls, method chains and operator chains at 10,000 levels (see the depth
/// tests in `tests/depth.rs`), doubled.
pub(crate) const PER_LEVEL: usize = 16 << 10;

/// The largest stack an expansion may ask for, 4 GiB: about 260,000 levels.
pub(crate) const MAX_STACK: usize = 4 << 30;

/// An upper bound on the depth of any syntax tree syn can build from `tokens`, and the innermost group on the
/// path that reaches it.
///
/// Within one group, an expression never spans a top-level `,` or `;`, and a path down its tree takes at most one
/// node per token of the group's own run before it enters a nested group, from which it never comes back; so the
/// bound of a group is its longest run between separators plus the largest bound of the groups inside it.
pub(crate) fn levels(tokens: &TokenStream) -> (usize, Span) {
    // Each entry: a group's remaining tokens, the current and the longest run of its own tokens, and the largest
    // bound of the groups inside it with the span that reaches it.
    struct Frame {
        iter: proc_macro2::token_stream::IntoIter,
        span: Span,
        run: usize,
        longest: usize,
        inner: usize,
        inner_span: Option<Span>,
    }
    let frame = |iter, span| Frame { iter, span, run: 0, longest: 0, inner: 0, inner_span: None };
    let mut stack = vec![frame(tokens.clone().into_iter(), Span::call_site())];
    loop {
        let Some(top) = stack.last_mut() else { unreachable!("the root frame is popped only by the return below") };
        match top.iter.next() {
            Some(TokenTree::Punct(p)) if matches!(p.as_char(), ',' | ';') => {
                top.longest = top.longest.max(top.run);
                top.run = 0;
            }
            Some(TokenTree::Group(g)) => {
                top.run += 1;
                stack.push(frame(g.stream().into_iter(), g.span_open()));
            }
            Some(_) => top.run += 1,
            None => {
                let Some(done) = stack.pop() else { unreachable!("the loop holds a frame") };
                let bound = done.longest.max(done.run).saturating_add(done.inner);
                let span = done.inner_span.unwrap_or(done.span);
                match stack.last_mut() {
                    Some(parent) if bound > parent.inner => {
                        parent.inner = bound;
                        parent.inner_span = Some(span);
                    }
                    Some(_) => {}
                    None => return (bound, span),
                }
            }
        }
    }
}

/// The stack an input of `levels` levels needs.
pub(crate) fn stack_for(levels: usize) -> usize {
    BASE.saturating_add(levels.saturating_mul(PER_LEVEL))
}

/// Runs `f` on `tokens` on a stack big enough for any syntax tree of `tokens`: on the current one when enough of it is left,
/// otherwise on a new one. An input that would need more than [`MAX_STACK`] is refused: the error says so, at the
/// deepest token.
pub(crate) fn with_stack_for<R>(tokens: TokenStream, f: impl FnOnce(TokenStream) -> R) -> Result<R, syn::Error> {
    let (levels, at) = levels(&tokens);
    let need = stack_for(levels);
    if need > MAX_STACK {
        return Err(syn::Error::new(
            at,
            format!(
                "this declaration nests about {levels} levels deep here, which would need {} MiB of stack to derive: \
                 name inner parts with `let` bindings",
                need >> 20
            ),
        ));
    }
    Ok(stacker::maybe_grow(need, need, || f(tokens)))
}

#[cfg(test)]
mod tests {
    use super::levels;

    #[track_caller]
    fn bound(text: &str) -> usize {
        levels(&text.parse().expect("tokens")).0
    }

    #[test]
    fn the_bound_counts_runs_and_groups() {
        assert_eq!(bound("a"), 1);
        assert_eq!(bound("a + b, c"), 3);
        assert_eq!(bound("a; b + c + d"), 5);
        // `f(x)`: `f` and the group in the outer run, then `x` inside it.
        assert_eq!(bound("f(x)"), 3);
        assert_eq!(bound("((x))"), 3);
        assert_eq!(bound("[a, b + c]"), 4);
        // Trailers after a nested group add to its depth: `((x)).a.b` is Field(Field(Paren(Paren(x)))).
        assert_eq!(bound("((x)).a.b"), 5 + 2);
        let deep = format!("{}x{}", "(".repeat(10_000), ")".repeat(10_000));
        assert_eq!(bound(&deep), 10_001);
    }
}
