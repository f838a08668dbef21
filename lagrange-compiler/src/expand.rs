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
use crate::constraints::{ConstraintError, Constraints};
use crate::ctxt::Ctxt;
use crate::equations::Equations;
use crate::forces::{ForceError, Forces, Source};
use crate::linearize::Analysis;
use crate::lower::{Lowered, Scope, Witness, lower};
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
                Some((pool, system)) if !cx.has_errors() => generate(&pool, &model, &system, &options.krate).0,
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

/// The generated code of a derived system and the operation counts of its functions.
fn generate(
    pool: &Pool,
    model: &Model<'_>,
    system: &System,
    krate: &TokenStream,
) -> (TokenStream, Vec<(&'static str, OpCount)>) {
    crate::emit::emit(pool, model, system, krate)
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
        if let Some((pool, system)) = derive_model(&model, &cx)
            && !cx.has_errors()
        {
            let (tokens, counts) = generate(&pool, &model, &system, &options.krate);
            let symbols = Symbols::new(
                model.coordinates.iter().map(|c| c.name.to_string()).collect(),
                model.parameters.iter().map(|p| p.decl.name.to_string()).collect(),
            );
            let mut equations = crate::equations::equations(&pool, &system.derived, &symbols, usize::MAX);
            equations.equations.extend(crate::equations::system_equations(&pool, &system, &symbols, usize::MAX));
            result = Some(Report { name: decl.name.to_string(), tokens, counts, equations });
        }
    }
    cx.check()?;
    result.ok_or_else(|| syn::Error::new(proc_macro2::Span::call_site(), "the declaration could not be read"))
}

/// Everything derived from a declaration: the mechanics, the generalized forces, the constraints and, for a system
/// without constraints, the linearisation and Hamiltonian quantities.
pub struct System {
    /// M, C, g and the rest.
    pub derived: crate::mechanics::Derived,
    /// The generalized forces and the input matrix.
    pub forces: Forces,
    /// The constraints, when the declaration has any.
    pub constraints: Option<Constraints>,
    /// The residual's Jacobians, momenta and ∂L/∂q, for a system without constraints.
    pub analysis: Option<Analysis>,
    /// The names of the inputs: the declared ones, or `tau_<coordinate>`.
    pub inputs: Vec<String>,
}

impl System {
    /// Whether the system is what a declaration without the sections of inputs, forces, time and constraints gives:
    /// its `FirstOrderSystem` is the forward dynamics with u = τ.
    #[must_use]
    pub fn is_classic(&self) -> bool {
        !self.forces.declared_inputs && !self.forces.applied && self.constraints.is_none() && !self.derived.time_varying
    }
}

/// A lowered expression section.
type LoweredSection<'a> = (&'a syn::Ident, Section, &'a Expr, Lowered);

/// A lowered list section: its keyword, section, brackets and entries (`None` where lowering failed).
struct LoweredList<'a> {
    keyword: &'a syn::Ident,
    section: Section,
    brackets: proc_macro2::Span,
    entries: Vec<(&'a Expr, Option<Lowered>)>,
}

impl LoweredList<'_> {
    /// The entries' series when every entry lowered.
    fn series(&self) -> Option<Vec<Series>> {
        self.entries.iter().map(|(_, l)| l.as_ref().map(|l| l.series.clone())).collect()
    }
}

/// The sections of a declaration after lowering.
struct Lowering<'a> {
    pool: Pool,
    scope: Scope,
    sections: Vec<LoweredSection<'a>>,
    lists: Vec<LoweredList<'a>>,
}

