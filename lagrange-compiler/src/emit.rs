//! Emission: the derived quantities as Rust source, a struct with the parameters and the runtime's traits.
//!
//! Invariants of the emitted code: it reaches the runtime and nalgebra only through absolute paths under the
//! configured crate path (`::lagrange::__private` by default), so user code may shadow any name; every local it
//! introduces has `Span::mixed_site()` hygiene and a name distinct from every other local; it allocates nothing on
//! the heap; each function's body is one straight-line [`Program`], so each common subexpression is computed once;
//! it is generic over the scalar type `T: Real` and compiles without warnings under `#![deny(warnings)]` and
//! `#![deny(missing_docs)]`.

use std::collections::HashSet;

use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

use crate::check::Model;
use crate::mechanics::Derived;
use crate::program::{Builder, Node, NodeId, OpCount, Program};
use crate::symbolic::{Pool, Series, Var};

/// What the emitter needs to know about names.
pub struct Names<'a> {
    /// The path of the facade crate, `::lagrange` unless configured otherwise.
    pub krate: TokenStream,
    /// The coordinates' names.
    pub coordinates: Vec<&'a Ident>,
    /// The parameters' names.
    pub parameters: Vec<&'a Ident>,
}

impl Names<'_> {
    /// The display name of a variable, as the user wrote it.
    #[must_use]
    pub fn display(&self, v: Var) -> String {
        match v {
            Var::Coord(i) => self.coordinates[i as usize].to_string(),
            Var::Vel(i) => format!("dot({})", self.coordinates[i as usize]),
            Var::Param(i) => self.parameters[i as usize].to_string(),
            Var::Time => "t".to_owned(),
            Var::Input(i) => format!("u{i}"),
        }
    }
}

/// Hands out distinct hygienic identifiers.
struct Locals {
    taken: HashSet<String>,
}

impl Locals {
    fn new(arguments: &[&str]) -> Locals {
        let mut taken: HashSet<String> = arguments.iter().map(|s| (*s).to_owned()).collect();
        taken.insert("self".to_owned());
        Locals { taken }
    }

    fn fresh(&mut self, base: &str) -> Ident {
        let mut name = base.to_owned();
        while self.taken.contains(&name) {
            name.push('_');
        }
        self.taken.insert(name.clone());
        Ident::new(&name, Span::mixed_site())
    }
}

/// The identifier of a function argument.
fn arg(name: &str) -> Ident {
    Ident::new(name, Span::mixed_site())
}

/// A function body: the statements and the expressions of its outputs.
pub struct Body {
    /// The `let` statements.
    pub statements: TokenStream,
    /// One expression per output.
    pub outputs: Vec<TokenStream>,
    /// The operation counts of the body.
    pub count: OpCount,
}

/// Emits a straight-line body computing `outputs`; `arguments` are the function's argument names, which locals
/// avoid.
pub fn body(pool: &Pool, names: &Names<'_>, outputs: &[&Series], arguments: &[&str]) -> Body {
    let mut builder = Builder::new(pool);
    let ids: Vec<NodeId> = outputs.iter().map(|s| builder.series(s)).collect();
    let program = builder.program;
    let count = program.count(&ids);
    let (statements, outputs) = emit_program(&program, &ids, names, arguments);
    Body { statements, outputs, count }
}

