//! Emission of the traits beyond `Lagrangian`: the generalized forces ([`Actuated`]), the phase-space dynamics of a
//! system with inputs, forces, time or constraints, the linearisation ([`Linearize`]), the Hamiltonian picture
//! ([`Hamiltonian`]) and the constrained dynamics ([`Constrained`]).
//!
//! Emission is in two steps: [`plan`] lists every function with its outputs and arguments; [`crate::emit`] builds
//! their outputs into the one program of all generated functions, after M, C and g, so a subexpression any two
//! functions share is built and named once; [`emit_system`] then writes each function from that shared emission,
//! with the invariants of [`crate::emit`]: absolute paths into the runtime, hygienic locals with a `__` prefix
//! distinct from every argument and from [`RESERVED`], no heap allocation. Arguments a function does not read are silenced with `let _ = arg;`, so the
//! code compiles without warnings whatever the declaration uses. The names `t`, `q`, `qd`, `qdd`, `u` of the
//! arguments are those of the runtime's traits.
//!
//! [`Actuated`]: https://docs.rs/lagrange-runtime
//! [`Linearize`]: https://docs.rs/lagrange-runtime
//! [`Hamiltonian`]: https://docs.rs/lagrange-runtime
//! [`Constrained`]: https://docs.rs/lagrange-runtime

use proc_macro2::{Delimiter, Group, Ident, TokenStream, TokenTree};
use quote::{ToTokens, quote};

use super::check::Model;
use super::system::System;
use crate::emit::table::{Arg, Body as TableBody, Dims, Generated, Local, Trait, matrix, signature, vector};
use crate::emit::{Loads, SharedEmission};
use crate::front::variables::Variables;
use crate::program::{Builder, Node, NodeId, OpCount, Program};
use crate::symbolic::{Pool, Series, Var};

/// The functions emitted here, planned before any is built: each one's name, outputs and arguments. Their outputs
/// join the program of [`crate::emit`], so a subexpression shared with M, C or g (M itself, in the residual's
/// Jacobians and the momentum map) is built and named once.
pub(super) struct Plan {
    functions: Vec<Planned>,
}

struct Planned {
    function: Generated,
    outputs: Vec<Series>,
}

impl Plan {
    /// Builds the outputs of every planned function with `builder`, in the order of the plan.
    pub(super) fn build(&self, builder: &mut Builder<'_>) -> Vec<Vec<NodeId>> {
        self.functions.iter().map(|f| builder.outputs(&f.outputs.iter().collect::<Vec<_>>())).collect()
    }

    /// The outputs [`Plan::build`] gave `function`, when it is planned.
    pub(super) fn outputs_of<'a>(&self, built: &'a [Vec<NodeId>], function: Generated) -> Option<&'a [NodeId]> {
        let k = self.functions.iter().position(|f| f.function == function)?;
        built.get(k).map(Vec::as_slice)
    }

    fn add(&mut self, function: Generated, outputs: impl IntoIterator<Item = Series>) {
        self.functions.push(Planned { function, outputs: outputs.into_iter().collect() });
    }
}

