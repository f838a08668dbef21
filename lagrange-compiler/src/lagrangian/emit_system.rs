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

use proc_macro2::{Group, Ident, Span, TokenStream};
use quote::{ToTokens, quote};

use super::check::Model;
use super::equations::SystemSymbols;
use super::system::System;
use crate::emit::{Loads, SharedEmission};
use crate::program::{Builder, Node, NodeId, OpCount, Program};
use crate::symbolic::{Pool, Series, Symbols, Var};

/// An argument of a generated function.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Arg {
    /// The time `t`.
    Time,
    /// The coordinates `q`.
    Q,
    /// The velocities `qd`.
    Qd,
    /// The accelerations `qdd`.
    Qdd,
    /// The inputs `u`.
    U,
}

impl Arg {
    fn name(self) -> &'static str {
        match self {
            Arg::Time => "t",
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::U => "u",
        }
    }

    /// Whether a variable is read from this argument.
    fn reads(self, v: Var) -> bool {
        matches!(
            (self, v),
            (Arg::Time, Var::Time)
                | (Arg::Q, Var::Coord(_))
                | (Arg::Qd, Var::Vel(_))
                | (Arg::Qdd, Var::Acc(_))
                | (Arg::U, Var::Input(_))
        )
    }
}

/// The identifier of an argument or a local introduced here, with the prefix and hygiene of every generated local.
fn ident(name: &str) -> Ident {
    Ident::new(&format!("__{name}"), Span::mixed_site())
}

/// Names that the locals of a program must avoid besides the arguments: the locals this module introduces.
pub(super) const RESERVED: [&str; 6] = ["mass", "jacobian", "force", "rhs", "solved", "lambda"];

/// The functions emitted here, planned before any is built: each one's name, outputs and arguments. Their outputs
/// join the program of [`crate::emit`], so a subexpression shared with M, C or g (M itself, in the residual's
/// Jacobians and the momentum map) is built and named once.
pub(super) struct Plan {
    functions: Vec<Planned>,
}

struct Planned {
    name: &'static str,
    outputs: Vec<Series>,
    args: Vec<Arg>,
}

impl Plan {
    /// Builds the outputs of every planned function with `builder`, in the order of the plan.
    pub(super) fn build(&self, builder: &mut Builder<'_>) -> Vec<Vec<NodeId>> {
        self.functions.iter().map(|f| builder.outputs(&f.outputs.iter().collect::<Vec<_>>())).collect()
    }

    fn add(&mut self, name: &'static str, outputs: impl IntoIterator<Item = Series>, args: &[Arg]) {
        self.functions.push(Planned { name, outputs: outputs.into_iter().collect(), args: args.to_vec() });
    }
}

