//! The one assembly of the mechanical traits that `lagrangian!`, `planar_chain!` and `robot!` share: the bodies of
//! `Lagrangian<N>` (or `TimeVaryingLagrangian<N>`) from one straight-line program, the trait's implementation, the
//! inherent sizes and names, the phase-space state functions and the classic `FirstOrderSystem<2N, N>`; and the same
//! items as stubs next to errors.
//!
//! Invariants: every signature comes from [`super::table`]; a stub has the real item's name, trait and sizes where
//! they are known, and is generic over the sizes where they are not, so a use of a failed system type-checks and
//! adds no error of its own.

use proc_macro2::{Group, Ident, TokenStream};
use quote::quote;

use super::dynamics::{forward_body, forward_lanes_body, unchecked_inputs};
use super::load::Names;
use super::table::{Body, Dims, Generated, Trait, signature};
use super::{Loads, SharedEmission, block};
use crate::program::{NodeId, OpCount, Program};

/// One emitted function of the `Lagrangian` family: which, its body and its size.
pub(crate) struct Function {
    /// The function.
    pub(crate) function: Generated,
    /// Its body.
    pub(crate) body: Group,
    /// Its operation count.
    pub(crate) count: OpCount,
    /// For forward dynamics, the body of its lane form (`ForwardLanes`), when the program has one.
    pub(crate) lanes: Option<Group>,
}

/// The bodies of the functions `uses` lists (each with the program outputs it returns), in that order: the
/// checked solve of forward dynamics, every other function its outputs built into its result's shape. `prefix`
/// opens every body (a time-varying system silences an unread `t` there).
pub(crate) fn bodies(
    program: &Program,
    shared: &SharedEmission<'_>,
    loads: &Loads<'_>,
    names: &Names<'_>,
    dims: Dims,
    uses: &[(Generated, Vec<NodeId>)],
    prefix: &TokenStream,
) -> Vec<Function> {
    let krate = &names.krate;
    let private = quote!(#krate::__private);
    let n = dims.n;
    uses.iter()
        .map(|(function, outputs)| {
            let (statements, values) = shared.function(outputs, loads);
            let count = program.count(outputs);
            let (body, lanes) = match function.body() {
                Body::CheckedSolve => {
                    let unchecked = unchecked_inputs(program, &outputs[..n], n);
                    let lanes =
                        forward_lanes_body(&private, n, prefix.clone(), statements.clone(), &values, &unchecked);
                    (forward_body(&private, names, n, prefix.clone(), statements, &values, &unchecked), lanes)
                }
                _ => {
                    let value = function.shape().construct(&private, dims, &values);
                    (block(prefix.clone(), statements, value), None)
                }
            };
            Function { function: *function, body, count, lanes }
        })
        .collect()
}

/// What names a mechanical system: the struct, its coordinates and the names of its phase-space states and inputs.
pub(crate) struct Mechanical<'a> {
    /// The path `krate::__private`.
    pub(crate) private: &'a TokenStream,
    /// The struct's name.
    pub(crate) name: &'a Ident,
    /// The coordinates' names, in order.
    pub(crate) coordinates: &'a [String],
    /// The states' names: the coordinates, then their velocities.
    pub(crate) states: &'a [String],
    /// The inputs' names.
    pub(crate) inputs: &'a [String],
    /// The sizes.
    pub(crate) dims: Dims,
    /// Whether the system implements `TimeVaryingLagrangian`, every function taking `t` first.
    pub(crate) time_varying: bool,
}

