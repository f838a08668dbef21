//! Mutated URDF files read by `robot!`: the bytes, as UTF-8, are the file (written to this process's own
//! directory); the declaration around it is fixed. Same oracle as `expand`.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    lagrange_fuzz::on_rustc_stack(|| lagrange_fuzz::check_urdf(text));
});
