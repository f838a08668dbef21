//! The one table of the runtime traits' functions that `lagrangian!` implements: each function's trait, name,
//! arguments and result shape. The real implementations ([`super::emit`], [`super::emit_system`]) and the stubs
//! next to errors ([`super::fallback`]) write their signatures from it, and emission finds each function's body by
//! its entry here, so no signature is typed twice and no body is looked up by a string.
//!
//! The functions of `Lagrangian` take no time; a time-varying system implements `TimeVaryingLagrangian`, whose
//! functions are the same with the time `t` first, which [`signature`] adds. The other traits take `t` wherever the
//! runtime declares it. The fixed locals emission introduces besides the arguments are the [`Local`]s, so the
//! names that generated locals avoid are derived from this table, not kept by hand.

use proc_macro2::{Delimiter, Group, Ident, Punct, Spacing, TokenStream, TokenTree};
use quote::{ToTokens, format_ident, quote};

use crate::emit::{Writer, arg};

/// A runtime trait `lagrangian!` implements.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Trait {
    /// `Lagrangian<N>` or, for a time-varying system, `TimeVaryingLagrangian<N>`.
    Lagrangian,
    /// `Actuated<N, NX, NU>`.
    Actuated,
    /// `Linearize<N, NX, NU>`.
    Linearize,
    /// `Hamiltonian<N, NX, NU>`.
    Hamiltonian,
    /// `Constrained<N, NX, NU, K>`.
    Constrained,
    /// `VariationalDerivatives<N, NX, NU>`.
    VariationalDerivatives,
    /// `hybrid::Contact<T, N, C>`, of a declaration with `contacts`.
    Contact,
}

/// A generated function of a runtime trait.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Generated {
    MassMatrix,
    CoriolisMatrix,
    CoriolisVector,
    /// Only in `TimeVaryingLagrangian`: ∂²L/∂q̇∂t.
    ExplicitMomentumRate,
    Gravity,
    Dissipation,
    DissipationForce,
    KineticEnergy,
    PotentialEnergy,
    EnergyFunction,
    MassMatrixAndBias,
    ForwardDynamics,
    InverseDynamics,
    GeneralizedForce,
    InputMatrix,
    UnactuatedForce,
    Residual,
    ResidualJacobians,
    Momenta,
    MomentumMap,
    Lagrangian,
    CanonicalForce,
    Inertia,
    ConstraintResidual,
    ConstraintVelocity,
    ConstraintJacobian,
    ConstraintBias,
    StabilizationRate,
    ConstrainedDynamics,
    MomentumJacobian,
    CanonicalForceJacobians,
    ContactGap,
    ContactJacobian,
}

/// An argument of a generated function, named as in the runtime's traits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Arg {
    /// The time `t`.
    Time,
    /// The coordinates `q`.
    Q,
    /// The velocities `qd`.
    Qd,
    /// The accelerations `qdd`.
    Qdd,
    /// The generalized forces `tau`.
    Tau,
    /// The inputs `u`.
    U,
    /// The phase-space state `x`, of `FirstOrderSystem::rhs`.
    X,
}

/// A size of a generated value: the coordinates, the inputs or the constraints.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Dim {
    /// `N`, the number of coordinates.
    N,
    /// `NU`, the number of inputs.
    Nu,
    /// `K`, the number of constraints.
    K,
    /// `C`, the number of contacts.
    C,
}

/// The shape of a function's result.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Shape {
    /// A scalar `T`.
    Scalar,
    /// A vector.
    Vector(Dim),
    /// A matrix, rows by columns.
    Matrix(Dim, Dim),
    /// The pair of an `N × N` matrix and an `N`-vector.
    MatrixAndVector,
    /// `Result` of an `N`-vector and a `DynamicsError`.
    FallibleVector,
    /// The runtime's `ResidualJacobians<T, N, NU>`.
    ResidualJacobians,
    /// `Result` of the runtime's `ConstrainedAcceleration<T, N, K>` and a `DynamicsError`.
    FallibleConstrained,
    /// The runtime's `CanonicalForceJacobians<T, N>`.
    CanonicalForceJacobians,
}

