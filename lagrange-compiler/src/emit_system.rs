//! Emission of the traits beyond `Lagrangian`: the generalized forces ([`Actuated`]), the phase-space dynamics of a
//! system with inputs, forces, time or constraints, the linearisation ([`Linearize`]), the Hamiltonian picture
//! ([`Hamiltonian`]) and the constrained dynamics ([`Constrained`]).
//!
//! Every function is one straight-line program from [`Builder`] written by [`emit_program`], with the invariants
//! of [`crate::emit`]: absolute paths into the runtime, hygienic locals with a `__` prefix distinct from every
//! argument, no heap allocation. Arguments a function does not read are silenced with `let _ = arg;`, so the
//! code compiles without warnings whatever the declaration uses. The names `t`, `q`, `qd`, `qdd`, `u` of the
//! arguments are those of the runtime's traits.
//!
//! [`Actuated`]: https://docs.rs/lagrange-runtime
//! [`Linearize`]: https://docs.rs/lagrange-runtime
//! [`Hamiltonian`]: https://docs.rs/lagrange-runtime
//! [`Constrained`]: https://docs.rs/lagrange-runtime

use proc_macro2::{Ident, Span, TokenStream};
use quote::quote;

use crate::check::Model;
use crate::emit::{Loads, emit_program};
use crate::equations::SystemSymbols;
use crate::expand::System;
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
const RESERVED: [&str; 6] = ["mass", "jacobian", "force", "rhs", "solved", "lambda"];

/// What every function of one system shares.
struct Emitter<'a> {
    pool: &'a Pool,
    krate: &'a TokenStream,
    coordinates: Vec<String>,
    parameters: Vec<&'a Ident>,
    inputs: Vec<String>,
}

/// The body of one function: its statements, the locals of its outputs and its size.
struct Body {
    statements: TokenStream,
    values: Vec<Ident>,
    count: OpCount,
}

