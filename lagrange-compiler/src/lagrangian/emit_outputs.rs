//! Emission of the named outputs ([`super::outputs`]): for each output `y`, the inherent methods `y`, `y_jacobian`
//! and `y_bias` of the generated struct.
//!
//! Invariants: the three methods of every output come from one straight-line program, so a subexpression shared by
//! outputs or by an output and its Jacobian is computed once per call; they allocate nothing; a method takes `t`
//! only when its output depends on time, and `qd` only when its value needs the velocities.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use super::outputs::{Level, Output};
use crate::emit::load::{Names, mechanical_load};
use crate::emit::table::{matrix, reserved, vector};
use crate::emit::{Loads, SharedEmission, arg, block};
use crate::program::Builder;
use crate::symbolic::{Pool, Series, Var};

/// The inherent methods of every output, in one `impl` block; empty without outputs.
pub(super) fn emit_outputs(pool: &Pool, outputs: &[Output], n: usize, names: &Names<'_>, name: &Ident) -> TokenStream {
    if outputs.is_empty() {
        return TokenStream::new();
    }
    let krate = &names.krate;
    let private = quote!(#krate::__private);
    let mut builder = Builder::new(pool);
    let all: Vec<&Series> =
        outputs.iter().flat_map(|o| o.value.entries.iter().chain(&o.jacobian).chain(&o.bias)).collect();
    builder.prime(&all);
    let uses: Vec<[Vec<crate::program::NodeId>; 3]> = outputs
        .iter()
        .map(|o| {
            let value: Vec<&Series> = o.value.entries.iter().collect();
            let jacobian: Vec<&Series> = o.jacobian.iter().collect();
            let bias: Vec<&Series> = o.bias.iter().collect();
            [builder.outputs(&value), builder.outputs(&jacobian), builder.outputs(&bias)]
        })
        .collect();
    let program = builder.program;
    let load = mechanical_load(names);
    let name_of = |v: Var| load(v).0;
    let arguments = reserved();
    let flat: Vec<&[crate::program::NodeId]> = uses.iter().flat_map(|u| u.iter().map(Vec::as_slice)).collect();
    let shared = SharedEmission::new(&program, &flat, krate, &arguments, &name_of);
    let loads = Loads { krate, arguments: &[], load: &load };
    let (t, q, qd) = (arg("t"), arg("q"), arg("qd"));
    let state = quote!(&#private::SVector<T, #n>);
    let methods = outputs.iter().zip(&uses).flat_map(|(output, [value, jacobian, bias])| {
        let time = output.time_varying.then(|| quote!(#t: T,));
        let silence = if output.time_varying { quote!(let _ = #t;) } else { TokenStream::new() };
        let takes_velocity = output.level == Level::Velocity;
        let m = output.rows();
        let body = |uses: &[crate::program::NodeId], shape: OutputShape| {
            let (statements, values) = shared.function(uses, &loads);
            let tail = shape.construct(&private, &values);
            block(silence.clone(), statements, tail)
        };
        let value_shape = match output.level {
            Level::Orientation => OutputShape::Matrix(3, 3),
            _ if output.value.shape.is_scalar() => OutputShape::Scalar,
            _ => OutputShape::Vector(m),
        };
        let bias_shape = if m == 1 { OutputShape::Scalar } else { OutputShape::Vector(m) };
        let (value_ty, jacobian_ty, bias_ty) =
            (value_shape.ty(&private), OutputShape::Matrix(m, n).ty(&private), bias_shape.ty(&private));
        let value_args = if takes_velocity { quote!(#q: #state, #qd: #state) } else { quote!(#q: #state) };
        let (value_body, jacobian_body, bias_body) =
            (body(value, value_shape), body(jacobian, OutputShape::Matrix(m, n)), body(bias, bias_shape));
        let method = &output.name;
        let (jacobian_name, bias_name) = (format_ident!("{}_jacobian", method), format_ident!("{}_bias", method));
        let what = output.name.to_string();
        let (value_doc, jacobian_doc, bias_doc) = docs(&what, output.level);
        [
            quote! { #[doc = #value_doc] #[must_use] pub fn #method(&self, #time #value_args) -> #value_ty #value_body },
            quote! { #[doc = #jacobian_doc] #[must_use] pub fn #jacobian_name(&self, #time #q: #state) -> #jacobian_ty #jacobian_body },
            quote! { #[doc = #bias_doc] #[must_use] pub fn #bias_name(&self, #time #q: #state, #qd: #state) -> #bias_ty #bias_body },
        ]
    });
    quote! {
        impl<T: #private::Real> #name<T> {
            #(#methods)*
        }
    }
}

/// The documentation of an output's three methods.
fn docs(what: &str, level: Level) -> (String, String, String) {
    match level {
        Level::Position => (
            format!("The output `{what}` y(q), as declared."),
            format!("The Jacobian J(q) = ∂y/∂q of the output `{what}`: ẏ = J q̇."),
            format!("The bias J̇(q, q̇) q̇ of the output `{what}`: ÿ = J q̈ + J̇ q̇."),
        ),
        Level::Orientation => (
            format!("The orientation `{what}`, a rotation matrix R(q), as declared."),
            format!(
                "The space-frame angular-velocity Jacobian J(q) of the orientation `{what}`: ω = J q̇, with ω̂ = Ṙ Rᵀ."
            ),
            format!("The bias J̇(q, q̇) q̇ of the orientation `{what}`: ω̇ = J q̈ + J̇ q̇."),
        ),
        Level::Velocity => (
            format!("The output `{what}` v(q, q̇) = J(q) q̇, as declared."),
            format!("The Jacobian J(q) = ∂v/∂q̇ of the output `{what}`."),
            format!("The bias of the output `{what}`: v̇ = J q̈ + bias(q, q̇)."),
        ),
    }
}

/// The Rust type of an output method's result.
#[derive(Clone, Copy)]
enum OutputShape {
    Scalar,
    Vector(usize),
    Matrix(usize, usize),
}

impl OutputShape {
    fn ty(self, private: &TokenStream) -> TokenStream {
        match self {
            OutputShape::Scalar => quote!(T),
            OutputShape::Vector(m) => quote!(#private::SVector<T, #m>),
            OutputShape::Matrix(r, c) => quote!(#private::SMatrix<T, #r, #c>),
        }
    }

    fn construct(self, private: &TokenStream, values: &[Ident]) -> TokenStream {
        match self {
            OutputShape::Scalar => quote!(#(#values)*),
            OutputShape::Vector(_) => vector(private, values),
            OutputShape::Matrix(r, c) => matrix(private, r, c, values),
        }
    }
}
