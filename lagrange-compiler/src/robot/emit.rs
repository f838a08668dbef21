//! Emission of a robot: the struct, `Lagrangian<N>` and `FirstOrderSystem<2N, N>` from the robot's program, the
//! joints' names and limits as constants, and every link frame's placement and Jacobian.
//!
//! Invariants: the same as `lagrangian!`'s emission (absolute `__private` paths, hygienic locals, no allocation, one
//! straight-line body per function with each common subexpression once, generic over `T: Real`); the signatures
//! come from the one table of generated functions ([`crate::emit::table`]); the crate is rebuilt when the
//! description file changes, through an `include_bytes!` of it.

use proc_macro2::{Ident, TokenStream};
use quote::{ToTokens, quote};

use super::check::Checked;
use super::derive::Derived;
use super::frames::FrameOutputs;
use super::sections::Section;
use super::tree::JointKind;
use crate::emit::dynamics::MAX_UNROLLED_SOLVE;
use crate::emit::load::{Names, mechanical_load};
use crate::emit::mechanical::{Mechanical, bodies, silence_arguments};
use crate::emit::shell::Shell;
use crate::emit::table::{Dims, Generated, Trait, matrix, reserved, vector};
use crate::emit::{Loads, SharedEmission, arg, block};
use crate::front::ast::Declaration;
use crate::front::variables::Variables;
use crate::program::{NodeId, OpCount};
use crate::symbolic::Var;

