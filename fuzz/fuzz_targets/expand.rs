//! Arbitrary text, lexed as Rust tokens, through the whole expander: no panic, and the output is valid Rust.
//!
//! Inputs that are not UTF-8 or do not lex (an unbalanced delimiter) are skipped: the compiler never sees them.
#![no_main]

use libfuzzer_sys::fuzz_target;
use proc_macro2::TokenStream;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    lagrange_fuzz::on_rustc_stack(|| {
        let Ok(tokens) = text.parse::<TokenStream>() else { return };
        lagrange_fuzz::check_expansion(tokens);
    });
});
