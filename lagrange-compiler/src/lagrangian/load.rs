//! How the generated functions of a mechanical system read their variables: `q`, `qd`, `self.<parameter>`, `qdd`,
//! `tau`, `u` and `t`, with one local name per variable from the declaration's table of variables.

use proc_macro2::{Ident, TokenStream};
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
pub(crate) fn mechanical_load<'n>(names: &'n Names<'n>) -> impl Fn(Var) -> (String, TokenStream) + 'n {
    move |v| {
        let local = names.variables.local(v);
        let (argument, k) = match v {
            Var::Param(k) => {
                let p = names.parameters[k as usize];
                return (local, quote!(self.#p));
            }
            Var::Time => {
                let t = arg("t");
                return (local, quote!(#t));
            }
            Var::Coord(k) => ("q", k),
            Var::Vel(k) => ("qd", k),
            Var::Acc(k) => ("qdd", k),
            Var::Force(k) => ("tau", k),
            Var::Input(k) => ("u", k),
        };
        let (a, k) = (arg(argument), usize::from(k));
        (local, quote!(#a[#k]))
    }
}