/// A fixed local that emission introduces besides the arguments; generated locals avoid these names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Local {
    /// The pivot resolution of the unrolled forward dynamics.
    Resolution,
    /// A checked solution.
    Solved,
    /// The mass matrix of the saddle-point system.
    Mass,
    /// The constraint Jacobian of the saddle-point system.
    Jacobian,
    /// The force side of the saddle-point system.
    Force,
    /// The constraint side of the saddle-point system.
    Rhs,
    /// The multipliers of the saddle-point system.
    Lambda,
    /// The bias b of a composed function's call to `mass_matrix_and_bias`.
    Bias,
    /// The momenta at rest a of a composed function's call to `momentum_map`.
    Offset,
}

impl Local {
    /// Every fixed local.
    pub(crate) const ALL: [Local; 9] = [
        Local::Resolution,
        Local::Solved,
        Local::Mass,
        Local::Jacobian,
        Local::Force,
        Local::Rhs,
        Local::Lambda,
        Local::Bias,
        Local::Offset,
    ];

    /// The local's name before the prefix of every generated local.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Local::Resolution => "resolution",
            Local::Solved => "solved",
            Local::Mass => "mass",
            Local::Jacobian => "jacobian",
            Local::Force => "force",
            Local::Rhs => "rhs",
            Local::Lambda => "lambda",
            Local::Bias => "bias",
            Local::Offset => "offset",
        }
    }

    /// The local's identifier.
    pub(crate) fn ident(self) -> Ident {
        arg(self.name())
    }
}

/// The names generated locals must avoid: every argument and every fixed local.
pub(crate) fn reserved() -> Vec<&'static str> {
    Arg::ALL.iter().map(|a| a.name()).chain(Local::ALL.iter().map(|l| l.name())).collect()
}

impl Generated {
    /// Every function of `Lagrangian` (and `TimeVaryingLagrangian`, with [`Generated::ExplicitMomentumRate`]), in
    /// the order of the trait.
    pub(crate) const LAGRANGIAN: [Generated; 13] = [
        Generated::MassMatrix,
        Generated::CoriolisMatrix,
        Generated::CoriolisVector,
        Generated::ExplicitMomentumRate,
        Generated::Gravity,
        Generated::Dissipation,
        Generated::DissipationForce,
        Generated::KineticEnergy,
        Generated::PotentialEnergy,
        Generated::EnergyFunction,
        Generated::MassMatrixAndBias,
        Generated::ForwardDynamics,
        Generated::InverseDynamics,
    ];
    /// The functions of `Actuated`.
    pub(crate) const ACTUATED: [Generated; 3] =
        [Generated::GeneralizedForce, Generated::InputMatrix, Generated::UnactuatedForce];
    /// The functions of `Linearize`.
    pub(crate) const LINEARIZE: [Generated; 2] = [Generated::Residual, Generated::ResidualJacobians];
    /// The functions of `Hamiltonian`.
    pub(crate) const HAMILTONIAN: [Generated; 4] =
        [Generated::Momenta, Generated::MomentumMap, Generated::Lagrangian, Generated::CanonicalForce];
    /// The functions of `Constrained`.
    pub(crate) const CONSTRAINED: [Generated; 7] = [
        Generated::Inertia,
        Generated::ConstraintResidual,
        Generated::ConstraintVelocity,
        Generated::ConstraintJacobian,
        Generated::ConstraintBias,
        Generated::StabilizationRate,
        Generated::ConstrainedDynamics,
    ];

    /// The functions of `VariationalDerivatives`.
    pub(crate) const VARIATIONAL: [Generated; 2] = [Generated::MomentumJacobian, Generated::CanonicalForceJacobians];

