//! The `control_system!` compiler: a first-order system ẋ = f(x, u) to Rust for f, its Jacobians, its
//! control-affine structure and its Lie brackets.
//!
//! The passes, each a pure function in its own module, chained in [`control_system_with`]:
//!
//! 1. the shared front end ([`crate::front`]) parses the declaration with this macro's [`sections`];
//! 2. [`check`]: the dynamics' length, the players and the bracket length, on top of the shared item loop, into a
//!    [`check::Model`];
//! 3. [`lower`]: the dynamics to the [`symbolic`](crate::symbolic) normal form with the shared lowering;
//! 4. [`lie`]: the Jacobians, the affine split and the Lie brackets; [`locate`] finds where an input enters
//!    non-linearly when brackets are requested of a system that is not control-affine;
//! 5. [`emit`]: straight-line programs ([`crate::program`]) written as Rust ([`crate::emit::emit_program`]), and
//!    for a game (inputs grouped by player) [`players`]: the `Game` implementation and the `play` method.
//!
//! Invariants of the expansion: it never panics; on errors it emits every error at once, next to a stub of the
//! struct and its trait implementations so that uses of the system elsewhere add no cascade of errors.

mod check;
mod emit;
mod lie;
mod locate;
mod lower;
mod players;
mod sections;

use proc_macro2::TokenStream;
use quote::quote;

use crate::ctxt::Ctxt;
use crate::emit::shell::Shell;
use crate::emit::table::{Dims, Generated, Trait, signature};
use crate::front::Options;
use crate::front::parse::parse_declaration;
use crate::symbolic::Pool;
use check::{BodyItem, Model};
use lie::{Derived, LieError, hall_basis};
use sections::MAX_BRACKETS;

/// Expands `control_system! { ... }` with the default options.
#[must_use]
pub fn control_system(input: TokenStream) -> TokenStream {
    control_system_with(input, &Options::default())
}

/// Expands `control_system! { ... }`.
#[must_use]
pub fn control_system_with(input: TokenStream, options: &Options) -> TokenStream {
    crate::front::expand(|cx| {
        let Some(decl) = parse_declaration(input, cx) else { return TokenStream::new() };
        let model = check::check(&decl, cx);
        match derive_model(&model, cx) {
            Some((pool, derived)) if !cx.has_errors() => emit::emit(&pool, &model, &derived, &options.krate),
            _ => stub(&model, &options.krate),
        }
    })
}

fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, Derived)> {
    let lower::Lowering { mut pool, scope, dynamics } = lower::lower_model(model, cx);
    let lets = model.body.iter().filter_map(|item| match item {
        BodyItem::Let(l) => Some(&l.name),
        BodyItem::Dynamics { .. } => None,
    });
    crate::front::scope::warn_unused(&scope, model.parameters.iter().map(|p| p.decl), lets, cx);
    let dynamics = dynamics?;
    if cx.has_errors() {
        return None;
    }
    let length = model.brackets.map(|(_, l)| l);
    match lie::derive(&mut pool, model.inputs.len(), dynamics, length) {
        Ok(derived) => Some((pool, derived)),
        Err(errors) => {
            let exprs = model.body.iter().find_map(|item| match item {
                BodyItem::Dynamics { exprs, .. } => Some(*exprs),
                BodyItem::Let(_) => None,
            });
            for e in errors {
                report(model, &mut pool, &scope, exprs.unwrap_or_default(), &e, cx);
            }
            None
        }
    }
}