impl Mechanical<'_> {
    /// `impl Name<f64> { DOF, COORDINATES, STATES, extra }`: on `f64` only, so that `Name::STATES` needs no type
    /// annotation; generic code reads the traits' constants.
    pub(crate) fn constants(&self, extra: TokenStream) -> TokenStream {
        let Mechanical { name, coordinates, states, .. } = self;
        let n = self.dims.n;
        let nx = 2 * n;
        quote! {
            impl #name<f64> {
                /// The number of generalized coordinates (degrees of freedom).
                pub const DOF: usize = #n;

                /// The names of the generalized coordinates, in the order of `q`.
                pub const COORDINATES: [&'static str; #n] = [#(#coordinates),*];

                /// The names of the phase-space state's components: the coordinates, then their velocities.
                pub const STATES: [&'static str; #nx] = [#(#states),*];

                #extra
            }
        }
    }

    /// `impl<T: Real> Name<T> { state, split_state, extra }`.
    pub(crate) fn inherent(&self, extra: TokenStream) -> TokenStream {
        let Mechanical { private, name, .. } = self;
        let state_functions = super::state_functions(private, self.dims.n);
        quote! {
            impl<T: #private::Real> #name<T> {
                #state_functions
                #extra
            }
        }
    }

    /// The implementation of `Lagrangian<N>` (or `TimeVaryingLagrangian<N>`) with the functions in `functions`, in
    /// the trait's order; a function that is absent (forward dynamics beyond the unrolled solve) keeps the trait's
    /// default. A time-invariant system whose forward dynamics has a lane form implements `ForwardLanes<N>` too.
    pub(crate) fn lagrangian(&self, functions: &[Function]) -> TokenStream {
        let items = Generated::in_lagrangian(self.time_varying).filter_map(|f| {
            let emitted = functions.iter().find(|e| e.function == f)?;
            let signature = signature(f, self.private, self.dims, self.time_varying, true);
            let body = &emitted.body;
            let inline = inlining(&emitted.count);
            if f == Generated::ForwardDynamics && !self.time_varying {
                return Some(inline_forward_dynamics(self.private, &emitted.count, signature, body));
            }
            Some(quote!(#inline #signature #body))
        });
        let lagrangian = self.lagrangian_impl(quote!(#(#items)*));
        let lanes = functions.iter().find_map(|f| f.lanes.as_ref()).filter(|_| !self.time_varying);
        match lanes {
            Some(body) => {
                let lanes = self.forward_lanes(body);
                quote!(#lagrangian #lanes)
            }
            None => lagrangian,
        }
    }

    /// `impl ForwardLanes<N> for Name<f64>` with `body` as its function: the forward dynamics of four states, generic
    /// over the lanes' implementation `L`, `#[inline(always)]` so that each caller compiles it with its own target
    /// features (the runtime's rollout calls it from one function built for the target and one for AVX2, and
    /// chooses at run time).
    fn forward_lanes(&self, body: &Group) -> TokenStream {
        let Mechanical { private, name, .. } = self;
        let n = self.dims.n;
        let (q, qd, tau) = (super::arg("q"), super::arg("qd"), super::arg("tau"));
        let lanes = quote!(#private::SVector<L, #n>);
        // The statements are those of the scalar forward dynamics, whose literals are linted there already (a
        // robot's file's numbers near named constants are allowed there too).
        quote! {
            #[allow(clippy::approx_constant, clippy::excessive_precision)]
            impl #private::ForwardLanes<#n> for #name<f64> {
                #[cfg_attr(debug_assertions, inline)]
                #[cfg_attr(not(debug_assertions), inline(always))]
                fn forward_dynamics_lanes<L: #private::Lanes>(&self, #q: &#lanes, #qd: &#lanes, #tau: &#lanes)
                    -> #private::LaneForward<L, #n>
                #body
            }
        }
    }

    /// `impl<T: Real> header for Name<T>` with the functions of `owner` that `functions` has, in the trait's order,
    /// each signature from the table.
    pub(crate) fn implementation(&self, owner: Trait, functions: &[Function]) -> TokenStream {
        let Mechanical { private, name, .. } = self;
        let header = owner.header(private, self.dims, false);
        let items = Generated::of(owner).filter_map(|f| {
            let emitted = functions.iter().find(|e| e.function == f)?;
            let signature = signature(f, private, self.dims, false, true);
            let body = &emitted.body;
            let inline = inlining(&emitted.count);
            Some(quote!(#inline #signature #body))
        });
        quote! {
            impl<T: #private::Real> #header for #name<T> {
                #(#items)*
            }
        }
    }

    /// The stub of [`Mechanical::lagrangian`]: every function of the trait, with a body that is never run.
    pub(crate) fn lagrangian_stub(&self) -> TokenStream {
        let never = never();
        let items = Generated::in_lagrangian(self.time_varying).map(|f| {
            let signature = signature(f, self.private, self.dims, self.time_varying, false);
            quote!(#signature { #never })
        });
        self.lagrangian_impl(quote!(#(#items)*))
    }

    fn lagrangian_impl(&self, items: TokenStream) -> TokenStream {
        let Mechanical { private, name, coordinates, .. } = self;
        let n = self.dims.n;
        let header = Trait::Lagrangian.header(private, self.dims, self.time_varying);
        quote! {
            impl<T: #private::Real> #header for #name<T> {
                type Scalar = T;
                const COORDINATES: [&'static str; #n] = [#(#coordinates),*];
                #items
            }
        }
    }

    /// `FirstOrderSystem<2N, NU>` with `body` as the contents of `rhs`, or its stub without one.
    pub(crate) fn first_order(&self, body: Option<TokenStream>) -> TokenStream {
        let nx = 2 * self.dims.n;
        super::first_order_system(self.private, self.name, (nx, self.dims.nu), (self.states, self.inputs), body)
    }

    /// The classic `FirstOrderSystem<2N, N>` of a system driven by generalized forces u = τ.
    pub(crate) fn classic_first_order(&self) -> TokenStream {
        self.first_order(Some(super::classic_first_order_body(self.private, self.dims.n)))
    }
}

/// Functions of more operations than this are never inlined into their callers.
const INLINE_LIMIT: usize = 1000;

/// The inlining attribute of a generated function of `count` operations: `#[inline]` for a short one, which LLVM
/// may inline into a caller's loop, `#[inline(never)]` beyond [`INLINE_LIMIT`] operations, where a call costs
/// under a percent of the body. Left to LLVM, a long body (a robot's thousands of operations) is inlined into some
/// callers and not others, each its own copy, and the speed of the whole crate moves with it: when the forward
/// dynamics became a one-call wrapper that LLVM inlined into a user crate's timing loops (four copies of the
/// Panda's body in one closure), the Panda's inverse dynamics in the same crate went from 150 to 620-850 ns.
fn inlining(count: &OpCount) -> TokenStream {
    if count.total() > INLINE_LIMIT { quote!(#[inline(never)]) } else { quote!(#[inline]) }
}

/// `forward_dynamics` and `forward_dynamics_inline`, which has the body: `#[inline(always)]` in release builds, so
/// that a caller compiled for other target features (the batch rollout's AVX2 loop) compiles a copy of it with
/// them. A short `forward_dynamics` is one `#[inline]` call of it, for the caller's loop to inline; a long one
/// (beyond [`INLINE_LIMIT`] operations) is `#[inline(never)]` and runs the copy for the CPU, the build's or one
/// compiled for AVX2 and FMA (`forward_dynamics_for_cpu`). The body is written once.
fn inline_forward_dynamics(
    private: &TokenStream,
    count: &OpCount,
    signature: TokenStream,
    body: &Group,
) -> TokenStream {
    let mut inner: Vec<proc_macro2::TokenTree> = signature.clone().into_iter().collect();
    // The signature is `fn forward_dynamics(…) -> …`: its second token is the name.
    inner[1] = proc_macro2::TokenTree::Ident(Ident::new("forward_dynamics_inline", proc_macro2::Span::call_site()));
    let inner: TokenStream = inner.into_iter().collect();
    let (q, qd, tau) = (super::arg("q"), super::arg("qd"), super::arg("tau"));
    let outer = if count.total() > INLINE_LIMIT {
        quote! {
            #[inline(never)]
            #signature { #private::forward_dynamics_for_cpu(self, #q, #qd, #tau) }
        }
    } else {
        quote! {
            #[inline]
            #signature { self.forward_dynamics_inline(#q, #qd, #tau) }
        }
    };
    quote! {
        #outer
        #[cfg_attr(debug_assertions, inline)]
        #[cfg_attr(not(debug_assertions), inline(always))]
        #inner #body
    }
}

/// `let _ = (a, b, …);` of a function's arguments: a body that reads only some of them (the identity input matrix
/// reads none) silences the rest.
pub(crate) fn silence_arguments(f: Generated) -> TokenStream {
    let args = f.args().iter().map(|a| a.ident());
    quote!(let _ = (#(#args,)*);)
}

/// The body of every stub function.
pub(crate) fn never() -> TokenStream {
    quote!(::core::unimplemented!("this system failed to compile"))
}

/// The inherent functions every robot has, generic in their arguments and results and never run: the state
/// functions and the frames, for the stubs of a robot whose sizes are unknown.
pub(crate) fn generic_inherent_stubs() -> TokenStream {
    let never = never();
    quote! {
        pub fn state<A, B, R>(_: A, _: B) -> R { #never }
        pub fn split_state<A, R>(_: A) -> R { #never }
        pub fn frame_placement<A, R>(&self, _: usize, _: A) -> R { #never }
        pub fn frame_jacobian<A, R>(&self, _: usize, _: A) -> R { #never }
        pub fn frame_bias<A, B, R>(&self, _: usize, _: A, _: B) -> R { #never }
    }
}

/// The stub of a mechanical system whose sizes are unknown (a `robot!` whose file could not be read): the
/// mechanical traits for every size, so that the compiler infers the sizes from each use, and the inherent items
/// every mechanical system has, generic in their arguments and results.
pub(crate) fn sizeless_stub(private: &TokenStream, name: &Ident) -> TokenStream {
    let never = never();
    let dims = Dims::sizeless();
    let functions = Generated::in_lagrangian(false).map(|f| {
        let signature = signature(f, private, dims, false, false);
        quote!(#signature { #never })
    });
    let first_order = super::sizeless_first_order_system(private, name);
    let inherent = generic_inherent_stubs();
    quote! {
        #[allow(dead_code, missing_docs)]
        impl #name<f64> {
            pub const DOF: usize = 0;
            pub const COORDINATES: [&'static str; 0] = [];
            pub const STATES: [&'static str; 0] = [];
            pub const FRAMES: [&'static str; 0] = [];
            pub const fn frame_index(_: &str) -> ::core::option::Option<usize> { ::core::option::Option::None }
        }
        #[allow(dead_code, missing_docs)]
        impl<T: #private::Real> #name<T> {
            #inherent
        }
        impl<T: #private::Real, const N: usize> #private::Lagrangian<N> for #name<T> {
            type Scalar = T;
            const COORDINATES: [&'static str; N] = [""; N];
            #(#functions)*
        }
        #first_order
    }
}
