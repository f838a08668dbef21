//! The `lagrangian!` expansion: the passes chained, and what is emitted when a declaration has errors.
//!
//! Invariants: the expansion never panics on any input; on errors it emits every error at once as
//! `compile_error!`s, next to a stub of the struct and its trait implementations so that uses of the system elsewhere
//! do not add a cascade of secondary errors.

use std::collections::HashSet;

use proc_macro2::TokenStream;
use quote::quote;
use syn::Expr;

use crate::check::{BodyItem, Model, check};
use crate::ctxt::Ctxt;
use crate::equations::Equations;
use crate::lower::{Lowered, Scope, lower};
use crate::mechanics::{Energies, PhysicsError, derive};
use crate::parse::parse_declaration;
use crate::program::OpCount;
use crate::symbol::Section;
use crate::symbolic::{Pool, Series, Symbols, Var};

/// Options of an expansion.
#[derive(Clone, Debug)]
pub struct Options {
    /// The path of the facade crate the generated code refers to, `::lagrange` by default.
    pub krate: TokenStream,
}

impl Default for Options {
    fn default() -> Self {
        Options { krate: quote!(::lagrange) }
    }
}

/// Expands `lagrangian! { ... }` with the default options.
#[must_use]
pub fn lagrangian(input: TokenStream) -> TokenStream {
    lagrangian_with(input, &Options::default())
}

/// Expands `lagrangian! { ... }`.
#[must_use]
pub fn lagrangian_with(input: TokenStream, options: &Options) -> TokenStream {
    let cx = Ctxt::new();
    let output = match parse_declaration(input, &cx) {
        Some(decl) => {
            let model = check(&decl, &cx);
            match derive_model(&model, &cx) {
                Some((pool, derived)) if !cx.has_errors() => {
                    crate::emit::emit(&pool, &model, &derived, &options.krate).0
                }
                _ => stub(&model, &options.krate),
            }
        }
        None => TokenStream::new(),
    };
    match cx.check() {
        Ok(()) => output,
        Err(e) => {
            let errors = e.to_compile_error();
            quote!(#errors #output)
        }
    }
}

/// What a successful expansion produced, for tools and benchmarks: the code, the size of each function and the
/// derived equations.
#[derive(Clone, Debug)]
pub struct Report {
    /// The struct's name.
    pub name: String,
    /// The generated code.
    pub tokens: TokenStream,
    /// The operation counts of every generated function.
    pub counts: Vec<(&'static str, OpCount)>,
    /// The derived equations as text and LaTeX, whole: the struct's docs and `Name::equations()` show the same,
    /// each equation cut after [`crate::equations::MAX_SHOWN_TERMS`] terms.
    pub equations: Equations,
}

/// Runs the whole pipeline on the input of `lagrangian!` and reports what it generates.
///
/// # Errors
/// The combined compile errors of the declaration.
pub fn report(input: TokenStream) -> Result<Report, syn::Error> {
    report_with(input, &Options::default())
}

/// [`report`] with options.
///
/// # Errors
/// The combined compile errors of the declaration.
pub fn report_with(input: TokenStream, options: &Options) -> Result<Report, syn::Error> {
    let cx = Ctxt::new();
    let mut result = None;
    if let Some(decl) = parse_declaration(input, &cx) {
        let model = check(&decl, &cx);
        if let Some((pool, derived)) = derive_model(&model, &cx)
            && !cx.has_errors()
        {
            let (tokens, counts) = crate::emit::emit(&pool, &model, &derived, &options.krate);
            let symbols = Symbols::new(
                model.coordinates.iter().map(|c| c.name.to_string()).collect(),
                model.parameters.iter().map(|p| p.decl.name.to_string()).collect(),
            );
            let equations = crate::equations::equations(&pool, &derived, &symbols, usize::MAX);
            result = Some(Report { name: decl.name.to_string(), tokens, counts, equations });
        }
    }
    cx.check()?;
    result.ok_or_else(|| syn::Error::new(proc_macro2::Span::call_site(), "the declaration could not be read"))
}

/// The sections of a declaration after lowering.
struct Lowering<'a> {
    pool: Pool,
    scope: Scope,
    sections: Vec<(&'a syn::Ident, Section, &'a Expr, Lowered)>,
}

fn lower_model<'a>(model: &Model<'a>, cx: &Ctxt) -> Lowering<'a> {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let parameters: Vec<String> = model.parameters.iter().map(|p| p.decl.name.to_string()).collect();
    let lets: HashSet<String> = model
        .body
        .iter()
        .filter_map(|item| match item {
            BodyItem::Let(l) => Some(l.name.to_string()),
            BodyItem::Expr { .. } => None,
        })
        .collect();
    let mut pool = Pool::new();
    let mut scope = Scope::new(coordinates, parameters, lets);
    for name in &model.rejected {
        scope.poison(name.clone());
    }
    let mut sections = Vec::new();
    if !model.coordinates_valid {
        // Every use of a coordinate would be an unknown symbol: the one error about the coordinates is enough.
        return Lowering { pool, scope, sections };
    }
    for item in &model.body {
        match item {
            BodyItem::Let(l) => match lower(&mut pool, &scope, &l.expr, cx) {
                Some(value) => scope.bind(l.name.to_string(), value),
                None => scope.poison(l.name.to_string()),
            },
            BodyItem::Expr { keyword, section, expr } => {
                if let Some(value) = lower(&mut pool, &scope, expr, cx) {
                    sections.push((*keyword, *section, *expr, value));
                }
            }
        }
    }
    Lowering { pool, scope, sections }
}

fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, crate::mechanics::Derived)> {
    let Lowering { mut pool, scope, sections } = lower_model(model, cx);
    let find = |section: Section| sections.iter().find(|s| s.1 == section);
    if let Some((_, _, _, value)) = find(Section::Potential)
        && let Some(w) = &value.velocity
    {
        let message = match &w.via {
                Some(l) => format!(
                    "the potential energy must not depend on velocities, but `{l}` does: V is a function of the \
                     coordinates only; move velocity-dependent terms into `kinetic`"
                ),
                None => "the potential energy must not depend on velocities: V is a function of the coordinates only; move velocity-dependent terms into `kinetic`".to_owned(),
            };
        cx.error(w.span, message);
    }
    if let Some((keyword, _, _, value)) = find(Section::Dissipation)
        && !pool.depends_on_any(&value.series, |v| matches!(v, Var::Vel(_)))
    {
        cx.error(keyword.span(), "the dissipation function does not depend on any velocity, so it dissipates nothing: write R(q, q̇) such as `b / 2.0 * dot(x).powi(2)`");
    }
    let (kinetic, potential) = (find(Section::Kinetic)?, find(Section::Potential)?);
    if cx.has_errors() || model.coordinates.is_empty() {
        return None;
    }
    let energies = Energies {
        kinetic: kinetic.3.series.clone(),
        potential: potential.3.series.clone(),
        dissipation: find(Section::Dissipation).map_or_else(Series::zero, |s| s.3.series.clone()),
    };
    match derive(&mut pool, model.coordinates.len(), energies) {
        Ok(derived) => Some((pool, derived)),
        Err(errors) => {
            for e in errors {
                report_physics(model, &pool, &scope, kinetic, &e, cx);
            }
            None
        }
    }
}

