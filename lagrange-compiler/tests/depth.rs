//! Nesting is limited by memory, not by a fixed depth: every kind of deep or long expression, in every position of
//! every macro, expands on the 8 MiB stack rustc gives a proc macro into an error or the generated code, never a
//! stack overflow, and the generated code is shallow enough for rustc to compile.

use proc_macro2::TokenStream;

/// The levels of nesting every case is tested at.
const LEVELS: usize = 10_000;

/// Runs `f` on a thread with the 8 MiB stack rustc gives the thread that expands macros, so that a test fails where
/// a build would crash.
fn on_rustc_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(8 << 20).spawn(f).expect("a thread").join().expect("no stack overflow")
}

/// The deepest expression of the generated code, by a loop over syn's tree.
fn deepest_expression(file: &syn::File) -> usize {
    use syn::visit::Visit;
    /// Collects every expression at the top of a statement or item; their depths are then measured by a loop.
    struct Roots<'a>(Vec<&'a syn::Expr>);
    impl<'a> Visit<'a> for Roots<'a> {
        fn visit_expr(&mut self, e: &'a syn::Expr) {
            self.0.push(e);
        }
    }
    let mut roots = Roots(Vec::new());
    roots.visit_file(file);
    let mut deepest = 0;
    let mut stack: Vec<(&syn::Expr, usize)> = roots.0.into_iter().map(|e| (e, 1)).collect();
    while let Some((e, d)) = stack.pop() {
        deepest = deepest.max(d);
        let mut children = Roots(Vec::new());
        syn::visit::visit_expr(&mut children, e);
        stack.extend(children.0.into_iter().map(|c| (c, d + 1)));
    }
    deepest
}

/// What an expansion gave: an error (with its text) or the generated code.
#[derive(Debug)]
enum Outcome {
    Error(#[allow(dead_code, reason = "read by the `Debug` the tests print")] String),
    Code,
}

/// Expands with `expand` on rustc's stack and checks the output: valid Rust whose expressions nest at most a few
/// hundred levels (rustc's own parser recurses on expressions in code).
fn outcome(expand: fn(TokenStream) -> TokenStream, text: String) -> Outcome {
    on_rustc_stack(move || {
        let tokens: TokenStream = text.parse().expect("the input lexes");
        let output = expand(tokens);
        let file: syn::File = syn::parse2(output.clone()).expect("the output is valid Rust");
        let depth = deepest_expression(&file);
        assert!(depth <= 200, "the generated code nests {depth} levels deep");
        let text = output.to_string();
        match text.find("compile_error") {
            Some(k) => Outcome::Error(text[k..text.len().min(k + 400)].to_owned()),
            None => Outcome::Code,
        }
    })
}

/// Expands every case with `expand` as [`outcome`] does, on as many threads as the machine has cores (each with
/// rustc's stack), and returns each case's name with its outcome, in the order of `cases`.
fn outcomes(expand: fn(TokenStream) -> TokenStream, cases: Vec<(String, String)>) -> Vec<(String, Outcome)> {
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let queue = std::sync::Mutex::new(cases.into_iter().enumerate());
    let mut done: Vec<(usize, String, Outcome)> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let next = queue.lock().expect("no worker panicked holding the queue").next();
                        let Some((k, (name, text))) = next else { break mine };
                        let start = std::time::Instant::now();
                        let got = outcome(expand, text);
                        eprintln!("{name} ({:?}): {got:?}", start.elapsed());
                        mine.push((k, name, got));
                    }
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("no worker panicked")).collect()
    });
    done.sort_by_key(|(k, ..)| *k);
    done.into_iter().map(|(_, name, got)| (name, got)).collect()
}

/// Every kind of nesting and chaining, as an expression of the coordinate `x`.
fn kinds() -> Vec<(&'static str, String)> {
    let n = LEVELS;
    vec![
        ("parentheses", format!("{}x{}", "(".repeat(n), ")".repeat(n))),
        // Nested functions of a coordinate cost derivation time that grows faster than the nesting, so at this
        // depth they are functions of a constant, which fold; `nested_functions_of_a_coordinate` takes them
        // through every pass at a smaller depth.
        ("constant calls", format!("x + {}0.5{}", "sin(".repeat(n), ")".repeat(n))),
        ("constant methods", format!("x + 0.5{}", ".cos()".repeat(n))),
        ("negations", format!("{}x", "- ".repeat(n))),
        ("casts", format!("x{}", " as f64".repeat(n))),
        ("components", format!("[x, x, x]{}", ".x".repeat(n))),
        ("indices", format!("[x]{}", "[0]".repeat(n))),
        ("arrays", format!("{}x{}", "[".repeat(n), "]".repeat(n))),
        ("branches", format!("{}{{ x }}", "if x > 0.0 { x } else ".repeat(n))),
        ("sums", vec!["x"; 5 * n].join(" + ")),
        ("products", vec!["x"; 5 * n].join(" * ")),
        ("powers", format!("x{}", ".powi(2)".repeat(2_360))),
    ]
}

