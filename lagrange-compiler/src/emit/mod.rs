//! The shared emission of every declaration macro: straight-line programs written as Rust statements, with
//! hygienic locals, one `sin_cos` per angle and each common subexpression once.
//!
//! Invariants of the emitted code: it reaches the runtime and nalgebra only through absolute paths under the
//! configured crate path (`::lagrange::__private` by default), so user code may shadow any name; every local it
//! introduces has `Span::mixed_site()` hygiene and a name distinct from every other local; it allocates nothing on
//! the heap.

use proc_macro2::{Delimiter, Group, Ident, Punct, Spacing, Span, TokenStream, TokenTree};
use quote::{format_ident, quote};

use crate::hash::{FxHashMap, FxHashSet};
use crate::program::{Node, NodeId, Program};
use crate::symbolic::Var;

pub(crate) mod derivatives;
pub(crate) mod dynamics;
pub(crate) mod load;
pub(crate) mod mechanical;
pub(crate) mod shell;
pub(crate) mod table;

/// Hands out distinct hygienic identifiers.
struct Locals {
    taken: FxHashSet<String>,
}

impl Locals {
    fn new(arguments: &[&str]) -> Locals {
        let mut taken: FxHashSet<String> = arguments.iter().map(|s| format!("__{s}")).collect();
        taken.insert("self".to_owned());
        Locals { taken }
    }

    fn fresh(&mut self, base: &str) -> Ident {
        self.fresh_with(format_args!("{base}"))
    }

    /// [`Locals::fresh`] of a base given as format arguments, such as `x{k}` for the k-th temporary.
    ///
    /// Why it is fast: the name is formatted once, straight after the prefix, and the string moves into the set
    /// of taken names after the identifier is made from it, one allocation for the name instead of three.
    fn fresh_with(&mut self, base: std::fmt::Arguments<'_>) -> Ident {
        use std::fmt::Write as _;
        // Mixed-site hygiene keeps locals apart from the user's variables but not from the user's constants: a
        // `const g` in scope would turn `let g = …` into a pattern. No one names a constant with two underscores.
        let mut name = String::with_capacity(16);
        name.push_str("__");
        name.write_fmt(base).expect("writing to a String cannot fail");
        while self.taken.contains(&name) {
            name.push('_');
        }
        let ident = Ident::new(&name, Span::mixed_site());
        self.taken.insert(name);
        ident
    }
}

/// The identifier of a function argument or a fixed local, prefixed like every generated local (see
/// `Locals::fresh`).
pub(crate) fn arg(name: &str) -> Ident {
    Ident::new(&format!("__{name}"), Span::mixed_site())
}

/// How a function's program reads its variables.
pub(crate) struct Loads<'a> {
    /// The path of the facade crate.
    pub krate: &'a TokenStream,
    /// The function's argument names, which locals avoid.
    pub arguments: &'a [&'a str],
    /// For each variable, the name of its local and the expression that loads it, such as `("th1", q[0])`.
    pub load: &'a dyn Fn(Var) -> (String, TokenStream),
}

/// Emits the `let` statements of the part of `program` that `outputs` need, and one identifier per output.
///
/// Every local is hygienic and distinct; the sine and cosine of one argument come from one `sin_cos` call.
pub(crate) fn emit_program(program: &Program, outputs: &[NodeId], loads: &Loads<'_>) -> (TokenStream, Vec<Ident>) {
    let name = |v: Var| (loads.load)(v).0;
    let shared = SharedEmission::new(program, &[outputs], loads.krate, loads.arguments, &name);
    shared.function(outputs, loads)
}

/// `{ prefix statements tail }` as one block, built by moving `statements` into it. Interpolating a stream into
/// `quote!` copies each of its tokens, and the statements are most of the generated code, so a function's body is
/// assembled by moves and copied once, when its statements are gathered from the shared emission.
pub(crate) fn block(prefix: TokenStream, statements: TokenStream, tail: TokenStream) -> Group {
    let mut body = prefix;
    body.extend(statements);
    body.extend(tail);
    Group::new(Delimiter::Brace, body)
}

/// The emission of several functions from one program: every node gets one local name and one statement, computed
/// once, and each function emits the statements of the nodes it needs. Variables are loaded per function, since
/// one variable can come from different arguments in different functions.
///
/// Why it is fast: a statement's value is kept as a flat list of tokens, and a function's body is written token by
/// token into one list that becomes its stream at the end. Going through `quote!` per statement built a stream for
/// each `let` and copied every token of the value into it and then again into the body, an allocation per
/// identifier each time; now each output token is cloned once.
pub(crate) struct SharedEmission<'p> {
    program: &'p Program,
    idents: Vec<Option<Ident>>,
    statements: Vec<Option<Statement>>,
    /// For a node computed by a `sin_cos` call, the node of its partner (a sine's cosine or the reverse).
    partner: FxHashMap<usize, usize>,
}

