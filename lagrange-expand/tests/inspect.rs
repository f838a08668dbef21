//! The library behind the tool: where declarations are found, how errors are placed, and that its equations are
//! the ones the generated `Name::equations()` returns at run time.

use lagrange::prelude::*;
use lagrange_expand::{MACROS, Options, Position, find, inspect};

lagrangian! {
    /// A mass on a spring, the system this file checks `equations()` of.
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 4.0, c = 0.1],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        dissipation: c / 2.0 * dot(x).powi(2),
    }
}

lagrangian! {
    /// A bead on a hoop of radius `r` spinning at rate `w`: T has a part free of velocities, so h ≠ T + V.
    pub struct Hoop {
        coordinates: [theta],
        parameters: [m = 1.0, r = 1.0, w = 2.0, g = 9.81],
        kinetic: m / 2.0 * r.powi(2) * (dot(theta).powi(2) + (w * sin(theta)).powi(2)),
        potential: -m * g * r * cos(theta),
    }
}

#[test]
fn runtime_equations_are_the_tools() {
    let inspection = inspect("inspect.rs", include_str!("inspect.rs"), Options::default()).expect("this file parses");
    assert_eq!((inspection.declarations, inspection.failed), (2, 0));
    let file = syn::parse_file(include_str!("inspect.rs")).expect("this file parses");
    let found = find(&file);
    assert_eq!(found.len(), 2);
    for (invocation, runtime) in found.iter().zip([Spring::equations(), Hoop::equations()]) {
        let report = lagrange_compiler::report(invocation.tokens.clone()).expect("the declaration derives");
        assert_eq!(report.name, runtime.system());
        assert_eq!(report.equations.equations.len(), runtime.as_slice().len());
        for (compiled, run) in report.equations.equations.iter().zip(runtime) {
            assert_eq!((compiled.name.as_str(), compiled.symbol.as_str()), (run.name, run.symbol));
            assert_eq!((compiled.text.as_str(), compiled.latex.as_str()), (run.text, run.latex));
        }
        let shown = invocation.expand().expect("the declaration derives");
        assert_eq!(shown.equations, runtime.to_string());
        assert_eq!(shown.latex, Some(runtime.to_latex()));
    }
}

#[test]
fn equations_name_every_quantity() {
    let spring = Spring::equations();
    let names: Vec<&str> = spring.iter().map(|e| e.name).collect();
    assert_eq!(names, ["T", "V", "R", "M[0][0]", "(C qd)[0]", "g[0]", "(dR/dqd)[0]"]);
    assert_eq!(spring.to_string().lines().next(), Some("T = 1/2*m*dot(x)^2"));
    assert_eq!(spring.get("g[0]").map(|e| e.to_latex()), Some("g_{1} = k\\,x".to_owned()));
    // The spinning hoop's conserved quantity is the energy function, so it is listed.
    let hoop = Hoop::equations();
    assert_eq!(hoop.get("h").map(|e| e.symbol), Some("h"));
    assert!(hoop.get("R").is_none());
    // `equations()` is a `const fn`.
    const SPRING: lagrange::equations::Equations = Spring::equations();
    assert_eq!(SPRING.system(), "Spring");
}

#[test]
fn declarations_are_found_everywhere() {
    let source = r#"
        lagrange::lagrangian! { pub struct AtItemLevel { coordinates: [x], kinetic: dot(x).powi(2), potential: x } }
        mod inner {
            lagrangian! { struct InModule { coordinates: [x], kinetic: dot(x).powi(2), potential: x } }
            fn f() {
                lagrangian! { struct InFunction { coordinates: [x], kinetic: dot(x).powi(2), potential: x } }
            }
        }
        impl Thing {
            fn g() { { planar_chain! { struct InBlock { links: 2 } } } }
        }
        fn not_ours() { println!("lagrangian! {{ }}"); vec![1]; }
    "#;
    let file = syn::parse_file(source).expect("the source parses");
    let found = find(&file);
    let names: Vec<_> = found.iter().map(|i| (i.macro_name, i.struct_name().unwrap_or_default())).collect();
    assert_eq!(
        names,
        [
            ("lagrangian", "AtItemLevel".to_owned()),
            ("lagrangian", "InModule".to_owned()),
            ("lagrangian", "InFunction".to_owned()),
            ("planar_chain", "InBlock".to_owned()),
        ]
    );
    assert_eq!(found[0].position, Position { line: 2, column: 9 });
    assert_eq!(found[2].position, Position { line: 6, column: 17 });
    let inspection = inspect("s.rs", source, Options { latex: false, code: false }).expect("the source parses");
    assert_eq!((inspection.declarations, inspection.failed), (4, 0));
    assert!(inspection.output.contains("==== InBlock: planar_chain! at s.rs:10:24 ===="), "{}", inspection.output);
    assert!(!inspection.output.contains("---- generated code ----"));
}