    /// The functions of `Contact`.
    pub(crate) const CONTACT: [Generated; 2] = [Generated::ContactGap, Generated::ContactJacobian];

    /// The functions of the Lagrangian trait a system implements, in the order of the trait.
    pub(crate) fn in_lagrangian(time_varying: bool) -> impl Iterator<Item = Generated> {
        Generated::LAGRANGIAN.into_iter().filter(move |f| time_varying || *f != Generated::ExplicitMomentumRate)
    }

    /// The trait the function belongs to.
    pub(crate) fn owner(self) -> Trait {
        if Generated::ACTUATED.contains(&self) {
            Trait::Actuated
        } else if Generated::LINEARIZE.contains(&self) {
            Trait::Linearize
        } else if Generated::HAMILTONIAN.contains(&self) {
            Trait::Hamiltonian
        } else if Generated::CONSTRAINED.contains(&self) {
            Trait::Constrained
        } else if Generated::VARIATIONAL.contains(&self) {
            Trait::VariationalDerivatives
        } else if Generated::CONTACT.contains(&self) {
            Trait::Contact
        } else {
            Trait::Lagrangian
        }
    }

    /// The function's name in its trait, also its name in the operation counts.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Generated::MassMatrix => "mass_matrix",
            Generated::CoriolisMatrix => "coriolis_matrix",
            Generated::CoriolisVector => "coriolis_vector",
            Generated::ExplicitMomentumRate => "explicit_momentum_rate",
            Generated::Gravity => "gravity",
            Generated::Dissipation => "dissipation_function",
            Generated::DissipationForce => "dissipation_force",
            Generated::KineticEnergy => "kinetic_energy",
            Generated::PotentialEnergy => "potential_energy",
            Generated::EnergyFunction => "energy_function",
            Generated::MassMatrixAndBias => "mass_matrix_and_bias",
            Generated::ForwardDynamics => "forward_dynamics",
            Generated::InverseDynamics => "inverse_dynamics",
            Generated::GeneralizedForce => "generalized_force",
            Generated::InputMatrix => "input_matrix",
            Generated::UnactuatedForce => "unactuated_force",
            Generated::Residual => "residual",
            Generated::ResidualJacobians => "residual_jacobians",
            Generated::Momenta => "momenta",
            Generated::MomentumMap => "momentum_map",
            Generated::Lagrangian => "lagrangian",
            Generated::CanonicalForce => "canonical_force",
            Generated::Inertia => "inertia",
            Generated::ConstraintResidual => "constraint_residual",
            Generated::ConstraintVelocity => "constraint_velocity",
            Generated::ConstraintJacobian => "constraint_jacobian",
            Generated::ConstraintBias => "constraint_bias",
            Generated::StabilizationRate => "stabilization_rate",
            Generated::ConstrainedDynamics => "constrained_dynamics",
            Generated::MomentumJacobian => "momentum_jacobian",
            Generated::CanonicalForceJacobians => "canonical_force_jacobians",
            Generated::ContactGap => "gap",
            Generated::ContactJacobian => "jacobian",
        }
    }

    /// The arguments after `&self`; for the Lagrangian trait, without the time a time-varying system adds first.
    pub(crate) fn args(self) -> &'static [Arg] {
        use Arg::{Q, Qd, Qdd, Tau, Time, U};
        match self {
            Generated::MassMatrix
            | Generated::Gravity
            | Generated::PotentialEnergy
            | Generated::ContactGap
            | Generated::ContactJacobian => &[Q],
            Generated::InverseDynamics => &[Q, Qd, Qdd],
            Generated::ForwardDynamics => &[Q, Qd, Tau],
            Generated::CoriolisMatrix
            | Generated::CoriolisVector
            | Generated::ExplicitMomentumRate
            | Generated::Dissipation
            | Generated::DissipationForce
            | Generated::KineticEnergy
            | Generated::EnergyFunction
            | Generated::MassMatrixAndBias => &[Q, Qd],
            Generated::GeneralizedForce
            | Generated::CanonicalForce
            | Generated::ConstrainedDynamics
            | Generated::CanonicalForceJacobians => &[Time, Q, Qd, U],
            Generated::InputMatrix
            | Generated::UnactuatedForce
            | Generated::Momenta
            | Generated::Lagrangian
            | Generated::ConstraintVelocity
            | Generated::ConstraintBias
            | Generated::MomentumJacobian => &[Time, Q, Qd],
            Generated::Residual | Generated::ResidualJacobians => &[Time, Q, Qd, Qdd, U],
            Generated::MomentumMap
            | Generated::Inertia
            | Generated::ConstraintResidual
            | Generated::ConstraintJacobian => &[Time, Q],
            Generated::StabilizationRate => &[],
        }
    }

    /// The shape of the result.
    pub(crate) fn shape(self) -> Shape {
        use Dim::{K, N, Nu};
        match self {
            Generated::MassMatrix | Generated::CoriolisMatrix | Generated::Inertia | Generated::MomentumJacobian => {
                Shape::Matrix(N, N)
            }
            Generated::CanonicalForceJacobians => Shape::CanonicalForceJacobians,
            Generated::ContactGap => Shape::Vector(Dim::C),
            Generated::ContactJacobian => Shape::Matrix(Dim::C, N),
            Generated::Dissipation
            | Generated::KineticEnergy
            | Generated::PotentialEnergy
            | Generated::EnergyFunction
            | Generated::Lagrangian
            | Generated::StabilizationRate => Shape::Scalar,
            Generated::MassMatrixAndBias | Generated::MomentumMap => Shape::MatrixAndVector,
            Generated::ForwardDynamics => Shape::FallibleVector,
            Generated::InputMatrix => Shape::Matrix(N, Nu),
            Generated::ResidualJacobians => Shape::ResidualJacobians,
            Generated::ConstraintResidual | Generated::ConstraintVelocity | Generated::ConstraintBias => {
                Shape::Vector(K)
            }
            Generated::ConstraintJacobian => Shape::Matrix(K, N),
            Generated::ConstrainedDynamics => Shape::FallibleConstrained,
            Generated::CoriolisVector
            | Generated::ExplicitMomentumRate
            | Generated::Gravity
            | Generated::DissipationForce
            | Generated::InverseDynamics
            | Generated::GeneralizedForce
            | Generated::UnactuatedForce
            | Generated::Residual
            | Generated::Momenta
            | Generated::CanonicalForce => Shape::Vector(N),
        }
    }
}

