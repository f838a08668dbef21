//! The one table of the control traits' functions that `control_system!` implements (`ControlSystem`,
//! `ControlAffine`, `LieBrackets`): name, arguments and result size, from which both the real implementations
//! ([`super::emit`]) and the stubs next to errors write their signatures.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use crate::emit::arg;

/// A generated function of the control traits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum ControlFn {
    /// `ControlSystem::dynamics`, f(x, u).
    Dynamics,
    /// `ControlSystem::state_jacobian`, ∂f/∂x.
    StateJacobian,
    /// `ControlSystem::input_jacobian`, ∂f/∂u.
    InputJacobian,
    /// `ControlAffine::drift`, f₀(x).
    Drift,
    /// `ControlAffine::input_fields`, the columns gₖ(x).
    InputFields,
    /// `LieBrackets::brackets`, the bracket fields as columns.
    Brackets,
}

/// The sizes of one control system: states, inputs and brackets.
#[derive(Clone, Copy, Debug)]
pub(super) struct Sizes {
    /// The number of states.
    pub(super) nx: usize,
    /// The number of inputs.
    pub(super) nu: usize,
    /// The number of Lie brackets.
    pub(super) nb: usize,
}

impl ControlFn {
    /// The functions of `ControlSystem`.
    pub(super) const CONTROL_SYSTEM: [ControlFn; 3] =
        [ControlFn::Dynamics, ControlFn::StateJacobian, ControlFn::InputJacobian];
    /// The functions of `ControlAffine`.
    pub(super) const CONTROL_AFFINE: [ControlFn; 2] = [ControlFn::Drift, ControlFn::InputFields];

    /// The function's name in its trait, also its name in the operation counts.
    pub(super) fn name(self) -> &'static str {
        match self {
            ControlFn::Dynamics => "dynamics",
            ControlFn::StateJacobian => "state_jacobian",
            ControlFn::InputJacobian => "input_jacobian",
            ControlFn::Drift => "drift",
            ControlFn::InputFields => "input_fields",
            ControlFn::Brackets => "brackets",
        }
    }

    /// Whether the function takes the inputs `u` after the state `x`.
    pub(super) fn takes_input(self) -> bool {
        matches!(self, ControlFn::Dynamics | ControlFn::StateJacobian | ControlFn::InputJacobian)
    }

    /// The result's rows and columns; a column of one is an `nx`-vector.
    pub(super) fn size(self, sizes: Sizes) -> (usize, usize) {
        let Sizes { nx, nu, nb } = sizes;
        match self {
            ControlFn::Dynamics | ControlFn::Drift => (nx, 1),
            ControlFn::StateJacobian => (nx, nx),
            ControlFn::InputJacobian | ControlFn::InputFields => (nx, nu),
            ControlFn::Brackets => (nx, nb),
        }
    }
}

/// `fn name(&self, x: &SVector<T, NX>[, u: &SVector<T, NU>]) -> …`; with `named` false the arguments are `_`.
pub(super) fn signature(f: ControlFn, private: &TokenStream, sizes: Sizes, named: bool) -> TokenStream {
    let Sizes { nx, nu, .. } = sizes;
    let name = format_ident!("{}", f.name());
    let binding = |a: &str| if named { quote::ToTokens::into_token_stream(arg(a)) } else { quote!(_) };
    let x = binding("x");
    let u = f.takes_input().then(|| {
        let u = binding("u");
        quote!(, #u: &#private::SVector<T, #nu>)
    });
    let result = match f.size(sizes) {
        (rows, 1) => quote!(#private::SVector<T, #rows>),
        (rows, cols) => quote!(#private::SMatrix<T, #rows, #cols>),
    };
    quote!(fn #name(&self, #x: &#private::SVector<T, #nx> #u) -> #result)
}