fn lower_model<'a>(model: &Model<'a>, cx: &Ctxt) -> Lowering<'a> {
    let coordinates: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let parameters: Vec<String> = model.parameters.iter().map(|p| p.decl.name.to_string()).collect();
    let inputs: Vec<String> = model.inputs.iter().map(|u| u.name.to_string()).collect();
    let lets: HashSet<String> = model
        .body
        .iter()
        .filter_map(|item| match item {
            BodyItem::Let(l) => Some(l.name.to_string()),
            BodyItem::Expr { .. } | BodyItem::List { .. } => None,
        })
        .collect();
    let mut pool = Pool::new();
    let mut scope = Scope::new(coordinates, parameters, lets).with_inputs(inputs).with_time();
    for name in &model.rejected {
        scope.poison(name.clone());
    }
    let (mut sections, mut lists) = (Vec::new(), Vec::new());
    if !model.coordinates_valid {
        // Every use of a coordinate would be an unknown symbol: the one error about the coordinates is enough.
        return Lowering { pool, scope, sections, lists };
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
            BodyItem::List { keyword, section, exprs, brackets } => {
                let entries = exprs.iter().map(|e| (e, lower(&mut pool, &scope, e, cx))).collect();
                lists.push(LoweredList { keyword, section: *section, brackets: *brackets, entries });
            }
        }
    }
    Lowering { pool, scope, sections, lists }
}

/// What a section must not depend on, for its messages: the subject of the sentence, such as "the kinetic energy".
fn subject(section: Section) -> &'static str {
    match section {
        Section::Kinetic => "the kinetic energy",
        Section::Potential => "the potential energy",
        Section::Dissipation => "the dissipation function",
        Section::Constraints => "a holonomic constraint",
        Section::VelocityConstraints => "a velocity constraint",
        _ => "this expression",
    }
}

/// ", but `w` does" when the dependence comes through a `let`.
fn through(w: &Witness) -> String {
    w.via.as_ref().map(|l| format!(", but `{l}` does")).unwrap_or_default()
}

/// Reports the dependences a section's expression must not have.
fn check_dependences(section: Section, value: &Lowered, cx: &Ctxt) {
    let forbids_inputs = matches!(
        section,
        Section::Kinetic
            | Section::Potential
            | Section::Dissipation
            | Section::Constraints
            | Section::VelocityConstraints
    );
    if forbids_inputs && let Some(w) = &value.input {
        cx.error(
            w.span,
            format!(
                "{} must not depend on an input{}: inputs act on the system only through `forces` and `power`",
                subject(section),
                through(w)
            ),
        );
    }
    match section {
        Section::Potential => {
            if let Some(w) = &value.velocity {
                let message = match &w.via {
                    Some(l) => format!(
                        "the potential energy must not depend on velocities, but `{l}` does: V is a function of the \
                         coordinates only; move velocity-dependent terms into `kinetic`"
                    ),
                    None => "the potential energy must not depend on velocities: V is a function of the coordinates only; move velocity-dependent terms into `kinetic`".to_owned(),
                };
                cx.error(w.span, message);
            }
        }
        Section::Constraints => {
            if let Some(w) = &value.velocity {
                cx.error(
                    w.span,
                    format!(
                        "a holonomic constraint must not depend on velocities{}: `constraints` restrict positions, \
                         φ(q, t) = 0; a condition on velocities belongs in `velocity_constraints`",
                        through(w)
                    ),
                );
            }
        }
        Section::Baumgarte => {
            let found = [
                (&value.time, "time `t`"),
                (&value.coordinate, "a coordinate"),
                (&value.velocity, "a velocity"),
                (&value.input, "an input"),
            ];
            if let Some((Some(w), what)) = found.into_iter().find(|(w, _)| w.is_some()) {
                let via = w.via.as_ref().map(|l| format!(" through `{l}`")).unwrap_or_default();
                cx.error(
                    w.span,
                    format!(
                        "the Baumgarte rate must be a constant, but it depends on {what}{via}: write it with \
                         parameters and numbers, such as `baumgarte: 10.0`"
                    ),
                );
            }
        }
        _ => {}
    }
}

