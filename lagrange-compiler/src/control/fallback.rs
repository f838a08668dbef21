//! What `control_system!` emits next to its errors: the struct and its trait implementations with bodies that are
//! never run, so that uses of the system elsewhere add no cascade of secondary errors.

use proc_macro2::TokenStream;
use quote::quote;

use super::check::Model;
use super::lie::hall_basis;
use super::players;
use super::sections::MAX_BRACKETS;
use crate::emit::shell::Shell;
use crate::emit::table::{Dims, Generated, Trait, signature};

/// The struct and trait implementations with bodies that are never run, emitted next to the errors.
pub(super) fn stub(model: &Model<'_>, krate: &TokenStream) -> TokenStream {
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
    let (system_header, affine_header, brackets_header) = (
        Trait::ControlSystem.header(&private, sizes, false),
        Trait::ControlAffine.header(&private, sizes, false),
        Trait::LieBrackets.header(&private, sizes, false),
    );
    let stubs = |owner: Trait| -> TokenStream {
        let signatures = Generated::of(owner).map(|f| signature(f, &private, sizes, false, false));
        quote!(#(#signatures { #never })*)
    };
    let first_order = crate::emit::first_order_system(&private, name, (nx, nu), (&states, &inputs), None);
    let (control, affine) = (stubs(Trait::ControlSystem), stubs(Trait::ControlAffine));
    out.extend(quote! {
        #first_order
        impl<T: #private::Real> #system_header for #name<T> {
            #control
        }
        impl<T: #private::Real> #affine_header for #name<T> {
            const DRIFTLESS: bool = true;
            #affine
        }
    });
    if model.optimal {
        let header = Trait::HamiltonianDerivatives.header(&private, sizes, false);
        let functions = stubs(Trait::HamiltonianDerivatives);
        out.extend(quote! {
            impl<T: #private::Real> #header for #name<T> {
                type Scalar = T;
                #functions
            }
        });
    }
    out.extend(players::emit(name, &model.players, nx, nu, krate, true));
    if let Some(nb) = bracket_count {
        let names = vec![""; nb];
        let lengths = vec![1usize; nb];
        let brackets = stubs(Trait::LieBrackets);
        out.extend(quote! {
            impl<T: #private::Real> #brackets_header for #name<T> {
                const BRACKETS: [&'static str; #nb] = [#(#names),*];
                const LENGTHS: [usize; #nb] = [#(#lengths),*];
                #brackets
            }
        });
    }
    out
}