impl Arg {
    /// Every argument.
    pub(crate) const ALL: [Arg; 7] = [Arg::Time, Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau, Arg::U, Arg::X];

    /// The argument's name in the runtime's traits.
    pub(crate) fn name(self) -> &'static str {
        match self {
            Arg::Time => "t",
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::U => "u",
            Arg::X => "x",
        }
    }

    /// The argument's identifier, with the prefix and hygiene of every generated local.
    pub(crate) fn ident(self) -> Ident {
        arg(self.name())
    }
}

/// The sizes of one system's generated values.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Dims {
    /// The number of coordinates.
    pub(crate) n: usize,
    /// The number of inputs.
    pub(crate) nu: usize,
    /// The number of constraints.
    pub(crate) k: usize,
    /// The number of contacts.
    pub(crate) c: usize,
}

impl Dims {
    fn of(self, d: Dim) -> usize {
        match d {
            Dim::N => self.n,
            Dim::Nu => self.nu,
            Dim::K => self.k,
            Dim::C => self.c,
        }
    }
}

/// `fn name(&self, …) -> Result` of a generated function. `time_varying` adds `t: T` first to the functions of the
/// Lagrangian trait; with `named` false the arguments are `_`, as in the stubs, whose bodies read none of them.
///
/// Why it is fast: the signature's tokens are pushed into one list, the runtime's path cloned from one copy of its
/// tokens, and the list becomes a stream once. Interpolating streams into nested `quote!`s copied the path once
/// per level and built a stream per part, for each of the two dozen signatures of a system. The tokens are the
/// ones `quote!(fn #name(&self, #(#args),*) -> #result)` writes.
pub(crate) fn signature(
    f: Generated,
    private: &TokenStream,
    dims: Dims,
    time_varying: bool,
    named: bool,
) -> TokenStream {
    let n = dims.n;
    let path: Vec<TokenTree> = private.clone().into_iter().collect();
    let mut w = Writer::new(64, &path);
    w.word("fn");
    w.out.push(TokenTree::Ident(format_ident!("{}", f.name())));
    let time = (time_varying && f.owner() == Trait::Lagrangian).then_some(Arg::Time);
    // `&self, a: A, b: B`: the comma after `self` is always there, as `quote!(&self, #(#args),*)` writes it.
    let mut params = Writer::new(48, &path);
    params.punct('&');
    params.word("self");
    params.punct(',');
    for (k, a) in time.into_iter().chain(f.args().iter().copied()).enumerate() {
        if k > 0 {
            params.punct(',');
        }
        if named {
            params.out.push(TokenTree::Ident(a.ident()));
        } else {
            params.word("_");
        }
        params.punct(':');
        match a {
            Arg::Time => params.word("T"),
            Arg::U => {
                params.punct('&');
                params.vector(dims.of(Dim::Nu));
            }
            Arg::X => {
                params.punct('&');
                params.vector(2 * n);
            }
            Arg::Q | Arg::Qd | Arg::Qdd | Arg::Tau => {
                params.punct('&');
                params.vector(n);
            }
        }
    }
    w.out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, params.finish())));
    w.out.push(TokenTree::Punct(Punct::new('-', Spacing::Joint)));
    w.punct('>');
    let (nu, k) = (dims.nu, dims.k);
    match f.shape() {
        Shape::Scalar => w.word("T"),
        Shape::Vector(d) => w.vector(dims.of(d)),
        Shape::Matrix(r, c) => w.matrix(dims.of(r), dims.of(c)),
        Shape::MatrixAndVector => {
            let mut pair = Writer::new(32, &path);
            pair.matrix(n, n);
            pair.punct(',');
            pair.vector(n);
            w.out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, pair.finish())));
        }
        Shape::FallibleVector => {
            w.path_to("Result");
            w.punct('<');
            w.vector(n);
            w.punct(',');
            w.path_to("DynamicsError");
            w.punct('>');
        }
        Shape::ResidualJacobians => w.generic("ResidualJacobians", &[n, nu]),
        Shape::FallibleConstrained => {
            w.path_to("Result");
            w.punct('<');
            w.generic("ConstrainedAcceleration", &[n, k]);
            w.punct(',');
            w.path_to("DynamicsError");
            w.punct('>');
        }
        Shape::CanonicalForceJacobians => w.generic("CanonicalForceJacobians", &[n]),
    }
    w.finish()
}