fn derive_model(model: &Model<'_>, cx: &Ctxt) -> Option<(Pool, System)> {
    let Lowering { mut pool, scope, sections, lists } = lower_model(model, cx);
    let find = |section: Section| sections.iter().find(|s| s.1 == section);
    let list = |section: Section| lists.iter().find(|l| l.section == section);
    for (_, section, _, value) in &sections {
        check_dependences(*section, value, cx);
    }
    for l in &lists {
        for (_, value) in &l.entries {
            if let Some(value) = value {
                check_dependences(l.section, value, cx);
            }
        }
    }
    if let Some((keyword, _, _, value)) = find(Section::Dissipation)
        && !pool.depends_on_any(&value.series, |v| matches!(v, Var::Vel(_)))
    {
        cx.error(keyword.span(), "the dissipation function does not depend on any velocity, so it dissipates nothing: write R(q, q̇) such as `b / 2.0 * dot(x).powi(2)`");
    }
    let n = model.coordinates.len();
    if let Some(forces) = list(Section::Forces)
        && forces.entries.len() != n
        && n > 0
    {
        let names: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
        let (count, plural) = (forces.entries.len(), if forces.entries.len() == 1 { "y" } else { "ies" });
        cx.error(
            forces.brackets,
            format!(
                "`forces` has {count} entr{plural} but there {} {n} coordinate{} ({}): give one generalized force per \
                 coordinate, in order, `0.0` where none acts",
                if n == 1 { "is" } else { "are" },
                if n == 1 { "" } else { "s" },
                crate::ctxt::name_list(&names)
            ),
        );
    }
    let (kinetic, potential) = (find(Section::Kinetic)?, find(Section::Potential)?);
    if cx.has_errors() || model.coordinates.is_empty() {
        return None;
    }
    let forces_series = match list(Section::Forces) {
        Some(l) => Some(l.series()?),
        None => None,
    };
    let holonomic = match list(Section::Constraints) {
        Some(l) => l.series()?,
        None => Vec::new(),
    };
    let pfaffian = match list(Section::VelocityConstraints) {
        Some(l) => l.series()?,
        None => Vec::new(),
    };
    let power = match (model.sections.contains(&Section::Power), find(Section::Power)) {
        (true, None) => return None,
        (_, found) => found.map(|s| s.3.series.clone()),
    };
    let rate = match (model.sections.contains(&Section::Baumgarte), find(Section::Baumgarte)) {
        (true, None) => return None,
        (_, found) => found.map(|s| s.3.series.clone()),
    };
    if model.has_inputs && model.inputs.is_empty() {
        return None;
    }
    let energies = Energies {
        kinetic: kinetic.3.series.clone(),
        potential: potential.3.series.clone(),
        dissipation: find(Section::Dissipation).map_or_else(Series::zero, |s| s.3.series.clone()),
    };
    let derived = match derive(&mut pool, n, energies) {
        Ok(derived) => derived,
        Err(errors) => {
            for e in errors {
                report_physics(model, &pool, &scope, kinetic, &e, cx);
            }
            return None;
        }
    };
    let sources = crate::forces::Sources {
        forces: forces_series.as_deref(),
        power: power.as_ref(),
        inputs: model.has_inputs.then_some(model.inputs.len()),
    };
    let forces = crate::forces::derive(&mut pool, n, &sources);
    let constraints = (!holonomic.is_empty() || !pfaffian.is_empty())
        .then(|| crate::constraints::derive(&mut pool, n, &holonomic, &pfaffian, rate.as_ref()));
    let mut failed = false;
    let forces = match forces {
        Ok(f) => Some(f),
        Err(errors) => {
            failed = true;
            for e in errors {
                report_forces(model, &e, list(Section::Forces), find(Section::Power), cx);
            }
            None
        }
    };
    let constraints = match constraints {
        Some(Ok(c)) => Some(c),
        Some(Err(errors)) => {
            failed = true;
            for e in errors {
                report_constraints(model, &e, list(Section::Constraints), list(Section::VelocityConstraints), cx);
            }
            None
        }
        None => None,
    };
    let forces = forces?;
    if failed {
        return None;
    }
    let analysis = match constraints {
        Some(_) => None,
        None => match crate::linearize::derive(&mut pool, &derived, &forces) {
            Ok(a) => Some(a),
            Err(e) => {
                cx.error(model.decl.name.span(), format!("the derivation stopped: {e}"));
                return None;
            }
        },
    };
    let inputs = if forces.declared_inputs {
        model.inputs.iter().map(|u| u.name.to_string()).collect()
    } else {
        model.coordinates.iter().map(|c| format!("tau_{}", c.name)).collect()
    };
    Some((pool, System { derived, forces, constraints, analysis, inputs }))
}

