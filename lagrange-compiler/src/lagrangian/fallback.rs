//! What `lagrangian!` emits next to its errors: the struct and its trait implementations with bodies that are never
//! run, so that uses of the system elsewhere add no cascade of secondary errors.

use proc_macro2::TokenStream;
use quote::quote;

use super::check::{BodyItem, Model};
use super::sections::Section;
use crate::emit::mechanical::{Mechanical, never};
use crate::emit::shell::Shell;
use crate::emit::table::{Dims, Generated, Trait, signature};
use crate::front::variables::Variables;

/// The struct and trait implementations with bodies that are never run, emitted next to the errors.
pub(super) fn stub(model: &Model<'_>, krate: &TokenStream) -> TokenStream {
    let decl = model.decl;
    let (vis, name) = (&decl.vis, &decl.name);
    let mut out = Shell { attrs: &decl.attrs, vis, name, parameters: &model.parameters }.stub(krate);
    let n = model.coordinates.len();
    if n > 0 {
        out.extend(stub_traits(model, krate, n));
    }
    out
}

/// Whether a syntax node mentions the identifier `t`, the stub's guess of a time-varying system.
fn mentions_time(tokens: TokenStream) -> bool {
    tokens.into_iter().any(|tree| match tree {
        proc_macro2::TokenTree::Ident(i) => i == "t",
        proc_macro2::TokenTree::Group(g) => mentions_time(g.stream()),
        _ => false,
    })
}

/// The stub's trait implementations, with the sizes the real ones would have: the inputs as declared, the
/// constraints as listed, `TimeVaryingLagrangian` when an energy or a `let` mentions `t`.
fn stub_traits(model: &Model<'_>, krate: &TokenStream, n: usize) -> TokenStream {
    let private = quote!(#krate::__private);
    let name = &model.decl.name;
    let nx = 2 * n;
    let names: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let inputs: Vec<String> = if model.has_inputs && !model.inputs.is_empty() {
        model.inputs.iter().map(|u| u.name.to_string()).collect()
    } else {
        names.iter().map(|c| format!("tau_{c}")).collect()
    };
    // The stub's names only need the right number of entries; the table gives them as the real system would.
    let variables = Variables::new(&names, &[], &inputs);
    let states = variables.states();
    let nu = inputs.len();
    let (mut time_varying, mut constraints, mut contacts) = (false, 0usize, 0usize);
    for item in &model.body {
        match item {
            BodyItem::Let(l) => time_varying |= mentions_time(quote::ToTokens::to_token_stream(&l.expr)),
            BodyItem::Expr { section: Section::Kinetic | Section::Potential | Section::Dissipation, expr, .. } => {
                time_varying |= mentions_time(quote::ToTokens::to_token_stream(*expr));
            }
            BodyItem::List { section: Section::Constraints | Section::VelocityConstraints, exprs, .. } => {
                constraints += exprs.len();
            }
            BodyItem::List { section: Section::Contacts, exprs, .. } => contacts = exprs.len(),
            BodyItem::Expr { .. } | BodyItem::List { .. } => {}
        }
    }
    let never = never();
    let dims = Dims::mechanical(n, nu, constraints, contacts);
    // Every function of a trait from the one table, forward and inverse dynamics too (the trait's defaults
    // would do, but the stub need not know which have one).
    let stubs = |functions: &mut dyn Iterator<Item = Generated>| -> TokenStream {
        let signatures = functions.map(|f| signature(f, &private, dims, time_varying, false));
        quote!(#(#signatures { #never })*)
    };
    let (coordinates, states) = (pad(names, n), pad(states, nx));
    let mechanical = Mechanical {
        private: &private,
        name,
        coordinates: &coordinates,
        states: &states,
        inputs: &inputs,
        dims,
        time_varying,
    };
    let constants = mechanical.constants(TokenStream::new());
    let inherent = mechanical.inherent(TokenStream::new());
    let lagrangian = mechanical.lagrangian_stub();
    let header = |owner: Trait| owner.header(&private, dims, false);
    let (constrained_header, linearize_header, hamiltonian_header, variational_header, actuated_header) = (
        header(Trait::Constrained),
        header(Trait::Linearize),
        header(Trait::Hamiltonian),
        header(Trait::VariationalDerivatives),
        header(Trait::Actuated),
    );
    let analysis = if constraints > 0 {
        let k = constraints;
        let texts = vec![String::new(); k];
        let functions = stubs(&mut Generated::of(Trait::Constrained));
        quote! {
            impl<T: #private::Real> #constrained_header for #name<T> {
                const CONSTRAINTS: [&'static str; #k] = [#(#texts),*];
                const HOLONOMIC: usize = 0;
                #functions
            }
        }
    } else {
        let (linearize, hamiltonian, variational) = (
            stubs(&mut Generated::of(Trait::Linearize)),
            stubs(&mut Generated::of(Trait::Hamiltonian)),
            stubs(&mut Generated::of(Trait::VariationalDerivatives)),
        );
        quote! {
            impl<T: #private::Real> #linearize_header for #name<T> {
                #linearize
            }
            impl<T: #private::Real> #hamiltonian_header for #name<T> {
                const CANONICAL_STATES: [&'static str; #nx] = [#(#states),*];
                #hamiltonian
            }
            impl<T: #private::Real> #variational_header for #name<T> {
                #variational
            }
        }
    };
    let actuated = stubs(&mut Generated::of(Trait::Actuated));
    let contact = (contacts > 0).then(|| {
        let functions = stubs(&mut Generated::of(Trait::Contact));
        let header = Trait::Contact.header(&private, dims, false);
        quote!(impl<T: #private::Real> #header for #name<T> { #functions })
    });
    let first_order = mechanical.first_order(None);
    let outputs = stub_outputs(model, krate, n);
    quote! {
        #constants
        #inherent
        #outputs
        #lagrangian
        #first_order
        impl<T: #private::Real> #actuated_header for #name<T> {
            #actuated
        }
        #analysis
        #contact
    }
}

