//! The compile-fail catalogue of `lagrangian!`: every diagnostic the compiler gives, with its exact text and span.
//!
//! Each case under `tests/ui/<category>/` is a tiny crate next to the `.stderr` it must produce. The cases under
//! `tests/ui/pass/` must compile; trybuild lets a later glob override an earlier one for the same file, so they are
//! matched by both patterns and expected to pass. Regenerate the expected output with
//! `TRYBUILD=overwrite cargo test --test compiletest`, then read every changed `.stderr`.

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*/*.rs");
    t.pass("tests/ui/pass/*.rs");
}
