//! Every declaration macro: the first line names it (`lagrangian`, `planar_chain`, `control_system` or `robot`),
//! the rest, lexed as Rust tokens, is its body. Seeds are every declaration of the examples, tests, benches and the
//! README, so the fuzzer reaches `control_system!`, `planar_chain!` and `robot!` with links and joints declared
//! inline. Same oracle as `expand`.
#![no_main]

use libfuzzer_sys::fuzz_target;
use proc_macro2::TokenStream;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let (name, body) = text.split_once('\n').unwrap_or((text, ""));
    let Some(which) = lagrange_fuzz::Macro::named(name) else { return };
    lagrange_fuzz::on_rustc_stack(|| {
        let Ok(tokens) = body.parse::<TokenStream>() else { return };
        lagrange_fuzz::check_macro(which, tokens, &lagrange_compiler::Options::default());
    });
});