/// Names padded or cut to the length the real system's constant would have: a rejected name leaves a gap.
fn pad(mut names: Vec<String>, n: usize) -> Vec<String> {
    names.resize(n, String::new());
    names
}

/// The methods of the declared outputs, generic in their result so that any use of them type-checks: their shapes
/// are unknown when the declaration failed. An output is taken to need velocities when its expression mentions
/// `dot` or an angular velocity, and time when it mentions `t`.
fn stub_outputs(model: &Model<'_>, krate: &TokenStream, n: usize) -> TokenStream {
    let private = quote!(#krate::__private);
    let name = &model.decl.name;
    let vector = quote!(&#private::SVector<T, #n>);
    let never = quote!(::core::unimplemented!("this system failed to compile"));
    let entries = model.body.iter().flat_map(|item| match item {
        BodyItem::List { section: Section::Outputs, exprs, .. } => exprs.iter().collect::<Vec<_>>(),
        _ => Vec::new(),
    });
    // The real emission reports a taken or repeated name; the stub defines each free method once.
    let mut seen = std::collections::HashSet::new();
    let methods = entries.filter_map(|e| {
        let syn::Expr::Assign(a) = e else { return None };
        let syn::Expr::Path(p) = &*a.left else { return None };
        let method = p.path.get_ident()?;
        let own = super::outputs::methods(&method.to_string());
        if super::outputs::shadowed(&method.to_string()).is_some() || own.iter().any(|m| seen.contains(m)) {
            return None;
        }
        seen.extend(own);
        let tokens = quote::ToTokens::to_token_stream(&a.right);
        let time = mentions_time(tokens.clone()).then(|| quote!(_: T,));
        let velocity = mentions(tokens, &["dot", "body_angular_velocity", "spatial_angular_velocity"]);
        let value_args = if velocity { quote!(_: #vector, _: #vector) } else { quote!(_: #vector) };
        let (jacobian, bias) = (quote::format_ident!("{}_jacobian", method), quote::format_ident!("{}_bias", method));
        Some(quote! {
            pub fn #method<R>(&self, #time #value_args) -> R { #never }
            pub fn #jacobian<R>(&self, #time _: #vector) -> R { #never }
            pub fn #bias<R>(&self, #time _: #vector, _: #vector) -> R { #never }
        })
    });
    // The real system has `validate()` when a body depends on a parameter; the stub has it when it might.
    let validate = (model.sections.contains(&Section::Bodies) && !model.parameters.is_empty())
        .then(|| quote!(pub fn validate(&self) -> #private::Result<(), #private::DynamicsError> { #never }));
    quote! {
        #[allow(dead_code, missing_docs)]
        impl<T: #private::Real> #name<T> {
            #(#methods)*
            #validate
        }
    }
}

/// Whether a syntax node mentions one of these identifiers.
fn mentions(tokens: TokenStream, names: &[&str]) -> bool {
    tokens.into_iter().any(|tree| match tree {
        proc_macro2::TokenTree::Ident(i) => names.iter().any(|n| i == n),
        proc_macro2::TokenTree::Group(g) => mentions(g.stream(), names),
        _ => false,
    })
}
