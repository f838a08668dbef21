//! Emission of the players of a game (a `control_system!` whose inputs are grouped by player): the runtime's
//! `Game` trait with the players' names and input ranges, and the `play` method joining one strategy per player
//! into the closed-loop controller.
//!
//! Invariants, as for the rest of the emitted code: the runtime is reached through absolute paths under the
//! configured crate path; the parameters of `play` and every local are prefixed with `__` and mixed-site, so that no
//! user item can capture them; nothing is emitted for a declaration without players.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::check::PlayerModel;

/// A player's name as written, without the `r#` of a raw identifier.
fn player_name(player: &PlayerModel<'_>) -> String {
    let name = player.name.to_string();
    name.strip_prefix("r#").map_or_else(|| name.clone(), str::to_owned)
}

/// A hygienic identifier for generated code.
fn local(name: &str) -> Ident {
    Ident::new(&format!("__{name}"), Span::mixed_site())
}

/// The `Game` implementation, the inherent `PLAYERS` and the `play` method of a game with `nx` states and `nu`
/// inputs; `stub` makes `play` return a controller that panics, for a declaration that failed to compile.
pub(super) fn emit(
    name: &Ident,
    players: &[PlayerModel<'_>],
    nx: usize,
    nu: usize,
    krate: &TokenStream,
    stub: bool,
) -> TokenStream {
    if players.is_empty() {
        return TokenStream::new();
    }
    let private = quote!(#krate::__private);
    let game = quote!(#krate::__private);
    let np = players.len();
    let entries = players.iter().map(|p| {
        let (player, start, end) = (player_name(p), p.inputs.start, p.inputs.end);
        quote!(#game::Player { name: #player, inputs: #start..#end })
    });
    let list = quote!([#(#entries),*]);
    let strategy_types: Vec<Ident> = (0..np).map(|i| local(&format!("P{i}"))).collect();
    // Named after the players; a name declared twice (an error reported already) is numbered to stay unique.
    let mut seen = std::collections::HashSet::new();
    let arguments: Vec<Ident> = players
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let name = player_name(p);
            if seen.insert(name.clone()) { local(&name) } else { local(&format!("{name}_{i}")) }
        })
        .collect();
    let keeps: Vec<Ident> = (0..np).map(|i| local(&format!("k{i}"))).collect();
    let controls: Vec<Ident> = (0..np).map(|i| local(&format!("u{i}"))).collect();
    let (t, x) = (local("t"), local("x"));
    let bounds = players.iter().zip(&strategy_types).map(|(p, ty)| {
        let m = p.inputs.len();
        quote!(#ty: #game::Strategy<T, #nx, #m>)
    });
    let state = quote!(#private::SVector<T, #nx>);
    let input = quote!(#private::SVector<T, #nu>);
    let body = if stub {
        quote! {
            let _ = (#(#arguments),*);
            move |_: T, _: &#state| -> #input { ::core::unimplemented!("this system failed to compile") }
        }
    } else {
        let evaluations = players.iter().enumerate().map(|(i, p)| {
            let (k, u, m) = (&keeps[i], &controls[i], p.inputs.len());
            quote!(let #u = #game::Strategy::<T, #nx, #m>::control(&mut #k, #t, #x);)
        });
        let components = players.iter().enumerate().flat_map(|(i, p)| {
            let u = &controls[i];
            (0..p.inputs.len()).map(move |j| quote!(#u[#j]))
        });
        quote! {
            #(let mut #keeps = #arguments;)*
            move |#t: T, #x: &#state| -> #input {
                #(#evaluations)*
                #private::SVector::<T, #nu>::from([#(#components),*])
            }
        }
    };
    let described: Vec<String> = players
        .iter()
        .map(|p| {
            format!("`{}` sets input{} {}", player_name(p), if p.inputs.len() == 1 { "" } else { "s" }, input_range(p))
        })
        .collect();
    let doc = format!(
        "The closed loop of one feedback strategy per player, u = ({}), as a controller for any integrator: {}.",
        players.iter().map(|p| format!("k_{}(t, x)", player_name(p))).collect::<Vec<_>>().join(", "),
        described.join(", ")
    );
    quote! {
        impl<T: #private::Real> #game::Game<#nx, #nu, #np> for #name<T> {
            const PLAYERS: [#game::Player; #np] = #list;
        }

        impl #name<f64> {
            /// The players, each with the range of inputs it sets, in declaration order.
            pub const PLAYERS: [#game::Player; #np] = #list;
        }

        impl<T: #private::Real> #name<T> {
            #[doc = #doc]
            #[allow(clippy::unused_self)]
            pub fn play<#(#strategy_types),*>(&self, #(#arguments: #strategy_types),*)
                -> impl #krate::__private::Controller<T, #nx, #nu> + use<T, #(#strategy_types),*>
            where
                #(#bounds),*
            {
                #body
            }
        }
    }
}

/// The inputs of a player as text for the documentation: `u[0]` or `u[1..3]`.
fn input_range(player: &PlayerModel<'_>) -> String {
    let r = &player.inputs;
    if r.len() == 1 { format!("`u[{}]`", r.start) } else { format!("`u[{}..{}]`", r.start, r.end) }
}

/// The lines naming the players and their inputs, for the generated struct's documentation.
pub(super) fn doc_lines(players: &[PlayerModel<'_>], inputs: &[String]) -> Vec<String> {
    players
        .iter()
        .map(|p| {
            let names: Vec<&str> = p.inputs.clone().filter_map(|k| inputs.get(k).map(String::as_str)).collect();
            format!("player {}: {}", player_name(p), names.join(", "))
        })
        .collect()
}
