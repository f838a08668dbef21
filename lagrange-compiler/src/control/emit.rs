//! Emission of a control system: the struct with its parameters and the runtime's control traits.
//!
//! Invariants of the emitted code, as for `lagrangian!` ([`crate::emit`]): it reaches the runtime only through
//! absolute paths under the configured crate path (`::lagrange::__private` only); every
//! function's body is one straight-line program built by [`Builder`] and written by [`emit_program`], so every
//! common subexpression is computed once and every local is hygienic; it allocates nothing; it is generic over the
//! scalar `T: Real` and compiles without warnings under `#![deny(warnings, missing_docs)]`.

use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::check::Model;
use super::hamiltonian::Optimal;
use super::lie::{Affine, Bracket, Derived};
use crate::emit::shell::Shell;
use crate::emit::table::{Arg, Dims, Generated, Shape, Trait, signature};
use crate::emit::{Loads, arg, emit_program};
use crate::front::variables::Variables;
use crate::program::{Builder, Node, NodeId, OpCount, Program};
use crate::symbolic::{Names as _, Pool, Series, Var};

/// One emitted function: which, its body and size.
struct Function {
    function: Generated,
    body: TokenStream,
    count: OpCount,
}

/// What every function of one system shares: the names and the pool.
struct Emitter<'a> {
    pool: &'a Pool,
    krate: &'a TokenStream,
    /// The one table of the declaration's variables.
    variables: Variables,
    /// The parameters' identifiers, which keep the spans the user wrote for `self.<parameter>`.
    parameters: Vec<&'a Ident>,
}

