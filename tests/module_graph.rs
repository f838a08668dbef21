//! No import cycles among the modules of the workspace's crates, checked from their sources.
//!
//! The rule (see `lagrange_test_support::module_graph`): at each crate's top level and in every folder, the modules
//! directly inside it, each standing for itself and everything below it, form a directed acyclic graph of `use` and
//! inline paths; `lib.rs` and a folder's `mod.rs` are the front doors of their level and not part of it.

use std::path::Path;

use lagrange_test_support::module_graph::{ModuleGraph, display};

/// The crates whose modules must form no cycle, as directories of the workspace (`.` is the facade). A new crate
/// joins this list; [`every_workspace_member_is_checked`] fails until it does.
const ACYCLIC: [&str; 6] =
    [".", "lagrange-compiler", "lagrange-expand", "lagrange-macro", "lagrange-runtime", "lagrange-test-support"];

fn graph(dir: &str) -> ModuleGraph {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(dir);
    ModuleGraph::read(&path).unwrap_or_else(|e| panic!("{dir}: {e}"))
}

/// Every cycle of the crates in `dirs`, one report per crate that has any.
fn cycles(dirs: &[&str]) -> Vec<String> {
    dirs.iter()
        .filter_map(|dir| {
            let cycles = graph(dir).cycles();
            (!cycles.is_empty()).then(|| {
                let lines: Vec<String> = cycles.iter().map(ToString::to_string).collect();
                format!("{dir}:\n{}", lines.join("\n"))
            })
        })
        .collect()
}

#[test]
fn workspace_crates_have_no_import_cycle() {
    let found = cycles(&ACYCLIC);
    assert!(found.is_empty(), "import cycles:\n{}", found.join("\n"));
}

#[test]
fn every_workspace_member_is_checked() {
    let manifest = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml")).unwrap();
    let members = manifest.lines().find_map(|line| line.strip_prefix("members = ")).expect("a members list");
    for member in members.trim_matches(['[', ']']).split(',').map(|m| m.trim().trim_matches('"')) {
        assert!(ACYCLIC.contains(&member), "`{member}` is not in ACYCLIC");
    }
}

#[test]
fn the_runtime_is_read_whole() {
    // A guard against a reader that silently finds nothing: the runtime's rooms and their dependencies are there.
    let runtime = graph("lagrange-runtime");
    let files: Vec<String> = runtime.files().iter().map(|f| display(f)).collect();
    for room in ["integrate", "integrate::dopri5", "plot", "linalg"] {
        assert!(files.iter().any(|f| f == room), "no `{room}` in {files:?}");
    }
    let compiler = graph("lagrange-compiler");
    let files: Vec<String> = compiler.files().iter().map(|f| display(f)).collect();
    for room in ["front", "front::namespace", "lagrangian", "emit::table", "control", "robot", "symbolic", "emit"] {
        assert!(files.iter().any(|f| f == room), "no `{room}` in {files:?}");
    }
    assert!(runtime.edges.iter().any(|e| display(&e.from) == "integrate::dopri5" && display(&e.to) == "controller"));
}

/// The compiler's folders of one macro each. They share the front end, the symbolic engine, the program and the
/// emission, and build on no other macro's folder, except `chain`, which is `lagrangian!` with generated energies.
const MACRO_FOLDERS: [&str; 4] = ["lagrangian", "control", "robot", "chain"];

#[test]
fn no_macro_folder_imports_another() {
    let compiler = graph("lagrange-compiler");
    let folder = |path: &str| path.split("::").next().unwrap_or_default().to_owned();
    let mut found = Vec::new();
    for edge in &compiler.edges {
        let (from, to) = (folder(&display(&edge.from)), folder(&display(&edge.to)));
        let allowed = from == "chain" && to == "lagrangian";
        if from != to && MACRO_FOLDERS.contains(&from.as_str()) && MACRO_FOLDERS.contains(&to.as_str()) && !allowed {
            found.push(format!("{} -> {} at {} ({})", display(&edge.from), display(&edge.to), edge.at, edge.path));
        }
    }
    assert!(found.is_empty(), "a macro's folder imports another's:\n{}", found.join("\n"));
    // A guard against a reader that finds no edge at all: `chain` does build on `lagrangian`.
    assert!(
        compiler.edges.iter().any(|e| folder(&display(&e.from)) == "chain" && folder(&display(&e.to)) == "lagrangian")
    );
}
