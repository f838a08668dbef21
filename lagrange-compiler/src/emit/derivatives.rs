//! `forward_dynamics_derivatives` as one straight-line body, for every mechanical macro: q̈ by the forward
//! dynamics' own solve and pivot tests, then ∂q̈/∂q, ∂q̈/∂q̇ and ∂q̈/∂τ = M⁻¹ from the same M and factors
//! ([`crate::program::forward_sensitivities`]) where the input is the generalized force (u = τ), or ∂q̈/∂u =
//! −M⁻¹ ∂r/∂u ([`crate::program::input_sensitivities`]) for a declaration with `inputs`, `forces` or time
//! dependence, whose body first evaluates the generalized force τ = Q(t, q, q̇, u) that its forward dynamics solves
//! with.
//!
//! Invariants: the body returns exactly the forward dynamics' error where the forward dynamics fails (the same
//! tests, through [`super::dynamics::forward_body`]; with declared inputs, a non-finite u is named first), and on
//! success the derivatives at that q̈; it is an item of the `Linearize` implementation, overriding the runtime's
//! default, which evaluates the forward dynamics and the residual's Jacobians separately and factors M twice.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::load::Names;
use super::table::matrix;
use super::{Loads, SharedEmission, arg};
use crate::program::{NodeId, Program};

/// The outputs of the body in [`forward_derivatives_function`]'s order: the forward dynamics' outputs (q̈, then
/// the two sides of each pivot test), then ∂q̈/∂q, ∂q̈/∂q̇ and M⁻¹ by rows.
pub(crate) fn forward_derivative_outputs(
    solve: &[NodeId],
    [position, velocity, input]: &[Vec<Vec<NodeId>>; 3],
) -> Vec<NodeId> {
    let rows = position.iter().chain(velocity).chain(input).flatten();
    solve.iter().chain(rows).copied().collect()
}

/// The item `fn forward_dynamics_derivatives(&self, t, q, qd, tau)` of `n` coordinates over `outputs` (see
/// [`forward_derivative_outputs`]), its statements from the shared emission of `program`.
pub(crate) fn forward_derivatives_function(
    private: &TokenStream,
    names: &Names<'_>,
    n: usize,
    program: &Program,
    shared: &SharedEmission<'_>,
    loads: &Loads<'_>,
    outputs: &[NodeId],
) -> TokenStream {
    function(private, names, n, None, program, shared, loads, outputs)
}

/// The item `fn forward_dynamics_derivatives(&self, t, q, qd, u)` of a system with `n` coordinates and `nu`
/// declared inputs (`nx` = 2n states) over `outputs` (see [`forward_derivative_outputs`], whose last matrix is
/// ∂q̈/∂u): the generalized force τ = Q(q, q̇, u) from the `Actuated` implementation, then the program, whose
/// forward dynamics reads τ.
#[allow(clippy::too_many_arguments)]
pub(crate) fn input_derivatives_function(
    private: &TokenStream,
    names: &Names<'_>,
    (n, nx, nu): (usize, usize, usize),
    program: &Program,
    shared: &SharedEmission<'_>,
    loads: &Loads<'_>,
    outputs: &[NodeId],
) -> TokenStream {
    function(private, names, n, Some((nx, nu)), program, shared, loads, outputs)
}

/// The body of both items; `inputs` is `Some((nx, nu))` for declared inputs.
#[allow(clippy::too_many_arguments)]
fn function(
    private: &TokenStream,
    names: &Names<'_>,
    n: usize,
    inputs: Option<(usize, usize)>,
    program: &Program,
    shared: &SharedEmission<'_>,
    loads: &Loads<'_>,
    outputs: &[NodeId],
) -> TokenStream {
    let nu = inputs.map_or(n, |(_, nu)| nu);
    let (statements, values) = shared.function(outputs, loads);
    let (solve, rest) = values.split_at(3 * n);
    let (position, rest) = rest.split_at(n * n);
    let (velocity, input) = rest.split_at(n * n);
    let unchecked = super::dynamics::unchecked_inputs(program, &outputs[..n], n);
    let check =
        super::dynamics::forward_body(private, names, n, TokenStream::new(), TokenStream::new(), solve, &unchecked);
    let (t, q, qd, tau, u) = (arg("t"), arg("q"), arg("qd"), arg("tau"), arg("u"));
    let checked = Ident::new("__checked", proc_macro2::Span::mixed_site());
    let (position, velocity, input) =
        (matrix(private, n, n, position), matrix(private, n, n, velocity), matrix(private, n, nu, input));
    let vector = quote!(#private::SVector<T, #n>);
    // With declared inputs the last argument is u, and the forward dynamics solves with τ = Q(q, q̇, u), as the
    // system's `rhs` does; u is tested first, since a non-finite u spoils τ.
    let (last, force) = match inputs {
        None => (quote!(#tau: &#vector), TokenStream::new()),
        Some((nx, nu)) => (
            quote!(#u: &#private::SVector<T, #nu>),
            quote! {
                #private::check_finite("u", #u)?;
                let #tau = &<Self as #private::Actuated<#n, #nx, #nu>>::generalized_force(self, #t, #q, #qd, #u);
            },
        ),
    };
    quote! {
        #[inline]
        fn forward_dynamics_derivatives(&self, #t: T, #q: &#vector, #qd: &#vector, #last)
            -> #private::Result<#private::ForwardDerivatives<T, #n, #nu>, #private::DynamicsError> {
            let _ = #t;
            #force
            #statements
            // The forward dynamics' tests return its error; on success the block is q̈.
            let #checked: #private::Result<#vector, #private::DynamicsError> = #check;
            #private::Ok(#private::ForwardDerivatives {
                qdd: #checked?,
                position: #position,
                velocity: #velocity,
                input: #input,
            })
        }
    }
}