impl Emitter<'_> {
    /// The function computing `outputs`, its result's shape given by rows (a vector when it has one column, the
    /// value itself for a scalar), from the function's arguments: the states `x`, the inputs `u`, the costates
    /// `costate`; the time `t` of the Hamiltonian's functions is not read, the system being time-invariant.
    fn function(&self, function: Generated, outputs: &[&Series], sizes: Dims) -> Function {
        let args = function.args();
        let (rows, cols) = function.shape().size(sizes);
        let krate = self.krate;
        let private = quote!(#krate::__private);
        let (x, u, costate) = (arg("x"), arg("u"), arg("costate"));
        let mut builder = Builder::new(self.pool);
        let ids = builder.outputs(outputs);
        let program = builder.program;
        let count = program.count(&ids);
        let load = |v: Var| -> (String, TokenStream) {
            match v {
                Var::Coord(i) => {
                    let i = i as usize;
                    (self.variables.local(v), quote!(#x[#i]))
                }
                Var::Input(k) => {
                    let k = k as usize;
                    (self.variables.local(v), quote!(#u[#k]))
                }
                Var::Param(j) => {
                    let p = self.parameters[j as usize];
                    (self.variables.local(v), quote!(self.#p))
                }
                // The costate λᵢ (see `hamiltonian::costate`).
                Var::Vel(i) => {
                    let name = format!("costate_{}", self.variables.local(Var::Coord(i)));
                    let i = i as usize;
                    (name, quote!(#costate[#i]))
                }
                // Lowering rejects `dot` and `t`, and control systems have no accelerations or generalized forces,
                // so these never occur.
                Var::Time | Var::Acc(_) | Var::Force(_) => ("zero".to_owned(), quote!(#private::constant::<T>(0.0))),
            }
        };
        let arguments: Vec<&str> = args.iter().map(|a| a.name()).collect();
        let (statements, values) = emit_program(&program, &ids, &Loads { krate, arguments: &arguments, load: &load });
        let (uses_x, uses_u, uses_costate) = used(&program, &ids);
        let silence = args.iter().filter_map(|a| {
            let unused = match a {
                Arg::X => !uses_x,
                Arg::U => !uses_u,
                Arg::Costate => !uses_costate,
                _ => true,
            };
            let name = a.ident();
            unused.then(|| quote!(let _ = #name;))
        });
        let value = if function.shape() == Shape::Scalar {
            let v = &values[0];
            quote!(#v)
        } else {
            let columns = (0..cols).map(|j| {
                let column = (0..rows).map(|i| &values[i * cols + j]);
                quote!([#(#column),*])
            });
            quote!(#private::SMatrix::<T, #rows, #cols>::from_array_storage(#private::ArrayStorage([#(#columns),*])))
        };
        Function { function, body: quote!(#(#silence)* #statements #value), count }
    }

    /// The function of the lower or upper bounds of the inputs: each bounded side from one program, ±∞ elsewhere.
    fn bounds(&self, function: Generated, ends: &[Option<&Series>], sizes: Dims) -> Function {
        let finite: Vec<&Series> = ends.iter().flatten().copied().collect();
        let krate = self.krate;
        let private = quote!(#krate::__private);
        let infinity =
            if function == Generated::InputLowerBounds { quote!(-f64::INFINITY) } else { quote!(f64::INFINITY) };
        let mut builder = Builder::new(self.pool);
        let ids = builder.outputs(&finite);
        let program = builder.program;
        let count = program.count(&ids);
        let load = |v: Var| -> (String, TokenStream) {
            match v {
                Var::Param(j) => {
                    let p = self.parameters[j as usize];
                    (self.variables.local(v), quote!(self.#p))
                }
                // Lowering reports a bound that depends on anything but the parameters.
                _ => ("zero".to_owned(), quote!(#private::constant::<T>(0.0))),
            }
        };
        let (statements, values) = emit_program(&program, &ids, &Loads { krate, arguments: &[], load: &load });
        let mut next = values.iter();
        let entries: Vec<TokenStream> = ends
            .iter()
            .map(|end| match end.and_then(|_| next.next()) {
                Some(v) => quote!(#v),
                None => quote!(#private::constant::<T>(#infinity)),
            })
            .collect();
        let nu = sizes.nu;
        let body = quote! {
            #statements
            #private::SMatrix::<T, #nu, 1>::from_array_storage(#private::ArrayStorage([[#(#entries),*]]))
        };
        Function { function, body, count }
    }

    fn text(&self, s: &Series) -> String {
        self.pool.to_text(s, &self.variables)
    }

    fn vector_text(&self, field: &[Series]) -> String {
        let parts: Vec<String> = field.iter().map(|s| self.text(s)).collect();
        format!("({})", parts.join(", "))
    }
}

/// References to the entries of a list of series.
fn refs_of(list: &[Series]) -> Vec<&Series> {
    list.iter().collect()
}

/// Whether the part of a program that `outputs` need reads any state, any input, and any costate.
fn used(program: &Program, outputs: &[NodeId]) -> (bool, bool, bool) {
    let live = program.reachable(outputs);
    let mut used = (false, false, false);
    for (i, alive) in live.iter().enumerate() {
        match (alive, program.node(NodeId::from_index(i))) {
            (true, Node::Var(Var::Coord(_))) => used.0 = true,
            (true, Node::Var(Var::Input(_))) => used.1 = true,
            (true, Node::Var(Var::Vel(_))) => used.2 = true,
            _ => {}
        }
    }
    used
}

/// Emits the struct, its inherent items and the runtime's control traits.
pub(super) fn emit(
    pool: &Pool,
    model: &Model<'_>,
    derived: &Derived,
    optimal: Option<&Optimal>,
    krate: &TokenStream,
) -> TokenStream {
    let names =
        |list: &[&crate::front::ast::NameDecl]| -> Vec<String> { list.iter().map(|n| n.name.to_string()).collect() };
    let (states, inputs) = (names(&model.states), names(&model.inputs));
    let parameters: Vec<String> = model.parameters.iter().map(|p| p.decl.name.to_string()).collect();
    let e = Emitter {
        pool,
        krate,
        variables: Variables::new(&states, &parameters, &inputs),
        parameters: model.parameters.iter().map(|p| &p.decl.name).collect(),
    };
    let private = quote!(#krate::__private);
    let (nx, nu) = (derived.nx, derived.nu);
    let name = &model.decl.name;
    let (t, x, u, value) = (arg("t"), arg("x"), arg("u"), arg("value"));

    let rows = |m: &[Vec<Series>]| -> Vec<Series> { m.iter().flatten().cloned().collect() };
    let refs = |v: &[Series]| -> Vec<Series> { v.to_vec() };
    let a = rows(&derived.state_jacobian);
    let b = rows(&derived.input_jacobian);
    let f = refs(&derived.dynamics);
    let brackets: &[Bracket] = derived.affine.as_ref().and_then(|a| a.brackets.as_deref()).unwrap_or(&[]);
    let sizes = Dims::first_order(nx, nu, brackets.len());
    let (system_header, affine_header, brackets_header) = (
        Trait::ControlSystem.header(&private, sizes, false),
        Trait::ControlAffine.header(&private, sizes, false),
        Trait::LieBrackets.header(&private, sizes, false),
    );
    let mut functions = vec![
        e.function(Generated::Dynamics, &f.iter().collect::<Vec<_>>(), sizes),
        e.function(Generated::StateJacobian, &a.iter().collect::<Vec<_>>(), sizes),
        e.function(Generated::InputJacobian, &b.iter().collect::<Vec<_>>(), sizes),
    ];
    if let Some(Affine { drift, fields, .. }) = &derived.affine {
        let g: Vec<&Series> = (0..nx).flat_map(|i| fields.iter().map(move |field| &field[i])).collect();
        functions.push(e.function(Generated::Drift, &drift.iter().collect::<Vec<_>>(), sizes));
        functions.push(e.function(Generated::InputFields, &g, sizes));
        if !brackets.is_empty() {
            let columns: Vec<&Series> = (0..nx).flat_map(|i| brackets.iter().map(move |br| &br.field[i])).collect();
            functions.push(e.function(Generated::Brackets, &columns, sizes));
        }
    }
    if let Some(o) = optimal {
        functions.extend([
            e.function(Generated::StateRate, &refs_of(&derived.dynamics), sizes),
            e.function(Generated::RunningCost, &[&o.running], sizes),
            e.function(Generated::HamiltonianStateGradient, &refs_of(&o.state_gradient), sizes),
            e.function(Generated::HamiltonianInputGradient, &refs_of(&o.input_gradient), sizes),
            e.function(
                Generated::HamiltonianInputHessian,
                &o.input_hessian.iter().flatten().collect::<Vec<_>>(),
                sizes,
            ),
            e.function(Generated::TerminalCost, &[&o.terminal], sizes),
            e.function(Generated::TerminalGradient, &refs_of(&o.terminal_gradient), sizes),
        ]);
        let lower: Vec<Option<&Series>> = o.bounds.iter().map(|(lo, _)| lo.as_ref()).collect();
        let upper: Vec<Option<&Series>> = o.bounds.iter().map(|(_, hi)| hi.as_ref()).collect();
        functions.push(e.bounds(Generated::InputLowerBounds, &lower, sizes));
        functions.push(e.bounds(Generated::InputUpperBounds, &upper, sizes));
    }
    // Each function of a trait that was emitted, its signature from the table.
    let implement = |owner: Trait| -> TokenStream {
        let items = Generated::of(owner).filter_map(|f| {
            let emitted = functions.iter().find(|g| g.function == f)?;
            let (signature, body) = (signature(f, &private, sizes, false, true), &emitted.body);
            Some(quote!(#[inline] #signature { #body }))
        });
        quote!(#(#items)*)
    };
    let counts: Vec<(&'static str, OpCount)> = functions.iter().map(|f| (f.function.name(), f.count)).collect();
    let (state_names, input_names) = (states, inputs);
    let struct_def = emit_struct(model, &e, derived, optimal, &counts);

    let operation_counts = crate::emit::operation_counts(&private, &counts);

    let affine_impl = derived.affine.as_ref().map(|affine| {
        let driftless = affine.drift.iter().all(Series::is_zero);
        let functions = implement(Trait::ControlAffine);
        quote! {
            impl<T: #private::Real> #affine_header for #name<T> {
                const DRIFTLESS: bool = #driftless;
                #functions
            }
        }
    });
    let bracket_items = (!brackets.is_empty()).then(|| {
        let nb = brackets.len();
        let names: Vec<&str> = brackets.iter().map(|b| b.name.as_str()).collect();
        let lengths: Vec<usize> = brackets.iter().map(|b| b.length).collect();
        let functions = implement(Trait::LieBrackets);
        let inherent = quote! {
            /// The names of the Lie brackets, in the order of the columns of `brackets` (`f` is the drift).
            pub const BRACKETS: [&'static str; #nb] = [#(#names),*];
        };
        let implementation = quote! {
            impl<T: #private::Real> #brackets_header for #name<T> {
                const BRACKETS: [&'static str; #nb] = [#(#names),*];
                const LENGTHS: [usize; #nb] = [#(#lengths),*];
                #functions
            }
        };
        (inherent, implementation)
    });
    let (bracket_consts, bracket_impl) = bracket_items.unzip();
    let control_system = implement(Trait::ControlSystem);
    let hamiltonian_impl = optimal.map(|_| {
        let header = Trait::HamiltonianDerivatives.header(&private, sizes, false);
        let functions = implement(Trait::HamiltonianDerivatives);
        quote! {
            impl<T: #private::Real> #header for #name<T> {
                type Scalar = T;
                #functions
            }
        }
    });
    let first_order = crate::emit::first_order_system(
        &private,
        name,
        (nx, nu),
        (&state_names, &input_names),
        Some(quote! {
            let _ = #t;
            #private::check_finite("x", #x)?;
            #private::check_finite("u", #u)?;
            let #value = <Self as #private::ControlSystem<#nx, #nu>>::dynamics(self, #x, #u);
            #private::check_output(&#value)?;
            #private::Ok(#value)
        }),
    );
    let game_items = super::players::emit(name, &model.players, nx, nu, krate, false);

    quote! {
        #struct_def

        // On `f64` only, so that `Name::STATES` needs no type annotation; generic code reads the traits' constants.
        impl #name<f64> {
            /// The names of the states, in declaration order.
            pub const STATES: [&'static str; #nx] = [#(#state_names),*];

            /// The names of the inputs, in declaration order.
            pub const INPUTS: [&'static str; #nu] = [#(#input_names),*];

            #bracket_consts

            #operation_counts
        }

        #first_order

        impl<T: #private::Real> #system_header for #name<T> {
            #control_system
        }

        #affine_impl
        #bracket_impl
        #hamiltonian_impl
        #game_items
    }
}

fn emit_struct(
    model: &Model<'_>,
    e: &Emitter<'_>,
    derived: &Derived,
    optimal: Option<&Optimal>,
    counts: &[(&'static str, OpCount)],
) -> TokenStream {
    let krate = e.krate;
    let decl = model.decl;
    let (attrs, vis, name) = (&decl.attrs, &decl.vis, &decl.name);
    let mut doc = vec![String::new(), "# Derived".to_owned(), String::new(), "```text".to_owned()];
    for (i, f) in derived.dynamics.iter().enumerate() {
        doc.push(format!("dot({}) = {}", e.variables.name(Var::Coord(i as u16)), e.text(f)));
    }
    match &derived.affine {
        Some(affine) => {
            doc.push(String::new());
            if affine.drift.iter().all(Series::is_zero) {
                doc.push("driftless: f = Σ gk(x) uk".to_owned());
            } else {
                doc.push(format!("drift f = {}", e.vector_text(&affine.drift)));
            }
            for (k, g) in affine.fields.iter().enumerate() {
                doc.push(format!("g{} ({}) = {}", k + 1, e.variables.name(Var::Input(k as u16)), e.vector_text(g)));
            }
            for b in affine.brackets.iter().flatten().filter(|b| b.length > 1) {
                doc.push(format!("{} = {}", b.name, e.vector_text(&b.field)));
            }
        }
        None => {
            doc.push(String::new());
            doc.push("not control-affine: f is not affine in the inputs".to_owned());
        }
    }
    if !model.players.is_empty() {
        let inputs = e.variables.inputs();
        doc.push(String::new());
        doc.extend(super::players::doc_lines(&model.players, &inputs));
    }
    if let Some(o) = optimal {
        doc.extend(optimal_doc(e, o, &model.inputs));
    }
    doc.push("```".to_owned());
    doc.extend([String::new(), "# Generated code".to_owned(), String::new()]);
    doc.extend(crate::emit::shell::count_table(counts));
    Shell { attrs, vis, name, parameters: &model.parameters }.emit(krate, &doc.join("\n"))
}

/// The names of a declaration's variables with the costates λᵢ (the engine's velocities) written `lambda_<state>`.
struct CostateNames<'a>(&'a Variables);

impl crate::symbolic::Names for CostateNames<'_> {
    fn name(&self, v: Var) -> String {
        match v {
            Var::Vel(i) => format!("lambda_{}", self.0.name(Var::Coord(i))),
            _ => self.0.name(v),
        }
    }
}

/// The lines of the documentation about the optimal-control problem: L, φ, H, its derivatives and the bounds.
fn optimal_doc(e: &Emitter<'_>, o: &Optimal, inputs: &[&crate::front::ast::NameDecl]) -> Vec<String> {
    let names = CostateNames(&e.variables);
    let text = |s: &Series| e.pool.to_text(s, &names);
    let vector = |v: &[Series]| format!("({})", v.iter().map(text).collect::<Vec<_>>().join(", "));
    let mut doc = vec![
        String::new(),
        "optimal control: minimise ∫ L dt + φ(x(T)), H = L + λᵀ f".to_owned(),
        format!("L = {}", text(&o.running)),
        format!("φ = {}", text(&o.terminal)),
        format!("H = {}", text(&o.hamiltonian)),
        format!("∂H/∂x = {}", vector(&o.state_gradient)),
        format!("∂H/∂u = {}", vector(&o.input_gradient)),
    ];
    let hessian: Vec<String> = o.input_hessian.iter().map(|row| vector(row)).collect();
    doc.push(format!("∂²H/∂u² = ({})", hessian.join(", ")));
    for ((lo, hi), input) in o.bounds.iter().zip(inputs) {
        if lo.is_some() || hi.is_some() {
            let side = |b: &Option<Series>, none: &str| b.as_ref().map_or_else(|| none.to_owned(), text);
            doc.push(format!("{} ≤ {} ≤ {}", side(lo, "-inf"), input.name, side(hi, "inf")));
        }
    }
    doc
}