/// Plans the functions of [`emit_system`] for a derived system.
#[must_use]
pub(super) fn plan(pool: &Pool, system: &System) -> Plan {
    use Generated as G;
    let (derived, forces) = (&system.derived, &system.forces);
    let n = derived.n;
    let mass = || derived.mass.iter().flatten().cloned();
    let mut plan = Plan { functions: Vec::new() };
    plan.add(G::GeneralizedForce, forces.total.iter().cloned());
    plan.add(G::InputMatrix, forces.input_matrix.iter().flatten().cloned());
    plan.add(G::UnactuatedForce, forces.unactuated.iter().cloned());
    if derived.time_varying {
        plan.add(G::ExplicitMomentumRate, derived.explicit_time.iter().cloned());
    }
    if let Some(contacts) = &system.contacts {
        plan.add(G::ContactGap, contacts.gap.iter().cloned());
        plan.add(G::ContactJacobian, contacts.jacobian.iter().flatten().cloned());
    }
    match &system.constraints {
        None => {
            let analysis = system.analysis.as_ref().expect("a system without constraints has its analysis");
            // The residual, the momenta and the Lagrangian are calls to other functions (see `Composed`); the
            // residual's Jacobians and the momentum map take M from `mass_matrix`, so only the rest is planned.
            let jacobians = analysis
                .position
                .iter()
                .flatten()
                .chain(analysis.velocity.iter().flatten())
                .chain(analysis.input.iter().flatten())
                .cloned();
            plan.add(G::ResidualJacobians, jacobians);
            plan.add(G::MomentumMap, analysis.momentum_offset.iter().cloned());
            plan.add(G::CanonicalForce, analysis.canonical_force.iter().cloned());
            plan.add(G::MomentumJacobian, analysis.momentum_jacobian.iter().flatten().cloned());
            let force_jacobians =
                analysis.force_position.iter().flatten().chain(analysis.force_velocity.iter().flatten()).cloned();
            plan.add(G::CanonicalForceJacobians, force_jacobians);
        }
        Some(c) => {
            plan.add(G::Inertia, mass());
            plan.add(G::ConstraintResidual, c.position.iter().cloned());
            plan.add(G::ConstraintVelocity, c.velocity.iter().cloned());
            plan.add(G::ConstraintJacobian, c.jacobian.iter().flatten().cloned());
            plan.add(G::ConstraintBias, c.bias.iter().cloned());
            plan.add(G::StabilizationRate, [c.rate.clone().unwrap_or_else(Series::zero)]);
            // The saddle-point system's blocks in one function: M, f = Q − b, J and the right side −γ − s.
            let f = (0..n).map(|i| pool.sub(&forces.total[i], &derived.bias[i]));
            let rhs = (0..c.velocity.len()).map(|r| pool.neg(&pool.add(&c.bias[r], &c.stabilization[r])));
            let blocks: Vec<Series> = mass().chain(f).chain(c.jacobian.iter().flatten().cloned()).chain(rhs).collect();
            plan.add(G::ConstrainedDynamics, blocks);
        }
    }
    plan
}

/// The program shared with [`crate::emit`], once every planned function is built into it.
pub(super) struct Shared<'a> {
    /// The program of every generated function.
    pub program: &'a Program,
    /// Its statements and locals.
    pub emission: &'a SharedEmission<'a>,
    /// How variables are loaded.
    pub loads: &'a Loads<'a>,
    /// The outputs of the planned functions, as [`Plan::build`] returned them.
    pub outputs: &'a [Vec<NodeId>],
    /// The operation counts of the Lagrangian trait's functions, which the composed functions call.
    pub lagrangian_counts: &'a [(&'static str, OpCount)],
    /// `forward_dynamics_derivatives` as one body ([`crate::emit::derivatives`]) with its operation count, for a
    /// system whose input is the generalized force; otherwise the runtime's default is used.
    pub forward_derivatives: Option<(TokenStream, OpCount)>,
}

/// What every function of one system shares.
struct Emitter<'a> {
    krate: &'a TokenStream,
    variables: &'a Variables,
    plan: &'a Plan,
    shared: Shared<'a>,
}

/// The body of one function: its statements and the locals of its outputs.
struct Body {
    statements: TokenStream,
    values: Vec<Ident>,
}

impl Body {
    /// `{ prefix statements tail }`, moving the statements into the block (see [`crate::emit::block`]).
    fn block(self, prefix: TokenStream, tail: TokenStream) -> Group {
        crate::emit::block(prefix, self.statements, tail)
    }
}

