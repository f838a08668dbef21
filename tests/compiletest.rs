//! The compile-fail catalogue of `lagrangian!`: every diagnostic the compiler gives, with its exact text and span.
//!
//! Each case under `tests/ui/<category>/` is a tiny crate next to the `.stderr` it must produce. The cases under
//! `tests/ui/pass/` must compile and run. Regenerate the expected output with
//! `TRYBUILD=overwrite cargo test --test compiletest`, then read every changed `.stderr`.
//!
//! The two kinds are two runs of trybuild, one after the other: a run with any passing case builds and links every
//! case, while a run of compile-fail cases alone only checks them (no code generation, no linking), which is most of
//! the suite's time. The categories are read from the folder, so a new one is never left out.

#[test]
fn ui() {
    let mut categories: Vec<String> = std::fs::read_dir("tests/ui")
        .expect("tests/ui is readable")
        .map(|entry| entry.expect("a directory entry"))
        .filter(|entry| entry.path().is_dir() && entry.file_name() != "pass")
        .map(|entry| entry.file_name().into_string().expect("a UTF-8 category name"))
        .collect();
    categories.sort();
    assert!(categories.len() >= 10, "the compile-fail categories of tests/ui: {categories:?}");
    {
        let failing = trybuild::TestCases::new();
        for category in &categories {
            failing.compile_fail(format!("tests/ui/{category}/*.rs"));
        }
        // Dropping the test cases runs them.
    }
    let passing = trybuild::TestCases::new();
    passing.pass("tests/ui/pass/*.rs");
}
