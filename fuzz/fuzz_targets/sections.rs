//! Section contents, one per line, placed into a well-formed declaration skeleton (see
//! `lagrange_fuzz::declaration`), so that the fuzzer spends its time in lowering, the derivation and emission rather
//! than in the section syntax. Same oracle as `expand`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    lagrange_fuzz::on_rustc_stack(|| {
        let Some(tokens) = lagrange_fuzz::declaration(text) else { return };
        lagrange_fuzz::check_expansion(tokens);
    });
});
