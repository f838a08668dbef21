//! Emission: the derived quantities as Rust source, a struct with the parameters and the runtime's traits.
//!
//! Invariants of the emitted code: it reaches the runtime and nalgebra only through absolute paths under the
//! configured crate path (`::lagrange::__private` by default), so user code may shadow any name; every local it
//! introduces has `Span::mixed_site()` hygiene and a name distinct from every other local; it allocates nothing on
//! the heap; each function's body is one straight-line [`Program`], so each common subexpression is computed once;
//! it is generic over the scalar type `T: Real` and compiles without warnings under `#![deny(warnings)]` and
//! `#![deny(missing_docs)]`.

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use super::check::Model;
use super::system::System;
use crate::emit::dynamics::MAX_UNROLLED_SOLVE;
use crate::emit::load::{Names, mechanical_load};
use crate::emit::mechanical::{Function, Mechanical, bodies};
use crate::emit::shell::Shell;
use crate::emit::table::{Dims, Generated, Trait, reserved};
use crate::emit::{Loads, SharedEmission, arg, block};
use crate::front::variables::Variables;
use crate::program::{Builder, NodeId, OpCount};
use crate::symbolic::{Pool, Series, Var};

/// Emits the struct, its inherent items and the runtime trait implementations, and returns the operation counts
/// of every generated function.
///
/// A system whose energies depend on time implements `TimeVaryingLagrangian` with the same bodies, each function
/// taking `t` first (the bodies load time from it), instead of `Lagrangian`. The traits of inputs, forces,
/// constraints, linearisation and the Hamiltonian come from [`crate::emit_system`], which also emits the
/// `FirstOrderSystem` of every system that is not [classic](super::system::System::is_classic).
pub(crate) fn emit(
    pool: &Pool,
    model: &Model<'_>,
    system: &System,
    variables: &Variables,
    krate: &TokenStream,
) -> (TokenStream, Vec<(&'static str, OpCount)>) {
    let derived = &system.derived;
    let plan = super::emit_system::plan(pool, system);
    let names =
        Names { krate: krate.clone(), parameters: model.parameters.iter().map(|p| &p.decl.name).collect(), variables };
    let n = derived.n;
    let dims = Dims::mechanical(n, system.forces.inputs, 0, 0);
    let private = quote!(#krate::__private);
    let name = &model.decl.name;

    // One program for every function, so each common subexpression is built once; each function emits the part
    // it needs.
    let mass: Vec<&Series> = derived.mass.iter().flatten().collect();
    let coriolis: Vec<&Series> = derived.coriolis.iter().flatten().collect();
    let force: Vec<Series> = derived.dissipation_gradient.iter().map(|s| pool.neg(s)).collect();
    // The functions whose outputs are derived series; inverse and forward dynamics are solves built on M and b.
    let series_functions: Vec<(Generated, Vec<&Series>)> = Generated::of(Trait::Lagrangian)
        .filter_map(|f| {
            let outputs: Vec<&Series> = match f {
                Generated::MassMatrix => mass.clone(),
                Generated::CoriolisMatrix => coriolis.clone(),
                Generated::CoriolisVector => derived.coriolis_vector.iter().collect(),
                Generated::Gravity => derived.gravity.iter().collect(),
                Generated::Dissipation => vec![&derived.dissipation],
                Generated::DissipationForce => force.iter().collect(),
                Generated::KineticEnergy => vec![&derived.kinetic],
                Generated::PotentialEnergy => vec![&derived.potential],
                Generated::EnergyFunction => vec![&derived.energy_function],
                Generated::MassMatrixAndBias => mass.iter().copied().chain(derived.bias.iter()).collect(),
                // Inverse and forward dynamics are built below; the rest belong to other traits.
                _ => return None,
            };
            Some((f, outputs))
        })
        .collect();
    let mut builder = Builder::new(pool);
    let everything: Vec<&Series> = series_functions.iter().flat_map(|(_, outputs)| outputs.iter().copied()).collect();
    builder.prime(&everything);
    let mut uses: Vec<(Generated, Vec<NodeId>)> =
        series_functions.iter().map(|(f, outputs)| (*f, builder.outputs(outputs))).collect();
    // The solves take M and b from `mass_matrix_and_bias`, whose outputs they are, so that one choice of how to
    // build the Fourier factors (see `program::TrigChoice`) serves both.
    let (m, b): (Vec<Vec<NodeId>>, Vec<NodeId>) = {
        let (_, both) = uses.iter().find(|(f, _)| *f == Generated::MassMatrixAndBias).expect("M and b are emitted");
        let (mass, bias) = both.split_at(n * n);
        (mass.chunks(n).map(<[NodeId]>::to_vec).collect(), bias.to_vec())
    };
    // The functions of the other traits join the same program, built after M, C and g so that their factoring
    // (primed by the functions above) is unchanged by them.
    let planned = plan.build(&mut builder);
    let mut program = builder.program;

    // The solves the program owns: inverse dynamics, and forward dynamics while an unrolled LDLᵀ stays small.
    uses.push((Generated::InverseDynamics, crate::program::inverse_dynamics(&mut program, &m, &b)));
    if n <= MAX_UNROLLED_SOLVE {
        uses.push((Generated::ForwardDynamics, crate::program::forward_dynamics(&mut program, &m, &b)));
    }

    // `forward_dynamics_derivatives` is one body: the residual's Jacobians read q̈ from the forward dynamics'
    // solve, and the derivatives use its factors. With u = τ the third matrix is M⁻¹; with declared inputs,
    // forces or time dependence it is −M⁻¹ ∂r/∂u, and the forward dynamics reads τ = Q(t, q, q̇, u) (see
    // `emit::derivatives`).
    let fused = system.constraints.is_none() && n <= MAX_UNROLLED_SOLVE;
    let forward_derivatives: Option<Vec<NodeId>> =
        fused.then(|| plan.outputs_of(&planned, Generated::ResidualJacobians)).flatten().map(|jacobians| {
            let solve = crate::program::forward_dynamics(&mut program, &m, &b);
            let qdd = solve[..n].to_vec();
            let width = if system.is_classic() { 2 * n * n } else { jacobians.len() };
            let jacobians = crate::program::substitute(&mut program, &jacobians[..width], &|v| match v {
                Var::Acc(j) => Some(qdd[usize::from(j)]),
                _ => None,
            });
            let (position, rest) = jacobians.split_at(n * n);
            let (velocity, input) = rest.split_at(n * n);
            let rows = |flat: &[NodeId]| flat.chunks(n).map(<[NodeId]>::to_vec).collect::<Vec<_>>();
            let derivatives = if system.is_classic() {
                crate::program::forward_sensitivities(&mut program, &m, &rows(position), &rows(velocity))
            } else {
                let nu = dims.nu;
                // By rows of `nu` entries, which may be none (forces but no inputs).
                let by_rows = |flat: &[NodeId]| (0..n).map(|i| flat[i * nu..(i + 1) * nu].to_vec()).collect::<Vec<_>>();
                let [position, velocity, input] = [rows(position), rows(velocity), by_rows(input)];
                crate::program::input_sensitivities(&mut program, &m, [&position, &velocity, &input])
            };
            crate::emit::derivatives::forward_derivative_outputs(&solve, &derivatives)
        });

    let load = mechanical_load(&names);
    let name_of = |v: Var| load(v).0;
    let all_uses: Vec<&[NodeId]> = uses
        .iter()
        .map(|(_, u)| u.as_slice())
        .chain(planned.iter().map(Vec::as_slice))
        .chain(forward_derivatives.as_deref())
        .collect();
    let arguments = reserved();
    let shared = SharedEmission::new(&program, &all_uses, krate, &arguments, &name_of);
    let loads = Loads { krate, arguments: &[], load: &load };
    // The composed functions of `emit_system` call these, so their counts add these.
    let lagrangian_counts: Vec<(&'static str, OpCount)> =
        uses.iter().map(|(f, outputs)| (f.name(), program.count(outputs))).collect();
    let linearize_items = forward_derivatives.as_ref().map(|outputs| {
        let item = if system.is_classic() {
            crate::emit::derivatives::forward_derivatives_function(
                &private, &names, n, &program, &shared, &loads, outputs,
            )
        } else {
            crate::emit::derivatives::input_derivatives_function(
                &private,
                &names,
                (n, dims.nx, dims.nu),
                &program,
                &shared,
                &loads,
                outputs,
            )
        };
        (item, program.count(outputs))
    });
    let extension = super::emit_system::emit_system(
        pool,
        model,
        system,
        variables,
        krate,
        &plan,
        super::emit_system::Shared {
            program: &program,
            emission: &shared,
            loads: &loads,
            outputs: &planned,
            lagrangian_counts: &lagrangian_counts,
            forward_derivatives: linearize_items,
        },
    );
    // A time-varying system takes the time first in every method; bodies that do not read it silence it.
    let t = arg("t");
    let silence_time = if derived.time_varying { quote!(let _ = #t;) } else { TokenStream::new() };
    let mut functions = bodies(&program, &shared, &loads, &names, dims, &uses, &silence_time);
    if let Some(body) = extension.explicit_momentum_rate {
        let body = block(silence_time.clone(), body, TokenStream::new());
        functions.push(Function {
            function: Generated::ExplicitMomentumRate,
            body,
            count: OpCount::default(),
            lanes: None,
        });
    }

    let coordinate_names: Vec<String> = variables.coordinates().map(str::to_owned).collect();
    let state_names = variables.states();
    let input_names = variables.inputs();
    let counts: Vec<(&'static str, OpCount)> = functions
        .iter()
        .filter(|f| f.function != Generated::ExplicitMomentumRate)
        .map(|f| (f.function.name(), f.count))
        .chain(extension.counts.iter().copied())
        .collect();
    let struct_def = emit_struct(model, &names, system, pool, &counts);
    let mechanical = Mechanical {
        private: &private,
        name,
        coordinates: &coordinate_names,
        states: &state_names,
        inputs: &input_names,
        dims,
        time_varying: derived.time_varying,
    };
    let operation_counts = crate::emit::operation_counts(&private, &counts);
    let constants = mechanical.constants(operation_counts);
    let inherent = mechanical.inherent(TokenStream::new());
    // Forward dynamics is absent beyond `MAX_UNROLLED_SOLVE` coordinates, where the trait's default solve is used.
    let lagrangian = mechanical.lagrangian(&functions);
    // A time-invariant, unconstrained system with lane forward dynamics has its generalized force on lanes too,
    // unless its forces read the time (a prescribed force f(t) leaves T and V time-invariant).
    let has_lanes =
        !derived.time_varying && system.constraints.is_none() && functions.iter().any(|f| f.lanes.is_some());
    let reads_time = |ids: &[NodeId]| {
        let live = program.reachable(ids);
        (0..program.len())
            .any(|i| live[i] && program.node(NodeId::from_index(i)) == crate::program::Node::Var(Var::Time))
    };
    let force_lanes = has_lanes
        .then(|| plan.outputs_of(&planned, Generated::GeneralizedForce))
        .flatten()
        .filter(|ids| !reads_time(ids))
        .and_then(|ids| {
            let (statements, values) = shared.function(ids, &loads);
            crate::emit::dynamics::actuated_lanes(&private, name, (n, dims.nu), statements, &values)
        });
    // The phase-space dynamics of a classic system, u = τ; every other system gets its own from `emit_system`.
    let first_order = (!extension.first_order).then(|| mechanical.classic_first_order());
    let extension_tokens = &extension.tokens;
    let outputs = super::emit_outputs::emit_outputs(pool, &system.outputs, n, &names, name);
    let validate = super::emit_validate::emit_validate(pool, &system.body_checks, &names, name);

    let tokens = quote! {
        #struct_def

        #constants

        #inherent

        #lagrangian

        #force_lanes

        #first_order

        #extension_tokens

        #outputs

        #validate
    };
    // M, C and g as one program, sharing their subexpressions: the size a user comparing with other tools (which
    // count the three together after common-subexpression elimination) would measure. Reported, not emitted.
    let mut counts = counts;
    let joint: Vec<NodeId> = [Generated::MassMatrix, Generated::CoriolisMatrix, Generated::Gravity]
        .iter()
        .flat_map(|f| uses.iter().find(|(g, _)| g == f).map(|(_, o)| o.clone()).unwrap_or_default())
        .collect();
    counts.push((JOINT_MASS_CORIOLIS_GRAVITY, program.count(&joint)));
    (tokens, counts)
}

/// The name under which `emit` reports the operation count of M, C and g together, sharing subexpressions.
pub const JOINT_MASS_CORIOLIS_GRAVITY: &str = "M, C and g together";

fn emit_struct(
    model: &Model<'_>,
    names: &Names<'_>,
    system: &System,
    pool: &Pool,
    counts: &[(&'static str, OpCount)],
) -> TokenStream {
    let derived = &system.derived;
    let krate = &names.krate;
    let private = quote!(#krate::__private);
    let decl = model.decl;
    let (attrs, vis, name) = (&decl.attrs, &decl.vis, &decl.name);
    let symbols = names.variables;
    let mut equations = super::equations::equations(pool, derived, symbols, super::equations::MAX_SHOWN_TERMS);
    equations.equations.extend(super::equations::system_equations(
        pool,
        system,
        symbols,
        super::equations::MAX_SHOWN_TERMS,
    ));
    // The equations as text, which reads anywhere, then in LaTeX, which the README's KaTeX header renders.
    let mut doc = vec![String::new(), "# Derived equations".to_owned(), String::new(), "```text".to_owned()];
    doc.extend(equations.equations.iter().map(ToString::to_string));
    doc.extend(["```".to_owned(), String::new()]);
    doc.push("The same in LaTeX, rendered where the documentation loads KaTeX (see the lagrange README):".to_owned());
    doc.extend([String::new(), "```math".to_owned()]);
    doc.extend(equations.to_aligned().lines().map(str::to_owned));
    doc.push("```".to_owned());
    doc.extend(["".to_owned(), "# Generated code".to_owned(), String::new()]);
    doc.extend(crate::emit::shell::count_table(counts));
    // One attribute for the whole section: rustdoc joins attributes by lines anyway, and one literal is cheaper.
    let doc = doc.join("\n");
    let shell = Shell { attrs, vis, name, parameters: &model.parameters }.emit(krate, &doc);
    let system = name.to_string();
    let entries = equations.equations.iter().map(|e| {
        let (n, s, t, l) = (&e.name, &e.symbol, &e.text, &e.latex);
        quote!(#private::Equation::new(#n, #s, #t, #l))
    });
    let table = Ident::new("EQUATIONS", Span::mixed_site());
    quote! {
        #shell

        impl #name<f64> {
            /// The derived equations of this system, the ones its documentation shows: T, V, M, C, g and the rest,
            /// printable as text (`Display`) and as LaTeX (`to_latex`).
            #[must_use]
            pub const fn equations() -> #private::Equations {
                const #table: &[#private::Equation] = &[#(#entries),*];
                #private::Equations::new(#system, #table)
            }
        }
    }
}