/// Emits the robot `checked` declared by `decl` from its derivation.
pub(crate) fn emit(
    decl: &Declaration<Section>,
    checked: &Checked,
    derived: Derived,
    krate: &TokenStream,
) -> TokenStream {
    if checked.floats() {
        return emit_multibody(decl, checked, derived, krate);
    }
    let Derived {
        mut dynamics,
        coriolis,
        dissipation,
        dissipation_force,
        energy,
        jacobians: inverse_jacobians,
        forward,
    } = derived;
    let tree = &checked.tree;
    let private = quote!(#krate::__private);
    let n = dynamics.n;
    let mass: Vec<NodeId> = dynamics.mass.iter().flatten().copied().collect();
    let coriolis_flat: Vec<NodeId> = coriolis.iter().flatten().copied().collect();
    let mut uses: Vec<(Generated, Vec<NodeId>)> = vec![
        (Generated::MassMatrix, dynamics.evaluated_mass().concat()),
        (Generated::CoriolisMatrix, coriolis_flat),
        (Generated::CoriolisVector, dynamics.coriolis_vector.clone()),
        (Generated::Gravity, dynamics.gravity.clone()),
        (Generated::Dissipation, vec![dissipation]),
        (Generated::DissipationForce, dissipation_force),
        (Generated::KineticEnergy, vec![dynamics.kinetic]),
        (Generated::PotentialEnergy, vec![dynamics.potential]),
        (Generated::EnergyFunction, vec![energy]),
        (Generated::MassMatrixAndBias, dynamics.mass_and_bias()),
    ];
    let program = &mut dynamics.graph.program;
    // The inverse dynamics by the recursive Newton-Euler algorithm, linear in the joints, rather than M q̈ + b.
    let inverse = match &dynamics.recursive_inverse {
        Some(tau) => tau.clone(),
        None => crate::program::inverse_dynamics(program, &dynamics.mass, &dynamics.bias),
    };
    uses.push((Generated::InverseDynamics, inverse));
    if n <= MAX_UNROLLED_SOLVE {
        uses.push((
            Generated::ForwardDynamics,
            crate::program::forward_dynamics(program, &dynamics.mass, &dynamics.bias),
        ));
    }
    // The generalized force is the input, u = τ (B = I, Q₀ = 0: damping is part of the bias); the residual and its
    // Jacobians come from the recursive inverse dynamics and its analytic derivatives.
    let g = &mut dynamics.graph;
    let (zero, one, minus_one) = (g.c(0.0), g.c(1.0), g.c(-1.0));
    let inputs_of: Vec<NodeId> = (0..n).map(|k| g.var(Var::input(k))).collect();
    let identity = |k: usize, value: NodeId| if k / n == k % n { value } else { zero };
    let mut analysis: Vec<(Generated, Vec<NodeId>)> = vec![
        (Generated::GeneralizedForce, inputs_of.clone()),
        (Generated::InputMatrix, (0..n * n).map(|k| identity(k, one)).collect()),
        (Generated::UnactuatedForce, vec![zero; n]),
    ];
    if let Some(jacobians) = &inverse_jacobians {
        let residual: Vec<NodeId> = (0..n).map(|i| g.sub(jacobians.tau[i], inputs_of[i])).collect();
        let all: Vec<NodeId> = mass
            .iter()
            .copied()
            .chain(jacobians.position.iter().flatten().copied())
            .chain(jacobians.velocity.iter().flatten().copied())
            .chain((0..n * n).map(|k| identity(k, minus_one)))
            .collect();
        analysis.push((Generated::Residual, residual));
        analysis.push((Generated::ResidualJacobians, all));
    }
    let frames = FrameOutputs::of(&dynamics, tree);
    let program = &dynamics.graph.program;
    // q̈, its pivot tests and the three derivative matrices by rows, one program for `forward_dynamics_derivatives`.
    let forward_outputs: Option<Vec<NodeId>> = forward.as_ref().map(|f| {
        let rows = f.position.iter().chain(&f.velocity).chain(&f.input).flatten();
        f.solve.iter().chain(rows).copied().collect()
    });

    let coordinates: Vec<String> = tree.joints.iter().filter(|j| j.moves()).map(|j| local_name(&j.name)).collect();
    let inputs: Vec<String> = coordinates.iter().map(|c| format!("tau_{c}")).collect();
    let variables = Variables::new(&coordinates, &[], &inputs);
    let names = Names { krate: krate.clone(), parameters: Vec::new(), variables: &variables };
    let load = mechanical_load(&names);
    let name_of = |v: Var| load(v).0;
    let all: Vec<&[NodeId]> = uses
        .iter()
        .chain(&analysis)
        .map(|(_, u)| u.as_slice())
        .chain(frames.outputs())
        .chain(forward_outputs.as_deref())
        .collect();
    let arguments = reserved();
    let shared = SharedEmission::new(program, &all, krate, &arguments, &name_of);
    let loads = Loads { krate, arguments: &[], load: &load };
    let dims = Dims::mechanical(n, n, 0, 0);
    let mut functions = bodies(program, &shared, &loads, &names, dims, &uses, &TokenStream::new());
    for (f, outputs) in &analysis {
        let prefix = silence_arguments(*f);
        functions.extend(bodies(program, &shared, &loads, &names, dims, &[(*f, outputs.clone())], &prefix));
    }
    let mut counts: Vec<(&'static str, OpCount)> = functions.iter().map(|f| (f.function.name(), f.count)).collect();
    if let Some(outputs) = &forward_outputs {
        counts.push(("forward_dynamics_derivatives", program.count(outputs)));
    }
    let frame_functions = frames.functions(&private, &shared, &loads, (n, n));
    let frame_names: Vec<&str> = dynamics.frames.iter().map(|f| f.name.as_str()).collect();
    let frame_count = frame_names.len();
    let joint_names: Vec<&str> = tree.joints.iter().filter(|j| j.moves()).map(|j| j.name.as_str()).collect();
    let limit = |f: &dyn Fn(&super::tree::Joint) -> Option<f64>, default: f64| -> Vec<f64> {
        tree.joints.iter().filter(|j| j.moves()).map(|j| f(j).unwrap_or(default)).collect()
    };
    let lower = limit(&|j| j.limits.lower.filter(|_| j.kind != super::tree::JointKind::Continuous), f64::NEG_INFINITY);
    let upper = limit(&|j| j.limits.upper.filter(|_| j.kind != super::tree::JointKind::Continuous), f64::INFINITY);
    let effort = limit(&|j| j.limits.effort, f64::INFINITY);
    let speed = limit(&|j| j.limits.velocity, f64::INFINITY);
    let floats = |v: &[f64]| -> Vec<TokenStream> { v.iter().map(|x| float(*x)).collect() };
    let (lower, upper, effort, speed) = (floats(&lower), floats(&upper), floats(&effort), floats(&speed));
    let damping = floats(&dynamics.damping);
    let operation_counts = crate::emit::operation_counts(&private, &counts);
    let state_names = variables.states();
    let name = &decl.name;
    let coordinate_names: Vec<String> = joint_names.iter().map(|j| (*j).to_owned()).collect();
    let mechanical = Mechanical {
        private: &private,
        name,
        coordinates: &coordinate_names,
        states: &state_names,
        inputs: &inputs,
        dims,
        time_varying: false,
    };
    let doc = format!(
        "\n\nGenerated by `robot!` from {}: {n} joints ({}), {} links.\n\n# Generated code\n\n{}",
        if checked.path.is_some() { format!("`{}`", checked.written) } else { checked.written.clone() },
        joint_names.iter().map(|j| format!("`{j}`")).collect::<Vec<_>>().join(", "),
        tree.links.len(),
        crate::emit::shell::count_table(&counts).join("\n")
    );
    let shell = Shell { attrs: &decl.attrs, vis: &decl.vis, name, parameters: &[] }.emit(krate, &doc);
    // The description file is read at compile time; including it makes cargo rebuild the crate when it changes.
    let rebuild = checked.path.as_ref().map(|path| {
        quote!(
            const _: &[u8] = ::core::include_bytes!(#path);
        )
    });
    let constants = mechanical.constants(quote! {
        /// The links' names, the frames of [`frame_placement`](Self::frame_placement), in the file's order.
        pub const FRAMES: [&'static str; #frame_count] = [#(#frame_names),*];
        /// The index in `FRAMES` of the link `name`, `None` for a name that is no link; usable in constants:
        /// `const HAND: usize = match Robot::frame_index("hand") { Some(k) => k, None => panic!() };`.
        #[must_use]
        pub const fn frame_index(name: &str) -> ::core::option::Option<usize> {
            #private::position_of(&Self::FRAMES, name)
        }
        /// The joints' lower position limits (−∞ for continuous joints and where the file gives none).
        pub const LOWER_LIMITS: [f64; #n] = [#(#lower),*];
        /// The joints' upper position limits (+∞ for continuous joints and where the file gives none).
        pub const UPPER_LIMITS: [f64; #n] = [#(#upper),*];
        /// The joints' effort limits, torque or force (+∞ where the file gives none).
        pub const EFFORT_LIMITS: [f64; #n] = [#(#effort),*];
        /// The joints' velocity limits (+∞ where the file gives none).
        pub const VELOCITY_LIMITS: [f64; #n] = [#(#speed),*];
        /// The joints' viscous damping, the dissipation ½ Σ dᵢ q̇ᵢ².
        pub const DAMPING: [f64; #n] = [#(#damping),*];

        #operation_counts
    });
    let inherent = mechanical.inherent(frame_functions);
    let lagrangian = mechanical.lagrangian(&functions);
    let first_order = mechanical.classic_first_order();
    let actuated = mechanical.implementation(Trait::Actuated, &functions);
    let linearize = inverse_jacobians.is_some().then(|| {
        let implementation = mechanical.implementation(Trait::Linearize, &functions);
        let implementation = match &forward_outputs {
            Some(outputs) => {
                let derivatives = crate::emit::derivatives::forward_derivatives_function(
                    &private, &names, n, program, &shared, &loads, outputs,
                );
                with_item(implementation, derivatives)
            }
            None => implementation,
        };
        quote!(#[allow(clippy::approx_constant, clippy::excessive_precision)] #implementation)
    });
    quote! {
        #shell

        #rebuild

        // The file's numbers are emitted as written, and some are near π/2 or other named constants.
        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        #constants

        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        #inherent

        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        #lagrangian

        #first_order

        #actuated

        #linearize
    }
}

/// The impl block `implementation` with `item` added at its end.
fn with_item(implementation: TokenStream, item: TokenStream) -> TokenStream {
    let mut tokens: Vec<proc_macro2::TokenTree> = implementation.into_iter().collect();
    match tokens.pop() {
        Some(proc_macro2::TokenTree::Group(body)) if body.delimiter() == proc_macro2::Delimiter::Brace => {
            let mut inner = body.stream();
            inner.extend(item);
            tokens.push(proc_macro2::TokenTree::Group(proc_macro2::Group::new(proc_macro2::Delimiter::Brace, inner)));
        }
        Some(other) => tokens.push(other),
        None => {}
    }
    tokens.into_iter().collect()
}

/// Emits a robot whose configuration and velocity differ in size (a floating base): the struct, `Multibody<NQ, NV>`
/// and `ConfigurationSpace<NQ, NV>` from the robot's program, `FirstOrderSystem<NQ + NV, NU>` driven by the scalar
/// joints' torques (the base unactuated), the constants and every link frame's placement, Jacobian and bias.
fn emit_multibody(
    decl: &Declaration<Section>,
    checked: &Checked,
    derived: Derived,
    krate: &TokenStream,
) -> TokenStream {
    let Derived { mut dynamics, energy, coriolis, jacobians: inverse_jacobians, forward: forward_jacobians, .. } =
        derived;
    let derivative_outputs =
        DerivativeOutputs::of(&dynamics, &coriolis, inverse_jacobians.as_ref(), forward_jacobians.as_ref());
    let tree = &checked.tree;
    let private = quote!(#krate::__private);
    let (nq, nv) = (tree.nq(), dynamics.n);
    let mass = dynamics.evaluated_mass().to_vec();
    let inverse = dynamics.inverse.clone().unwrap_or_default();
    let _ = energy;
    // The contacts' rows are the linear rows of their links' frames.
    let contact_frames: Vec<&super::dynamics::Frame> =
        checked.contacts.iter().filter_map(|c| dynamics.frames.iter().find(|f| &f.name == c)).collect();
    let contact_rows = 3 * contact_frames.len();
    let jacobian: Vec<Vec<NodeId>> = contact_frames.iter().flat_map(|f| f.jacobian[..3].to_vec()).collect();
    let bias = dynamics.local_bias.clone().unwrap_or_else(|| dynamics.bias.clone());
    // γ alone, and γ next to M, the bias and J in the contact program.
    let gamma_alone = dynamics.contact_bias(tree, &checked.contacts, &[]);
    let with: Vec<NodeId> = mass.concat().into_iter().chain(bias.iter().copied()).chain(jacobian.concat()).collect();
    let gamma = dynamics.contact_bias(tree, &checked.contacts, &with);
    let contact_frames: Vec<&super::dynamics::Frame> =
        checked.contacts.iter().filter_map(|c| dynamics.frames.iter().find(|f| &f.name == c)).collect();
    let mut uses: Vec<(Generated, Vec<NodeId>)> = vec![
        (Generated::MultibodyMassMatrix, mass.concat()),
        (Generated::MultibodyCoriolisVector, dynamics.coriolis_vector.clone()),
        (Generated::MultibodyGravity, dynamics.gravity.clone()),
        (Generated::MultibodyKineticEnergy, vec![dynamics.kinetic]),
        (Generated::MultibodyPotentialEnergy, vec![dynamics.potential]),
        // M and the bias by the local-frame passes where they are cheaper.
        (Generated::MultibodyMassMatrixAndBias, dynamics.mass_and_bias()),
        (Generated::MultibodyInverseDynamics, inverse),
    ];
    if !contact_frames.is_empty() {
        uses.push((Generated::ContactPositions, contact_frames.iter().flat_map(|f| f.translation).collect()));
        uses.push((Generated::ContactRows, jacobian.concat()));
        uses.push((Generated::ContactBias, gamma_alone));
    }
    let forward = dynamics.forward.clone();
    // The contact dynamics' factor, solves and Schur complement, one program over M, b, J and γ.
    let contact_solve = (!contact_frames.is_empty())
        .then(|| super::dynamics::contact::contact_solve(&mut dynamics.graph.program, &mass, &bias, &jacobian, &gamma));
    let contact_outputs: Option<Vec<NodeId>> =
        contact_solve.as_ref().map(super::dynamics::contact::ContactSolve::outputs);
    let frames = FrameOutputs::of(&dynamics, tree);
    let centroidal = &dynamics.centroidal;
    let center = centroidal.center.to_vec();
    let com_jacobian: Vec<NodeId> = centroidal.jacobian.iter().flatten().copied().collect();
    let momentum: Vec<NodeId> = centroidal.momentum.iter().flatten().copied().collect();
    let program = &dynamics.graph.program;
    let (configuration, velocities) = multibody_names(tree);
    let actuated: Vec<&super::tree::Joint> =
        tree.joints.iter().filter(|j| j.moves() && j.kind != JointKind::Floating).collect();
    let inputs: Vec<String> = actuated.iter().map(|j| format!("tau_{}", local_name(&j.name))).collect();
    let locals = |names: &[String]| -> Vec<String> { names.iter().map(|c| local_name(c)).collect() };
    let variables = Variables::with_velocities(&locals(&configuration), &locals(&velocities), &inputs);
    let names = Names { krate: krate.clone(), parameters: Vec::new(), variables: &variables };
    let load = mechanical_load(&names);
    let name_of = |v: Var| load(v).0;
    let all: Vec<&[NodeId]> = uses
        .iter()
        .map(|(_, u)| u.as_slice())
        .chain(frames.outputs())
        .chain([center.as_slice(), com_jacobian.as_slice(), momentum.as_slice()])
        .chain(derivative_outputs.iter().flat_map(DerivativeOutputs::outputs))
        .chain(forward.as_deref())
        .chain(contact_outputs.as_deref())
        .collect();
    let arguments = reserved();
    let shared = SharedEmission::new(program, &all, krate, &arguments, &name_of);
    let loads = Loads { krate, arguments: &[], load: &load };
    let dims = Dims::multibody(nq, nv, inputs.len(), contact_rows);
    let mut functions = bodies(program, &shared, &loads, &names, dims, &uses, &TokenStream::new());
    let contact_function = contact_outputs.as_ref().map(|outputs| {
        let lower = contact_solve.as_ref().map(|c| c.lower.as_slice()).unwrap_or_default();
        let body = contact_dynamics_body(&private, &shared, &loads, (nv, contact_rows), outputs, lower, &velocities);
        let (q, qd, tau) = (arg("q"), arg("qd"), arg("tau"));
        let active = Ident::new("active", proc_macro2::Span::mixed_site());
        let configuration = quote!(#private::SVector<T, #nq>);
        let velocity = quote!(#private::SVector<T, #nv>);
        (
            quote! {
                #[inline]
                fn contact_dynamics(&self, #q: &#configuration, #qd: &#velocity, #tau: &#velocity, #active: #private::ContactSet)
                    -> #private::Result<#private::ContactAcceleration<T, #nv, #contact_rows>, #private::DynamicsError> #body
            },
            program.count(outputs),
        )
    });
    if let Some(outputs) = &forward {
        let body = multibody_forward_body(&private, program, &shared, &loads, (nq, nv), outputs, &velocities);
        functions.push(crate::emit::mechanical::Function {
            function: Generated::MultibodyForwardDynamics,
            body,
            count: program.count(&outputs[..nv]),
            lanes: None,
        });
    }
    let mut counts: Vec<(&'static str, OpCount)> = functions.iter().map(|f| (f.function.name(), f.count)).collect();
    if let Some(d) = &derivative_outputs {
        counts.extend(d.counts(program));
    }
    if let Some((_, count)) = &contact_function {
        counts.push(("contact_dynamics", *count));
    }
    let frame_functions = frames.functions(&private, &shared, &loads, (nq, nv));
    let centroidal_functions = {
        let function = |outputs: &[NodeId], build: &dyn Fn(&[Ident]) -> TokenStream| {
            let (statements, values) = shared.function(outputs, &loads);
            block(TokenStream::new(), statements, build(&values))
        };
        let c = function(&center, &|v| vector(&private, v));
        let jc = function(&com_jacobian, &|v| matrix(&private, 3, nv, v));
        let ag = function(&momentum, &|v| matrix(&private, 6, nv, v));
        let q = arg("q");
        let configuration = quote!(#private::SVector<T, #nq>);
        quote! {
            /// The centre of mass in the world, Pinocchio's `centerOfMass`.
            #[must_use]
            pub fn center_of_mass(&self, #q: &#configuration) -> #private::SVector<T, 3> #c

            /// The Jacobian of the centre of mass, ċ = J_c v, Pinocchio's `jacobianCenterOfMass`.
            #[must_use]
            pub fn center_of_mass_jacobian(&self, #q: &#configuration) -> #private::SMatrix<T, 3, #nv> #jc

            /// The centroidal momentum matrix A_G: h_G = A_G v is the linear momentum, then the angular momentum
            /// about the centre of mass, in world axes (Pinocchio's `ccrba`).
            #[must_use]
            pub fn centroidal_momentum_matrix(&self, #q: &#configuration) -> #private::SMatrix<T, 6, #nv> #ag
        }
    };
    let items = |owner: Trait| -> Vec<TokenStream> {
        Generated::of(owner)
            .filter_map(|f| {
                let emitted = functions.iter().find(|e| e.function == f)?;
                let signature = crate::emit::table::signature(f, &private, dims, false, true);
                let body = &emitted.body;
                Some(quote!(#[inline] #signature #body))
            })
            .collect()
    };
    let header = Trait::Multibody.header(&private, dims, false);
    let name = &decl.name;
    let contacts = (!contact_frames.is_empty()).then(|| {
        let header = Trait::PointContacts.header(&private, dims, false);
        let items = items(Trait::PointContacts);
        let names = &checked.contacts;
        let contact_dynamics = contact_function.as_ref().map(|(f, _)| f);
        quote! {
            #[allow(clippy::approx_constant, clippy::excessive_precision)]
            impl<T: #private::Real> #header for #name<T> {
                const CONTACTS: &'static [&'static str] = &[#(#names),*];
                #(#items)*
                #contact_dynamics
            }
        }
    });
    let items = items(Trait::Multibody);
    let derivatives =
        derivative_outputs.as_ref().map(|d| d.functions(&private, name, (nq, nv), &shared, &loads, &velocities));
    let spaces = tree.joints.iter().filter(|j| j.moves()).map(|j| match j.kind {
        JointKind::Floating => quote!(#private::JointSpace::FreeFlyer),
        _ => quote!(#private::JointSpace::Scalar),
    });
    let nx = nq + nv;
    let nu = inputs.len();
    let state_names: Vec<String> = configuration.iter().chain(&velocities).cloned().collect();
    // τ: zero on the floating joints' velocities, the inputs on the scalar joints'.
    let u = arg("u");
    let mut next_input: usize = 0;
    let tau_entries: Vec<TokenStream> = tree
        .joints
        .iter()
        .filter(|j| j.moves())
        .flat_map(|j| {
            if j.kind == JointKind::Floating {
                vec![quote!(#private::constant::<T>(0.0)); 6]
            } else {
                next_input += 1;
                let k = next_input - 1;
                vec![quote!(#u[#k])]
            }
        })
        .collect();
    let (t, x, q, qd, qdd, tau, rate) = (arg("t"), arg("x"), arg("q"), arg("qd"), arg("qdd"), arg("tau"), arg("rate"));
    let first: Vec<usize> = (0..nq).collect();
    let second: Vec<usize> = (0..nv).collect();
    let rhs = quote! {
        let _ = #t;
        #private::check_finite("x", #x)?;
        #private::check_finite("u", #u)?;
        let (#q, #qd) = Self::split_state(#x);
        let #tau = #private::SVector::<T, #nv>::from_array_storage(#private::ArrayStorage([[#(#tau_entries,)*]]));
        let #qdd = <Self as #header>::forward_dynamics(self, &#q, &#qd, &#tau)?;
        let #rate = <Self as #private::ConfigurationSpace<#nq, #nv>>::configuration_rate(self, &#q, &#qd);
        #private::Ok(#private::SVector::<T, #nx>::from_array_storage(#private::ArrayStorage([[#(#rate[#first],)* #(#qdd[#second],)*]])))
    };
    let first_order = crate::emit::first_order_system(&private, name, (nx, nu), (&state_names, &inputs), Some(rhs));
    let state_functions = crate::emit::sized_state_functions(&private, nq, nv);
    let operation_counts = crate::emit::operation_counts(&private, &counts);
    let limits = Limits::of(&actuated);
    let frame_names: Vec<&str> = dynamics.frames.iter().map(|f| f.name.as_str()).collect();
    let frame_count = frame_names.len();
    let joint_names: Vec<&str> = actuated.iter().map(|j| j.name.as_str()).collect();
    let doc = format!(
        "\n\nGenerated by `robot!` from {} on a floating base: the free flyer `root_joint` (q: position, unit \
         quaternion x, y, z, w; v: linear and angular velocity in the base frame, as Pinocchio's) and {nu} joints \
         ({}), {} links; {nq} configuration coordinates, {nv} velocities.\n\n# Generated code\n\n{}",
        if checked.path.is_some() { format!("`{}`", checked.written) } else { checked.written.clone() },
        joint_names.iter().map(|j| format!("`{j}`")).collect::<Vec<_>>().join(", "),
        frame_count,
        crate::emit::shell::count_table(&counts).join("\n")
    );
    let shell = Shell { attrs: &decl.attrs, vis: &decl.vis, name, parameters: &[] }.emit(krate, &doc);
    let rebuild = checked.path.as_ref().map(|path| {
        quote!(
            const _: &[u8] = ::core::include_bytes!(#path);
        )
    });
    let limit_constants = limits.constants(nu);
    quote! {
        #shell

        #rebuild

        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        impl #name<f64> {
            /// The number of degrees of freedom, the velocities.
            pub const DOF: usize = #nv;
            /// The number of configuration coordinates.
            pub const NQ: usize = #nq;
            /// The number of velocities.
            pub const NV: usize = #nv;
            /// The names of the configuration's components, in the order of `q`.
            pub const CONFIGURATION: [&'static str; #nq] = [#(#configuration),*];
            /// The names of the velocities, in the order of `v`.
            pub const VELOCITIES: [&'static str; #nv] = [#(#velocities),*];
            /// The names of the state's components: the configuration, then the velocities.
            pub const STATES: [&'static str; #nx] = [#(#state_names),*];
            /// The actuated joints' names, the inputs' order.
            pub const JOINTS: [&'static str; #nu] = [#(#joint_names),*];
            /// The links' names, the frames of [`frame_placement`](Self::frame_placement), in the file's order.
            pub const FRAMES: [&'static str; #frame_count] = [#(#frame_names),*];
            /// The index in `FRAMES` of the link `name`, `None` for a name that is no link; usable in constants:
            /// `const HAND: usize = match Robot::frame_index("hand") { Some(k) => k, None => panic!() };`.
            #[must_use]
            pub const fn frame_index(name: &str) -> ::core::option::Option<usize> {
                #private::position_of(&Self::FRAMES, name)
            }
            #limit_constants
            #operation_counts
        }

        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        impl<T: #private::Real> #name<T> {
            #state_functions
            #frame_functions
            #centroidal_functions
        }

        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        impl<T: #private::Real> #header for #name<T> {
            type Scalar = T;
            const CONFIGURATION: [&'static str; #nq] = [#(#configuration),*];
            const VELOCITIES: [&'static str; #nv] = [#(#velocities),*];
            #(#items)*
        }

        impl<T: #private::Real> #private::ConfigurationSpace<#nq, #nv> for #name<T> {
            const JOINT_SPACES: &'static [#private::JointSpace] = &[#(#spaces),*];
        }

        #contacts

        #derivatives

        #first_order
    }
}

/// The program outputs of a floating robot's `MultibodyDerivatives`, with `derivatives: true`.
struct DerivativeOutputs {
    /// C by rows.
    coriolis: Vec<NodeId>,
    /// τ, ∂τ/∂q, ∂τ/∂v and M by rows.
    inverse: Vec<NodeId>,
    /// v̇, the pivots and the diagonal entries in the order of elimination, then ∂v̇/∂q, ∂v̇/∂v and M⁻¹ by rows.
    forward: Vec<NodeId>,
}

impl DerivativeOutputs {
    fn of(
        dynamics: &super::dynamics::Dynamics,
        coriolis: &[Vec<NodeId>],
        inverse: Option<&super::derivatives::InverseJacobians>,
        forward: Option<&super::forward_derivatives::ForwardJacobians>,
    ) -> Option<DerivativeOutputs> {
        let (inverse, forward) = (inverse?, forward?);
        let rows = |m: &[Vec<NodeId>]| -> Vec<NodeId> { m.iter().flatten().copied().collect() };
        let mut all = inverse.tau.clone();
        all.extend(rows(&inverse.position).into_iter().chain(rows(&inverse.velocity)).chain(rows(&dynamics.mass)));
        let mut solve = forward.solve.clone();
        solve.extend(rows(&forward.position).into_iter().chain(rows(&forward.velocity)).chain(rows(&forward.input)));
        Some(DerivativeOutputs { coriolis: rows(coriolis), inverse: all, forward: solve })
    }

    fn outputs(&self) -> [&[NodeId]; 3] {
        [&self.coriolis, &self.inverse, &self.forward]
    }

    fn counts(&self, program: &crate::program::Program) -> [(&'static str, OpCount); 3] {
        [
            ("coriolis_matrix", program.count(&self.coriolis)),
            ("inverse_dynamics_derivatives", program.count(&self.inverse)),
            ("forward_dynamics_derivatives", program.count(&self.forward)),
        ]
    }

    /// The implementation of `MultibodyDerivatives<NQ, NV>`; `velocities` name the velocities in the order of v.
    fn functions(
        &self,
        private: &TokenStream,
        name: &Ident,
        (nq, nv): (usize, usize),
        shared: &SharedEmission<'_>,
        loads: &Loads<'_>,
        velocities: &[String],
    ) -> TokenStream {
        let n = nv;
        let (q, qd, qdd, tau) = (arg("q"), arg("qd"), arg("qdd"), arg("tau"));
        let body = |outputs: &[NodeId], tail: &dyn Fn(&[Ident]) -> TokenStream| {
            let (statements, values) = shared.function(outputs, loads);
            block(TokenStream::new(), statements, tail(&values))
        };
        let coriolis = body(&self.coriolis, &|v| matrix(private, n, n, v));
        let inverse = body(&self.inverse, &|v| {
            let (tau, rest) = v.split_at(n);
            let (position, rest) = rest.split_at(n * n);
            let (velocity, mass) = rest.split_at(n * n);
            let (tau, position) = (vector(private, tau), matrix(private, n, n, position));
            let (velocity, mass) = (matrix(private, n, n, velocity), matrix(private, n, n, mass));
            quote!(#private::InverseDerivatives { tau: #tau, position: #position, velocity: #velocity, mass: #mass })
        });
        let order: Vec<usize> = (0..n).rev().collect();
        debug_assert_eq!(velocities.len(), n);
        let forward = body(&self.forward, &|v| {
            let (qdd, rest) = v.split_at(n);
            let (pivots, rest) = rest.split_at(n);
            let (diagonals, rest) = rest.split_at(n);
            let (position, rest) = rest.split_at(n * n);
            let (velocity, input) = rest.split_at(n * n);
            let resolution = Ident::new("__resolution", proc_macro2::Span::mixed_site());
            // NaN fails a test, comparing as unordered; a non-finite argument makes v̇ non-finite.
            let tests =
                pivots.iter().zip(diagonals).map(|(l, r)| quote!(#private::PartialOrd::gt(&#l, &(#resolution * #r))));
            let solved = vector(private, qdd);
            let (position, velocity) = (matrix(private, n, n, position), matrix(private, n, n, velocity));
            let input = matrix(private, n, n, input);
            quote! {
                let #resolution: T = #private::pivot_resolution::<T>(#n);
                if !(#(#tests &)* #private::all_finite([#(#qdd,)*])) {
                    return #private::Err(#private::forward_derivatives_error(
                        self, #q, #qd, #tau, [#(#pivots,)*], [#(#diagonals,)*], [#(#order,)*],
                    ));
                }
                #private::Ok(#private::ForwardDerivatives {
                    qdd: #solved,
                    position: #position,
                    velocity: #velocity,
                    input: #input,
                })
            }
        });
        let (configuration, velocity) = (quote!(#private::SVector<T, #nq>), quote!(#private::SVector<T, #nv>));
        let square = quote!(#private::SMatrix<T, #nv, #nv>);
        quote! {
            #[allow(clippy::approx_constant, clippy::excessive_precision)]
            impl<T: #private::Real> #private::MultibodyDerivatives<#nq, #nv> for #name<T> {
                #[inline]
                fn coriolis_matrix(&self, #q: &#configuration, #qd: &#velocity) -> #square #coriolis

                #[inline]
                fn inverse_dynamics_derivatives(&self, #q: &#configuration, #qd: &#velocity, #qdd: &#velocity)
                    -> #private::InverseDerivatives<T, #nv> #inverse

                #[inline]
                fn forward_dynamics_derivatives(&self, #q: &#configuration, #qd: &#velocity, #tau: &#velocity)
                    -> #private::Result<#private::ForwardDerivatives<T, #nv, #nv>, #private::DynamicsError> #forward
            }
        }
    }
}

/// The body of a floating robot's `forward_dynamics` from the articulated-body program's `outputs` (v̇, then the
/// pivots and their scales, by velocity): each pivot tested as the unrolled solve's, `d > 4·N·ε · scale`, then the
/// result's finiteness together with the inputs it does not cover; a failure returns the error the runtime's
/// Cholesky would, a non-finite argument first (`NonFiniteInput`), then `MassMatrixNotPositiveDefinite` naming the
/// velocity, then `NonFiniteOutput`.
fn multibody_forward_body(
    private: &TokenStream,
    program: &crate::program::Program,
    shared: &SharedEmission<'_>,
    loads: &Loads<'_>,
    (nq, nv): (usize, usize),
    outputs: &[NodeId],
    velocities: &[String],
) -> proc_macro2::Group {
    let (statements, values) = shared.function(outputs, loads);
    let (x, rest) = values.split_at(nv);
    let (left, right) = rest.split_at(nv);
    let (q, qd, tau) = (arg("q"), arg("qd"), arg("tau"));
    let resolution = crate::emit::table::Local::Resolution.ident();
    let solved = crate::emit::table::Local::Solved.ident();
    let inputs = quote! {
        #private::check_finite("q", #q)?;
        #private::check_finite("v", #qd)?;
        #private::check_finite("tau", #tau)?;
    };
    let checks = left.iter().zip(right).enumerate().map(|(k, (l, r))| {
        let name = &velocities[k];
        quote! {
            if !#private::PartialOrd::gt(&#l, &(#resolution * #r)) {
                #inputs
                return #private::Err(#private::DynamicsError::MassMatrixNotPositiveDefinite {
                    pivot: #k,
                    coordinate: #name,
                    value: #private::to_f64(#l),
                });
            }
        }
    });
    let all: Vec<Var> = (0..nq).map(Var::coord).chain((0..nv).flat_map(|i| [Var::vel(i), Var::force(i)])).collect();
    let unchecked = crate::program::finiteness::uncovered(program, &outputs[..nv], &all);
    let unchecked = unchecked.iter().filter_map(|v| match *v {
        Var::Coord(i) => Some(usize::from(i)).map(|i| quote!(#q[#i])),
        Var::Vel(i) => Some(usize::from(i)).map(|i| quote!(#qd[#i])),
        Var::Force(i) => Some(usize::from(i)).map(|i| quote!(#tau[#i])),
        _ => None,
    });
    let unchecked: Vec<TokenStream> = unchecked.collect();
    let value = vector(private, x);
    let tail = quote! {
        let #resolution: T = #private::pivot_resolution::<T>(#nv);
        #(#checks)*
        let #solved = #value;
        if !#private::all_finite([#(#x,)* #(#unchecked,)*]) {
            #inputs
            #private::check_output(&#solved)?;
        }
        #private::Ok(#solved)
    };
    block(TokenStream::new(), statements, tail)
}

/// The body of a floating robot's `contact_dynamics` from [`super::dynamics::contact::ContactSolve`]'s outputs:
/// the arguments tested finite, each pivot of M's factor tested (`MassMatrixNotPositiveDefinite` naming the
/// velocity), the inactive contacts' rows of G made λ_r = 0, λ from G's Cholesky (`DependentConstraints` naming the
/// first dependent row), then v̇ = v̇₀ + L⁻¹ D⁻¹ Z λ tested finite: the runtime's default's errors and results.
fn contact_dynamics_body(
    private: &TokenStream,
    shared: &SharedEmission<'_>,
    loads: &Loads<'_>,
    (nv, k): (usize, usize),
    outputs: &[NodeId],
    lower: &[(usize, usize)],
    velocities: &[String],
) -> proc_macro2::Group {
    let (statements, values) = shared.function(outputs, loads);
    let (x0, rest) = values.split_at(nv);
    let (z, rest) = rest.split_at(nv * k);
    let (inverse, rest) = rest.split_at(nv);
    let (l, rest) = rest.split_at(lower.len());
    let (schur, rest) = rest.split_at(k * k);
    let (rhs, rest) = rest.split_at(k);
    let (left, right) = rest.split_at(nv);
    let (q, qd, tau) = (arg("q"), arg("qd"), arg("tau"));
    let active = Ident::new("active", proc_macro2::Span::mixed_site());
    let resolution = crate::emit::table::Local::Resolution.ident();
    let checks = left.iter().zip(right).enumerate().map(|(c, (l, r))| {
        let name = &velocities[c];
        quote! {
            if !#private::PartialOrd::gt(&#l, &(#resolution * #r)) {
                return #private::Err(#private::DynamicsError::MassMatrixNotPositiveDefinite {
                    pivot: #c,
                    coordinate: #name,
                    value: #private::to_f64(#l),
                });
            }
        }
    });
    let [g, b, lambda, a] =
        ["schur", "rhs", "lambda", "acceleration"].map(|n| Ident::new(n, proc_macro2::Span::mixed_site()));
    let (g_value, b_value, x0_value, z_value) =
        (matrix(private, k, k, schur), vector(private, rhs), vector(private, x0), matrix(private, nv, k, z));
    // v̇ = v̇₀ + L⁻¹ D⁻¹ (Z λ): w = Z λ, w_i /= D_i, then Lᵀ x = w from the root (reversed index 0 is the last
    // velocity) over L's nonzero entries, x_i −= L_ci x_c for c > i.
    let w = Ident::new("response", proc_macro2::Span::mixed_site());
    let scale = inverse.iter().enumerate().map(|(i, d)| quote!(#w[#i] *= #d;));
    let mut back = Vec::new();
    for i in (0..nv).rev() {
        for (e, &(row, column)) in lower.iter().enumerate() {
            if column == i {
                let value = &l[e];
                let term = Ident::new("term", proc_macro2::Span::mixed_site());
                back.push(quote!(let #term: T = #value * #w[#row]; #w[#i] -= #term;));
            }
        }
    }
    let reversed = (0..nv).map(|c| nv - 1 - c);
    let prefix = quote! {
        #private::check_finite("q", #q)?;
        #private::check_finite("v", #qd)?;
        #private::check_finite("tau", #tau)?;
    };
    let tail = quote! {
        let #resolution: T = #private::pivot_resolution::<T>(#nv);
        #(#checks)*
        let mut #g = #g_value;
        let mut #b = #b_value;
        for r in 0..#k {
            // An inactive row is the equation λ_r = 0.
            if !#active.contains(r / 3) {
                for s in 0..#k {
                    #g[(r, s)] = #private::constant::<T>(0.0);
                    #g[(s, r)] = #private::constant::<T>(0.0);
                }
                #g[(r, r)] = #private::constant::<T>(1.0);
                #b[r] = #private::constant::<T>(0.0);
            }
        }
        let #lambda = #private::cholesky_solve(&#g, &#b).map_err(|e| #private::DynamicsError::DependentConstraints {
            constraint: e.pivot,
            value: e.value,
        })?;
        let mut #w: #private::SVector<T, #nv> = #z_value * #lambda;
        #(#scale)*
        #(#back)*
        let #a = #x0_value + #private::SVector::<T, #nv>::from_array_storage(#private::ArrayStorage([[#(#w[#reversed],)*]]));
        #private::check_output(&#a)?;
        #private::Ok(#private::ContactAcceleration { acceleration: #a, forces: #lambda })
    };
    block(prefix, statements, tail)
}

/// The names of a floating robot's configuration and velocities: `root_x` … `root_qw` and `root_vx` … `root_wz`
/// for a floating joint `root`, the joint's name for a scalar joint.
fn multibody_names(tree: &super::tree::Tree) -> (Vec<String>, Vec<String>) {
    let (mut configuration, mut velocities) = (Vec::new(), Vec::new());
    for joint in tree.joints.iter().filter(|j| j.moves()) {
        if joint.kind == JointKind::Floating {
            let base = joint.name.strip_suffix("_joint").unwrap_or(&joint.name);
            configuration.extend(["x", "y", "z", "qx", "qy", "qz", "qw"].map(|c| format!("{base}_{c}")));
            velocities.extend(["vx", "vy", "vz", "wx", "wy", "wz"].map(|c| format!("{base}_{c}")));
        } else {
            configuration.push(joint.name.clone());
            velocities.push(joint.name.clone());
        }
    }
    (configuration, velocities)
}

/// The limits of the actuated joints, as the file gives them.
struct Limits {
    lower: Vec<TokenStream>,
    upper: Vec<TokenStream>,
    effort: Vec<TokenStream>,
    speed: Vec<TokenStream>,
    damping: Vec<TokenStream>,
}

impl Limits {
    fn of(joints: &[&super::tree::Joint]) -> Limits {
        let list = |f: &dyn Fn(&super::tree::Joint) -> f64| -> Vec<TokenStream> {
            joints.iter().map(|j| float(f(j))).collect()
        };
        let continuous = |j: &super::tree::Joint| j.kind == JointKind::Continuous;
        Limits {
            lower: list(&|j| j.limits.lower.filter(|_| !continuous(j)).unwrap_or(f64::NEG_INFINITY)),
            upper: list(&|j| j.limits.upper.filter(|_| !continuous(j)).unwrap_or(f64::INFINITY)),
            effort: list(&|j| j.limits.effort.unwrap_or(f64::INFINITY)),
            speed: list(&|j| j.limits.velocity.unwrap_or(f64::INFINITY)),
            damping: list(&|j| j.damping),
        }
    }

    fn constants(&self, n: usize) -> TokenStream {
        let Limits { lower, upper, effort, speed, damping } = self;
        quote! {
            /// The joints' lower position limits (−∞ for continuous joints and where the file gives none).
            pub const LOWER_LIMITS: [f64; #n] = [#(#lower),*];
            /// The joints' upper position limits (+∞ for continuous joints and where the file gives none).
            pub const UPPER_LIMITS: [f64; #n] = [#(#upper),*];
            /// The joints' effort limits, torque or force (+∞ where the file gives none).
            pub const EFFORT_LIMITS: [f64; #n] = [#(#effort),*];
            /// The joints' velocity limits (+∞ where the file gives none).
            pub const VELOCITY_LIMITS: [f64; #n] = [#(#speed),*];
            /// The joints' viscous damping, the dissipation ½ Σ dᵢ q̇ᵢ².
            pub const DAMPING: [f64; #n] = [#(#damping),*];
        }
    }
}

/// What `robot!` emits next to its errors: the struct, and its traits and inherent items as stubs that are never
/// run, with the robot's sizes when its tree was read and for every size when it was not, so that uses of the robot
/// elsewhere add no error of their own.
pub(crate) fn stub(decl: &Declaration<Section>, checked: Option<&Checked>, krate: &TokenStream) -> TokenStream {
    let private = quote!(#krate::__private);
    let name = &decl.name;
    let mut out = Shell { attrs: &decl.attrs, vis: &decl.vis, name, parameters: &[] }.stub(krate);
    if checked.map_or_else(|| declares_floating(decl), Checked::floats) {
        out.extend(multibody_stub(&private, name, checked));
        return out;
    }
    let Some(checked) = checked else {
        out.extend(crate::emit::mechanical::sizeless_stub(&private, name));
        return out;
    };
    let tree = &checked.tree;
    let n = tree.dof();
    let coordinates: Vec<String> = tree.joints.iter().filter(|j| j.moves()).map(|j| j.name.clone()).collect();
    let locals: Vec<String> = coordinates.iter().map(|c| local_name(c)).collect();
    let inputs: Vec<String> = locals.iter().map(|c| format!("tau_{c}")).collect();
    let states = Variables::new(&locals, &[], &inputs).states();
    let frames: Vec<&str> = tree.links.iter().map(|l| l.name.as_str()).collect();
    let mechanical = Mechanical {
        private: &private,
        name,
        coordinates: &coordinates,
        states: &states,
        inputs: &inputs,
        dims: Dims::mechanical(n, n, 0, 0),
        time_varying: false,
    };
    let never = crate::emit::mechanical::never();
    let vector = quote!(&#private::SVector<T, #n>);
    let frame_count = frames.len();
    out.extend(mechanical.constants(quote! {
        #[allow(missing_docs)]
        pub const FRAMES: [&'static str; #frame_count] = [#(#frames),*];
        #[allow(missing_docs)]
        pub const fn frame_index(_: &str) -> ::core::option::Option<usize> { ::core::option::Option::None }
    }));
    out.extend(mechanical.inherent(quote! {
        #[allow(dead_code, missing_docs)]
        pub fn frame_placement(&self, _: usize, _: #vector) -> #private::Option<(#private::SMatrix<T, 3, 3>, #private::SVector<T, 3>)> { #never }
        #[allow(dead_code, missing_docs)]
        pub fn frame_jacobian(&self, _: usize, _: #vector) -> #private::Option<#private::SMatrix<T, 6, #n>> { #never }
        #[allow(dead_code, missing_docs)]
        pub fn frame_bias(&self, _: usize, _: #vector, _: #vector) -> #private::Option<#private::SVector<T, 6>> { #never }
    }));
    out.extend(mechanical.lagrangian_stub());
    out.extend(mechanical.first_order(None));
    out
}

/// Whether the declaration writes `base: floating`, read from its syntax when its meaning could not be checked.
fn declares_floating(decl: &Declaration<Section>) -> bool {
    decl.items.iter().any(|item| match item {
        crate::front::ast::Item::Section(s) if s.section == Section::Base => {
            matches!(&s.value, crate::front::ast::SectionValue::Expr(e) if matches!(&**e, syn::Expr::Path(p) if p.path.is_ident("floating")))
        }
        _ => false,
    })
}

/// The stub of a floating robot: its traits and inherent items with the robot's sizes when its tree was read, for
/// every size when it was not, every body never run.
fn multibody_stub(private: &TokenStream, name: &Ident, checked: Option<&Checked>) -> TokenStream {
    let never = crate::emit::mechanical::never();
    let sized = checked.map(|c| (c.tree.nq(), c.tree.dof(), 3 * c.contacts.len()));
    let dims = match sized {
        Some((nq, nv, k)) => Dims::multibody(nq, nv, nv.saturating_sub(6), k),
        None => Dims::sizeless(),
    };
    let functions = |owner: Trait| -> Vec<TokenStream> {
        Generated::of(owner)
            .map(|f| {
                let signature = crate::emit::table::signature(f, private, dims, false, false);
                quote!(#signature { #never })
            })
            .collect()
    };
    let (multibody, contacts) = (functions(Trait::Multibody), functions(Trait::PointContacts));
    let (generics, nq, nv, k) = match sized {
        Some((nq, nv, k)) => {
            let lit = |n: usize| proc_macro2::Literal::usize_suffixed(n);
            (quote!(), lit(nq).into_token_stream(), lit(nv).into_token_stream(), lit(k).into_token_stream())
        }
        None => (quote!(, const NQ: usize, const N: usize), quote!(NQ), quote!(N), quote!(K)),
    };
    let contact_generics = if sized.is_some() { quote!() } else { quote!(, const K: usize) };
    let first_order = match sized {
        Some((nq, nv, _)) => {
            let states = vec![String::new(); nq + nv];
            let inputs = vec![String::new(); nv.saturating_sub(6)];
            crate::emit::first_order_system(private, name, (nq + nv, nv.saturating_sub(6)), (&states, &inputs), None)
        }
        None => crate::emit::sizeless_first_order_system(private, name),
    };
    let frames: Vec<String> = checked
        .map(|c| c.tree.links.iter().filter(|l| l.name != super::tree::WORLD).map(|l| l.name.clone()).collect())
        .unwrap_or_default();
    let frame_count = frames.len();
    let inherent = crate::emit::mechanical::generic_inherent_stubs();
    quote! {
        #[allow(dead_code, missing_docs)]
        impl #name<f64> {
            pub const FRAMES: [&'static str; #frame_count] = [#(#frames),*];
            pub const fn frame_index(_: &str) -> ::core::option::Option<usize> { ::core::option::Option::None }
        }
        #[allow(dead_code, missing_docs)]
        impl<T: #private::Real> #name<T> {
            #inherent
            pub fn center_of_mass<A, R>(&self, _: A) -> R { #never }
            pub fn center_of_mass_jacobian<A, R>(&self, _: A) -> R { #never }
            pub fn centroidal_momentum_matrix<A, R>(&self, _: A) -> R { #never }
        }
        impl<T: #private::Real #generics> #private::ConfigurationSpace<#nq, #nv> for #name<T> {
            const JOINT_SPACES: &'static [#private::JointSpace] = &[];
        }
        impl<T: #private::Real #generics> #private::Multibody<#nq, #nv> for #name<T> {
            type Scalar = T;
            const CONFIGURATION: [&'static str; #nq] = [""; #nq];
            const VELOCITIES: [&'static str; #nv] = [""; #nv];
            #(#multibody)*
        }
        impl<T: #private::Real #generics #contact_generics> #private::PointContacts<#nq, #nv, #k> for #name<T> {
            const CONTACTS: &'static [&'static str] = &[];
            #(#contacts)*
        }
        impl<T: #private::Real #generics> #private::MultibodyDerivatives<#nq, #nv> for #name<T> {
            fn coriolis_matrix(&self, _: &#private::SVector<T, #nq>, _: &#private::SVector<T, #nv>) -> #private::SMatrix<T, #nv, #nv> { #never }
            fn inverse_dynamics_derivatives(&self, _: &#private::SVector<T, #nq>, _: &#private::SVector<T, #nv>, _: &#private::SVector<T, #nv>) -> #private::InverseDerivatives<T, #nv> { #never }
            fn forward_dynamics_derivatives(&self, _: &#private::SVector<T, #nq>, _: &#private::SVector<T, #nv>, _: &#private::SVector<T, #nv>) -> #private::Result<#private::ForwardDerivatives<T, #nv, #nv>, #private::DynamicsError> { #never }
        }
        #first_order
    }
}

/// A joint's name as a local variable's name: letters, digits and underscores.
fn local_name(name: &str) -> String {
    let s: String = name.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '_' }).collect();
    if s.starts_with(|c: char| c.is_ascii_digit()) { format!("j_{s}") } else { s }
}

/// An `f64` literal, infinities included.
fn float(x: f64) -> TokenStream {
    if x == f64::INFINITY {
        quote!(::core::f64::INFINITY)
    } else if x == f64::NEG_INFINITY {
        quote!(::core::f64::NEG_INFINITY)
    } else {
        let lit = proc_macro2::Literal::f64_suffixed(x);
        quote!(#lit)
    }
}
