//! The one table of the `Lagrangian` family's functions: name, arguments and result shape, from which both the
//! real implementations ([`super::emit`]) and the stubs next to errors ([`super::fallback`]) write their
//! signatures, so no signature of these traits is typed twice.
//!
//! A time-varying system implements `TimeVaryingLagrangian`, whose functions are the same with the time `t`
//! first; [`signature`] adds it.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};

use crate::emit::arg;

/// A function of the `Lagrangian` and `TimeVaryingLagrangian` traits, in the order they are emitted.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum LagrangianFn {
    MassMatrix,
    CoriolisMatrix,
    CoriolisVector,
    Gravity,
    DissipationFunction,
    DissipationForce,
    KineticEnergy,
    PotentialEnergy,
    EnergyFunction,
    MassMatrixAndBias,
    InverseDynamics,
    ForwardDynamics,
    /// Only in `TimeVaryingLagrangian`: ∂²L/∂q̇∂t.
    ExplicitMomentumRate,
}

/// An argument of a generated function, named as in the runtime's traits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Arg {
    /// The coordinates `q`.
    Q,
    /// The velocities `qd`.
    Qd,
    /// The accelerations `qdd`.
    Qdd,
    /// The generalized forces `tau`.
    Tau,
}

/// The shape of a function's result, for an `n`-coordinate system.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Shape {
    /// A scalar `T`.
    Scalar,
    /// An `n`-vector.
    Vector,
    /// An `n × n` matrix.
    Matrix,
    /// The pair of an `n × n` matrix and an `n`-vector.
    MatrixAndVector,
    /// `Result` of an `n`-vector and a `DynamicsError`.
    FallibleVector,
}

impl LagrangianFn {
    /// Every function of `Lagrangian`, in the order of the trait; `TimeVaryingLagrangian` adds
    /// [`LagrangianFn::ExplicitMomentumRate`] after [`LagrangianFn::CoriolisVector`] ([`LagrangianFn::in_trait`]).
    pub(super) const LAGRANGIAN: [LagrangianFn; 12] = [
        LagrangianFn::MassMatrix,
        LagrangianFn::CoriolisMatrix,
        LagrangianFn::CoriolisVector,
        LagrangianFn::Gravity,
        LagrangianFn::DissipationFunction,
        LagrangianFn::DissipationForce,
        LagrangianFn::KineticEnergy,
        LagrangianFn::PotentialEnergy,
        LagrangianFn::EnergyFunction,
        LagrangianFn::MassMatrixAndBias,
        LagrangianFn::ForwardDynamics,
        LagrangianFn::InverseDynamics,
    ];

    /// The functions of the trait a system implements, in the order of the trait.
    pub(super) fn in_trait(time_varying: bool) -> impl Iterator<Item = LagrangianFn> {
        LagrangianFn::LAGRANGIAN.into_iter().flat_map(move |f| {
            let extra =
                (time_varying && f == LagrangianFn::CoriolisVector).then_some(LagrangianFn::ExplicitMomentumRate);
            std::iter::once(f).chain(extra)
        })
    }

    /// The function's name in the traits, also its name in the operation counts.
    pub(super) fn name(self) -> &'static str {
        match self {
            LagrangianFn::MassMatrix => "mass_matrix",
            LagrangianFn::CoriolisMatrix => "coriolis_matrix",
            LagrangianFn::CoriolisVector => "coriolis_vector",
            LagrangianFn::Gravity => "gravity",
            LagrangianFn::DissipationFunction => "dissipation_function",
            LagrangianFn::DissipationForce => "dissipation_force",
            LagrangianFn::KineticEnergy => "kinetic_energy",
            LagrangianFn::PotentialEnergy => "potential_energy",
            LagrangianFn::EnergyFunction => "energy_function",
            LagrangianFn::MassMatrixAndBias => "mass_matrix_and_bias",
            LagrangianFn::InverseDynamics => "inverse_dynamics",
            LagrangianFn::ForwardDynamics => "forward_dynamics",
            LagrangianFn::ExplicitMomentumRate => "explicit_momentum_rate",
        }
    }

    /// The arguments after `&self` (and after `t` in the time-varying trait).
    pub(super) fn args(self) -> &'static [Arg] {
        match self {
            LagrangianFn::MassMatrix | LagrangianFn::Gravity | LagrangianFn::PotentialEnergy => &[Arg::Q],
            LagrangianFn::InverseDynamics => &[Arg::Q, Arg::Qd, Arg::Qdd],
            LagrangianFn::ForwardDynamics => &[Arg::Q, Arg::Qd, Arg::Tau],
            _ => &[Arg::Q, Arg::Qd],
        }
    }

    /// The shape of the result.
    pub(super) fn shape(self) -> Shape {
        match self {
            LagrangianFn::MassMatrix | LagrangianFn::CoriolisMatrix => Shape::Matrix,
            LagrangianFn::DissipationFunction
            | LagrangianFn::KineticEnergy
            | LagrangianFn::PotentialEnergy
            | LagrangianFn::EnergyFunction => Shape::Scalar,
            LagrangianFn::MassMatrixAndBias => Shape::MatrixAndVector,
            LagrangianFn::ForwardDynamics => Shape::FallibleVector,
            LagrangianFn::CoriolisVector
            | LagrangianFn::Gravity
            | LagrangianFn::DissipationForce
            | LagrangianFn::InverseDynamics
            | LagrangianFn::ExplicitMomentumRate => Shape::Vector,
        }
    }
}

impl Arg {
    /// The argument's identifier, with the prefix and hygiene of every generated local.
    pub(super) fn ident(self) -> Ident {
        arg(match self {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
        })
    }
}

/// `fn name(&self, [t: T,] q: &SVector<T, n>, …) -> Result` for an `n`-coordinate system. With `named` false the
/// arguments are `_`, as in the stubs, whose bodies read none of them.
pub(super) fn signature(f: LagrangianFn, private: &TokenStream, n: usize, time: bool, named: bool) -> TokenStream {
    let vector = quote!(#private::SVector<T, #n>);
    let matrix = quote!(#private::SMatrix<T, #n, #n>);
    let name = format_ident!("{}", f.name());
    let binding = |ident: Ident| if named { quote!(#ident) } else { quote!(_) };
    let t = time.then(|| {
        let t = binding(arg("t"));
        quote!(#t: T,)
    });
    let args = f.args().iter().map(|a| {
        let a = binding(a.ident());
        quote!(#a: &#vector)
    });
    let result = match f.shape() {
        Shape::Scalar => quote!(T),
        Shape::Vector => vector.clone(),
        Shape::Matrix => matrix.clone(),
        Shape::MatrixAndVector => quote!((#matrix, #vector)),
        Shape::FallibleVector => quote!(#private::Result<#vector, #private::DynamicsError>),
    };
    quote!(fn #name(&self, #t #(#args),*) -> #result)
}