impl Shape {
    /// The result built from the locals of a function's outputs, in the order the program lists them (matrices
    /// by rows). The fallible shapes' functions check their results first and write them themselves.
    pub(crate) fn construct(self, private: &TokenStream, dims: Dims, values: &[Ident]) -> TokenStream {
        let n = dims.n;
        match self {
            Shape::Scalar => values[0].to_token_stream(),
            // A fallible vector's function wraps this in `Ok` after its checks.
            Shape::Vector(_) | Shape::FallibleVector => vector(private, values),
            Shape::Matrix(r, c) => matrix(private, dims.of(r), dims.of(c), values),
            Shape::MatrixAndVector => {
                let (m, v) = (matrix(private, n, n, &values[..n * n]), vector(private, &values[n * n..]));
                quote!((#m, #v))
            }
            Shape::ResidualJacobians => {
                let (mass, rest) = values.split_at(n * n);
                let (position, rest) = rest.split_at(n * n);
                let (velocity, input) = rest.split_at(n * n);
                let (mass, position, velocity, input) = (
                    matrix(private, n, n, mass),
                    matrix(private, n, n, position),
                    matrix(private, n, n, velocity),
                    matrix(private, n, dims.nu, input),
                );
                quote!(#private::ResidualJacobians { mass: #mass, position: #position, velocity: #velocity, input: #input })
            }
            Shape::CanonicalForceJacobians => {
                let (position, velocity) = values.split_at(n * n);
                let (position, velocity) = (matrix(private, n, n, position), matrix(private, n, n, velocity));
                quote!(#private::CanonicalForceJacobians { position: #position, velocity: #velocity })
            }
            // The saddle-point blocks, which `constrained_dynamics` solves; never a plain value.
            Shape::FallibleConstrained => vector(private, values),
        }
    }
}

/// A `rows` × `cols` matrix of the locals `values`, given by rows.
///
/// Written token by token (see [`Writer`]): the tokens of
/// `path::SMatrix::<T, rows, cols>::from_array_storage(path::ArrayStorage([[…], …]))`.
pub(crate) fn matrix(private: &TokenStream, rows: usize, cols: usize, values: &[Ident]) -> TokenStream {
    // nalgebra stores matrices by column.
    let mut columns = Vec::with_capacity(2 * cols);
    for j in 0..cols {
        if j > 0 {
            columns.push(TokenTree::Punct(Punct::new(',', Spacing::Alone)));
        }
        let column = (0..rows).map(|i| &values[i * cols + j]);
        columns.push(TokenTree::Group(Group::new(Delimiter::Bracket, list(column))));
    }
    from_array_storage(private, "SMatrix", &[rows, cols], columns.into_iter().collect())
}

/// A vector of the locals `values`: `path::SVector::<T, n>::from_array_storage(path::ArrayStorage([[…]]))`.
pub(crate) fn vector(private: &TokenStream, values: &[Ident]) -> TokenStream {
    let column = TokenTree::Group(Group::new(Delimiter::Bracket, list(values.iter())));
    from_array_storage(private, "SVector", &[values.len()], column.into())
}

/// `a, b, c` of identifiers.
fn list<'a>(values: impl Iterator<Item = &'a Ident>) -> TokenStream {
    let mut out = Vec::new();
    for (k, v) in values.enumerate() {
        if k > 0 {
            out.push(TokenTree::Punct(Punct::new(',', Spacing::Alone)));
        }
        out.push(TokenTree::Ident(v.clone()));
    }
    out.into_iter().collect()
}

/// `path::ty::<T, sizes…>::from_array_storage(path::ArrayStorage([columns]))`.
fn from_array_storage(private: &TokenStream, ty: &str, sizes: &[usize], columns: TokenStream) -> TokenStream {
    let path: Vec<TokenTree> = private.clone().into_iter().collect();
    let mut w = Writer::new(32, &path);
    w.path_to(ty);
    w.out.push(TokenTree::Punct(Punct::new(':', Spacing::Joint)));
    w.punct(':');
    w.punct('<');
    w.word("T");
    for &size in sizes {
        w.punct(',');
        w.out.push(TokenTree::Literal(proc_macro2::Literal::usize_suffixed(size)));
    }
    w.punct('>');
    w.out.push(TokenTree::Punct(Punct::new(':', Spacing::Joint)));
    w.punct(':');
    w.word("from_array_storage");
    let mut storage = Writer::new(12, &path);
    storage.path_to("ArrayStorage");
    let array = TokenTree::Group(Group::new(Delimiter::Bracket, columns));
    storage.out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, array.into())));
    w.out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, storage.finish())));
    w.finish()
}
