//! The tool on every example of the workspace, as a person runs it: each declaration is found and derives, and the
//! output has the equations, the formatted code and the operation counts.

use std::path::{Path, PathBuf};
use std::process::Command;

/// Every `examples/*.rs` of the facade, found when the test runs so that new examples are covered too.
fn examples() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .expect("the examples folder exists")
        .map(|entry| entry.expect("the examples folder can be listed").path())
        .filter(|path| path.extension().is_some_and(|e| e == "rs"))
        .collect();
    files.sort();
    files
}

/// What a run of the binary gives: its status code, its standard output and its standard error.
type Output = (Option<i32>, String, String);

/// Runs the binary with these arguments and returns its status code and standard output.
fn run(args: &[&str]) -> Output {
    let output = Command::new(env!("CARGO_BIN_EXE_lagrange-expand")).args(args).output().expect("the tool runs");
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

/// Runs the binary on every file, as many at a time as the machine has cores, and returns each file's path with
/// what [`run`] returns for it, in the order of `files`.
fn run_each(files: &[PathBuf]) -> Vec<(&str, Output)> {
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get());
    let queue = std::sync::Mutex::new(files.iter().map(|p| p.to_str().expect("a UTF-8 path")).enumerate());
    let mut done: Vec<_> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|_| {
                scope.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let next = queue.lock().expect("no worker panicked holding the queue").next();
                        let Some((k, path)) = next else { break mine };
                        mine.push((k, path, run(&[path])));
                    }
                })
            })
            .collect();
        handles.into_iter().flat_map(|h| h.join().expect("no worker panicked")).collect()
    });
    done.sort_by_key(|(k, ..)| *k);
    done.into_iter().map(|(_, path, output)| (path, output)).collect()
}

#[test]
fn every_example_expands() {
    let examples = examples();
    assert!(examples.len() >= 4, "the examples are found: {examples:?}");
    let outputs = run_each(&examples);
    assert_eq!(outputs.len(), examples.len());
    for (path, (status, out, err)) in outputs {
        let source = std::fs::read_to_string(path).expect("the example can be read");
        assert_eq!(status, Some(0), "{path}: {err}\n{out}");
        assert!(!out.contains(": error: "), "{path}: errors\n{out}");
        let declarations = out.lines().filter(|l| l.starts_with("==== ")).count();
        // An invocation starts its line; a mention in a comment or a doc does not.
        let mentions = |m: &str| source.lines().filter(|l| l.trim_start().starts_with(m)).count();
        let mechanical = mentions("lagrangian!") + mentions("planar_chain!");
        let robots = mentions("robot!");
        let invocations = mechanical + robots + mentions("control_system!");
        // A macro invoked through another macro is not found by the text search, so it only bounds the count.
        assert!(declarations <= invocations, "{path}: {declarations} declarations from {invocations} mentions");
        assert_eq!(declarations == 0, invocations == 0, "{path}: declarations are found\n{out}");
        for section in ["---- derived equations ----", "---- generated code ----", "---- operation counts ----"] {
            assert_eq!(out.matches(section).count(), declarations, "{path}: `{section}` once per declaration");
        }
        if robots > 0 {
            // Every robot generates its inverse dynamics and its forward dynamics (a floating one's by the articulated-body
            // algorithm).
            for expected in ["fn mass_matrix(", "fn frame_jacobian(", "\ninverse_dynamics "] {
                assert!(out.contains(expected), "{path}: no `{expected}` in\n{out}");
            }
        }
        if mechanical > 0 {
            for expected in ["\nM[0][0] = ", "fn mass_matrix(", "\nforward_dynamics "] {
                assert!(out.contains(expected), "{path}: no `{expected}` in\n{out}");
            }
        }
    }
}

#[test]
fn latex_replaces_the_text_equations() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/double_pendulum.rs");
    let (status, out, err) = run(&["--latex", "--no-code", path.to_str().expect("a UTF-8 path")]);
    assert_eq!(status, Some(0), "{err}");
    assert!(out.contains("\\begin{align*}\nT &= "), "{out}");
    assert!(out.contains("M_{22} &= l_{2}^{2}\\,m_{2}"), "{out}");
    assert!(!out.contains("\nM[0][0] = "), "{out}");
    assert!(!out.contains("---- generated code ----"), "{out}");
}

#[test]
fn usage_errors_exit_with_2() {
    assert_eq!(run(&[]).0, Some(2));
    assert_eq!(run(&["--bogus", "x.rs"]).0, Some(2));
    assert_eq!(run(&["no/such/file.rs"]).0, Some(2));
    let (status, out, _) = run(&["--help"]);
    assert_eq!(status, Some(0));
    assert!(out.starts_with("usage: lagrange-expand"));
}

#[test]
fn a_failing_declaration_exits_with_1_and_its_position() {
    let dir = std::env::temp_dir().join(format!("lagrange-expand-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    let path = dir.join("bad.rs");
    let source = "use lagrange::prelude::*;\n\nlagrangian! {\n    pub struct Bad {\n        coordinates: [x],\n        kinetic: dot(x).powi(2) / 2.0,\n        potential: k * x,\n    }\n}\n";
    std::fs::write(&path, source).expect("the file is written");
    let path = path.to_str().expect("a UTF-8 path");
    let (status, out, _) = run(&[path]);
    std::fs::remove_dir_all(&dir).expect("the temporary folder is removed");
    assert_eq!(status, Some(1), "{out}");
    assert!(out.contains(&format!("{path}:7:20: error: unknown symbol `k`")), "{out}");
}
