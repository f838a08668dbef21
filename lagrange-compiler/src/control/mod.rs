//! The `control_system!` compiler: a first-order system ẋ = f(x, u) to Rust for f, its Jacobians, its
//! control-affine structure and its Lie brackets.
//!
//! The passes, each a pure function in its own module, chained in [`control_system_with`]:
//!
//! 1. the shared front end ([`crate::front`]) parses the declaration with this macro's [`sections`];
//! 2. [`check`]: the dynamics' length, the players and the bracket length, on top of the shared item loop, into a
//!    [`check::Model`];
//! 3. [`lower`]: the dynamics to the [`symbolic`](crate::symbolic) normal form with the shared lowering;
//! 4. [`derive`]: [`lie`] derives the Jacobians, the affine split and the Lie brackets, [`hamiltonian`] the
//!    Hamiltonian of a declaration with a running or terminal cost and its derivatives, and [`diagnostics`] renders
//!    its failures ([`locate`] finds where an input enters non-linearly when brackets are requested of a system
//!    that is not control-affine);
//! 5. [`emit`]: straight-line programs ([`crate::program`]) written as Rust ([`crate::emit::emit_program`]), the
//!    runtime's `optimal::HamiltonianDerivatives` for an optimal-control problem, and
//!    for a game (inputs grouped by player) [`players`]: the `Game` implementation and the `play` method;
//! 6. on any error, [`fallback`]: a stub of the struct and its traits.
//!
//! Invariants of the expansion: it never panics; on errors it emits every error at once, next to a stub of the
//! struct and its trait implementations so that uses of the system elsewhere add no cascade of errors.

mod check;
mod derive;
mod diagnostics;
mod emit;
mod fallback;
mod hamiltonian;
mod lie;
mod locate;
mod lower;
mod players;
mod sections;

use proc_macro2::TokenStream;

use crate::front::Options;
use crate::front::parse::parse_declaration;

/// Expands `control_system! { ... }` with the default options.
#[must_use]
pub fn control_system(input: TokenStream) -> TokenStream {
    control_system_with(input, &Options::default())
}

/// Expands `control_system! { ... }`.
#[must_use]
pub fn control_system_with(input: TokenStream, options: &Options) -> TokenStream {
    crate::front::expand(input, |input, cx| {
        let Some(decl) = parse_declaration(input, cx) else { return TokenStream::new() };
        let model = check::check(&decl, cx);
        match derive::derive_model(&model, cx) {
            Some((pool, derived, optimal)) if !cx.has_errors() => {
                emit::emit(&pool, &model, &derived, optimal.as_ref(), &options.krate)
            }
            _ => fallback::stub(&model, &options.krate),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use quote::quote;

    /// The expansion of a declaration, checked to be valid Rust, pretty-printed.
    fn expand(input: TokenStream) -> String {
        let tokens = control_system(input);
        let file: syn::File = syn::parse2(tokens).expect("the expansion is valid Rust");
        prettyplease::unparse(&file)
    }

    #[test]
    fn unicycle_expands_to_straight_line_code() {
        let code = expand(quote! {
            pub struct Unicycle {
                states: [x, y, theta],
                inputs: [v, omega],
                dynamics: [v * cos(theta), v * sin(theta), omega],
                brackets: 2,
            }
        });
        if std::env::var_os("SHOW_EXPANSION").is_some() {
            println!("{code}");
        }
        assert!(
            code.contains("ControlAffine<3usize, 2usize>") && code.contains("LieBrackets<3usize, 2usize, 3usize>"),
            "{code}"
        );
        assert!(code.contains("const DRIFTLESS: bool = true"), "{code}");
        assert!(!code.contains("compile_error"), "{code}");
    }

    #[test]
    fn players_give_a_game_and_play() {
        let code = expand(quote! {
            pub struct Duel {
                states: [x, y],
                inputs: [pursuer: [phi], evader: [psi, speed]],
                dynamics: [speed * cos(psi) - cos(phi), speed * sin(psi) - sin(phi)],
            }
        });
        assert!(code.contains("Game<2usize, 3usize, 2usize>"), "{code}");
        assert!(code.contains("inputs: 0usize..1usize") && code.contains("inputs: 1usize..3usize"), "{code}");
        assert!(code.contains("pub fn play<__P0, __P1>(") && code.contains("__evader: __P1"), "{code}");
        assert!(code.contains("Strategy<T, 2usize, 2usize>"), "{code}");
        assert!(code.contains("player evader: psi, speed"), "{code}");
        assert!(!code.contains("compile_error"), "{code}");
        // Without groups, nothing of the kind.
        let plain = expand(quote! {
            pub struct Plain { states: [x], inputs: [u], dynamics: [u] }
        });
        assert!(!plain.contains("Game<") && !plain.contains("fn play"), "{plain}");
    }

    #[test]
    fn costs_give_the_hamiltonian() {
        let code = expand(quote! {
            pub struct Fishing {
                states: [prey, predator],
                inputs: [w],
                parameters: [c0 = 0.4, c1 = 0.2, w_max = 1.0],
                dynamics: [prey - prey * predator - c0 * prey * w, -predator + prey * predator - c1 * predator * w],
                running_cost: (prey - 1.0).powi(2) + (predator - 1.0).powi(2),
                terminal_cost: prey * predator,
                bounds: [0.0..=w_max],
            }
        });
        if std::env::var_os("SHOW_EXPANSION").is_some() {
            println!("{code}");
        }
        assert!(code.contains("HamiltonianDerivatives<2usize, 1usize> for Fishing<T>"), "{code}");
        assert!(code.contains("type Scalar = T"), "{code}");
        for f in ["state_rate", "running_cost", "state_gradient", "input_gradient", "input_hessian", "terminal_cost"] {
            assert!(code.contains(&format!("fn {f}(")), "no `{f}` in {code}");
        }
        assert!(code.contains("0 ≤ w ≤ w_max"), "{code}");
        assert!(!code.contains("compile_error"), "{code}");
        // Without costs, nothing of the kind.
        let plain = expand(quote! {
            pub struct Plain { states: [x], inputs: [u], dynamics: [u] }
        });
        assert!(!plain.contains("HamiltonianDerivatives"), "{plain}");
    }

    #[test]
    fn errors_come_with_a_stub() {
        let code = expand(quote! {
            pub struct Car {
                states: [x, y, theta],
                inputs: [v, phi],
                dynamics: [v * cos(theta), v * sin(theta), v * tan(phi)],
                brackets: 2,
            }
        });
        assert!(code.contains("compile_error"), "{code}");
        assert!(code.contains("unimplemented"), "{code}");
        assert!(code.contains("LieBrackets<3usize, 2usize, 3usize>"), "{code}");
    }
}
