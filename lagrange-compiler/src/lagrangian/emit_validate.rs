//! Emission of `validate()`: the run-time half of the rigid bodies' physical validity ([`super::validity`]), for a
//! declaration whose bodies' mass, inertia or rotation depend on parameters.
//!
//! Invariants: the method exists exactly when some body leaves a quantity for run time; its body is one
//! straight-line program of the quantities (they depend on parameters only, read as `self.<parameter>`), then one
//! call of the runtime's check per such body, in body order, returning the first failure; it allocates nothing.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::validity::RuntimeChecks;
use crate::emit::load::{Names, mechanical_load};
use crate::emit::{Loads, emit_program};
use crate::program::Builder;
use crate::symbolic::{Pool, Series};

/// The name of the generated method, which an output must not take.
pub(super) const VALIDATE: &str = "validate";

/// The inherent `validate()` of a system whose bodies leave checks for run time; empty when none does.
pub(super) fn emit_validate(
    pool: &Pool,
    checks: &[(usize, RuntimeChecks)],
    names: &Names<'_>,
    name: &Ident,
) -> TokenStream {
    if checks.is_empty() {
        return TokenStream::new();
    }
    let krate = &names.krate;
    let private = quote!(#krate::__private);
    // Every quantity of every body, in the order of the calls below.
    let mut all: Vec<&Series> = Vec::new();
    for (_, c) in checks {
        all.extend(&c.mass);
        all.extend(c.gram.iter().flatten());
        all.extend(&c.determinant);
        all.extend(c.inertia.iter().flatten());
    }
    let mut builder = Builder::new(pool);
    builder.prime(&all);
    let outputs = builder.outputs(&all);
    let program = builder.program;
    let load = mechanical_load(names);
    let loads = Loads { krate, arguments: &[], load: &load };
    let (statements, values) = emit_program(&program, &outputs, &loads);
    let mut values = values.into_iter();
    // `Some(value)` of the next `count` locals, an array when `matrix`, or `None`.
    let mut take = |count: Option<usize>, matrix: bool| match count {
        Some(count) => {
            let v: Vec<Ident> = values.by_ref().take(count).collect();
            if matrix { quote!(#private::Some([#(#v),*])) } else { quote!(#private::Some(#(#v)*)) }
        }
        None => quote!(#private::None),
    };
    let calls: Vec<TokenStream> = checks
        .iter()
        .map(|(body, c)| {
            let mass = take(c.mass.as_ref().map(|_| 1), false);
            let gram = take(c.gram.as_ref().map(Vec::len), true);
            let determinant = take(c.determinant.as_ref().map(|_| 1), false);
            let inertia = take(c.inertia.as_ref().map(Vec::len), true);
            quote!(#private::DynamicsError::__check_body::<T>(#body, #mass, #gram, #determinant, #inertia)?;)
        })
        .collect();
    let bodies: Vec<String> = checks.iter().map(|(k, _)| k.to_string()).collect();
    let doc = format!(
        "Checks that the rigid bodies are physically valid with these parameters: a mass that is not negative, an \
         inertia tensor that is positive definite with principal moments within the triangle inequality, and a \
         rotation that is orthogonal with determinant 1.\n\n\
         The compiler judges every constant of a body, and the quantities that depend on parameters at the \
         parameters' defaults; this method judges the latter (those of bodies {}, counted from 0 in `bodies`) with \
         the values the struct holds, for a system built with a struct literal, with parameters without defaults or \
         with fields changed after `new()`. `new()` does not call it: its defaults passed at compile time.\n\n\
         # Errors\n\n\
         `DynamicsError::InvalidBody` for the first body and check that fail, in body order and, within a body, \
         mass, rotation, inertia; its `check` says which and its `value` the offending value.",
        bodies.join(", ")
    );
    quote! {
        impl<T: #private::Real> #name<T> {
            #[doc = #doc]
            pub fn validate(&self) -> #private::Result<(), #private::DynamicsError> {
                #statements
                #(#calls)*
                #private::Ok(())
            }
        }
    }
}