fn report(
    model: &Model<'_>,
    pool: &mut Pool,
    scope: &crate::front::scope::Scope,
    exprs: &[syn::Expr],
    e: &LieError,
    cx: &Ctxt,
) {
    let names = |list: &[usize]| -> String {
        let names: Vec<String> = list.iter().map(|&k| model.inputs[k].name.to_string()).collect();
        let plural = if names.len() == 1 { "input" } else { "inputs" };
        format!("{plural} {}", crate::ctxt::name_list(&names))
    };
    match e {
        LieError::NotAffine { state, inputs } => {
            let Some(expr) = exprs.get(*state) else { return };
            let (at, inputs) = locate::locate_nonlinear(pool, scope, model.inputs.len(), expr)
                .map_or_else(|| (expr, inputs.clone()), |(at, found)| (at, found));
            let verb = if inputs.len() == 1 { "enters" } else { "enter" };
            let through = match at {
                syn::Expr::Path(p) => p.path.get_ident().filter(|i| scope.lookup_let(&i.to_string()).is_some()),
                _ => None,
            }
            .map(|binding| format!(" (through `{binding}`)"))
            .unwrap_or_default();
            cx.error_spanned_by(
                at,
                format!(
                    "`brackets` needs dynamics affine in the inputs, ẋ = f₀(x) + Σₖ gₖ(x) uₖ, but the {} {verb} the \
                     derivative of `{}` non-linearly here{through}",
                    names(&inputs),
                    model.states[*state].name
                ),
            );
        }
        LieError::TooManyBrackets(count) => {
            let Some((keyword, length)) = model.brackets else { return };
            cx.error(
                keyword.span(),
                format!(
                    "the brackets up to length {length} number {count}, more than the limit of {MAX_BRACKETS}: \
                     request a shorter length"
                ),
            );
        }
        LieError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}

/// The struct and trait implementations with bodies that are never run, emitted next to the errors.
fn stub(model: &Model<'_>, krate: &TokenStream) -> TokenStream {
    let private = quote!(#krate::__private);
    let decl = model.decl;
    let name = &decl.name;
    let mut out = Shell { attrs: &decl.attrs, vis: &decl.vis, name, parameters: &model.parameters }.stub(krate);
    let (nx, nu) = (model.nx, model.nu);
    if nx == 0 || nu == 0 {
        return out;
    }
    let states: Vec<String> = model.states.iter().map(|n| n.name.to_string()).collect();
    let inputs: Vec<String> = model.inputs.iter().map(|n| n.name.to_string()).collect();
    // Rejected names leave gaps; the stub's name lists only need the right length.
    let pad = |mut names: Vec<String>, n: usize| {
        names.resize(n, String::new());
        names
    };
    let (states, inputs) = (pad(states, nx), pad(inputs, nu));
    let bracket_count = model.brackets.map(|(_, length)| hall_basis(nu, length).len().min(MAX_BRACKETS));
    let bracket_names = bracket_count.map(|nb| {
        let names = vec![""; nb];
        quote!(#[allow(missing_docs)] pub const BRACKETS: [&'static str; #nb] = [#(#names),*];)
    });
    out.extend(quote! {
        impl #name<f64> {
            #[allow(missing_docs)]
            pub const STATES: [&'static str; #nx] = [#(#states),*];
            #[allow(missing_docs)]
            pub const INPUTS: [&'static str; #nu] = [#(#inputs),*];
            #bracket_names
        }
    });
    let never = quote!(::core::unimplemented!("this system failed to compile"));
    let sizes = Dims::first_order(nx, nu, bracket_count.unwrap_or(0));
    let stubs = |owner: Trait| -> TokenStream {
        let signatures = Generated::of(owner).map(|f| signature(f, &private, sizes, false, false));
        quote!(#(#signatures { #never })*)
    };
    let first_order = crate::emit::first_order_system(&private, name, (nx, nu), (&states, &inputs), None);
    let (control, affine) = (stubs(Trait::ControlSystem), stubs(Trait::ControlAffine));
    out.extend(quote! {
        #first_order
        impl<T: #private::Real> #private::ControlSystem<#nx, #nu> for #name<T> {
            #control
        }
        impl<T: #private::Real> #private::ControlAffine<#nx, #nu> for #name<T> {
            const DRIFTLESS: bool = true;
            #affine
        }
    });
    out.extend(players::emit(name, &model.players, nx, nu, krate, true));
    if let Some(nb) = bracket_count {
        let names = vec![""; nb];
        let lengths = vec![1usize; nb];
        let brackets = stubs(Trait::LieBrackets);
        out.extend(quote! {
            impl<T: #private::Real> #private::LieBrackets<#nx, #nu, #nb> for #name<T> {
                const BRACKETS: [&'static str; #nb] = [#(#names),*];
                const LENGTHS: [usize; #nb] = [#(#lengths),*];
                #brackets
            }
        });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