impl Emitter<'_> {
    /// The body of a planned function, with the arguments it does not read silenced; `None` when the function is
    /// not planned for this system.
    fn body(&self, function: Generated) -> Option<Body> {
        let k = self.plan.functions.iter().position(|f| f.function == function)?;
        let ids = &self.shared.outputs[k];
        let (statements, values) = self.shared.emission.function(ids, self.shared.loads);
        let program = self.shared.program;
        let live = program.reachable(ids);
        let read: Vec<Var> = (0..program.len())
            .filter(|&i| live[i])
            .filter_map(|i| match program.node(NodeId::from_index(i)) {
                Node::Var(v) => Some(v),
                _ => None,
            })
            .collect();
        let silence = function.args().iter().filter(|a| !read.iter().any(|v| reads(**a, *v))).map(|a| {
            let a = a.ident();
            quote!(let _ = #a;)
        });
        let mut silenced = quote!(#(#silence)*);
        silenced.extend(statements);
        Some(Body { statements: silenced, values })
    }

    fn private(&self) -> TokenStream {
        let krate = self.krate;
        quote!(#krate::__private)
    }
}

/// Whether a variable is read from an argument.
fn reads(a: Arg, v: Var) -> bool {
    matches!(
        (a, v),
        (Arg::Time, Var::Time)
            | (Arg::Q, Var::Coord(_))
            | (Arg::Qd, Var::Vel(_))
            | (Arg::Qdd, Var::Acc(_))
            | (Arg::Tau, Var::Force(_))
            | (Arg::U, Var::Input(_))
    )
}

/// What [`emit_system`] produces.
pub(super) struct Emitted {
    /// The trait implementations.
    pub tokens: TokenStream,
    /// The operation counts of the functions emitted here.
    pub counts: Vec<(&'static str, OpCount)>,
    /// Whether `tokens` has the system's `FirstOrderSystem` implementation (for every system that is not
    /// [classic](System::is_classic)).
    pub first_order: bool,
    /// For a time-varying system, the body of `explicit_momentum_rate(t, q, qd)`.
    pub explicit_momentum_rate: Option<TokenStream>,
}

/// Emits the implementations of `Actuated` and, as they apply, `FirstOrderSystem`, `Linearize`, `Hamiltonian` and
/// `Constrained` for a derived system.
#[must_use]
pub(super) fn emit_system(
    pool: &Pool,
    model: &Model<'_>,
    system: &System,
    variables: &Variables,
    krate: &TokenStream,
    plan: &Plan,
    shared: Shared<'_>,
) -> Emitted {
    let coordinates: Vec<&str> = variables.coordinates().collect();
    let mut counts = composed_counts(plan, &shared, system);
    if let Some((_, count)) = &shared.forward_derivatives {
        counts.push(("forward_dynamics_derivatives", *count));
    }
    let e = Emitter { krate, variables, plan, shared };
    let private = e.private();
    let name = &model.decl.name;
    let derived = &system.derived;
    let (n, nu) = (derived.n, system.forces.inputs);
    let k = system.constraints.as_ref().map_or(0, |c| c.velocity.len());
    let c = system.contacts.as_ref().map_or(0, |c| c.gap.len());
    let dims = Dims::mechanical(n, nu, k, c);
    let nx = 2 * n;
    let coordinate_list = quote!([#(#coordinates),*]);
    // Every planned function of a trait, its signature from the table and its body from the shared program. Each
    // item is `#[inline] signature block`, with the signature moved in rather than interpolated (which copies it).
    let functions = |list: &mut dyn Iterator<Item = Generated>| -> TokenStream {
        let mut items = TokenStream::new();
        for f in list {
            let block = match (f.body(), Composed::of(f)) {
                (TableBody::Composed, Some(composed)) => composed.body(&private, dims, derived.time_varying),
                (source, _) => {
                    let Some(body) = e.body(f) else { continue };
                    match source {
                        TableBody::SaddlePoint => constrained_body(&private, dims, body, &coordinate_list),
                        TableBody::WithMassMatrix => with_mass_matrix(f, &private, dims, derived.time_varying, body),
                        _ => {
                            let value = f.shape().construct(&private, dims, &body.values);
                            body.block(TokenStream::new(), value)
                        }
                    }
                }
            };
            items.extend(quote!(#[inline]));
            items.extend(signature(f, &private, dims, false, true));
            items.extend([TokenTree::Group(block)]);
        }
        items
    };
    // `impl<T: Real> header for Name<T> { items }`, the items moved into the braces.
    let implementation = |header: TokenStream, items: TokenStream| -> TokenStream {
        let mut out = quote!(impl<T: #private::Real>);
        out.extend(header);
        out.extend(quote!(for #name<T>));
        out.extend([TokenTree::Group(Group::new(Delimiter::Brace, items))]);
        out
    };

    let actuated = functions(&mut Generated::of(Trait::Actuated));
    let mut tokens = implementation(Trait::Actuated.header(&private, dims, false), actuated);
    let explicit_momentum_rate = e.body(Generated::ExplicitMomentumRate).map(|body| {
        let value = Generated::ExplicitMomentumRate.shape().construct(&private, dims, &body.values);
        let mut statements = body.statements;
        statements.extend(value);
        statements
    });
    match &system.constraints {
        None => {
            let mut linearize = functions(&mut Generated::of(Trait::Linearize));
            if let Some((item, _)) = &e.shared.forward_derivatives {
                linearize.extend(item.clone());
            }
            let hamiltonian = functions(&mut Generated::of(Trait::Hamiltonian));
            let variational = functions(&mut Generated::of(Trait::VariationalDerivatives));
            let canonical_states: Vec<String> = coordinates
                .iter()
                .map(|c| (*c).to_owned())
                .chain(coordinates.iter().map(|c| format!("p_{c}")))
                .collect();
            tokens.extend(implementation(Trait::Linearize.header(&private, dims, false), linearize));
            let mut items = quote!(const CANONICAL_STATES: [&'static str; #nx] = [#(#canonical_states),*];);
            items.extend(hamiltonian);
            tokens.extend(implementation(Trait::Hamiltonian.header(&private, dims, false), items));
            tokens.extend(implementation(Trait::VariationalDerivatives.header(&private, dims, false), variational));
        }
        Some(c) => {
            let holonomic = c.holonomic;
            let texts: Vec<String> = (0..k)
                .map(|r| {
                    let s = if r < holonomic { &c.position[r] } else { &c.velocity[r] };
                    format!("{} = 0", pool.to_text(s, variables))
                })
                .collect();
            let constrained = functions(&mut Generated::of(Trait::Constrained));
            let mut items = quote! {
                const CONSTRAINTS: [&'static str; #k] = [#(#texts),*];
                const HOLONOMIC: usize = #holonomic;
            };
            items.extend(constrained);
            tokens.extend(implementation(Trait::Constrained.header(&private, dims, false), items));
        }
    }

    if system.contacts.is_some() {
        let contact = functions(&mut Generated::of(Trait::Contact));
        tokens.extend(implementation(Trait::Contact.header(&private, dims, false), contact));
    }

    let first_order = !system.is_classic();
    if first_order {
        tokens.extend(first_order_system(&e, model, system));
    }
    Emitted { tokens, counts, first_order, explicit_momentum_rate }
}

/// The body of `constrained_dynamics`: the inputs checked, the saddle-point system's blocks from the program, its
/// solve for q̈ and λ, and the outputs checked.
fn constrained_body(private: &TokenStream, dims: Dims, body: Body, coordinates: &TokenStream) -> Group {
    let Dims { n, k, .. } = dims;
    let (m_vals, rest) = body.values.split_at(n * n);
    let (f_vals, rest) = rest.split_at(n);
    let (j_vals, c_vals) = rest.split_at(k * n);
    let (m_id, j_id, f_id, c_id, solved, lambda) = (
        Local::Mass.ident(),
        Local::Jacobian.ident(),
        Local::Force.ident(),
        Local::Rhs.ident(),
        Local::Solved.ident(),
        Local::Lambda.ident(),
    );
    let (m_value, j_value, f_value, c_value) = (
        matrix(private, n, n, m_vals),
        matrix(private, k, n, j_vals),
        vector(private, f_vals),
        vector(private, c_vals),
    );
    let (q, qd, u) = (Arg::Q.ident(), Arg::Qd.ident(), Arg::U.ident());
    body.block(
        quote! {
            #private::check_finite("q", #q)?;
            #private::check_finite("qd", #qd)?;
            #private::check_finite("u", #u)?;
        },
        quote! {
            let #m_id = #m_value;
            let #j_id = #j_value;
            let #f_id = #f_value;
            let #c_id = #c_value;
            let (#solved, #lambda) = #private::saddle_point_solve(&#m_id, &#j_id, &#f_id, &#c_id, &#coordinates)?;
            #private::check_output(&#solved)?;
            #private::check_output(&#lambda)?;
            #private::Ok(#private::ConstrainedAcceleration { qdd: #solved, lambda: #lambda })
        },
    )
}

/// `FirstOrderSystem<2N, NU>` of a system that is not classic: ẋ = (q̇, q̈) with q̈ from the forward dynamics under
/// τ = Q(q, q̇, t, u), or from the constrained dynamics.
fn first_order_system(e: &Emitter<'_>, model: &Model<'_>, system: &System) -> TokenStream {
    let private = e.private();
    let name = &model.decl.name;
    let (n, nu) = (system.derived.n, system.forces.inputs);
    let nx = 2 * n;
    let state_names = e.variables.states();
    let input_names = e.variables.inputs();
    let (t, x, u, q, qd, qdd, tau) = (
        Arg::Time.ident(),
        Arg::X.ident(),
        Arg::U.ident(),
        Arg::Q.ident(),
        Arg::Qd.ident(),
        Arg::Qdd.ident(),
        Arg::Tau.ident(),
    );
    let acceleration = match &system.constraints {
        Some(c) => {
            let k = c.velocity.len();
            quote!(<Self as #private::Constrained<#n, #nx, #nu, #k>>::constrained_dynamics(self, #t, &#q, &#qd, #u)?.qdd)
        }
        None => {
            let forward = if system.derived.time_varying {
                quote!(<Self as #private::TimeVaryingLagrangian<#n>>::forward_dynamics(self, #t, &#q, &#qd, &#tau)?)
            } else {
                quote!(<Self as #private::Lagrangian<#n>>::forward_dynamics(self, &#q, &#qd, &#tau)?)
            };
            quote! {{
                let #tau = <Self as #private::Actuated<#n, #nx, #nu>>::generalized_force(self, #t, &#q, &#qd, #u);
                #forward
            }}
        }
    };
    let indices: Vec<usize> = (0..n).collect();
    let body = quote! {
        #private::check_finite("x", #x)?;
        #private::check_finite("u", #u)?;
        let (#q, #qd) = Self::split_state(#x);
        let #qdd = #acceleration;
        #private::Ok(#private::SVector::<T, #nx>::from_array_storage(#private::ArrayStorage([[#(#qd[#indices],)* #(#qdd[#indices],)*]])))
    };
    crate::emit::first_order_system(&private, name, (nx, nu), (&state_names, &input_names), Some(body))
}

/// A function of the linearisation or the Hamiltonian picture written as calls to the `Lagrangian` and `Actuated`
/// functions it equals, so that its body is a few lines instead of its own straight-line program: each of these
/// repeats a program the core already emits, and a crate that never calls it would still type-check and
/// borrow-check that program (generic functions are only code-generated where used, but always checked).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Composed {
    /// r = M q̈ + b − Q, from `mass_matrix_and_bias` and `generalized_force`.
    Residual,
    /// p = M q̇ + a, from `momentum_map`.
    Momenta,
    /// L = T − V, from `kinetic_energy` and `potential_energy`.
    Lagrangian,
}

impl Composed {
    /// The composition of a function, if it is written as one.
    fn of(f: Generated) -> Option<Composed> {
        match f {
            Generated::Residual => Some(Composed::Residual),
            Generated::Momenta => Some(Composed::Momenta),
            Generated::Lagrangian => Some(Composed::Lagrangian),
            _ => None,
        }
    }

    /// The body: the calls, and the few vector operations that join their results.
    fn body(self, private: &TokenStream, dims: Dims, time_varying: bool) -> Group {
        let Dims { n, nu, .. } = dims;
        let nx = 2 * n;
        let (t, q, qd, qdd, u) = (Arg::Time.ident(), Arg::Q.ident(), Arg::Qd.ident(), Arg::Qdd.ident(), Arg::U.ident());
        let (mass, bias, offset) = (Local::Mass.ident(), Local::Bias.ident(), Local::Offset.ident());
        let core = |function: &str, args: TokenStream| lagrangian_call(private, n, time_varying, function, args);
        let body = match self {
            Composed::Residual => {
                let mass_and_bias = core("mass_matrix_and_bias", quote!(#q, #qd));
                quote! {
                    let (#mass, #bias) = #mass_and_bias;
                    #mass * #qdd + #bias
                        - <Self as #private::Actuated<#n, #nx, #nu>>::generalized_force(self, #t, #q, #qd, #u)
                }
            }
            Composed::Momenta => quote! {
                let (#mass, #offset) = <Self as #private::Hamiltonian<#n, #nx, #nu>>::momentum_map(self, #t, #q);
                #mass * #qd + #offset
            },
            Composed::Lagrangian => {
                let (kinetic, potential) =
                    (core("kinetic_energy", quote!(#q, #qd)), core("potential_energy", quote!(#q)));
                let silence = (!time_varying).then(|| quote!(let _ = #t;));
                quote! {
                    #silence
                    #kinetic - #potential
                }
            }
        };
        Group::new(proc_macro2::Delimiter::Brace, body)
    }

    /// The operation count of the body: the functions it calls and the operations joining them.
    fn count(self, n: usize, called: impl Fn(&str) -> OpCount) -> OpCount {
        // M v for an N-vector v: N² products and N (N − 1) sums.
        let product = OpCount { mul: n * n, add: n * (n - 1), ..OpCount::default() };
        match self {
            Composed::Residual => {
                called("mass_matrix_and_bias")
                    + called("generalized_force")
                    + product
                    + OpCount { add: 2 * n, ..OpCount::default() }
            }
            Composed::Momenta => called("momentum_map") + product + OpCount { add: n, ..OpCount::default() },
            Composed::Lagrangian => {
                called("kinetic_energy") + called("potential_energy") + OpCount { add: 1, ..OpCount::default() }
            }
        }
    }
}

/// `<Self as Lagrangian<N>>::function(self, args)`, or the `TimeVaryingLagrangian` call with the time first.
fn lagrangian_call(
    private: &TokenStream,
    n: usize,
    time_varying: bool,
    function: &str,
    args: TokenStream,
) -> TokenStream {
    let function = proc_macro2::Ident::new(function, proc_macro2::Span::call_site());
    if time_varying {
        let t = Arg::Time.ident();
        quote!(<Self as #private::TimeVaryingLagrangian<#n>>::#function(self, #t, #args))
    } else {
        quote!(<Self as #private::Lagrangian<#n>>::#function(self, #args))
    }
}

/// The body of the momentum map or of the residual's Jacobians: the planned outputs from the program and M from
/// a call to `mass_matrix`, which the core emits anyway.
fn with_mass_matrix(f: Generated, private: &TokenStream, dims: Dims, time_varying: bool, body: Body) -> Group {
    let n = dims.n;
    let mass = lagrangian_call(private, n, time_varying, "mass_matrix", Arg::Q.ident().into_token_stream());
    let tail = if f == Generated::MomentumMap {
        let offset = vector(private, &body.values);
        quote!((#mass, #offset))
    } else {
        let (position, rest) = body.values.split_at(n * n);
        let (velocity, input) = rest.split_at(n * n);
        let (position, velocity, input) =
            (matrix(private, n, n, position), matrix(private, n, n, velocity), matrix(private, n, dims.nu, input));
        quote!(#private::ResidualJacobians { mass: #mass, position: #position, velocity: #velocity, input: #input })
    };
    body.block(TokenStream::new(), tail)
}

/// The operation counts of the functions emitted here, in the order of their traits: the planned ones from the
/// program (with the `mass_matrix` call of [`with_mass_matrix`]), the composed ones from what they call.
fn composed_counts(plan: &Plan, shared: &Shared<'_>, system: &System) -> Vec<(&'static str, OpCount)> {
    use Generated as G;
    let n = system.derived.n;
    let planned = |f: Generated| -> Option<OpCount> {
        let k = plan.functions.iter().position(|p| p.function == f)?;
        Some(shared.program.count(&shared.outputs[k]))
    };
    let core = |name: &str| -> OpCount {
        shared.lagrangian_counts.iter().find(|(f, _)| *f == name).map(|(_, c)| *c).unwrap_or_default()
    };
    let mass = core("mass_matrix");
    let called = |name: &str| -> OpCount {
        match name {
            "generalized_force" => planned(G::GeneralizedForce).unwrap_or_default(),
            "momentum_map" => planned(G::MomentumMap).unwrap_or_default() + mass,
            other => core(other),
        }
    };
    let order = [
        G::GeneralizedForce,
        G::InputMatrix,
        G::UnactuatedForce,
        G::ExplicitMomentumRate,
        G::ContactGap,
        G::ContactJacobian,
        G::Residual,
        G::ResidualJacobians,
        G::Momenta,
        G::MomentumMap,
        G::Lagrangian,
        G::CanonicalForce,
        G::MomentumJacobian,
        G::CanonicalForceJacobians,
    ];
    let unconstrained = system.constraints.is_none();
    order
        .into_iter()
        .chain(Generated::of(Trait::Constrained))
        .filter_map(|f| {
            let count = match (Composed::of(f), planned(f)) {
                (Some(c), _) if unconstrained => c.count(n, called),
                (None, Some(count)) if matches!(f, G::MomentumMap | G::ResidualJacobians) => count + mass,
                (None, Some(count)) => count,
                _ => return None,
            };
            Some((f.name(), count))
        })
        .collect()
}