impl Emitter<'_> {
    fn load(&self, v: Var) -> (String, TokenStream) {
        let indexed = |argument: &str, k: u16| {
            let (a, k) = (ident(argument), usize::from(k));
            quote!(#a[#k])
        };
        let coordinate = |k: u16| self.coordinates.get(usize::from(k)).cloned().unwrap_or_else(|| k.to_string());
        match v {
            Var::Coord(k) => (coordinate(k), indexed("q", k)),
            Var::Vel(k) => (format!("dot_{}", coordinate(k)), indexed("qd", k)),
            Var::Acc(k) => (format!("ddot_{}", coordinate(k)), indexed("qdd", k)),
            Var::Input(k) => {
                let name = self.inputs.get(usize::from(k)).cloned().unwrap_or_else(|| format!("u{k}"));
                (name, indexed("u", k))
            }
            Var::Param(k) => {
                let p = self.parameters[usize::from(k)];
                (p.to_string(), quote!(self.#p))
            }
            Var::Time => {
                let t = ident("t");
                ("time".to_owned(), quote!(#t))
            }
            // Generalized forces are never variables of these functions; the load keeps the match total.
            Var::Force(k) => (format!("tau_{}", coordinate(k)), indexed("tau", k)),
        }
    }

    /// The program of `outputs` over the arguments `args`, with the unused arguments silenced.
    fn body(&self, outputs: &[&Series], args: &[Arg]) -> Body {
        let mut builder = Builder::new(self.pool);
        let ids = builder.outputs(outputs);
        let program = builder.program;
        self.body_of(&program, &ids, args)
    }

    fn body_of(&self, program: &Program, ids: &[NodeId], args: &[Arg]) -> Body {
        let count = program.count(ids);
        let mut arguments: Vec<&str> = args.iter().map(|a| a.name()).collect();
        arguments.extend(RESERVED);
        let load = |v: Var| self.load(v);
        let loads = Loads { krate: self.krate, arguments: &arguments, load: &load };
        let (statements, values) = emit_program(program, ids, &loads);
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
        Body { statements: quote!(#(#silence)* #statements), values, count }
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
pub struct Emitted {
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
pub fn emit_system(pool: &Pool, model: &Model<'_>, system: &System, krate: &TokenStream) -> Emitted {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let e = Emitter {
        pool,
        krate,
        coordinates: coordinates.clone(),
        parameters: model.parameters.iter().map(|p| &p.decl.name).collect(),
        inputs: system.inputs.clone(),
    };
    let private = e.private();
    let name = &model.decl.name;
    let derived = &system.derived;
    let forces = &system.forces;
    let (n, nu) = (derived.n, forces.inputs);
    let nx = 2 * n;
    let vector = quote!(#private::SVector<T, #n>);
    let mut counts = Vec::new();
    let mut function = |fname: &'static str, outputs: Vec<&Series>, args: &[Arg]| -> Body {
        let body = e.body(&outputs, args);
        counts.push((fname, body.count));
        body
    };
    let signature = |args: &[Arg]| {
        let params = args.iter().map(|a| parameter(&private, *a, n, nu));
        quote!(#(#params),*)
    };
    use Arg::{Q, Qd, Qdd, Time, U};

    // Actuated: Q, B and Q₀.
    let q_body = function("generalized_force", forces.total.iter().collect(), &[Time, Q, Qd, U]);
    let b_body = function("input_matrix", forces.input_matrix.iter().flatten().collect(), &[Time, Q, Qd]);
    let q0_body = function("unactuated_force", forces.unactuated.iter().collect(), &[Time, Q, Qd]);
    let (q_sig, b_sig, q0_sig) = (signature(&[Time, Q, Qd, U]), signature(&[Time, Q, Qd]), signature(&[Time, Q, Qd]));
    let (q_stmts, q_value) = (&q_body.statements, e.vector(&q_body.values));
    let (b_stmts, b_value) = (&b_body.statements, e.matrix(n, nu, &b_body.values));
    let (q0_stmts, q0_value) = (&q0_body.statements, e.vector(&q0_body.values));
    let mut tokens = quote! {
        impl<T: #private::Real> #private::Actuated<#n, #nx, #nu> for #name<T> {
            #[inline]
            fn generalized_force(&self, #q_sig) -> #vector { #q_stmts #q_value }
            #[inline]
            fn input_matrix(&self, #b_sig) -> #private::SMatrix<T, #n, #nu> { #b_stmts #b_value }
            #[inline]
            fn unactuated_force(&self, #q0_sig) -> #vector { #q0_stmts #q0_value }
        }
    };

    let explicit_momentum_rate = derived.time_varying.then(|| {
        let body = function("explicit_momentum_rate", derived.explicit_time.iter().collect(), &[Time, Q, Qd]);
        let (statements, value) = (&body.statements, e.vector(&body.values));
        quote!(#statements #value)
    });

    let coordinate_list = quote!([#(#coordinates),*]);
    match &system.constraints {
        None => {
            let analysis = system.analysis.as_ref().expect("a system without constraints has its analysis");
            let five = [Time, Q, Qd, Qdd, U];
            let residual = function("residual", analysis.residual.iter().collect(), &five);
            let mut jacobians: Vec<&Series> = derived.mass.iter().flatten().collect();
            jacobians.extend(analysis.position.iter().flatten());
            jacobians.extend(analysis.velocity.iter().flatten());
            jacobians.extend(analysis.input.iter().flatten());
            let jac = function("residual_jacobians", jacobians, &five);
            let sig5 = signature(&five);
            let (r_stmts, r_value) = (&residual.statements, e.vector(&residual.values));
            let (j_stmts, values) = (&jac.statements, &jac.values);
            let (mass, rest) = values.split_at(n * n);
            let (position, rest) = rest.split_at(n * n);
            let (velocity, input) = rest.split_at(n * n);
            let (mass, position, velocity, input) =
                (e.matrix(n, n, mass), e.matrix(n, n, position), e.matrix(n, n, velocity), e.matrix(n, nu, input));

            let momenta = function("momenta", analysis.momenta.iter().collect(), &[Time, Q, Qd]);
            let mut map: Vec<&Series> = derived.mass.iter().flatten().collect();
            map.extend(analysis.momentum_offset.iter());
            let map = function("momentum_map", map, &[Time, Q]);
            let lagrangian = function("lagrangian", vec![&analysis.lagrangian], &[Time, Q, Qd]);
            let canonical = function("canonical_force", analysis.canonical_force.iter().collect(), &[Time, Q, Qd, U]);
            let (p_stmts, p_value) = (&momenta.statements, e.vector(&momenta.values));
            let (map_m, map_a) = map.values.split_at(n * n);
            let (map_stmts, map_value) = (&map.statements, {
                let (m, a) = (e.matrix(n, n, map_m), e.vector(map_a));
                quote!((#m, #a))
            });
            let (l_stmts, l_value) = (&lagrangian.statements, &lagrangian.values[0]);
            let (c_stmts, c_value) = (&canonical.statements, e.vector(&canonical.values));
            let canonical_states: Vec<String> =
                coordinates.iter().cloned().chain(coordinates.iter().map(|c| format!("p_{c}"))).collect();
            let (sig_tqqd, sig_tq, sig_tqqdu) =
                (signature(&[Time, Q, Qd]), signature(&[Time, Q]), signature(&[Time, Q, Qd, U]));
            tokens.extend(quote! {
                impl<T: #private::Real> #private::Linearize<#n, #nx, #nu> for #name<T> {
                    #[inline]
                    fn residual(&self, #sig5) -> #vector { #r_stmts #r_value }
                    #[inline]
                    fn residual_jacobians(&self, #sig5) -> #private::ResidualJacobians<T, #n, #nu> {
                        #j_stmts
                        #private::ResidualJacobians { mass: #mass, position: #position, velocity: #velocity, input: #input }
                    }
                }

                impl<T: #private::Real> #private::Hamiltonian<#n, #nx, #nu> for #name<T> {
                    const CANONICAL_STATES: [&'static str; #nx] = [#(#canonical_states),*];
                    #[inline]
                    fn momenta(&self, #sig_tqqd) -> #vector { #p_stmts #p_value }
                    #[inline]
                    fn momentum_map(&self, #sig_tq) -> (#private::SMatrix<T, #n, #n>, #vector) { #map_stmts #map_value }
                    #[inline]
                    fn lagrangian(&self, #sig_tqqd) -> T { #l_stmts #l_value }
                    #[inline]
                    fn canonical_force(&self, #sig_tqqdu) -> #vector { #c_stmts #c_value }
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
            let inertia = function("inertia", derived.mass.iter().flatten().collect(), &[Time, Q]);
            let residual = function("constraint_residual", c.position.iter().collect(), &[Time, Q]);
            let velocity = function("constraint_velocity", c.velocity.iter().collect(), &[Time, Q, Qd]);
            let jacobian = function("constraint_jacobian", c.jacobian.iter().flatten().collect(), &[Time, Q]);
            let bias = function("constraint_bias", c.bias.iter().collect(), &[Time, Q, Qd]);
            let zero = Series::zero();
            let rate = function("stabilization_rate", vec![c.rate.as_ref().unwrap_or(&zero)], &[]);
            // The saddle-point system's blocks in one program: M, f = Q − b, J and the right side −γ − s.
            let f: Vec<Series> = (0..n).map(|i| pool.sub(&forces.total[i], &derived.bias[i])).collect();
            let rhs: Vec<Series> = (0..k).map(|r| pool.neg(&pool.add(&c.bias[r], &c.stabilization[r]))).collect();
            let mut blocks: Vec<&Series> = derived.mass.iter().flatten().collect();
            blocks.extend(f.iter());
            blocks.extend(c.jacobian.iter().flatten());
            blocks.extend(rhs.iter());
            let dynamics = function("constrained_dynamics", blocks, &[Time, Q, Qd, U]);
            let (m_vals, rest) = dynamics.values.split_at(n * n);
            let (f_vals, rest) = rest.split_at(n);
            let (j_vals, c_vals) = rest.split_at(k * n);
            let (m_id, j_id, f_id, c_id, solved, lambda) =
                (ident("mass"), ident("jacobian"), ident("force"), ident("rhs"), ident("solved"), ident("lambda"));
            let (m_value, j_value, f_value, c_value) =
                (e.matrix(n, n, m_vals), e.matrix(k, n, j_vals), e.vector(f_vals), e.vector(c_vals));
            let d_stmts = &dynamics.statements;
            let (q, qd, u) = (ident("q"), ident("qd"), ident("u"));
            let (i_stmts, i_value) = (&inertia.statements, e.matrix(n, n, &inertia.values));
            let (r_stmts, r_value) = (&residual.statements, e.vector(&residual.values));
            let (v_stmts, v_value) = (&velocity.statements, e.vector(&velocity.values));
            let (jac_stmts, jac_value) = (&jacobian.statements, e.matrix(k, n, &jacobian.values));
            let (g_stmts, g_value) = (&bias.statements, e.vector(&bias.values));
            let (w_stmts, w_value) = (&rate.statements, &rate.values[0]);
            let (sig_tq, sig_tqqd, sig_tqqdu) =
                (signature(&[Time, Q]), signature(&[Time, Q, Qd]), signature(&[Time, Q, Qd, U]));
            let kvector = quote!(#private::SVector<T, #k>);
            tokens.extend(quote! {
                impl<T: #private::Real> #private::Constrained<#n, #nx, #nu, #k> for #name<T> {
                    const CONSTRAINTS: [&'static str; #k] = [#(#texts),*];
                    const HOLONOMIC: usize = #holonomic;
                    #[inline]
                    fn inertia(&self, #sig_tq) -> #private::SMatrix<T, #n, #n> { #i_stmts #i_value }
                    #[inline]
                    fn constraint_residual(&self, #sig_tq) -> #kvector { #r_stmts #r_value }
                    #[inline]
                    fn constraint_velocity(&self, #sig_tqqd) -> #kvector { #v_stmts #v_value }
                    #[inline]
                    fn constraint_jacobian(&self, #sig_tq) -> #private::SMatrix<T, #k, #n> { #jac_stmts #jac_value }
                    #[inline]
                    fn constraint_bias(&self, #sig_tqqd) -> #kvector { #g_stmts #g_value }
                    #[inline]
                    fn stabilization_rate(&self) -> T { #w_stmts #w_value }
                    #[inline]
                    fn constrained_dynamics(&self, #sig_tqqdu) -> #private::Result<#private::ConstrainedAcceleration<T, #n, #k>, #private::DynamicsError> {
                        #private::check_finite("q", #q)?;
                        #private::check_finite("qd", #qd)?;
                        #private::check_finite("u", #u)?;
                        #d_stmts
                        let #m_id = #m_value;
                        let #j_id = #j_value;
                        let #f_id = #f_value;
                        let #c_id = #c_value;
                        let (#solved, #lambda) = #private::saddle_point_solve(&#m_id, &#j_id, &#f_id, &#c_id, &#coordinate_list)?;
                        #private::check_output(&#solved)?;
                        #private::check_output(&#lambda)?;
                        #private::Ok(#private::ConstrainedAcceleration { qdd: #solved, lambda: #lambda })
                    }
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