impl<'p> SharedEmission<'p> {
    /// Names and emits every node that any of `uses` (the outputs of each function) needs; locals avoid every
    /// name in `arguments`, and a variable's local is named `name(variable)`.
    pub(crate) fn new(
        program: &'p Program,
        uses: &[&[NodeId]],
        krate: &TokenStream,
        arguments: &[&str],
        name: &dyn Fn(Var) -> String,
    ) -> SharedEmission<'p> {
        let private = quote!(#krate::__private);
        let all: Vec<NodeId> = uses.iter().flat_map(|u| u.iter().copied()).collect();
        let live = program.reachable(&all);
        let mut locals = Locals::new(arguments);
        let mut idents: Vec<Option<Ident>> = vec![None; program.len()];
        let mut statements: Vec<Option<Statement>> = vec![None; program.len()];
        let mut temporaries = 0usize;
        let mut sin_of = FxHashMap::default();
        let mut cos_of = FxHashMap::default();
        for (i, alive) in live.iter().enumerate() {
            match (alive, program.node(NodeId::from_index(i))) {
                (true, Node::Sin(a)) => {
                    sin_of.insert(a, i);
                }
                (true, Node::Cos(a)) => {
                    cos_of.insert(a, i);
                }
                _ => {}
            }
        }
        let mut partner = FxHashMap::default();
        for i in 0..program.len() {
            if !live[i] || idents[i].is_some() {
                continue;
            }
            let node = program.node(NodeId::from_index(i));
            let id = |n: NodeId, idents: &[Option<Ident>]| idents[n.index()].clone().expect("operands come first");
            let statement = match node {
                Node::Var(v) => {
                    idents[i] = Some(locals.fresh(&name(v)));
                    continue;
                }
                Node::Const(bits) => {
                    let ident = locals.fresh_with(format_args!("c{temporaries}"));
                    temporaries += 1;
                    let literal = float_literal(f64::from_bits(bits));
                    let s = Statement {
                        names: Defined::One(i),
                        value: Value::Tokens(tokens(quote!(#private::constant::<T>(#literal)))),
                        typed: true,
                    };
                    idents[i] = Some(ident);
                    s
                }
                Node::Sin(a) | Node::Cos(a) if sin_of.contains_key(&a) && cos_of.contains_key(&a) => {
                    let base = match (program.node(a), &idents[a.index()]) {
                        (Node::Var(_), Some(ident)) => ident.to_string().trim_start_matches("__").to_owned(),
                        _ => format!("x{temporaries}"),
                    };
                    let (s_ident, c_ident) =
                        (locals.fresh_with(format_args!("sin_{base}")), locals.fresh_with(format_args!("cos_{base}")));
                    let x = id(a, &idents);
                    let (si, ci) = (sin_of[&a], cos_of[&a]);
                    idents[si] = Some(s_ident);
                    idents[ci] = Some(c_ident);
                    partner.insert(si, ci);
                    partner.insert(ci, si);
                    let s = Statement {
                        names: Defined::Pair(si, ci),
                        value: Value::Tokens(tokens(quote!(#private::sin_cos(#x)))),
                        typed: false,
                    };
                    // The statement belongs to whichever of the two comes first; the other is its partner.
                    statements[si.min(ci)] = Some(s);
                    continue;
                }
                _ => {
                    let expr = match node {
                        Node::Add(a, b) => Value::Binary('+', a.index(), b.index()),
                        Node::Sub(a, b) => Value::Binary('-', a.index(), b.index()),
                        Node::Mul(a, b) => Value::Binary('*', a.index(), b.index()),
                        Node::Div(a, b) => Value::Binary('/', a.index(), b.index()),
                        Node::Neg(a) => Value::Neg(a.index()),
                        Node::Sin(a) => Value::Tokens(tokens(call(&private, "sin", id(a, &idents)))),
                        Node::Cos(a) => Value::Tokens(tokens(call(&private, "cos", id(a, &idents)))),
                        Node::Tan(a) => Value::Tokens(tokens(call(&private, "tan", id(a, &idents)))),
                        Node::Exp(a) => Value::Tokens(tokens(call(&private, "exp", id(a, &idents)))),
                        Node::Ln(a) => Value::Tokens(tokens(call(&private, "ln", id(a, &idents)))),
                        Node::Sqrt(a) => Value::Tokens(tokens(call(&private, "sqrt", id(a, &idents)))),
                        Node::Powi(a, n) => {
                            let a = id(a, &idents);
                            Value::Tokens(tokens(quote!(#private::ComplexField::powi(#a, #n))))
                        }
                        Node::Powf(a, b) => {
                            let (a, b) = (id(a, &idents), id(b, &idents));
                            Value::Tokens(tokens(quote!(#private::ComplexField::powf(#a, #b))))
                        }
                        Node::Abs(_)
                        | Node::Signum(_)
                        | Node::Asin(_)
                        | Node::Acos(_)
                        | Node::Atan2(..)
                        | Node::Min(..)
                        | Node::Max(..)
                        | Node::Clamp(..)
                        | Node::Select { .. } => Value::Tokens(tokens(
                            crate::program::nonsmooth_expression(node, &private, &|n| id(n, &idents))
                                .unwrap_or_default(),
                        )),
                        Node::Var(_) | Node::Const(_) => Value::Tokens(Vec::new()),
                    };
                    let ident = locals.fresh_with(format_args!("x{temporaries}"));
                    temporaries += 1;
                    let s = Statement { names: Defined::One(i), value: expr, typed: false };
                    idents[i] = Some(ident);
                    s
                }
            };
            statements[i] = Some(statement);
        }
        SharedEmission { program, idents, statements, partner }
    }

    /// The statements one function needs for `outputs`, variables loaded as `loads` says, and the outputs' locals.
    #[must_use]
    pub(crate) fn function(&self, outputs: &[NodeId], loads: &Loads<'_>) -> (TokenStream, Vec<Ident>) {
        let live = self.program.reachable(outputs);
        let (own, body) = self.lines(&live, loads);
        let lines: Vec<&Statement> = body.iter().map(|&(_, line)| self.line(&own, line)).collect();
        let statements = write_statements(&lines, &self.idents);
        (statements, self.locals_of(outputs))
    }

    /// The statements of a function that returns early from blocks nested as a tree (`parents[b]` is block `b`'s
    /// enclosing block, of a smaller index, `None` for the outermost), where block `b` returns the outputs
    /// `steps[b]`: each statement once, in the innermost block that encloses every block needing it, so that a
    /// return from block `b` has run exactly the statements of `b` and of the blocks enclosing it.
    ///
    /// Why: a function returning one of many related results (a robot's link frames, each needing its ancestors'
    /// kinematics) written as one arm per result repeats every shared statement in each arm, quadratic in the links
    /// of a chain; nested blocks write each statement once.
    #[must_use]
    pub(crate) fn nested(&self, steps: &[&[NodeId]], parents: &[Option<usize>], loads: &Loads<'_>) -> Nested {
        debug_assert_eq!(steps.len(), parents.len());
        debug_assert!(parents.iter().enumerate().all(|(b, p)| p.is_none_or(|p| p < b)));
        let mut depth = vec![0usize; parents.len()];
        for b in 0..parents.len() {
            depth[b] = parents[b].map_or(0, |p| depth[p] + 1);
        }
        // The innermost block enclosing both `a` and `b`.
        let meet = |a: Option<usize>, b: usize| -> usize {
            let Some(mut a) = a else { return b };
            let mut b = b;
            while a != b {
                if depth[a] >= depth[b] {
                    a = parents[a].expect("blocks of one tree meet");
                } else {
                    b = parents[b].expect("blocks of one tree meet");
                }
            }
            a
        };
        let mut home: Vec<Option<usize>> = vec![None; self.program.len()];
        for (b, outputs) in steps.iter().enumerate() {
            for o in *outputs {
                home[o.index()] = Some(meet(home[o.index()], b));
            }
        }
        for i in (0..home.len()).rev() {
            if let Some(h) = home[i] {
                for operand in crate::program::operands(self.program.node(NodeId::from_index(i))) {
                    home[operand.index()] = Some(meet(home[operand.index()], h));
                }
            }
        }
        let live: Vec<bool> = home.iter().map(Option::is_some).collect();
        let (own, body) = self.lines(&live, loads);
        let mut by_block: Vec<Vec<&Statement>> = vec![Vec::new(); steps.len()];
        let mut all: Vec<&Statement> = Vec::with_capacity(body.len());
        for &(_, line) in &body {
            let statement = self.line(&own, line);
            let block = match statement.names {
                Defined::One(i) => home[i].expect("a line's node is live"),
                Defined::Pair(s, c) => meet(home[s], home[c].expect("a pair's nodes are live")),
            };
            by_block[block].push(statement);
            all.push(statement);
        }
        let grouped = all.len() > MAX_NESTED_LETS;
        let declarations = if grouped { declarations(&all, &self.idents) } else { TokenStream::new() };
        let blocks = by_block.iter().map(|lines| assignments(lines, &self.idents, grouped)).collect();
        let outputs = steps.iter().map(|outputs| self.locals_of(outputs)).collect();
        Nested { declarations, blocks, outputs }
    }

    /// The locals of `outputs`.
    fn locals_of(&self, outputs: &[NodeId]) -> Vec<Ident> {
        outputs.iter().map(|o| self.idents[o.index()].clone().expect("outputs are live")).collect()
    }

    /// The statement of a line.
    fn line<'s>(&'s self, own: &'s [Statement], line: Line) -> &'s Statement {
        match line {
            Line::Own(k) => &own[k],
            Line::Shared(i) => self.statements[i].as_ref().expect("a shared line has its statement"),
        }
    }

    /// The lines of a function computing the `live` nodes, in order, each with its node: the function's own
    /// statements (the variables' loads, lone trigonometric calls) and the shared emission's.
    fn lines(&self, live: &[bool], loads: &Loads<'_>) -> (Vec<Statement>, Vec<(usize, Line)>) {
        let private = {
            let krate = loads.krate;
            quote!(#krate::__private)
        };
        let trig = if live.iter().filter(|&&l| l).count() > LONG_FUNCTION { Trig::Intrinsic } else { Trig::Runtime };
        // A sine or cosine called alone: the partner of a pair this function does not need, or a node without one.
        let alone = |i: usize| self.partner.get(&i).is_none_or(|&j| !live[j]);
        let singles = (0..live.len())
            .filter(|&i| live[i] && matches!(self.program.node(NodeId::from_index(i)), Node::Sin(_) | Node::Cos(_)))
            .filter(|&i| alone(i))
            .count();
        let single = if singles > MANY_SINGLE_CALLS { Trig::Intrinsic } else { trig };
        // The variables' loads, the single calls of a `sin_cos` pair and, in a long function, every trigonometric
        // call are this function's own; every other statement is borrowed from the shared emission.
        let mut own: Vec<Statement> = Vec::new();
        let mut body: Vec<(usize, Line)> = Vec::new();
        for (i, alive) in live.iter().enumerate() {
            if !alive {
                continue;
            }
            match self.program.node(NodeId::from_index(i)) {
                Node::Var(v) => {
                    let (_, load) = (loads.load)(v);
                    own.push(Statement { names: Defined::One(i), value: Value::Tokens(tokens(load)), typed: false });
                    body.push((i, Line::Own(own.len() - 1)));
                }
                // A sine whose cosine other functions need but this one does not (or the reverse) is one call
                // here: the `sin_cos` statement is for functions that need both.
                node @ (Node::Sin(a) | Node::Cos(a)) if self.partner.get(&i).is_some_and(|&j| !live[j]) => {
                    let x = self.idents[a.index()].clone().expect("operands come first");
                    let function = if matches!(node, Node::Sin(_)) { "sin" } else { "cos" };
                    let value = Value::Tokens(tokens(single.call(&private, function, x)));
                    own.push(Statement { names: Defined::One(i), value, typed: false });
                    body.push((i, Line::Own(own.len() - 1)));
                }
                node @ (Node::Sin(a) | Node::Cos(a)) if (if alone(i) { single } else { trig }) == Trig::Intrinsic => {
                    // The pair's statement sits at the first of the two; the other has none.
                    if let Some(shared) = &self.statements[i] {
                        let x = self.idents[a.index()].clone().expect("operands come first");
                        let function = match (shared.names, node) {
                            (Defined::Pair(..), _) => "sin_cos",
                            (Defined::One(_), Node::Sin(_)) => "sin",
                            (Defined::One(_), _) => "cos",
                        };
                        let value = Value::Tokens(tokens(Trig::Intrinsic.call(&private, function, x)));
                        own.push(Statement { names: shared.names, value, typed: false });
                        body.push((i, Line::Own(own.len() - 1)));
                    }
                }
                _ => {
                    if self.statements[i].is_some() {
                        body.push((i, Line::Shared(i)));
                    }
                }
            }
        }
        (own, body)
    }
}

/// The statements of [`SharedEmission::nested`]: the declarations that go before the outermost block (empty for a
/// short function, whose statements are `let`s), each block's statements and each block's outputs' locals.
pub(crate) struct Nested {
    /// The locals' declarations, for a function beyond [`MAX_NESTED_LETS`] statements.
    pub(crate) declarations: TokenStream,
    /// Each block's statements, in the blocks' order.
    pub(crate) blocks: Vec<TokenStream>,
    /// Each block's outputs' locals.
    pub(crate) outputs: Vec<Vec<Ident>>,
}

/// Where a line of a function's body comes from: its own statements or the shared emission's, by index.
#[derive(Clone, Copy)]
enum Line {
    Own(usize),
    Shared(usize),
}

/// One statement of a function: the locals it defines (one, or a sine and a cosine) and their value.
///
/// Locals and operands are held by node index into the emission's identifiers and cloned only into the bodies:
/// a copy of each statement's tokens kept beside them cost two identifiers and a list per node.
#[derive(Clone)]
struct Statement {
    names: Defined,
    value: Value,
    /// Whether the `let` states the type `T`, which a constant needs for inference.
    typed: bool,
}

/// The locals a statement defines, by node index.
#[derive(Clone, Copy)]
enum Defined {
    /// One local.
    One(usize),
    /// The sine and the cosine of a `sin_cos` call.
    Pair(usize, usize),
}

/// The value of a statement.
#[derive(Clone)]
enum Value {
    /// `a op b` of the nodes' locals, most of every body.
    Binary(char, usize, usize),
    /// `-a`.
    Neg(usize),
    /// Any other value, as its tokens.
    Tokens(Vec<TokenTree>),
}

/// The tokens of a stream, moved out of it.
fn tokens(stream: TokenStream) -> Vec<TokenTree> {
    stream.into_iter().collect()
}

/// A single-character punctuation token, spaced as `quote!` spaces it.
fn punct(c: char) -> TokenTree {
    TokenTree::Punct(Punct::new(c, Spacing::Alone))
}

/// A keyword or type name at the call site, as `quote!` writes it.
fn word(name: &str) -> TokenTree {
    TokenTree::Ident(Ident::new(name, Span::call_site()))
}

/// Beyond this many statements a body declares its locals in groups up front and assigns them after: every `let`
/// opens a lexical scope nested in the previous one, and LLVM writes the debug information of nested scopes
/// recursively, so a default debug build of a body of thousands of `let`s (the linearisation of a 30-link chain)
/// overflowed rustc's stack. Smaller bodies keep one `let` per local, which reads best.
pub(crate) const MAX_NESTED_LETS: usize = 256;

/// How many locals one grouped declaration declares; the scopes nest once per group.
const LOCALS_PER_DECLARATION: usize = 64;

/// The statements as Rust: `let x = v;` each, or, for a long body, the locals declared in groups of
/// [`LOCALS_PER_DECLARATION`] (`let (a, b, …): (T, T, …);`) and then assigned (`a = v;`, `(s, c) = x.sin_cos();`).
///
/// The tokens are exactly those `quote!(let #x = #v;)` and its variants write, pushed into one list: the keyword
/// `let` and the type `T` are made once and cloned, and each value's tokens are cloned once, into the body.
fn write_statements(body: &[&Statement], idents: &[Option<Ident>]) -> TokenStream {
    if body.len() <= MAX_NESTED_LETS {
        return assignments(body, idents, false);
    }
    let mut out = declarations(body, idents);
    out.extend(assignments(body, idents, true));
    out
}

/// A local of a node, as a token.
fn local(idents: &[Option<Ident>], i: usize) -> TokenTree {
    TokenTree::Ident(idents[i].clone().expect("every live node is named"))
}

/// The declarations of the statements' locals in groups of [`LOCALS_PER_DECLARATION`]: `let (a, b, …): (T, T, …);`.
fn declarations(body: &[&Statement], idents: &[Option<Ident>]) -> TokenStream {
    let (let_word, t_word) = (word("let"), word("T"));
    let names: Vec<usize> = body
        .iter()
        .flat_map(|s| match s.names {
            Defined::One(i) => vec![i],
            Defined::Pair(a, b) => vec![a, b],
        })
        .collect();
    let mut out: Vec<TokenTree> = Vec::with_capacity(names.len() * 4 / LOCALS_PER_DECLARATION + 2 * names.len());
    for group in names.chunks(LOCALS_PER_DECLARATION) {
        let (mut pattern, mut types) = (TokenStream::new(), TokenStream::new());
        for &name in group {
            pattern.extend([local(idents, name), punct(',')]);
            types.extend([t_word.clone(), punct(',')]);
        }
        out.push(let_word.clone());
        out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, pattern)));
        out.push(punct(':'));
        out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, types)));
        out.push(punct(';'));
    }
    out.into_iter().collect()
}

/// The statements as `let x = v;` each, or, when the locals are `declared` before, as `x = v;`.
fn assignments(body: &[&Statement], idents: &[Option<Ident>], declared: bool) -> TokenStream {
    let (let_word, t_word) = (word("let"), word("T"));
    let local = |i: usize| local(idents, i);
    let size: usize = body.iter().map(|s| if let Value::Tokens(v) = &s.value { v.len() + 6 } else { 7 }).sum();
    let mut out: Vec<TokenTree> = Vec::with_capacity(size);
    // `(a, b)`, the pattern of a `sin_cos` pair.
    let pattern = |names: Defined| match names {
        Defined::One(i) => local(i),
        Defined::Pair(s, c) => {
            let inner: TokenStream = [local(s), punct(','), local(c)].into_iter().collect();
            TokenTree::Group(Group::new(Delimiter::Parenthesis, inner))
        }
    };
    let value = |out: &mut Vec<TokenTree>, value: &Value| match value {
        Value::Binary(op, a, b) => {
            out.push(local(*a));
            out.push(punct(*op));
            out.push(local(*b));
        }
        Value::Neg(a) => {
            out.push(punct('-'));
            out.push(local(*a));
        }
        Value::Tokens(tokens) => out.extend(tokens.iter().cloned()),
    };
    for statement in body {
        if !declared {
            out.push(let_word.clone());
        }
        out.push(pattern(statement.names));
        if !declared && statement.typed && matches!(statement.names, Defined::One(_)) {
            out.push(punct(':'));
            out.push(t_word.clone());
        }
        out.push(punct('='));
        value(&mut out, &statement.value);
        out.push(punct(';'));
    }
    out.into_iter().collect()
}

/// Beyond this many nodes a function calls std's sine and cosine (through nalgebra's `ComplexField`) instead of the
/// runtime's. The runtime's (libm's kernels for `f64`) are faster per call, and win in every function up to the
/// robots' forward and inverse dynamics (1,900 to 3,200 operations: 3 to 9 % faster); but a call into another
/// crate is opaque to LLVM, while std's are intrinsics it knows to be pure, and in the robots' Coriolis matrices
/// (6,600 and 14,100 operations, a few calls among them) libm's made the whole function 4 to 8 % slower
/// (callgrind: 4 % more instructions for the UR5's).
const LONG_FUNCTION: usize = 5000;

/// Beyond this many sines and cosines called alone (not as a `sin_cos` pair) a function calls std's for those.
/// libm's single `sin` won where a function makes a few such calls (the double pendulum's gravity 0.79–0.83 of
/// std's, the four-link chain's 0.78–0.84), but a chain's gravity, one `sin` per link back to back, measured
/// 1.02, 1.07 and 1.05 of std's at 7, 9 and 10 links (`benches/interleaved.sh`), where `sin_cos` pairs stayed faster.
const MANY_SINGLE_CALLS: usize = 6;

/// Which sine and cosine a function calls (see [`LONG_FUNCTION`] and [`MANY_SINGLE_CALLS`]).
#[derive(Clone, Copy, PartialEq, Eq)]
enum Trig {
    /// The runtime's, `__private::{sin, cos, sin_cos}`.
    Runtime,
    /// std's, through `ComplexField`.
    Intrinsic,
}

impl Trig {
    fn call(self, private: &TokenStream, name: &str, a: Ident) -> TokenStream {
        match self {
            Trig::Runtime => call(private, name, a),
            Trig::Intrinsic => {
                let f = format_ident!("{}", name);
                quote!(#private::ComplexField::#f(#a))
            }
        }
    }
}

/// A call of the scalar function `name`: the sine and cosine through the runtime's own (`lagrange_runtime::scalar`,
/// libm's kernels for `f64`), every other function through nalgebra's `ComplexField`.
fn call(private: &TokenStream, name: &str, a: Ident) -> TokenStream {
    let f = format_ident!("{}", name);
    match name {
        "sin" | "cos" | "sin_cos" => quote!(#private::#f(#a)),
        _ => quote!(#private::ComplexField::#f(#a)),
    }
}

/// Pushes tokens into one list, each as `quote!` writes it: punctuation alone (a `::` joint then alone), words at
/// the call site, sizes as `usize` literals; the runtime's path is cloned from one copy of its tokens.
///
/// Why it exists: interpolating streams into nested `quote!`s copies every token at each level and builds a stream
/// per part, and the fixed parts of the expansion (signatures, the table of operation counts) are built this way
/// with one list each.
pub(crate) struct Writer<'p> {
    /// The tokens so far.
    pub(crate) out: Vec<TokenTree>,
    /// The tokens of the runtime's path, `::lagrange::__private` by default.
    path: &'p [TokenTree],
}

impl<'p> Writer<'p> {
    /// An empty writer with room for `capacity` tokens.
    pub(crate) fn new(capacity: usize, path: &'p [TokenTree]) -> Writer<'p> {
        Writer { out: Vec::with_capacity(capacity), path }
    }

    /// A punctuation character, alone.
    pub(crate) fn punct(&mut self, c: char) {
        self.out.push(punct(c));
    }

    /// A word at the call site.
    pub(crate) fn word(&mut self, name: &str) {
        self.out.push(word(name));
    }

    /// `path::name`.
    pub(crate) fn path_to(&mut self, name: &str) {
        self.out.extend(self.path.iter().cloned());
        self.out.push(TokenTree::Punct(Punct::new(':', Spacing::Joint)));
        self.punct(':');
        self.word(name);
    }

    /// `path::name<T, sizes…>` with each size given as its token, a number or a const generic's name.
    pub(crate) fn sized(&mut self, name: &str, sizes: &[TokenTree]) {
        self.path_to(name);
        self.punct('<');
        self.word("T");
        for size in sizes {
            self.punct(',');
            self.out.push(size.clone());
        }
        self.punct('>');
    }

    /// The tokens as a stream.
    pub(crate) fn finish(self) -> TokenStream {
        self.out.into_iter().collect()
    }
}

/// An `f64` literal token that round-trips exactly.
pub(crate) fn float_literal(value: f64) -> TokenStream {
    if value.is_finite() {
        let lit = proc_macro2::Literal::f64_suffixed(value);
        quote!(#lit)
    } else if value.is_nan() {
        quote!(f64::NAN)
    } else if value > 0.0 {
        quote!(f64::INFINITY)
    } else {
        quote!(f64::NEG_INFINITY)
    }
}

/// `fn rhs(&self, t: T, x: &SVector<T, NX>, u: &SVector<T, NU>) -> Result<SVector<T, NX>, DynamicsError>`, the one
/// function of the runtime's `FirstOrderSystem` that every macro implements; with `named` false the arguments are
/// `_`, as in the stubs.
fn rhs_signature(private: &TokenStream, nx: &TokenTree, nu: &TokenTree, named: bool) -> TokenStream {
    let [t, x, u] = ["t", "x", "u"].map(|a| if named { quote::ToTokens::into_token_stream(arg(a)) } else { quote!(_) });
    quote! {
        fn rhs(&self, #t: T, #x: &#private::SVector<T, #nx>, #u: &#private::SVector<T, #nu>)
            -> #private::Result<#private::SVector<T, #nx>, #private::DynamicsError>
    }
}

/// The implementation of the runtime's `FirstOrderSystem<NX, NU>` for `name`, with its state and input names, and
/// `rhs` written from [`rhs_signature`] with `body` as its block's contents; without a body, the stub that is
/// never run.
pub(crate) fn first_order_system(
    private: &TokenStream,
    name: &Ident,
    (nx, nu): (usize, usize),
    (states, inputs): (&[String], &[String]),
    body: Option<TokenStream>,
) -> TokenStream {
    let (nx_size, nu_size) = (size(nx), size(nu));
    let rhs = match body {
        Some(body) => {
            let signature = rhs_signature(private, &nx_size, &nu_size, true);
            quote!(#[inline] #signature { #body })
        }
        None => {
            let signature = rhs_signature(private, &nx_size, &nu_size, false);
            quote!(#signature { ::core::unimplemented!("this system failed to compile") })
        }
    };
    quote! {
        impl<T: #private::Real> #private::FirstOrderSystem<#nx, #nu> for #name<T> {
            type Scalar = T;
            const STATES: [&'static str; #nx] = [#(#states),*];
            const INPUTS: [&'static str; #nu] = [#(#inputs),*];
            #rhs
        }
    }
}

/// A size as the `usize` literal a signature writes.
fn size(n: usize) -> TokenTree {
    TokenTree::Literal(proc_macro2::Literal::usize_suffixed(n))
}

/// `FirstOrderSystem<NX, NU>` for every size, its `rhs` never run: the stub of a system whose sizes are unknown.
pub(crate) fn sizeless_first_order_system(private: &TokenStream, name: &Ident) -> TokenStream {
    let (nx, nu) = (TokenTree::Ident(format_ident!("NX")), TokenTree::Ident(format_ident!("NU")));
    let signature = rhs_signature(private, &nx, &nu, false);
    quote! {
        impl<T: #private::Real, const NX: usize, const NU: usize> #private::FirstOrderSystem<NX, NU> for #name<T> {
            type Scalar = T;
            const STATES: [&'static str; NX] = [""; NX];
            const INPUTS: [&'static str; NU] = [""; NU];
            #signature { ::core::unimplemented!("this system failed to compile") }
        }
    }
}

/// The inherent constant `OPERATION_COUNTS` of a generated struct: the size of every generated function.
pub(crate) fn operation_counts(
    private: &TokenStream,
    counts: &[(&'static str, crate::program::OpCount)],
) -> TokenStream {
    // The entries are written into the array's brackets with one writer, the tokens of
    // `path::OperationCount { function: "f", additions: 1usize, … }` each.
    let path: Vec<TokenTree> = private.clone().into_iter().collect();
    let mut items = Writer::new(32 * counts.len(), &path);
    for (k, (f, c)) in counts.iter().enumerate() {
        if k > 0 {
            items.punct(',');
        }
        let crate::program::OpCount { add, mul, div, neg, calls } = *c;
        items.path_to("OperationCount");
        let mut fields = Writer::new(24, &path);
        fields.word("function");
        fields.punct(':');
        fields.out.push(TokenTree::Literal(proc_macro2::Literal::string(f)));
        for (field, value) in
            [("additions", add), ("multiplications", mul), ("divisions", div), ("negations", neg), ("calls", calls)]
        {
            fields.punct(',');
            fields.word(field);
            fields.punct(':');
            fields.out.push(TokenTree::Literal(proc_macro2::Literal::usize_suffixed(value)));
        }
        items.out.push(TokenTree::Group(Group::new(Delimiter::Brace, fields.finish())));
    }
    let items = Group::new(Delimiter::Bracket, items.finish());
    let len = counts.len();
    quote! {
        /// The size of every generated function: arithmetic operations and function calls, a `sin`/`cos` pair of
        /// one angle counted as one `sin_cos` call.
        pub const OPERATION_COUNTS: [#private::OperationCount; #len] = #items;
    }
}

/// `Name::state(q, qd)` and `Name::split_state(&x)`, the inherent functions between coordinates and velocities and
/// the phase-space state of every mechanical system.
pub(crate) fn state_functions(private: &TokenStream, n: usize) -> TokenStream {
    sized_state_functions(private, n, n)
}

/// `Name::state(q, v)` and `Name::split_state(&x)` of a system of `nq` configuration coordinates and `nv`
/// velocities, x = (q, v) of `nq + nv` components.
pub(crate) fn sized_state_functions(private: &TokenStream, nq: usize, nv: usize) -> TokenStream {
    let (q, qd, x) = (arg("q"), arg("qd"), arg("x"));
    let nx = nq + nv;
    let configuration = quote::quote!(#private::SVector<T, #nq>);
    let vector = quote::quote!(#private::SVector<T, #nv>);
    let state = quote::quote!(#private::SVector<T, #nx>);
    let (first, second): (Vec<usize>, Vec<usize>) = ((0..nq).collect(), (0..nv).collect());
    let shifted: Vec<usize> = (nq..nx).collect();
    let (join, split) = if nq == nv {
        (
            " Joins coordinates and velocities into the phase-space state x = (q, q̇).",
            " Splits a phase-space state x = (q, q̇) into coordinates and velocities.",
        )
    } else {
        (
            " Joins the configuration and the velocities into the state x = (q, v).",
            " Splits a state x = (q, v) into the configuration and the velocities.",
        )
    };
    quote::quote! {
        #[doc = #join]
        #[must_use]
        pub fn state(#q: #configuration, #qd: #vector) -> #state {
            #private::SVector::<T, #nx>::from_array_storage(#private::ArrayStorage([[#(#q[#first],)* #(#qd[#second],)*]]))
        }

        #[doc = #split]
        #[must_use]
        pub fn split_state(#x: &#state) -> (#configuration, #vector) {
            (
                #private::SVector::<T, #nq>::from_array_storage(#private::ArrayStorage([[#(#x[#first],)*]])),
                #private::SVector::<T, #nv>::from_array_storage(#private::ArrayStorage([[#(#x[#shifted],)*]])),
            )
        }
    }
}

/// The body of the phase-space dynamics ẋ = (q̇, q̈) of a system driven by generalized forces u = τ, through its
/// `Lagrangian<N>` forward dynamics.
pub(crate) fn classic_first_order_body(private: &TokenStream, n: usize) -> TokenStream {
    let (t, x, u, q, qd, qdd) = (arg("t"), arg("x"), arg("u"), arg("q"), arg("qd"), arg("qdd"));
    let nx = 2 * n;
    let indices: Vec<usize> = (0..n).collect();
    quote::quote! {
        let _ = #t;
        #private::check_finite("x", #x)?;
        #private::check_finite("u", #u)?;
        let (#q, #qd) = Self::split_state(#x);
        let #qdd = <Self as #private::Lagrangian<#n>>::forward_dynamics(self, &#q, &#qd, #u)?;
        #private::Ok(#private::SVector::<T, #nx>::from_array_storage(#private::ArrayStorage([[#(#qd[#indices],)* #(#qdd[#indices],)*]])))
    }
}