fn emit_program(
    program: &Program,
    outputs: &[NodeId],
    names: &Names<'_>,
    arguments: &[&str],
) -> (TokenStream, Vec<TokenStream>) {
    let krate = &names.krate;
    let private = quote!(#krate::__private);
    let live = program.reachable(outputs);
    let mut locals = Locals::new(arguments);
    let mut idents: Vec<Option<Ident>> = vec![None; program.len()];
    let mut statements = TokenStream::new();
    let mut temporaries = 0usize;
    let (q, qd) = (arg("q"), arg("qd"));
    // The sine and the cosine of one argument come from one `sin_cos` call.
    let mut sin_of = std::collections::HashMap::new();
    let mut cos_of = std::collections::HashMap::new();
    for i in 0..program.len() {
        if !live[i] {
            continue;
        }
        match program.node(node_id(i)) {
            Node::Sin(a) => {
                sin_of.insert(a, i);
            }
            Node::Cos(a) => {
                cos_of.insert(a, i);
            }
            _ => {}
        }
    }
    for i in 0..program.len() {
        if !live[i] || idents[i].is_some() {
            continue;
        }
        let node = program.node(node_id(i));
        let id = |n: NodeId, idents: &[Option<Ident>]| idents[n.index()].clone().expect("operands come first");
        let mut temporary = |locals: &mut Locals| {
            temporaries += 1;
            locals.fresh(&format!("x{}", temporaries - 1))
        };
        let statement = match node {
            Node::Var(v) => {
                let (name, load) = match v {
                    Var::Coord(k) => (names.coordinates[k as usize].to_string(), {
                        let k = k as usize;
                        quote!(#q[#k])
                    }),
                    Var::Vel(k) => (format!("dot_{}", names.coordinates[k as usize]), {
                        let k = k as usize;
                        quote!(#qd[#k])
                    }),
                    Var::Param(k) => {
                        let p = names.parameters[k as usize];
                        (p.to_string(), quote!(self.#p))
                    }
                    Var::Time => ("time".to_owned(), quote!(t)),
                    Var::Input(k) => (format!("u{k}"), {
                        let k = k as usize;
                        quote!(u[#k])
                    }),
                };
                let ident = locals.fresh(&name);
                let s = quote!(let #ident = #load;);
                idents[i] = Some(ident);
                s
            }
            Node::Const(bits) => {
                let value = f64::from_bits(bits);
                let ident = locals.fresh(&format!("c{}", temporaries));
                temporaries += 1;
                let literal = float_literal(value);
                let s = quote!(let #ident: T = #private::constant::<T>(#literal););
                idents[i] = Some(ident);
                s
            }
            Node::Sin(a) | Node::Cos(a) if sin_of.contains_key(&a) && cos_of.contains_key(&a) => {
                let base = match program.node(a) {
                    Node::Var(Var::Coord(k)) => names.coordinates[k as usize].to_string(),
                    _ => format!("x{}", temporaries),
                };
                let (s_ident, c_ident) = (locals.fresh(&format!("sin_{base}")), locals.fresh(&format!("cos_{base}")));
                let x = id(a, &idents);
                idents[sin_of[&a]] = Some(s_ident.clone());
                idents[cos_of[&a]] = Some(c_ident.clone());
                quote!(let (#s_ident, #c_ident) = #private::ComplexField::sin_cos(#x);)
            }
            _ => {
                let expr = match node {
                    Node::Add(a, b) => binary(quote!(+), id(a, &idents), id(b, &idents)),
                    Node::Sub(a, b) => binary(quote!(-), id(a, &idents), id(b, &idents)),
                    Node::Mul(a, b) => binary(quote!(*), id(a, &idents), id(b, &idents)),
                    Node::Div(a, b) => binary(quote!(/), id(a, &idents), id(b, &idents)),
                    Node::Neg(a) => {
                        let a = id(a, &idents);
                        quote!(-#a)
                    }
                    Node::Sin(a) => call(&private, "sin", id(a, &idents)),
                    Node::Cos(a) => call(&private, "cos", id(a, &idents)),
                    Node::Tan(a) => call(&private, "tan", id(a, &idents)),
                    Node::Exp(a) => call(&private, "exp", id(a, &idents)),
                    Node::Ln(a) => call(&private, "ln", id(a, &idents)),
                    Node::Sqrt(a) => call(&private, "sqrt", id(a, &idents)),
                    Node::Powi(a, n) => {
                        let a = id(a, &idents);
                        quote!(#private::ComplexField::powi(#a, #n))
                    }
                    Node::Powf(a, b) => {
                        let (a, b) = (id(a, &idents), id(b, &idents));
                        quote!(#private::ComplexField::powf(#a, #b))
                    }
                    Node::Var(_) | Node::Const(_) => TokenStream::new(),
                };
                let ident = temporary(&mut locals);
                let s = quote!(let #ident = #expr;);
                idents[i] = Some(ident);
                s
            }
        };
        statements.extend(statement);
    }
    let outputs = outputs.iter().map(|o| {
        let ident = idents[o.index()].clone().expect("outputs are live");
        quote!(#ident)
    });
    (statements, outputs.collect())
}

fn node_id(i: usize) -> NodeId {
    NodeId::from_index(i)
}

fn binary(op: TokenStream, a: Ident, b: Ident) -> TokenStream {
    quote!(#a #op #b)
}

fn call(private: &TokenStream, name: &str, a: Ident) -> TokenStream {
    let f = format_ident!("{}", name);
    quote!(#private::ComplexField::#f(#a))
}

/// An `f64` literal token that round-trips exactly.
fn float_literal(value: f64) -> TokenStream {
    if value.is_finite() {
        let lit = proc_macro2::Literal::f64_suffixed(value);
        quote!(#lit)
    } else if value.is_nan() {
        quote!(f64::NAN)
    } else if value > 0.0 {
        quote!(f64::INFINITY)
    } else {
        quote!(f64::NEG_INFINITY)
    }
}

/// Emits the struct, its inherent items and the runtime trait implementations.
pub fn emit(pool: &Pool, model: &Model<'_>, derived: &Derived, krate: &TokenStream) -> TokenStream {
    let names = Names {
        krate: krate.clone(),
        coordinates: model.coordinates.iter().map(|c| &c.name).collect(),
        parameters: model.parameters.iter().map(|p| &p.decl.name).collect(),
    };
    let n = derived.n;
    let private = quote!(#krate::__private);
    let name = &model.decl.name;
    let scalar = quote!(T);
    let vector = quote!(#private::SVector<#scalar, #n>);
    let matrix = quote!(#private::SMatrix<#scalar, #n, #n>);
    let (q, qd) = (arg("q"), arg("qd"));

    let function = |outputs: &[&Series], uses_qd: bool, shape: Shape| -> (TokenStream, OpCount) {
        let args: &[&str] = if uses_qd { &["q", "qd"] } else { &["q"] };
        let b = body(pool, &names, outputs, args);
        let used = used_arguments(outputs, pool);
        let mut silence = TokenStream::new();
        if !used.0 {
            silence.extend(quote!(let _ = #q;));
        }
        if uses_qd && !used.1 {
            silence.extend(quote!(let _ = #qd;));
        }
        let statements = b.statements;
        let value = shape.construct(&private, n, &b.outputs);
        (quote!(#silence #statements #value), b.count)
    };

    let mass: Vec<&Series> = derived.mass.iter().flatten().collect();
    let coriolis: Vec<&Series> = derived.coriolis.iter().flatten().collect();
    let (mass_body, _) = function(&mass, false, Shape::Matrix);
    let (coriolis_body, _) = function(&coriolis, true, Shape::Matrix);
    let cv: Vec<&Series> = derived.coriolis_vector.iter().collect();
    let (coriolis_vector_body, _) = function(&cv, true, Shape::Vector);
    let g: Vec<&Series> = derived.gravity.iter().collect();
    let (gravity_body, _) = function(&g, false, Shape::Vector);
    let (dissipation_body, _) = function(&[&derived.dissipation], true, Shape::Scalar);
    let force: Vec<Series> = derived.dissipation_gradient.iter().map(|s| pool.neg(s)).collect();
    let force_refs: Vec<&Series> = force.iter().collect();
    let (dissipation_force_body, _) = function(&force_refs, true, Shape::Vector);
    let (kinetic_body, _) = function(&[&derived.kinetic], true, Shape::Scalar);
    let (potential_body, _) = function(&[&derived.potential], false, Shape::Scalar);
    let (energy_function_body, _) = function(&[&derived.energy_function], true, Shape::Scalar);
    let mut fused: Vec<&Series> = mass.clone();
    fused.extend(derived.bias.iter());
    let (fused_body, _) = function(&fused, true, Shape::MatrixAndVector);

    let coordinate_names: Vec<String> = names.coordinates.iter().map(ToString::to_string).collect();
    let state_names: Vec<String> =
        coordinate_names.iter().cloned().chain(coordinate_names.iter().map(|c| format!("dot({c})"))).collect();
    let input_names: Vec<String> = coordinate_names.iter().map(|c| format!("tau_{c}")).collect();
    let nx = 2 * n;
    let state = quote!(#private::SVector<#scalar, #nx>);

    let struct_def = emit_struct(model, &names, derived, pool);
    let x = arg("x");
    let u = arg("u");
    let indices: Vec<usize> = (0..n).collect();
    let shifted: Vec<usize> = (n..2 * n).collect();
    let qdd = arg("qdd");

    quote! {
        #struct_def

        impl<T: #private::Real> #name<T> {
            /// The number of generalized coordinates (degrees of freedom).
            pub const DOF: usize = #n;

            /// The names of the generalized coordinates, in declaration order.
            pub const COORDINATES: [&'static str; #n] = [#(#coordinate_names),*];

            /// The names of the phase-space state's components: the coordinates, then their velocities.
            pub const STATES: [&'static str; #nx] = [#(#state_names),*];

            /// Joins coordinates and velocities into the phase-space state x = (q, q̇).
            #[must_use]
            pub fn state(#q: #vector, #qd: #vector) -> #state {
                #private::SVector::<#scalar, #nx>::from_array_storage(#private::ArrayStorage([[#(#q[#indices],)* #(#qd[#indices],)*]]))
            }

            /// Splits a phase-space state x = (q, q̇) into coordinates and velocities.
            #[must_use]
            pub fn split_state(#x: &#state) -> (#vector, #vector) {
                (
                    #private::SVector::<#scalar, #n>::from_array_storage(#private::ArrayStorage([[#(#x[#indices],)*]])),
                    #private::SVector::<#scalar, #n>::from_array_storage(#private::ArrayStorage([[#(#x[#shifted],)*]])),
                )
            }
        }

        impl<T: #private::Real> #private::Lagrangian<#n> for #name<T> {
            type Scalar = T;
            const COORDINATES: [&'static str; #n] = [#(#coordinate_names),*];

            #[inline]
            fn mass_matrix(&self, #q: &#vector) -> #matrix { #mass_body }
            #[inline]
            fn coriolis_matrix(&self, #q: &#vector, #qd: &#vector) -> #matrix { #coriolis_body }
            #[inline]
            fn coriolis_vector(&self, #q: &#vector, #qd: &#vector) -> #vector { #coriolis_vector_body }
            #[inline]
            fn gravity(&self, #q: &#vector) -> #vector { #gravity_body }
            #[inline]
            fn dissipation_function(&self, #q: &#vector, #qd: &#vector) -> T { #dissipation_body }
            #[inline]
            fn dissipation_force(&self, #q: &#vector, #qd: &#vector) -> #vector { #dissipation_force_body }
            #[inline]
            fn kinetic_energy(&self, #q: &#vector, #qd: &#vector) -> T { #kinetic_body }
            #[inline]
            fn potential_energy(&self, #q: &#vector) -> T { #potential_body }
            #[inline]
            fn energy_function(&self, #q: &#vector, #qd: &#vector) -> T { #energy_function_body }
            #[inline]
            fn mass_matrix_and_bias(&self, #q: &#vector, #qd: &#vector) -> (#matrix, #vector) { #fused_body }
        }

        impl<T: #private::Real> #private::FirstOrderSystem<#nx, #n> for #name<T> {
            type Scalar = T;
            const STATES: [&'static str; #nx] = [#(#state_names),*];
            const INPUTS: [&'static str; #n] = [#(#input_names),*];

            #[inline]
            fn rhs(&self, _t: T, #x: &#state, #u: &#vector) -> #private::Result<#state, #private::DynamicsError> {
                #private::check_finite("x", #x)?;
                #private::check_finite("u", #u)?;
                let (#q, #qd) = Self::split_state(#x);
                let #qdd = <Self as #private::Lagrangian<#n>>::forward_dynamics(self, &#q, &#qd, #u)?;
                #private::Ok(#private::SVector::<#scalar, #nx>::from_array_storage(#private::ArrayStorage([[#(#qd[#indices],)* #(#qdd[#indices],)*]])))
            }
        }
    }
}

/// Which variables among the coordinates and velocities some outputs use.
fn used_arguments(outputs: &[&Series], pool: &Pool) -> (bool, bool) {
    let coordinates = outputs.iter().any(|s| pool.depends_on_any(s, |v| matches!(v, Var::Coord(_))));
    let velocities = outputs.iter().any(|s| pool.depends_on_any(s, |v| matches!(v, Var::Vel(_))));
    (coordinates, velocities)
}

/// The shape of a function's result.
#[derive(Clone, Copy)]
enum Shape {
    Scalar,
    Vector,
    Matrix,
    MatrixAndVector,
}

impl Shape {
    fn construct(self, private: &TokenStream, n: usize, values: &[TokenStream]) -> TokenStream {
        // nalgebra stores matrices by column; `values` holds a matrix by row.
        let matrix = |values: &[TokenStream]| {
            let columns = (0..n).map(|j| {
                let column = (0..n).map(|i| &values[i * n + j]);
                quote!([#(#column),*])
            });
            quote!(#private::SMatrix::<T, #n, #n>::from_array_storage(#private::ArrayStorage([#(#columns),*])))
        };
        let vector = |values: &[TokenStream]| quote!(#private::SVector::<T, #n>::from_array_storage(#private::ArrayStorage([[#(#values),*]])));
        match self {
            Shape::Scalar => values[0].clone(),
            Shape::Vector => vector(values),
            Shape::Matrix => matrix(values),
            Shape::MatrixAndVector => {
                let (m, v) = (matrix(&values[..n * n]), vector(&values[n * n..]));
                quote!((#m, #v))
            }
        }
    }
}

fn emit_struct(model: &Model<'_>, names: &Names<'_>, derived: &Derived, pool: &Pool) -> TokenStream {
    let krate = &names.krate;
    let private = quote!(#krate::__private);
    let decl = model.decl;
    let (attrs, vis, name) = (&decl.attrs, &decl.vis, &decl.name);
    let text = |s: &Series| pool.to_text(s, &|v| names.display(v));
    let mut doc = vec![String::new(), "# Derived equations".to_owned(), String::new(), "```text".to_owned()];
    doc.push(format!("T = {}", text(&derived.kinetic)));
    doc.push(format!("V = {}", text(&derived.potential)));
    if !derived.dissipation.is_zero() {
        doc.push(format!("R = {}", text(&derived.dissipation)));
    }
    for i in 0..derived.n {
        for j in i..derived.n {
            doc.push(format!("M[{i}][{j}] = {}", text(&derived.mass[i][j])));
        }
    }
    for i in 0..derived.n {
        doc.push(format!("(C qd)[{i}] = {}", text(&derived.coriolis_vector[i])));
    }
    for i in 0..derived.n {
        doc.push(format!("g[{i}] = {}", text(&derived.gravity[i])));
    }
    doc.push("```".to_owned());
    let fields = model.parameters.iter().map(|p| {
        let field = &p.decl.name;
        let field_attrs = &p.decl.attrs;
        let about = match &p.default {
            Some((_, literal)) => format!("Parameter `{field}` (default `{literal}`)."),
            None => format!("Parameter `{field}`."),
        };
        let has_doc = field_attrs.iter().any(|a| a.path().is_ident("doc"));
        let about = if has_doc { format!("\n{about}") } else { about };
        quote!(#(#field_attrs)* #[doc = #about] pub #field: T,)
    });
    let phantom =
        model.parameters.is_empty().then(|| quote!(#[doc(hidden)] pub __scalar: ::core::marker::PhantomData<T>,));
    let all_defaults = model.parameters.iter().all(|p| p.default.is_some());
    let new_doc = format!(
        "The system in `f64` with every parameter at its declared default; for another scalar type use `Default`, \
         as in `{name}::<f32>::default()`."
    );
    let default_impl = all_defaults.then(|| {
        let inits = model.parameters.iter().map(|p| {
            let field = &p.decl.name;
            let value = float_literal(p.default.as_ref().map_or(0.0, |d| d.0));
            quote!(#field: #private::constant::<T>(#value),)
        });
        let phantom_init = model.parameters.is_empty().then(|| quote!(__scalar: ::core::marker::PhantomData,));
        quote! {
            impl<T: #private::Real> #private::Default for #name<T> {
                /// The system with every parameter at its declared default.
                fn default() -> Self {
                    Self { #(#inits)* #phantom_init }
                }
            }

            impl #name<f64> {
                #[doc = #new_doc]
                #[must_use]
                pub fn new() -> Self {
                    <Self as #private::Default>::default()
                }
            }
        }
    });
    quote! {
        #(#attrs)*
        #(#[doc = #doc])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        #vis struct #name<T = f64> {
            #(#fields)*
            #phantom
        }

        #default_impl
    }
}