/// Plans the functions of [`emit_system`] for a derived system.
#[must_use]
pub(super) fn plan(pool: &Pool, system: &System) -> Plan {
    use Arg::{Q, Qd, Qdd, Time, U};
    let (derived, forces) = (&system.derived, &system.forces);
    let n = derived.n;
    let mass = || derived.mass.iter().flatten().cloned();
    let mut plan = Plan { functions: Vec::new() };
    plan.add("generalized_force", forces.total.iter().cloned(), &[Time, Q, Qd, U]);
    plan.add("input_matrix", forces.input_matrix.iter().flatten().cloned(), &[Time, Q, Qd]);
    plan.add("unactuated_force", forces.unactuated.iter().cloned(), &[Time, Q, Qd]);
    if derived.time_varying {
        plan.add("explicit_momentum_rate", derived.explicit_time.iter().cloned(), &[Time, Q, Qd]);
    }
    match &system.constraints {
        None => {
            let analysis = system.analysis.as_ref().expect("a system without constraints has its analysis");
            let five = [Time, Q, Qd, Qdd, U];
            plan.add("residual", analysis.residual.iter().cloned(), &five);
            let jacobians = mass()
                .chain(analysis.position.iter().flatten().cloned())
                .chain(analysis.velocity.iter().flatten().cloned())
                .chain(analysis.input.iter().flatten().cloned());
            plan.add("residual_jacobians", jacobians, &five);
            plan.add("momenta", analysis.momenta.iter().cloned(), &[Time, Q, Qd]);
            plan.add("momentum_map", mass().chain(analysis.momentum_offset.iter().cloned()), &[Time, Q]);
            plan.add("lagrangian", [analysis.lagrangian.clone()], &[Time, Q, Qd]);
            plan.add("canonical_force", analysis.canonical_force.iter().cloned(), &[Time, Q, Qd, U]);
        }
        Some(c) => {
            plan.add("inertia", mass(), &[Time, Q]);
            plan.add("constraint_residual", c.position.iter().cloned(), &[Time, Q]);
            plan.add("constraint_velocity", c.velocity.iter().cloned(), &[Time, Q, Qd]);
            plan.add("constraint_jacobian", c.jacobian.iter().flatten().cloned(), &[Time, Q]);
            plan.add("constraint_bias", c.bias.iter().cloned(), &[Time, Q, Qd]);
            plan.add("stabilization_rate", [c.rate.clone().unwrap_or_else(Series::zero)], &[]);
            // The saddle-point system's blocks in one function: M, f = Q − b, J and the right side −γ − s.
            let f = (0..n).map(|i| pool.sub(&forces.total[i], &derived.bias[i]));
            let rhs = (0..c.velocity.len()).map(|r| pool.neg(&pool.add(&c.bias[r], &c.stabilization[r])));
            let blocks: Vec<Series> = mass().chain(f).chain(c.jacobian.iter().flatten().cloned()).chain(rhs).collect();
            plan.add("constrained_dynamics", blocks, &[Time, Q, Qd, U]);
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
}

/// What every function of one system shares.
struct Emitter<'a> {
    krate: &'a TokenStream,
    coordinates: Vec<String>,
    parameters: Vec<&'a Ident>,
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
    /// The body of the planned function `name`, with the arguments it does not read silenced.
    fn body(&self, name: &str) -> Body {
        let k = self.plan.functions.iter().position(|f| f.name == name).expect("every emitted function is planned");
        let (ids, args) = (&self.shared.outputs[k], &self.plan.functions[k].args);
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
        let silence = args.iter().filter(|a| !read.iter().any(|v| a.reads(*v))).map(|a| {
            let a = ident(a.name());
            quote!(let _ = #a;)
        });
        let mut silenced = quote!(#(#silence)*);
        silenced.extend(statements);
        Body { statements: silenced, values }
    }

    fn private(&self) -> TokenStream {
        let krate = self.krate;
        quote!(#krate::__private)
    }

    /// A `rows` × `cols` matrix of the locals `values`, given by rows.
    fn matrix(&self, rows: usize, cols: usize, values: &[Ident]) -> TokenStream {
        let private = self.private();
        // nalgebra stores matrices by column.
        let columns = (0..cols).map(|j| {
            let column = (0..rows).map(|i| &values[i * cols + j]);
            quote!([#(#column),*])
        });
        quote!(#private::SMatrix::<T, #rows, #cols>::from_array_storage(#private::ArrayStorage([#(#columns),*])))
    }

    fn vector(&self, values: &[Ident]) -> TokenStream {
        let private = self.private();
        let n = values.len();
        quote!(#private::SVector::<T, #n>::from_array_storage(#private::ArrayStorage([[#(#values),*]])))
    }
}

/// The signature fragment of an argument, such as `__q: &SVector<T, N>`.
fn parameter(private: &TokenStream, arg: Arg, n: usize, nu: usize) -> TokenStream {
    let a = ident(arg.name());
    match arg {
        Arg::Time => quote!(#a: T),
        Arg::U => quote!(#a: &#private::SVector<T, #nu>),
        Arg::Q | Arg::Qd | Arg::Qdd => quote!(#a: &#private::SVector<T, #n>),
    }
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
    krate: &TokenStream,
    plan: &Plan,
    shared: Shared<'_>,
) -> Emitted {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let counts: Vec<(&'static str, OpCount)> =
        plan.functions.iter().zip(shared.outputs).map(|(f, ids)| (f.name, shared.program.count(ids))).collect();
    let e = Emitter {
        krate,
        coordinates: coordinates.clone(),
        parameters: model.parameters.iter().map(|p| &p.decl.name).collect(),
        plan,
        shared,
    };
    let private = e.private();
    let name = &model.decl.name;
    let derived = &system.derived;
    let forces = &system.forces;
    let (n, nu) = (derived.n, forces.inputs);
    let nx = 2 * n;
    let vector = quote!(#private::SVector<T, #n>);
    let function = |fname: &'static str| e.body(fname);
    let signature = |args: &[Arg]| {
        let params = args.iter().map(|a| parameter(&private, *a, n, nu));
        quote!(#(#params),*)
    };
    use Arg::{Q, Qd, Qdd, Time, U};

    // Actuated: Q, B and Q₀.
    let q_body = function("generalized_force");
    let b_body = function("input_matrix");
    let q0_body = function("unactuated_force");
    let (q_sig, b_sig, q0_sig) = (signature(&[Time, Q, Qd, U]), signature(&[Time, Q, Qd]), signature(&[Time, Q, Qd]));
    let q_block = {
        let value = e.vector(&q_body.values);
        q_body.block(TokenStream::new(), value)
    };
    let b_block = {
        let value = e.matrix(n, nu, &b_body.values);
        b_body.block(TokenStream::new(), value)
    };
    let q0_block = {
        let value = e.vector(&q0_body.values);
        q0_body.block(TokenStream::new(), value)
    };
    let mut tokens = quote! {
        impl<T: #private::Real> #private::Actuated<#n, #nx, #nu> for #name<T> {
            #[inline]
            fn generalized_force(&self, #q_sig) -> #vector #q_block
            #[inline]
            fn input_matrix(&self, #b_sig) -> #private::SMatrix<T, #n, #nu> #b_block
            #[inline]
            fn unactuated_force(&self, #q0_sig) -> #vector #q0_block
        }
    };

    let explicit_momentum_rate = derived.time_varying.then(|| {
        let body = function("explicit_momentum_rate");
        let value = e.vector(&body.values);
        let mut statements = body.statements;
        statements.extend(value);
        statements
    });

    let coordinate_list = quote!([#(#coordinates),*]);
    match &system.constraints {
        None => {
            let five = [Time, Q, Qd, Qdd, U];
            let residual = function("residual");
            let jac = function("residual_jacobians");
            let sig5 = signature(&five);
            let r_block = {
                let value = e.vector(&residual.values);
                residual.block(TokenStream::new(), value)
            };
            let (mass, rest) = jac.values.split_at(n * n);
            let (position, rest) = rest.split_at(n * n);
            let (velocity, input) = rest.split_at(n * n);
            let (mass, position, velocity, input) =
                (e.matrix(n, n, mass), e.matrix(n, n, position), e.matrix(n, n, velocity), e.matrix(n, nu, input));
            let j_block = jac.block(
                TokenStream::new(),
                quote!(#private::ResidualJacobians { mass: #mass, position: #position, velocity: #velocity, input: #input }),
            );

            let momenta = function("momenta");
            let map = function("momentum_map");
            let lagrangian = function("lagrangian");
            let canonical = function("canonical_force");
            let p_block = {
                let value = e.vector(&momenta.values);
                momenta.block(TokenStream::new(), value)
            };
            let map_block = {
                let (map_m, map_a) = map.values.split_at(n * n);
                let (m, a) = (e.matrix(n, n, map_m), e.vector(map_a));
                map.block(TokenStream::new(), quote!((#m, #a)))
            };
            let l_block = {
                let value = lagrangian.values[0].to_token_stream();
                lagrangian.block(TokenStream::new(), value)
            };
            let c_block = {
                let value = e.vector(&canonical.values);
                canonical.block(TokenStream::new(), value)
            };
            let canonical_states: Vec<String> =
                coordinates.iter().cloned().chain(coordinates.iter().map(|c| format!("p_{c}"))).collect();
            let (sig_tqqd, sig_tq, sig_tqqdu) =
                (signature(&[Time, Q, Qd]), signature(&[Time, Q]), signature(&[Time, Q, Qd, U]));
            tokens.extend(quote! {
                impl<T: #private::Real> #private::Linearize<#n, #nx, #nu> for #name<T> {
                    #[inline]
                    fn residual(&self, #sig5) -> #vector #r_block
                    #[inline]
                    fn residual_jacobians(&self, #sig5) -> #private::ResidualJacobians<T, #n, #nu> #j_block
                }

                impl<T: #private::Real> #private::Hamiltonian<#n, #nx, #nu> for #name<T> {
                    const CANONICAL_STATES: [&'static str; #nx] = [#(#canonical_states),*];
                    #[inline]
                    fn momenta(&self, #sig_tqqd) -> #vector #p_block
                    #[inline]
                    fn momentum_map(&self, #sig_tq) -> (#private::SMatrix<T, #n, #n>, #vector) #map_block
                    #[inline]
                    fn lagrangian(&self, #sig_tqqd) -> T #l_block
                    #[inline]
                    fn canonical_force(&self, #sig_tqqdu) -> #vector #c_block
                }
            });
        }
        Some(c) => {
            let k = c.velocity.len();
            let holonomic = c.holonomic;
            let symbols = Symbols::new(coordinates.clone(), e.parameters.iter().map(ToString::to_string).collect());
            let names = SystemSymbols::new(&symbols, &system.inputs);
            let texts: Vec<String> = (0..k)
                .map(|r| {
                    let s = if r < holonomic { &c.position[r] } else { &c.velocity[r] };
                    format!("{} = 0", pool.to_text(s, &names))
                })
                .collect();
            let inertia = function("inertia");
            let residual = function("constraint_residual");
            let velocity = function("constraint_velocity");
            let jacobian = function("constraint_jacobian");
            let bias = function("constraint_bias");
            let rate = function("stabilization_rate");
            let dynamics = function("constrained_dynamics");
            let (m_vals, rest) = dynamics.values.split_at(n * n);
            let (f_vals, rest) = rest.split_at(n);
            let (j_vals, c_vals) = rest.split_at(k * n);
            let (m_id, j_id, f_id, c_id, solved, lambda) =
                (ident("mass"), ident("jacobian"), ident("force"), ident("rhs"), ident("solved"), ident("lambda"));
            let (m_value, j_value, f_value, c_value) =
                (e.matrix(n, n, m_vals), e.matrix(k, n, j_vals), e.vector(f_vals), e.vector(c_vals));
            let (q, qd, u) = (ident("q"), ident("qd"), ident("u"));
            let d_block = dynamics.block(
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
                    let (#solved, #lambda) = #private::saddle_point_solve(&#m_id, &#j_id, &#f_id, &#c_id, &#coordinate_list)?;
                    #private::check_output(&#solved)?;
                    #private::check_output(&#lambda)?;
                    #private::Ok(#private::ConstrainedAcceleration { qdd: #solved, lambda: #lambda })
                },
            );
            let i_block = {
                let value = e.matrix(n, n, &inertia.values);
                inertia.block(TokenStream::new(), value)
            };
            let r_block = {
                let value = e.vector(&residual.values);
                residual.block(TokenStream::new(), value)
            };
            let v_block = {
                let value = e.vector(&velocity.values);
                velocity.block(TokenStream::new(), value)
            };
            let jac_block = {
                let value = e.matrix(k, n, &jacobian.values);
                jacobian.block(TokenStream::new(), value)
            };
            let g_block = {
                let value = e.vector(&bias.values);
                bias.block(TokenStream::new(), value)
            };
            let w_block = {
                let value = rate.values[0].to_token_stream();
                rate.block(TokenStream::new(), value)
            };
            let (sig_tq, sig_tqqd, sig_tqqdu) =
                (signature(&[Time, Q]), signature(&[Time, Q, Qd]), signature(&[Time, Q, Qd, U]));
            let kvector = quote!(#private::SVector<T, #k>);
            tokens.extend(quote! {
                impl<T: #private::Real> #private::Constrained<#n, #nx, #nu, #k> for #name<T> {
                    const CONSTRAINTS: [&'static str; #k] = [#(#texts),*];
                    const HOLONOMIC: usize = #holonomic;
                    #[inline]
                    fn inertia(&self, #sig_tq) -> #private::SMatrix<T, #n, #n> #i_block
                    #[inline]
                    fn constraint_residual(&self, #sig_tq) -> #kvector #r_block
                    #[inline]
                    fn constraint_velocity(&self, #sig_tqqd) -> #kvector #v_block
                    #[inline]
                    fn constraint_jacobian(&self, #sig_tq) -> #private::SMatrix<T, #k, #n> #jac_block
                    #[inline]
                    fn constraint_bias(&self, #sig_tqqd) -> #kvector #g_block
                    #[inline]
                    fn stabilization_rate(&self) -> T #w_block
                    #[inline]
                    fn constrained_dynamics(&self, #sig_tqqdu) -> #private::Result<#private::ConstrainedAcceleration<T, #n, #k>, #private::DynamicsError> #d_block
                }
            });
        }
    }

    let first_order = !system.is_classic();
    if first_order {
        tokens.extend(first_order_system(&e, model, system));
    }
    Emitted { tokens, counts, first_order, explicit_momentum_rate }
}

/// `FirstOrderSystem<2N, NU>` of a system that is not classic: ẋ = (q̇, q̈) with q̈ from the forward dynamics under
/// τ = Q(q, q̇, t, u), or from the constrained dynamics.
fn first_order_system(e: &Emitter<'_>, model: &Model<'_>, system: &System) -> TokenStream {
    let private = e.private();
    let name = &model.decl.name;
    let (n, nu) = (system.derived.n, system.forces.inputs);
    let nx = 2 * n;
    let state_names: Vec<String> =
        e.coordinates.iter().cloned().chain(e.coordinates.iter().map(|c| format!("dot({c})"))).collect();
    let input_names = &system.inputs;
    let (t, x, u, q, qd, qdd, tau) =
        (ident("t"), ident("x"), ident("u"), ident("q"), ident("qd"), ident("qdd"), ident("tau"));
    let state = quote!(#private::SVector<T, #nx>);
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
    quote! {
        impl<T: #private::Real> #private::FirstOrderSystem<#nx, #nu> for #name<T> {
            type Scalar = T;
            const STATES: [&'static str; #nx] = [#(#state_names),*];
            const INPUTS: [&'static str; #nu] = [#(#input_names),*];

            #[inline]
            fn rhs(&self, #t: T, #x: &#state, #u: &#private::SVector<T, #nu>) -> #private::Result<#state, #private::DynamicsError> {
                #private::check_finite("x", #x)?;
                #private::check_finite("u", #u)?;
                let (#q, #qd) = Self::split_state(#x);
                let #qdd = #acceleration;
                #private::Ok(#private::SVector::<T, #nx>::from_array_storage(#private::ArrayStorage([[#(#qd[#indices],)* #(#qdd[#indices],)*]])))
            }
        }
    }
}