fn report_forces(
    model: &Model<'_>,
    e: &ForceError,
    forces: Option<&LoweredList<'_>>,
    power: Option<&LoweredSection<'_>>,
    cx: &Ctxt,
) {
    let power_expr = power.map(|p| p.2);
    match e {
        ForceError::PowerNotLinear => cx.error_spanned_by(
            power_expr,
            "the power must be linear in the velocities, P = Q(q, t, u)·q̇, since the generalized forces are \
             Q = ∂P/∂q̇; forces that depend on velocities belong in `forces`",
        ),
        ForceError::PowerStatic => cx.error_spanned_by(
            power_expr,
            "the power has a part without velocities, which does no virtual work: every term of P = Q·q̇ must \
             contain exactly one velocity",
        ),
        ForceError::NotAffine(source) => {
            let message = "the generalized forces must be affine in the inputs, Q = Q₀(q, q̇, t) + B(q, q̇, t) u: an \
                           input enters this expression non-linearly";
            match (source, forces, power_expr) {
                (Source::Entry(i), Some(l), _) => cx.error_spanned_by(l.entries[*i].0, message),
                (_, _, Some(p)) => cx.error_spanned_by(p, message),
                _ => cx.error(model.decl.name.span(), message),
            }
        }
        ForceError::UnusedInput(k) => {
            let u = &model.inputs[*k].name;
            cx.error(
                u.span(),
                format!(
                    "input `{u}` is never used: no generalized force depends on it; apply it in `forces` or `power`, \
                     such as `power: {u} * dot(x)`"
                ),
            );
        }
        ForceError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}

fn report_constraints(
    model: &Model<'_>,
    e: &ConstraintError,
    holonomic: Option<&LoweredList<'_>>,
    pfaffian: Option<&LoweredList<'_>>,
    cx: &Ctxt,
) {
    let count = holonomic.map_or(0, |l| l.entries.len());
    let entry = |k: usize| -> Option<&Expr> {
        if k < count { holonomic.map(|l| l.entries[k].0) } else { pfaffian.map(|l| l.entries[k - count].0) }
    };
    let at = |k: usize, message: &str| match entry(k) {
        Some(expr) => cx.error_spanned_by(expr, message),
        None => cx.error(model.decl.name.span(), message),
    };
    match e {
        ConstraintError::NoCoordinate(k) => at(
            *k,
            "this constraint depends on no coordinate, so it does not restrict the motion: φ(q, t) = 0 must involve \
             the coordinates",
        ),
        ConstraintError::NoVelocity(k) => {
            at(*k, "this velocity constraint depends on no velocity: a condition on positions belongs in `constraints`")
        }
        ConstraintError::NotLinear(k) => {
            at(*k, "a velocity constraint must be linear in the velocities, A(q, t)·q̇ + b(q, t) = 0 (Pfaffian form)")
        }
        ConstraintError::TooMany { constraints } => {
            let n = model.coordinates.len();
            let keyword = holonomic.or(pfaffian).map_or_else(|| model.decl.name.span(), |l| l.keyword.span());
            cx.error(
                keyword,
                format!(
                    "{constraints} constraint{} on {n} coordinate{} leave{} no degree of freedom: declare fewer \
                     constraints than coordinates",
                    if *constraints == 1 { "" } else { "s" },
                    if n == 1 { "" } else { "s" },
                    if *constraints == 1 { "s" } else { "" },
                ),
            );
        }
        ConstraintError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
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
            impl #name<f64> {
                #[allow(dead_code)]
                pub fn new() -> Self { ::core::unimplemented!("this system failed to compile") }
            }
        });
    }
    if n > 0 {
        let nx = 2 * n;
        let vector = quote!(#private::SVector<T, #n>);
        let state = quote!(#private::SVector<T, #nx>);
        out.extend(quote! {
            #[allow(dead_code)]
            impl<T: #private::Real> #name<T> {
                pub const DOF: usize = #n;
                pub fn state(_: #vector, _: #vector) -> #state { ::core::unimplemented!("this system failed to compile") }
                pub fn split_state(_: &#state) -> (#vector, #vector) { ::core::unimplemented!("this system failed to compile") }
            }
        });
    }
    if n > 0 {
        out.extend(stub_traits(model, krate, n));
    }
    out
}

/// Whether a syntax node mentions the identifier `t`, the stub's guess of a time-varying system.
fn mentions_time(tokens: TokenStream) -> bool {
    tokens.into_iter().any(|tree| match tree {
        proc_macro2::TokenTree::Ident(i) => i == "t",
        proc_macro2::TokenTree::Group(g) => mentions_time(g.stream()),
        _ => false,
    })
}

/// The stub's trait implementations, with the sizes the real ones would have: the inputs as declared, the
/// constraints as listed, `TimeVaryingLagrangian` when an energy or a `let` mentions `t`.
fn stub_traits(model: &Model<'_>, krate: &TokenStream, n: usize) -> TokenStream {
    let private = quote!(#krate::__private);
    let name = &model.decl.name;
    let nx = 2 * n;
    let names: Vec<String> = model.coordinates.iter().map(|c| c.name.to_string()).collect();
    let states: Vec<String> = names.iter().cloned().chain(names.iter().map(|c| format!("dot({c})"))).collect();
    let inputs: Vec<String> = if model.has_inputs && !model.inputs.is_empty() {
        model.inputs.iter().map(|u| u.name.to_string()).collect()
    } else {
        names.iter().map(|c| format!("tau_{c}")).collect()
    };
    let nu = inputs.len();
    let (mut time_varying, mut constraints) = (false, 0usize);
    for item in &model.body {
        match item {
            BodyItem::Let(l) => time_varying |= mentions_time(quote::ToTokens::to_token_stream(&l.expr)),
            BodyItem::Expr { section: Section::Kinetic | Section::Potential | Section::Dissipation, expr, .. } => {
                time_varying |= mentions_time(quote::ToTokens::to_token_stream(*expr));
            }
            BodyItem::List { section: Section::Constraints | Section::VelocityConstraints, exprs, .. } => {
                constraints += exprs.len();
            }
            BodyItem::Expr { .. } | BodyItem::List { .. } => {}
        }
    }
    let vector = quote!(#private::SVector<T, #n>);
    let matrix = quote!(#private::SMatrix<T, #n, #n>);
    let uvector = quote!(#private::SVector<T, #nu>);
    let never = quote!(::core::unimplemented!("this system failed to compile"));
    let lagrangian = if time_varying {
        quote! {
            impl<T: #private::Real> #private::TimeVaryingLagrangian<#n> for #name<T> {
                type Scalar = T;
                const COORDINATES: [&'static str; #n] = [#(#names),*];
                fn mass_matrix(&self, _: T, _: &#vector) -> #matrix { #never }
                fn coriolis_matrix(&self, _: T, _: &#vector, _: &#vector) -> #matrix { #never }
                fn coriolis_vector(&self, _: T, _: &#vector, _: &#vector) -> #vector { #never }
                fn explicit_momentum_rate(&self, _: T, _: &#vector, _: &#vector) -> #vector { #never }
                fn gravity(&self, _: T, _: &#vector) -> #vector { #never }
                fn dissipation_function(&self, _: T, _: &#vector, _: &#vector) -> T { #never }
                fn dissipation_force(&self, _: T, _: &#vector, _: &#vector) -> #vector { #never }
                fn kinetic_energy(&self, _: T, _: &#vector, _: &#vector) -> T { #never }
                fn potential_energy(&self, _: T, _: &#vector) -> T { #never }
                fn energy_function(&self, _: T, _: &#vector, _: &#vector) -> T { #never }
                fn mass_matrix_and_bias(&self, _: T, _: &#vector, _: &#vector) -> (#matrix, #vector) { #never }
            }
        }
    } else {
        quote! {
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
        }
    };
    let analysis = if constraints > 0 {
        let k = constraints;
        let kvector = quote!(#private::SVector<T, #k>);
        let texts = vec![String::new(); k];
        quote! {
            impl<T: #private::Real> #private::Constrained<#n, #nx, #nu, #k> for #name<T> {
                const CONSTRAINTS: [&'static str; #k] = [#(#texts),*];
                const HOLONOMIC: usize = 0;
                fn inertia(&self, _: T, _: &#vector) -> #matrix { #never }
                fn constraint_residual(&self, _: T, _: &#vector) -> #kvector { #never }
                fn constraint_velocity(&self, _: T, _: &#vector, _: &#vector) -> #kvector { #never }
                fn constraint_jacobian(&self, _: T, _: &#vector) -> #private::SMatrix<T, #k, #n> { #never }
                fn constraint_bias(&self, _: T, _: &#vector, _: &#vector) -> #kvector { #never }
                fn stabilization_rate(&self) -> T { #never }
                fn constrained_dynamics(&self, _: T, _: &#vector, _: &#vector, _: &#uvector) -> #private::Result<#private::ConstrainedAcceleration<T, #n, #k>, #private::DynamicsError> { #never }
            }
        }
    } else {
        quote! {
            impl<T: #private::Real> #private::Linearize<#n, #nx, #nu> for #name<T> {
                fn residual(&self, _: T, _: &#vector, _: &#vector, _: &#vector, _: &#uvector) -> #vector { #never }
                fn residual_jacobians(&self, _: T, _: &#vector, _: &#vector, _: &#vector, _: &#uvector) -> #private::ResidualJacobians<T, #n, #nu> { #never }
            }
            impl<T: #private::Real> #private::Hamiltonian<#n, #nx, #nu> for #name<T> {
                const CANONICAL_STATES: [&'static str; #nx] = [#(#states),*];
                fn momenta(&self, _: T, _: &#vector, _: &#vector) -> #vector { #never }
                fn momentum_map(&self, _: T, _: &#vector) -> (#matrix, #vector) { #never }
                fn lagrangian(&self, _: T, _: &#vector, _: &#vector) -> T { #never }
                fn canonical_force(&self, _: T, _: &#vector, _: &#vector, _: &#uvector) -> #vector { #never }
            }
        }
    };
    quote! {
        #lagrangian
        impl<T: #private::Real> #private::FirstOrderSystem<#nx, #nu> for #name<T> {
            type Scalar = T;
            const STATES: [&'static str; #nx] = [#(#states),*];
            const INPUTS: [&'static str; #nu] = [#(#inputs),*];
            fn rhs(&self, _: T, _: &#private::SVector<T, #nx>, _: &#uvector) -> #private::Result<#private::SVector<T, #nx>, #private::DynamicsError> { #never }
        }
        impl<T: #private::Real> #private::Actuated<#n, #nx, #nu> for #name<T> {
            fn generalized_force(&self, _: T, _: &#vector, _: &#vector, _: &#uvector) -> #vector { #never }
            fn input_matrix(&self, _: T, _: &#vector, _: &#vector) -> #private::SMatrix<T, #n, #nu> { #never }
            fn unactuated_force(&self, _: T, _: &#vector, _: &#vector) -> #vector { #never }
        }
        #analysis
    }
}