/// `lagrangian!` with `e` in each position: a `let`, a section, a body, an output and a contact.
fn lagrangian_positions(e: &str) -> Vec<(&'static str, String)> {
    let energy = "kinetic: dot(x).powi(2) + dot(y).powi(2),";
    vec![
        ("let", format!("pub struct S {{ coordinates: [x, y], let a = {e}; {energy} potential: a, }}")),
        ("section", format!("pub struct S {{ coordinates: [x, y], {energy} potential: {e}, }}")),
        ("forces", format!("pub struct S {{ coordinates: [x, y], {energy} potential: 0.0, forces: [{e}, 0.0], }}")),
        (
            "body",
            format!(
                "pub struct S {{ coordinates: [x, y], {energy} bodies: [Body {{ mass: 1.0, position: [{e}, y, 0.0] \
                 }}], }}"
            ),
        ),
        ("output", format!("pub struct S {{ coordinates: [x, y], {energy} potential: 0.0, outputs: [out = {e}], }}")),
        ("contact", format!("pub struct S {{ coordinates: [x, y], {energy} potential: 0.0, contacts: [y + {e}], }}")),
    ]
}

#[test]
fn every_kind_of_nesting_in_every_position_of_lagrangian() {
    let mut cases = Vec::new();
    for (kind, e) in kinds() {
        for (position, text) in lagrangian_positions(&e) {
            cases.push((format!("lagrangian!, {kind} in {position}"), text));
        }
    }
    let count = cases.len();
    assert_eq!(outcomes(lagrange_compiler::lagrangian, cases).len(), count);
}

#[test]
fn every_kind_of_nesting_in_control_system() {
    let mut cases = Vec::new();
    for (kind, e) in kinds() {
        for (position, text) in [
            ("dynamics", format!("pub struct S {{ states: [x], inputs: [u], dynamics: [{e} + u], }}")),
            ("let", format!("pub struct S {{ states: [x], inputs: [u], let a = {e}; dynamics: [a + u], }}")),
        ] {
            cases.push((format!("control_system!, {kind} in {position}"), text));
        }
    }
    let count = cases.len();
    assert_eq!(outcomes(lagrange_compiler::control_system, cases).len(), count);
}

#[test]
fn every_kind_of_nesting_in_planar_chain_and_robot() {
    let n = LEVELS;
    let numbers = [
        ("parentheses", format!("{}3{}", "(".repeat(n), ")".repeat(n))),
        ("negations", format!("{}3", "- ".repeat(n))),
        ("sums", vec!["1"; 5 * n].join(" + ")),
    ];
    for (kind, number) in &numbers {
        let got = outcome(lagrange_compiler::planar_chain, format!("pub struct S {{ links: {number} }}"));
        eprintln!("planar_chain!, {kind}: {got:?}");
        let robot = format!(
            "pub struct R {{
                links: [Link {{ name: base }}, Link {{ name: arm, mass: {number}, center: [0.0, 0.0, 0.1], inertia: diag(0.1, 0.1, 0.1) }}],
                joints: [Joint {{ name: j, kind: revolute, parent: base, child: arm, origin: [0.0, 0.0, {number}], axis: [0.0, 0.0, 1.0] }}],
            }}"
        );
        let got = outcome(lagrange_compiler::robot, robot);
        eprintln!("robot!, {kind}: {got:?}");
    }
}

#[test]
fn nested_functions_of_a_coordinate() {
    // Nested `abs` is refused at once in a potential (a kink in V), at any depth. Nested `sin` of a coordinate goes
    // through every pass, but its derivatives grow so fast with the nesting that from about 20 levels the engine
    // refuses it as too large to expand, an error about its size, not its depth. 300 nested calls of a constant
    // and 256 nested parentheses, which a limit of 128 refused, derive.
    let n = 300;
    for (kind, e, derives) in [
        ("calls", format!("{}x{}", "abs(".repeat(LEVELS), ")".repeat(LEVELS)), false),
        ("methods", format!("x{}", ".abs()".repeat(LEVELS)), false),
        ("sines", format!("{}x{}", "sin(".repeat(10), ")".repeat(10)), true),
        ("sine methods", format!("x{}", ".sin()".repeat(10)), true),
        ("too many sines", format!("{}x{}", "sin(".repeat(n), ")".repeat(n)), false),
        ("constant calls", format!("x.powi(2) + {}0.5{}", "sqrt(".repeat(n), ")".repeat(n)), true),
        ("parentheses", format!("{}x{}", "(".repeat(256), ")".repeat(256)), true),
    ] {
        let text = format!("pub struct S {{ coordinates: [x], kinetic: dot(x).powi(2), potential: {e}, }}");
        let got = outcome(lagrange_compiler::lagrangian, text);
        eprintln!("lagrangian!, {kind} in the potential: {got:?}");
        assert_eq!(matches!(got, Outcome::Code), derives, "{kind}: {got:?}");
    }
}
