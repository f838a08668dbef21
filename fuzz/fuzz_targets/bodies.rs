//! Rigid bodies in 3D with outputs, contacts and constraints, one item per line in a well-formed skeleton (see
//! `lagrange_fuzz::bodies_declaration`), so that mutations land in the bodies' fields, the rotations, the outputs'
//! Jacobians and the contacts. Same oracle as `expand`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    lagrange_fuzz::on_rustc_stack(|| {
        let Some(tokens) = lagrange_fuzz::bodies_declaration(text) else { return };
        lagrange_fuzz::check_expansion(tokens);
    });
});
