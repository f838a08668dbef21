//! How the generated functions of a mechanical system read their variables: `q`, `qd`, `self.<parameter>`, `qdd`,
//! `tau`, `u` and `t`, with one local name per variable from the declaration's table of variables.

use proc_macro2::{Delimiter, Group, Ident, Literal, TokenStream, TokenTree};
use quote::quote;

use crate::emit::arg;
use crate::front::variables::Variables;
use crate::symbolic::Var;

/// What the emitter needs to know about names: the variables' table, and the parameters' identifiers, which
/// keep the spans the user wrote for `self.<parameter>`.
pub(crate) struct Names<'a> {
    /// The path of the facade crate, `::lagrange` unless configured otherwise.
    pub(crate) krate: TokenStream,
    /// The parameters' identifiers.
    pub(crate) parameters: Vec<&'a Ident>,
    /// The one table of the declaration's variables.
    pub(crate) variables: &'a Variables,
}

/// How a mechanical system's functions read their variables: `q`, `qd`, `self.<parameter>`, `qdd` for
/// accelerations, `tau` for generalized forces, `u` for inputs and `t` for time.
///
/// Why it is fast: the arguments' identifiers are made once, here, and each load is three tokens pushed into one
/// stream; every function loads every variable it reads, so formatting and checking the argument's name and
/// building the index through `quote!` at each load added up.
pub(crate) fn mechanical_load<'n>(names: &'n Names<'n>) -> impl Fn(Var) -> (String, TokenStream) + 'n {
    let [q, qd, qdd, tau, u, t] = ["q", "qd", "qdd", "tau", "u", "t"].map(arg);
    move |v| {
        let local = names.variables.local(v);
        let (argument, k) = match v {
            Var::Param(k) => {
                let p = names.parameters[k as usize];
                return (local, quote!(self.#p));
            }
            Var::Time => return (local, TokenTree::Ident(t.clone()).into()),
            Var::Coord(k) => (&q, k),
            Var::Vel(k) => (&qd, k),
            Var::Acc(k) => (&qdd, k),
            Var::Force(k) => (&tau, k),
            Var::Input(k) => (&u, k),
        };
        // `a[k]`, as `quote!(#a[#k])` writes it: the index is a `usize` literal in brackets.
        let index = TokenTree::Literal(Literal::usize_suffixed(usize::from(k)));
        let bracket = Group::new(Delimiter::Bracket, index.into());
        let load: TokenStream = [TokenTree::Ident(argument.clone()), TokenTree::Group(bracket)].into_iter().collect();
        (local, load)
    }
}
