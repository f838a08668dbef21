//! The one table of every generated trait function, as data rows: each function's trait, name, arguments, result
//! shape over the system's sizes and the source of its body. Every macro's emission, the stubs next to errors
//! ([`super::fallback`]) and the documentation of the generated code read it, so no signature is typed twice and no
//! body is looked up by a string.
//!
//! The functions of `Lagrangian` take no time; a time-varying system implements `TimeVaryingLagrangian`, whose
//! functions are the same with the time `t` first, which [`signature`] adds. The other traits take `t` wherever the
//! runtime declares it. The fixed locals emission introduces besides the arguments are the [`Local`]s, so the
//! names that generated locals avoid are derived from this table, not kept by hand.
//!
//! Invariants: `ROWS[f as usize].function == f` for every [`Generated`] (a unit test checks it), and the rows of one
//! trait stand in the order the runtime's trait declares its functions.

use proc_macro2::{Delimiter, Group, Ident, Punct, Spacing, TokenStream, TokenTree};
use quote::{ToTokens, format_ident, quote};

use crate::emit::{Writer, arg};

/// A runtime trait a macro implements.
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
    /// `ControlSystem<NX, NU>`, of `control_system!`.
    ControlSystem,
    /// `ControlAffine<NX, NU>`, of a `control_system!` affine in its inputs.
    ControlAffine,
    /// `LieBrackets<NX, NU, NB>`, of a `control_system!` with `brackets`.
    LieBrackets,
    /// `optimal::HamiltonianDerivatives<NX, NU>`, of a `control_system!` with a running or terminal cost.
    HamiltonianDerivatives,
    /// `Multibody<NQ, N>`, of a `robot!` whose configuration and velocity differ in size (a floating base); its
    /// functions take q of `NQ` coordinates and v of `N` velocities.
    Multibody,
    /// `PointContacts<NQ, N, K>`, of a floating `robot!` with `contacts`, K = 3 × the contacts.
    PointContacts,
}