#[test]
fn control_systems_show_their_expansion() {
    let source = "control_system! {\n    pub struct Unicycle {\n        states: [x, y, theta],\n        inputs: [v, omega],\n        dynamics: [v * cos(theta), v * sin(theta), omega],\n    }\n}\ncontrol_system! {\n    struct Broken {\n        states: [x],\n        inputs: [u],\n        dynamics: [u * nope],\n    }\n}\n";
    let inspection = inspect("c.rs", source, Options::default()).expect("the source parses");
    assert_eq!((inspection.declarations, inspection.failed), (2, 1), "{}", inspection.output);
    let out = &inspection.output;
    assert!(out.contains("==== Unicycle: control_system! at c.rs:1:1 ===="), "{out}");
    assert!(out.contains("---- generated code ----\n\n"), "{out}");
    assert!(out.contains("pub struct Unicycle<T = f64>"), "{out}");
    let counts = out.split("---- operation counts ----").nth(1).expect("the counts are shown");
    assert!(counts.lines().count() > 3, "{out}");
    assert!(out.contains("c.rs:12:24: error: unknown symbol `nope`"), "{out}");
}

#[test]
fn errors_are_placed_at_their_tokens() {
    let source = "lagrangian! {\n    struct Two {\n        coordinates: [x],\n        kinetic: dot(y).powi(2),\n        potential: sin(x, x),\n    }\n}\nplanar_chain! { struct Long { links: 0 } }\n";
    let inspection = inspect("e.rs", source, Options::default()).expect("the source parses");
    assert_eq!((inspection.declarations, inspection.failed), (2, 2));
    let errors: Vec<&str> = inspection.output.lines().filter(|l| l.contains(": error: ")).collect();
    assert_eq!(errors.len(), 3, "{}", inspection.output);
    assert!(errors[0].starts_with("e.rs:4:22: error: unknown symbol `y`"), "{errors:?}");
    assert!(errors[1].starts_with("e.rs:5:20: error: "), "{errors:?}");
    assert_eq!(errors[2], "e.rs:8:38: error: `links` must be a whole number from 1 to 64");
}

#[test]
fn a_file_that_does_not_parse_is_an_error_with_its_position() {
    let e = inspect("p.rs", "fn main() {\n    let x = ;\n}\n", Options::default()).expect_err("the source is not Rust");
    assert_eq!(e.position.line, 2);
}

/// Every `#[proc_macro]` of lagrange-macro must be in `MACROS`, so the tool finds declarations of every kind.
#[test]
fn every_exported_macro_is_known() {
    let source = include_str!("../../lagrange-macro/src/lib.rs");
    let file = syn::parse_file(source).expect("lagrange-macro parses");
    let exported: Vec<String> = file
        .items
        .iter()
        .filter_map(|item| match item {
            syn::Item::Fn(f) if f.attrs.iter().any(|a| a.path().is_ident("proc_macro")) => {
                Some(f.sig.ident.to_string())
            }
            _ => None,
        })
        .collect();
    let known: Vec<&str> = MACROS.iter().map(|(name, _)| *name).collect();
    for name in &exported {
        assert!(
            known.contains(&name.as_str()),
            "lagrange-macro exports `{name}!`: add it to `lagrange_expand::MACROS`"
        );
    }
    assert!(exported.len() >= 2, "{exported:?}");
}
