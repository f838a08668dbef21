//! Inputs the fuzzer (fuzz/) found troublesome, expanded in-process: each must finish, without a panic or a stack
//! overflow, and give syntactically valid Rust (an error or the generated code).

fn expand(text: &str) -> String {
    let tokens: proc_macro2::TokenStream = text.parse().expect("the input lexes");
    let output = lagrange_compiler::lagrangian(tokens);
    syn::parse2::<syn::File>(output.clone()).expect("the output is valid Rust");
    output.to_string()
}

#[test]
fn a_high_multiple_angle_is_one_call_not_a_deep_recursion() {
    // `cos(100000 x)` once recursed once per unit of the multiple and overflowed the stack.
    let out = expand("pub struct S { coordinates: [x], kinetic: dot(x).powi(2), potential: cos(100000 * x), }");
    assert!(!out.contains("compile_error"), "{out}");
    assert!(out.len() < 200_000, "the output stays small: {} bytes", out.len());
}

#[test]
fn a_high_power_of_a_fourier_factor_stays_small() {
    // `sin(30x + 30y)^99` has about a hundred frequencies up to 2970; each is one call, not thousands of products.
    let out = expand(
        "pub struct S { coordinates: [x, y], kinetic: dot(x).powi(2) + dot(y).powi(2), \
         potential: sin(30 * x + 30 * y).powi(99), }",
    );
    assert!(out.len() < 2_000_000, "the output stays small: {} bytes", out.len());
}

#[test]
fn an_expansion_beyond_the_limits_is_an_error_not_a_long_wait() {
    let out = expand(
        "pub struct S { coordinates: [a, b, c], kinetic: dot(cos(a) + cos(b) + cos(c)).powi(84), potential: 0, }",
    );
    assert!(out.contains("too large to expand"), "{out}");
}

/// Runs `f` on a thread with the 8 MiB stack rustc gives the thread that expands macros, so that a test fails where
/// a build would crash, not earlier or later.
fn on_rustc_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new().stack_size(8 << 20).spawn(f).expect("a thread").join().expect("no stack overflow")
}

#[test]
fn a_potential_of_ten_thousand_terms_lowers_without_deep_recursion() {
    // Pasted computer-algebra output: a left-deep chain of `+`, once lowered with one recursion per term.
    let terms: Vec<String> = (1..=10_000).map(|k| format!("{k}.0 * x.powi({})", k % 7)).collect();
    let text =
        format!("pub struct S {{ coordinates: [x], kinetic: dot(x).powi(2), potential: {}, }}", terms.join(" + "));
    let out = on_rustc_stack(move || expand(&text));
    assert!(!out.contains("compile_error"), "{}", &out[..out.len().min(2000)]);
}

#[test]
fn two_thousand_nested_parentheses_derive_on_a_grown_stack() {
    // Once refused by a fixed depth limit of 128; the expansion now runs on a stack grown to fit the input.
    let text = format!(
        "pub struct S {{ coordinates: [x], kinetic: dot(x).powi(2), potential: {}x{}, }}",
        "(".repeat(2000),
        ")".repeat(2000)
    );
    let out = on_rustc_stack(move || expand(&text));
    assert!(!out.contains("compile_error"), "{}", &out[..out.len().min(2000)]);
}
