//! Snapshots of what the compiler generates for three textbook systems, so that every change to code generation
//! or to the derived equations is a diff to review.
//!
//! For the damped pendulum, the double pendulum and the cart-pole (declared below) the snapshots under
//! `lagrange-compiler/tests/snapshots/` hold the equations as text and LaTeX (`<system>_equations.snap`) and the
//! whole generated Rust formatted with prettyplease (`<system>_code.snap`). A test fails on any difference and
//! prints it. After an intended change, rewrite them and read the diff:
//!
//! ```sh
//! INSTA_UPDATE=always cargo test -p lagrange-compiler --test snapshots
//! git diff lagrange-compiler/tests/snapshots
//! ```
//!
//! (`cargo insta review` works too where cargo-insta is installed, but is not needed.)

use lagrange_compiler::{Report, report};
use proc_macro2::TokenStream;
use quote::quote;

fn pendulum() -> TokenStream {
    quote! {
        /// A point mass `m` on a massless rod of length `l`, with viscous damping `b` at the pivot.
        pub struct Pendulum {
            coordinates: [theta],
            parameters: [m = 1.0, l = 1.0, g = 9.81, b = 1.0],
            kinetic: m / 2.0 * (l * dot(theta)).powi(2),
            potential: m * g * l * (1.0 - cos(theta)),
            dissipation: b / 2.0 * dot(theta).powi(2),
        }
    }
}

fn double_pendulum() -> TokenStream {
    quote! {
        /// Planar double pendulum with point masses; `th2` is measured relative to link 1.
        pub struct DoublePendulum {
            coordinates: [th1, th2],
            parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
            let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
            let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
            kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
            potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
        }
    }
}

fn cart_pole() -> TokenStream {
    quote! {
        /// A cart of mass `mc` on a frictionless rail with a point mass `mp` on a rod of length `l`; `theta` is
        /// measured from upright.
        pub struct CartPole {
            coordinates: [x, theta],
            parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
            let px = x + l * sin(theta);
            let py = l * cos(theta);
            kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
            potential: mp * g * py,
        }
    }
}

fn derive(input: TokenStream) -> Report {
    report(input).unwrap_or_else(|e| panic!("the declaration derives: {e}"))
}

/// The generated code, formatted.
fn code(input: TokenStream) -> String {
    let file = syn::parse2(derive(input).tokens).expect("the generated code parses as a file");
    prettyplease::unparse(&file)
}

/// The equations as text, then as a LaTeX `align*` environment.
fn equations(input: TokenStream) -> String {
    let equations = derive(input).equations;
    format!("{equations}\n\n{}\n", equations.to_latex())
}

/// Compares `value` with the snapshot `tests/snapshots/<name>.snap`.
#[track_caller]
fn snapshot(name: &str, value: &str) {
    let mut settings = insta::Settings::clone_current();
    settings.set_prepend_module_to_snapshot(false);
    settings.bind(|| insta::assert_snapshot!(name, value));
}

#[test]
fn pendulum_equations() {
    snapshot("pendulum_equations", &equations(pendulum()));
}

#[test]
fn pendulum_code() {
    snapshot("pendulum_code", &code(pendulum()));
}

#[test]
fn double_pendulum_equations() {
    snapshot("double_pendulum_equations", &equations(double_pendulum()));
}

#[test]
fn double_pendulum_code() {
    snapshot("double_pendulum_code", &code(double_pendulum()));
}

#[test]
fn cart_pole_equations() {
    snapshot("cart_pole_equations", &equations(cart_pole()));
}

#[test]
fn cart_pole_code() {
    snapshot("cart_pole_code", &code(cart_pole()));
}