fn report_physics(
    model: &Model<'_>,
    pool: &Pool,
    scope: &Scope,
    kinetic: &(&syn::Ident, Section, &Expr, Lowered),
    e: &PhysicsError,
    cx: &Ctxt,
) {
    let (keyword, _, expr, _) = kinetic;
    match e {
        PhysicsError::KineticNotPolynomial | PhysicsError::KineticDegree(_) => {
            let what = match e {
                PhysicsError::KineticDegree(d) => format!("has a term of degree {d} in the velocities"),
                _ => "is not a polynomial in the velocities".to_owned(),
            };
            let message = format!(
                "the kinetic energy {what}: T must be a polynomial of degree at most 2 in the velocities, \
                 T = ½ q̇ᵀM(q)q̇ + a(q)·q̇ + T₀(q)"
            );
            match crate::locate::locate_degree(pool, scope, expr) {
                Some(cause) => cx.error_spanned_by(cause, message),
                None => cx.error_spanned_by(expr, message),
            }
        }
        PhysicsError::NoQuadraticPart => cx.error(
            keyword.span(),
            "the kinetic energy has no part quadratic in the velocities, so the mass matrix is zero: \
             T must contain terms like `m / 2.0 * dot(x).powi(2)`",
        ),
        PhysicsError::NoKineticEnergy(i) => {
            let c = &model.coordinates[*i].name;
            cx.error(c.span(), format!(
                "coordinate `{c}` has no kinetic energy: `dot({c})` does not appear in the quadratic part of `kinetic`, \
                 so the mass matrix is singular for every q"
            ));
        }
        PhysicsError::NonFinite(what) => {
            cx.error(model.decl.name.span(), format!("the derived {what} has a coefficient that is not finite"))
        }
        PhysicsError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}

/// The struct and trait implementations with bodies that are never run, emitted next to the errors.
fn stub(model: &Model<'_>, krate: &TokenStream) -> TokenStream {
    let private = quote!(#krate::__private);
    let decl = model.decl;
    let (attrs, vis, name) = (&decl.attrs, &decl.vis, &decl.name);
    let docs = attrs.iter().filter(|a| a.path().is_ident("doc"));
    let fields = model.parameters.iter().map(|p| {
        let f = &p.decl.name;
        quote!(#[allow(missing_docs)] pub #f: T,)
    });
    // The stub has the real struct's fields so that struct literals elsewhere do not add errors.
    let phantom =
        model.parameters.is_empty().then(|| quote!(#[doc(hidden)] pub __scalar: ::core::marker::PhantomData<T>,));
    let n = model.coordinates.len();
    let derives = crate::check::DERIVED.map(|d| syn::Ident::new(d, proc_macro2::Span::call_site()));
    let mut out = quote! {
        #(#docs)*
        #[allow(dead_code)]
        #[derive(#(#derives),*)]
        #vis struct #name<T = f64> {
            #(#fields)*
            #phantom
        }
    };
    if model.parameters.iter().all(|p| p.default.is_some()) {
        out.extend(quote! {
            impl<T: #private::Real> #private::Default for #name<T> {
                fn default() -> Self { ::core::unimplemented!("this system failed to compile") }
            }
        });
    }
    if n > 0 {
        let nx = 2 * n;
        let names: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
        let states: Vec<String> = names.iter().cloned().chain(names.iter().map(|c| format!("dot({c})"))).collect();
        let vector = quote!(#private::SVector<T, #n>);
        let matrix = quote!(#private::SMatrix<T, #n, #n>);
        let never = quote!(::core::unimplemented!("this system failed to compile"));
        out.extend(quote! {
            impl<T: #private::Real> #private::Lagrangian<#n> for #name<T> {
                type Scalar = T;
                const COORDINATES: [&'static str; #n] = [#(#names),*];
                fn mass_matrix(&self, _: &#vector) -> #matrix { #never }
                fn coriolis_matrix(&self, _: &#vector, _: &#vector) -> #matrix { #never }
                fn coriolis_vector(&self, _: &#vector, _: &#vector) -> #vector { #never }
                fn gravity(&self, _: &#vector) -> #vector { #never }
                fn dissipation_function(&self, _: &#vector, _: &#vector) -> T { #never }
                fn dissipation_force(&self, _: &#vector, _: &#vector) -> #vector { #never }
                fn kinetic_energy(&self, _: &#vector, _: &#vector) -> T { #never }
                fn potential_energy(&self, _: &#vector) -> T { #never }
                fn energy_function(&self, _: &#vector, _: &#vector) -> T { #never }
                fn mass_matrix_and_bias(&self, _: &#vector, _: &#vector) -> (#matrix, #vector) { #never }
            }
            impl<T: #private::Real> #private::FirstOrderSystem<#nx, #n> for #name<T> {
                type Scalar = T;
                const STATES: [&'static str; #nx] = [#(#states),*];
                const INPUTS: [&'static str; #n] = [#(#names),*];
                fn rhs(&self, _: T, _: &#private::SVector<T, #nx>, _: &#vector) -> #private::Result<#private::SVector<T, #nx>, #private::DynamicsError> { #never }
            }
        });
    }
    out
}