impl Trait {
    /// The trait's path with its sizes, `path::Actuated<N, NX, NU>` and so on, as every implementation and every
    /// call through `<Self as …>` names it; `time_varying` picks `TimeVaryingLagrangian` for the Lagrangian trait.
    pub(crate) fn header(self, private: &TokenStream, dims: Dims, time_varying: bool) -> TokenStream {
        let size = |d: Dim| dims.size(d);
        let (n, nx, nu) = (size(Dim::N), size(Dim::Nx), size(Dim::Nu));
        match self {
            Trait::Lagrangian if time_varying => quote!(#private::TimeVaryingLagrangian<#n>),
            Trait::Lagrangian => quote!(#private::Lagrangian<#n>),
            Trait::Actuated => quote!(#private::Actuated<#n, #nx, #nu>),
            Trait::Linearize => quote!(#private::Linearize<#n, #nx, #nu>),
            Trait::Hamiltonian => quote!(#private::Hamiltonian<#n, #nx, #nu>),
            Trait::VariationalDerivatives => quote!(#private::VariationalDerivatives<#n, #nx, #nu>),
            Trait::Constrained => {
                let k = size(Dim::K);
                quote!(#private::Constrained<#n, #nx, #nu, #k>)
            }
            Trait::Contact => {
                let c = size(Dim::C);
                quote!(#private::Contact<T, #n, #c>)
            }
            Trait::ControlSystem => quote!(#private::ControlSystem<#nx, #nu>),
            Trait::ControlAffine => quote!(#private::ControlAffine<#nx, #nu>),
            Trait::LieBrackets => {
                let nb = size(Dim::Nb);
                quote!(#private::LieBrackets<#nx, #nu, #nb>)
            }
            Trait::HamiltonianDerivatives => quote!(#private::HamiltonianDerivatives<#nx, #nu>),
            Trait::Multibody => {
                let nq = size(Dim::Nq);
                quote!(#private::Multibody<#nq, #n>)
            }
            Trait::PointContacts => {
                let (nq, k) = (size(Dim::Nq), size(Dim::K));
                quote!(#private::PointContacts<#nq, #n, #k>)
            }
        }
    }
}

/// The items of the runtime's traits that a generated system implements and the table has no row for: provided
/// functions, which an inherent method of the same name would shadow, and associated constants. The first entry
/// names the trait; a unit test parses the runtime's trait declarations and checks that every item is listed here
/// or has a row.
pub(crate) const PROVIDED: [(&str, &[&str]); 17] = [
    ("FirstOrderSystem", &["rhs", "STATES", "INPUTS"]),
    // `forward_dynamics_inline` is the forward dynamics' body, which `emit::mechanical` writes beside its row.
    ("Lagrangian", &["COORDINATES", "total_energy", "forward_dynamics_inline"]),
    // The lane form of forward dynamics, which `emit::mechanical` writes beside `Lagrangian` without a row.
    ("ForwardLanes", &["forward_dynamics_lanes", "forward_dynamics_each"]),
    ("TimeVaryingLagrangian", &["COORDINATES", "total_energy"]),
    ("Actuated", &[]),
    ("Linearize", &["forward_dynamics_derivatives", "linearize", "find_equilibrium"]),
    ("Hamiltonian", &["CANONICAL_STATES", "velocities", "hamiltonian", "hamilton_equations"]),
    ("Constrained", &["CONSTRAINTS", "HOLONOMIC", "constraint_force", "project_velocity", "project_position"]),
    ("VariationalDerivatives", &[]),
    ("Contact", &[]),
    ("ControlSystem", &[]),
    ("ControlAffine", &["DRIFTLESS", "input_field"]),
    ("LieBrackets", &["BRACKETS", "LENGTHS", "lie_algebra_rank", "lie_algebra_rank_with"]),
    ("HamiltonianDerivatives", &["hamiltonian"]),
    ("Multibody", &["CONFIGURATION", "VELOCITIES", "total_energy"]),
    ("PointContacts", &["CONTACTS", "contact_dynamics", "contact_impulse", "check_contact_forces"]),
    (
        "ConfigurationSpace",
        &[
            "JOINT_SPACES",
            "check_layout",
            "integrate",
            "difference",
            "configuration_rate",
            "normalize",
            "neutral",
            "check_configuration",
        ],
    ),
];

/// The methods of the standard traits every generated struct derives or implements (`Clone`, `Copy`, `Debug`,
/// `PartialEq`, `Default`).
pub(crate) const STANDARD: [&str; 6] = ["clone", "clone_from", "fmt", "eq", "ne", "default"];

/// The inherent items of every generated mechanical struct besides its outputs: the constructor, the state
/// functions, the equations and the constants. A unit test expands a declaration and checks that its inherent
/// items are these.
pub(crate) const INHERENT: [&str; 8] =
    ["new", "state", "split_state", "equations", "DOF", "COORDINATES", "STATES", "OPERATION_COUNTS"];

/// Every associated name a generated struct has already, which an inherent item the user names (an output's
/// methods) must not take: it would shadow the trait's function (`s.mass_matrix(&q)` would call the output) or
/// clash with the inherent item.
pub(crate) fn taken_names() -> impl Iterator<Item = &'static str> {
    ROWS.iter()
        .map(|r| r.name)
        .chain(PROVIDED.iter().flat_map(|(_, items)| items.iter().copied()))
        .chain(STANDARD)
        .chain(INHERENT)
}

/// Where a generated function's body comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Body {
    /// The outputs of the shared straight-line program, built into the result's [`Shape`].
    Program,
    /// The program's unrolled LDLᵀ solve with its pivot and finiteness tests ([`super::dynamics::forward_body`]).
    CheckedSolve,
    /// Calls of other generated functions joined by a few vector operations (`lagrangian!`'s `emit_system`).
    Composed,
    /// The program's outputs around a call of another generated function (`lagrangian!`'s `emit_system`).
    WithMassMatrix,
    /// The saddle-point blocks from the program, solved in the body (`lagrangian!`'s `emit_system`).
    SaddlePoint,
}

/// A generated function of a runtime trait; its row in [`ROWS`] says everything else about it.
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
    Dynamics,
    StateJacobian,
    InputJacobian,
    Drift,
    InputFields,
    Brackets,
    /// ∂H/∂λ = f of `HamiltonianDerivatives`.
    StateRate,
    RunningCost,
    /// ∂H/∂x.
    HamiltonianStateGradient,
    /// ∂H/∂u.
    HamiltonianInputGradient,
    /// ∂²H/∂u².
    HamiltonianInputHessian,
    TerminalCost,
    /// ∂φ/∂x.
    TerminalGradient,
    InputLowerBounds,
    InputUpperBounds,
    /// The functions of `Multibody<NQ, N>`, as the `Lagrangian` ones of the same names but over (q, v).
    MultibodyMassMatrix,
    MultibodyCoriolisVector,
    MultibodyGravity,
    MultibodyKineticEnergy,
    MultibodyPotentialEnergy,
    MultibodyMassMatrixAndBias,
    MultibodyForwardDynamics,
    MultibodyInverseDynamics,
    /// The functions of `PointContacts<NQ, N, K>`.
    ContactPositions,
    ContactRows,
    ContactBias,
}

/// One generated function: its trait, its name there (also its name in the operation counts), its arguments after
/// `&self` (for the Lagrangian trait without the time a time-varying system adds first), the shape of its result
/// and the source of its body.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Row {
    /// The function this row describes.
    pub(crate) function: Generated,
    /// The trait it belongs to.
    pub(crate) owner: Trait,
    /// Its name.
    pub(crate) name: &'static str,
    /// Its arguments after `&self`.
    pub(crate) args: &'static [Arg],
    /// The shape of its result.
    pub(crate) shape: Shape,
    /// Where its body comes from.
    pub(crate) body: Body,
}

/// A row, in the order of the columns.
const fn row(
    function: Generated,
    owner: Trait,
    name: &'static str,
    args: &'static [Arg],
    shape: Shape,
    body: Body,
) -> Row {
    Row { function, owner, name, args, shape, body }
}

/// Every generated trait function, one row each, in the order of [`Generated`].
#[rustfmt::skip]
pub(crate) const ROWS: [Row; 59] = {
    use Arg::{Costate, Q, Qd, Qdd, Tau, Time, U, X};
    use Body::{CheckedSolve, Composed, Program, SaddlePoint, WithMassMatrix};
    use Dim::{C, K, N, Nb, Nu, Nx};
    use Trait::Multibody as Mb;
    use Generated as G;
    use Shape::{Matrix, MatrixAndVector, Scalar, Vector};
    use Trait as Tr;
    [
        row(G::MassMatrix, Tr::Lagrangian, "mass_matrix", &[Q], Matrix(N, N), Program),
        row(G::CoriolisMatrix, Tr::Lagrangian, "coriolis_matrix", &[Q, Qd], Matrix(N, N), Program),
        row(G::CoriolisVector, Tr::Lagrangian, "coriolis_vector", &[Q, Qd], Vector(N), Program),
        row(G::ExplicitMomentumRate, Tr::Lagrangian, "explicit_momentum_rate", &[Q, Qd], Vector(N), Program),
        row(G::Gravity, Tr::Lagrangian, "gravity", &[Q], Vector(N), Program),
        row(G::Dissipation, Tr::Lagrangian, "dissipation_function", &[Q, Qd], Scalar, Program),
        row(G::DissipationForce, Tr::Lagrangian, "dissipation_force", &[Q, Qd], Vector(N), Program),
        row(G::KineticEnergy, Tr::Lagrangian, "kinetic_energy", &[Q, Qd], Scalar, Program),
        row(G::PotentialEnergy, Tr::Lagrangian, "potential_energy", &[Q], Scalar, Program),
        row(G::EnergyFunction, Tr::Lagrangian, "energy_function", &[Q, Qd], Scalar, Program),
        row(G::MassMatrixAndBias, Tr::Lagrangian, "mass_matrix_and_bias", &[Q, Qd], MatrixAndVector, Program),
        row(G::ForwardDynamics, Tr::Lagrangian, "forward_dynamics", &[Q, Qd, Tau], Shape::FallibleVector, CheckedSolve),
        row(G::InverseDynamics, Tr::Lagrangian, "inverse_dynamics", &[Q, Qd, Qdd], Vector(N), Program),
        row(G::GeneralizedForce, Tr::Actuated, "generalized_force", &[Time, Q, Qd, U], Vector(N), Program),
        row(G::InputMatrix, Tr::Actuated, "input_matrix", &[Time, Q, Qd], Matrix(N, Nu), Program),
        row(G::UnactuatedForce, Tr::Actuated, "unactuated_force", &[Time, Q, Qd], Vector(N), Program),
        row(G::Residual, Tr::Linearize, "residual", &[Time, Q, Qd, Qdd, U], Vector(N), Composed),
        row(G::ResidualJacobians, Tr::Linearize, "residual_jacobians", &[Time, Q, Qd, Qdd, U], Shape::ResidualJacobians, WithMassMatrix),
        row(G::Momenta, Tr::Hamiltonian, "momenta", &[Time, Q, Qd], Vector(N), Composed),
        row(G::MomentumMap, Tr::Hamiltonian, "momentum_map", &[Time, Q], MatrixAndVector, WithMassMatrix),
        row(G::Lagrangian, Tr::Hamiltonian, "lagrangian", &[Time, Q, Qd], Scalar, Composed),
        row(G::CanonicalForce, Tr::Hamiltonian, "canonical_force", &[Time, Q, Qd, U], Vector(N), Program),
        row(G::Inertia, Tr::Constrained, "inertia", &[Time, Q], Matrix(N, N), Program),
        row(G::ConstraintResidual, Tr::Constrained, "constraint_residual", &[Time, Q], Vector(K), Program),
        row(G::ConstraintVelocity, Tr::Constrained, "constraint_velocity", &[Time, Q, Qd], Vector(K), Program),
        row(G::ConstraintJacobian, Tr::Constrained, "constraint_jacobian", &[Time, Q], Matrix(K, N), Program),
        row(G::ConstraintBias, Tr::Constrained, "constraint_bias", &[Time, Q, Qd], Vector(K), Program),
        row(G::StabilizationRate, Tr::Constrained, "stabilization_rate", &[], Scalar, Program),
        row(G::ConstrainedDynamics, Tr::Constrained, "constrained_dynamics", &[Time, Q, Qd, U], Shape::FallibleConstrained, SaddlePoint),
        row(G::MomentumJacobian, Tr::VariationalDerivatives, "momentum_jacobian", &[Time, Q, Qd], Matrix(N, N), Program),
        row(G::CanonicalForceJacobians, Tr::VariationalDerivatives, "canonical_force_jacobians", &[Time, Q, Qd, U], Shape::CanonicalForceJacobians, Program),
        row(G::ContactGap, Tr::Contact, "gap", &[Q], Vector(C), Program),
        row(G::ContactJacobian, Tr::Contact, "jacobian", &[Q], Matrix(C, N), Program),
        row(G::Dynamics, Tr::ControlSystem, "dynamics", &[X, U], Vector(Nx), Program),
        row(G::StateJacobian, Tr::ControlSystem, "state_jacobian", &[X, U], Matrix(Nx, Nx), Program),
        row(G::InputJacobian, Tr::ControlSystem, "input_jacobian", &[X, U], Matrix(Nx, Nu), Program),
        row(G::Drift, Tr::ControlAffine, "drift", &[X], Vector(Nx), Program),
        row(G::InputFields, Tr::ControlAffine, "input_fields", &[X], Matrix(Nx, Nu), Program),
        row(G::Brackets, Tr::LieBrackets, "brackets", &[X], Matrix(Nx, Nb), Program),
        row(G::StateRate, Tr::HamiltonianDerivatives, "state_rate", &[Time, X, U], Vector(Nx), Program),
        row(G::RunningCost, Tr::HamiltonianDerivatives, "running_cost", &[Time, X, U], Scalar, Program),
        row(G::HamiltonianStateGradient, Tr::HamiltonianDerivatives, "state_gradient", &[Time, X, Costate, U], Vector(Nx), Program),
        row(G::HamiltonianInputGradient, Tr::HamiltonianDerivatives, "input_gradient", &[Time, X, Costate, U], Vector(Nu), Program),
        row(G::HamiltonianInputHessian, Tr::HamiltonianDerivatives, "input_hessian", &[Time, X, Costate, U], Matrix(Nu, Nu), Program),
        row(G::TerminalCost, Tr::HamiltonianDerivatives, "terminal_cost", &[X], Scalar, Program),
        row(G::TerminalGradient, Tr::HamiltonianDerivatives, "terminal_gradient", &[X], Vector(Nx), Program),
        row(G::InputLowerBounds, Tr::HamiltonianDerivatives, "input_lower_bounds", &[], Vector(Nu), Program),
        row(G::InputUpperBounds, Tr::HamiltonianDerivatives, "input_upper_bounds", &[], Vector(Nu), Program),
        row(G::MultibodyMassMatrix, Mb, "mass_matrix", &[Q], Matrix(N, N), Program),
        row(G::MultibodyCoriolisVector, Mb, "coriolis_vector", &[Q, Qd], Vector(N), Program),
        row(G::MultibodyGravity, Mb, "gravity", &[Q], Vector(N), Program),
        row(G::MultibodyKineticEnergy, Mb, "kinetic_energy", &[Q, Qd], Scalar, Program),
        row(G::MultibodyPotentialEnergy, Mb, "potential_energy", &[Q], Scalar, Program),
        row(G::MultibodyMassMatrixAndBias, Mb, "mass_matrix_and_bias", &[Q, Qd], MatrixAndVector, Program),
        row(G::MultibodyForwardDynamics, Mb, "forward_dynamics", &[Q, Qd, Tau], Shape::FallibleVector, CheckedSolve),
        row(G::MultibodyInverseDynamics, Mb, "inverse_dynamics", &[Q, Qd, Qdd], Vector(N), Program),
        row(G::ContactPositions, Tr::PointContacts, "contact_positions", &[Q], Vector(K), Program),
        row(G::ContactRows, Tr::PointContacts, "contact_jacobian", &[Q], Matrix(K, N), Program),
        row(G::ContactBias, Tr::PointContacts, "contact_bias", &[Q, Qd], Vector(K), Program),
    ]
};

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
    /// The costate `costate`, λ, of `HamiltonianDerivatives`.
    Costate,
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
    /// `NX`, the number of states of a first-order system.
    Nx,
    /// `NB`, the number of Lie brackets.
    Nb,
    /// `NQ`, the number of configuration coordinates of a `Multibody` (`N` is then its number of velocities).
    Nq,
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
    /// The functions of a trait, in the order of the trait.
    pub(crate) fn of(owner: Trait) -> impl Iterator<Item = Generated> {
        ROWS.iter().filter(move |r| r.owner == owner).map(|r| r.function)
    }

    /// The functions of the Lagrangian trait a system implements, in the order of the trait.
    pub(crate) fn in_lagrangian(time_varying: bool) -> impl Iterator<Item = Generated> {
        Generated::of(Trait::Lagrangian).filter(move |f| time_varying || *f != Generated::ExplicitMomentumRate)
    }

    /// The function's row.
    pub(crate) fn row(self) -> &'static Row {
        &ROWS[self as usize]
    }

    /// The trait the function belongs to.
    pub(crate) fn owner(self) -> Trait {
        self.row().owner
    }

    /// The function's name in its trait, also its name in the operation counts.
    pub(crate) fn name(self) -> &'static str {
        self.row().name
    }

    /// The arguments after `&self`; for the Lagrangian trait, without the time a time-varying system adds first.
    pub(crate) fn args(self) -> &'static [Arg] {
        self.row().args
    }

    /// The shape of the result.
    pub(crate) fn shape(self) -> Shape {
        self.row().shape
    }

    /// Where the body comes from.
    pub(crate) fn body(self) -> Body {
        self.row().body
    }
}

impl Arg {
    /// Every argument.
    pub(crate) const ALL: [Arg; 8] = [Arg::Time, Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau, Arg::U, Arg::X, Arg::Costate];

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
            Arg::Costate => "costate",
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
    /// The number of states: 2N for a mechanical system in phase space.
    pub(crate) nx: usize,
    /// The number of Lie brackets.
    pub(crate) nb: usize,
    /// The number of configuration coordinates: `n` but for a `Multibody`, whose `n` counts its velocities.
    pub(crate) nq: usize,
    /// Whether signatures name the sizes by the const generics `N`, `NU`, `K`, `C`, `NX` and `NB` of a stub that
    /// implements the traits for every size, rather than by the numbers above.
    pub(crate) generic: bool,
}

impl Dims {
    /// The sizes of a mechanical system of `n` coordinates, `nu` inputs, `k` constraints and `c` contacts.
    pub(crate) fn mechanical(n: usize, nu: usize, k: usize, c: usize) -> Dims {
        Dims { n, nu, k, c, nx: 2 * n, nb: 0, nq: n, generic: false }
    }

    /// The sizes of a multibody system of `nq` configuration coordinates, `nv` velocities, `nu` inputs and `k`
    /// contact rows (three per point contact).
    pub(crate) fn multibody(nq: usize, nv: usize, nu: usize, k: usize) -> Dims {
        Dims { n: nv, nu, k, c: 0, nx: nq + nv, nb: 0, nq, generic: false }
    }

    /// The sizes of a first-order system of `nx` states, `nu` inputs and `nb` Lie brackets.
    pub(crate) fn first_order(nx: usize, nu: usize, nb: usize) -> Dims {
        Dims { n: 0, nu, k: 0, c: 0, nx, nb, nq: 0, generic: false }
    }

    /// The sizes of a stub for every size: signatures name the const generics (see [`Dims::generic`]).
    pub(crate) fn sizeless() -> Dims {
        Dims { n: 0, nu: 0, k: 0, c: 0, nx: 0, nb: 0, nq: 0, generic: true }
    }

    /// The token of a size in a signature: its number, or the name of its const generic in a sizeless stub.
    pub(crate) fn size(self, d: Dim) -> TokenTree {
        if self.generic {
            let name = match d {
                Dim::N => "N",
                Dim::Nu => "NU",
                Dim::K => "K",
                Dim::C => "C",
                Dim::Nx => "NX",
                Dim::Nb => "NB",
                Dim::Nq => "NQ",
            };
            TokenTree::Ident(Ident::new(name, proc_macro2::Span::call_site()))
        } else {
            TokenTree::Literal(proc_macro2::Literal::usize_suffixed(self.of(d)))
        }
    }

    /// The size a [`Dim`] stands for.
    pub(crate) fn of(self, d: Dim) -> usize {
        match d {
            Dim::N => self.n,
            Dim::Nu => self.nu,
            Dim::K => self.k,
            Dim::C => self.c,
            Dim::Nx => self.nx,
            Dim::Nb => self.nb,
            Dim::Nq => self.nq,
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
                params.sized("SVector", &[dims.size(Dim::Nu)]);
            }
            Arg::X | Arg::Costate => {
                params.punct('&');
                params.sized("SVector", &[dims.size(Dim::Nx)]);
            }
            // A multibody's configuration has its own size.
            Arg::Q if matches!(f.owner(), Trait::Multibody | Trait::PointContacts) => {
                params.punct('&');
                params.sized("SVector", &[dims.size(Dim::Nq)]);
            }
            Arg::Q | Arg::Qd | Arg::Qdd | Arg::Tau => {
                params.punct('&');
                params.sized("SVector", &[dims.size(Dim::N)]);
            }
        }
    }
    w.out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, params.finish())));
    w.out.push(TokenTree::Punct(Punct::new('-', Spacing::Joint)));
    w.punct('>');
    match f.shape() {
        Shape::Scalar => w.word("T"),
        Shape::Vector(d) => w.sized("SVector", &[dims.size(d)]),
        Shape::Matrix(r, c) => w.sized("SMatrix", &[dims.size(r), dims.size(c)]),
        Shape::MatrixAndVector => {
            let mut pair = Writer::new(32, &path);
            pair.sized("SMatrix", &[dims.size(Dim::N), dims.size(Dim::N)]);
            pair.punct(',');
            pair.sized("SVector", &[dims.size(Dim::N)]);
            w.out.push(TokenTree::Group(Group::new(Delimiter::Parenthesis, pair.finish())));
        }
        Shape::FallibleVector => {
            w.path_to("Result");
            w.punct('<');
            w.sized("SVector", &[dims.size(Dim::N)]);
            w.punct(',');
            w.path_to("DynamicsError");
            w.punct('>');
        }
        Shape::ResidualJacobians => w.sized("ResidualJacobians", &[dims.size(Dim::N), dims.size(Dim::Nu)]),
        Shape::FallibleConstrained => {
            w.path_to("Result");
            w.punct('<');
            w.sized("ConstrainedAcceleration", &[dims.size(Dim::N), dims.size(Dim::K)]);
            w.punct(',');
            w.path_to("DynamicsError");
            w.punct('>');
        }
        Shape::CanonicalForceJacobians => w.sized("CanonicalForceJacobians", &[dims.size(Dim::N)]),
    }
    w.finish()
}

impl Shape {
    /// The rows and columns of a vector or matrix result; a vector has one column.
    pub(crate) fn size(self, dims: Dims) -> (usize, usize) {
        match self {
            Shape::Vector(d) => (dims.of(d), 1),
            Shape::Matrix(r, c) => (dims.of(r), dims.of(c)),
            _ => (1, 1),
        }
    }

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

#[cfg(test)]
mod tests {
    use std::collections::HashSet;
    use std::path::Path;

    use super::{Generated, PROVIDED, ROWS, taken_names};

    #[test]
    fn every_row_stands_at_its_function() {
        for (k, row) in ROWS.iter().enumerate() {
            assert_eq!(row.function as usize, k, "the row of {:?}", row.function);
        }
        assert_eq!(Generated::ContactBias as usize + 1, ROWS.len());
    }

    /// The list of names an output must not take cannot fall behind the runtime: every function and constant of
    /// every trait a generated system implements has a row or is listed in [`PROVIDED`].
    #[test]
    fn every_item_of_the_implemented_traits_is_taken() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../lagrange-runtime/src");
        let mut traits = Vec::new();
        runtime_traits(&dir, &mut traits);
        let taken: HashSet<&str> = taken_names().collect();
        for (name, _) in PROVIDED {
            let (_, items) = traits
                .iter()
                .find(|(t, _)| t == name)
                .unwrap_or_else(|| panic!("the runtime declares no trait `{name}`"));
            let missing: Vec<&String> = items.iter().filter(|i| !taken.contains(i.as_str())).collect();
            assert!(missing.is_empty(), "items of `{name}` not among the taken names: {missing:?}");
        }
    }

    /// Every trait declared in a file of the runtime's sources, by name, with the names of its functions and constants.
    fn runtime_traits(dir: &Path, out: &mut Vec<(String, Vec<String>)>) {
        for entry in std::fs::read_dir(dir).expect("the runtime's sources are beside the compiler") {
            let path = entry.expect("a readable directory").path();
            if path.is_dir() {
                runtime_traits(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("a readable source file");
                let file = syn::parse_file(&text).expect("the runtime parses");
                collect_traits(&file.items, out);
            }
        }
    }

    fn collect_traits(items: &[syn::Item], out: &mut Vec<(String, Vec<String>)>) {
        for item in items {
            match item {
                syn::Item::Trait(t) => {
                    let names = t
                        .items
                        .iter()
                        .filter_map(|i| match i {
                            syn::TraitItem::Fn(f) => Some(f.sig.ident.to_string()),
                            syn::TraitItem::Const(c) => Some(c.ident.to_string()),
                            _ => None,
                        })
                        .collect();
                    out.push((t.ident.to_string(), names));
                }
                syn::Item::Mod(m) => {
                    if let Some((_, items)) = &m.content {
                        collect_traits(items, out);
                    }
                }
                _ => {}
            }
        }
    }
}
