//! The unrolled forward dynamics every mechanical macro emits: the body that tests each pivot of the program's
//! LDLᵀ solve and the result's finiteness, calling out of line only on a failure.
//!
//! Invariants: the body returns `Ok` only of a finite q̈ whose every pivot passed `check_pivot`'s resolution, and
//! every error names the coordinate of the failing pivot or the non-finite input.

use proc_macro2::{Group, Ident, TokenStream};
use quote::quote;

use crate::emit::load::Names;
use crate::emit::table::Local;
use crate::emit::{arg, block};
use crate::program::NodeId;
use crate::symbolic::{Names as _, Var};

/// The largest number of coordinates for which forward dynamics is emitted with an unrolled LDLᵀ solve; beyond it
/// the runtime's Cholesky loop is used, since unrolled code grows as n³.
pub(crate) const MAX_UNROLLED_SOLVE: usize = 16;

/// Up to this many coordinates forward dynamics joins all its tests into one branch; beyond, each pivot has its
/// own (see [`forward_body`]).
const JOINED_TESTS: usize = 2;

/// The body of the unrolled forward dynamics: the program, each pivot tested against the resolution of
/// `check_pivot`, and the result tested finite together with the inputs in `unchecked`; only a failure calls out of
/// line (`forward_error`, `pivot_error`, `non_finite_error`), where the cause is sorted out, a non-finite input
/// named first since it spoils what follows.
///
/// Every input not in `unchecked` makes the result non-finite, or a pivot test fail, whenever it is non-finite
/// (`crate::program::finiteness::uncovered`), so testing the result tests it too; before, every input was tested on entry.
/// Up to [`JOINED_TESTS`] coordinates all the tests are one branch with one small call site: the double pendulum's
/// forward dynamics then inlines into its caller, and takes 15.7 ns against 17.4 ns with a branch per test and
/// 15.5 ns for a hand-written version with the same trigonometry and only a determinant test (interleaved runs of
/// one binary). For more coordinates one joined branch keeps every pivot live to the end and was slower (the
/// four-link chain by 11 %, the UR5 by 8 %), so each pivot keeps its own branch there.
pub(crate) fn forward_body(
    private: &TokenStream,
    names: &Names<'_>,
    n: usize,
    prefix: TokenStream,
    statements: TokenStream,
    values: &[Ident],
    unchecked: &[Var],
) -> Group {
    // The outputs are q̈, then the left sides of the pivot tests, then their right sides.
    let (x, rest) = values.split_at(n);
    let (left, right) = rest.split_at(n);
    let (q, qd, tau) = (arg("q"), arg("qd"), arg("tau"));
    let value = crate::emit::table::vector(private, x);
    let resolution = Local::Resolution.ident();
    // NaN fails a pivot test, comparing as unordered; `abs` is not needed, since with the earlier pivots positive
    // d_k ≤ m_kk, so a negative m_kk fails too.
    let tests = left.iter().zip(right).map(|(l, r)| quote!(#private::PartialOrd::gt(&#l, &(#resolution * #r))));
    let coordinates = (0..n).map(|k| names.variables.name(Var::coord(k)));
    let divisors = (0..n).map(|k| match crate::program::pivot_divisor(n, k) {
        Some(j) => quote!(#private::Some(#j)),
        None => quote!(#private::None),
    });
    let solved = Local::Solved.ident();
    let unchecked = unchecked.iter().filter_map(|v| match *v {
        Var::Coord(i) => Some((&q, usize::from(i))),
        Var::Vel(i) => Some((&qd, usize::from(i))),
        Var::Force(i) => Some((&tau, usize::from(i))),
        _ => None,
    });
    let unchecked = unchecked.map(|(v, i)| quote!(#v[#i]));
    let finite = quote!(#private::all_finite([#(#x,)* #(#unchecked,)*]));
    let tail = if n <= JOINED_TESTS {
        quote! {
            let #resolution: T = #private::pivot_resolution::<T>(#n);
            let #solved = #value;
            if !(#(#tests &)* #finite) {
                return #private::Err(#private::forward_error(
                    #private::ForwardFailure {
                        q: #q,
                        qd: #qd,
                        tau: #tau,
                        pivots: [#(#left,)*],
                        diagonals: [#(#right,)*],
                        divisors: [#(#divisors,)*],
                        coordinates: &[#(#coordinates,)*],
                        result: &#solved,
                    },
                ));
            }
            #private::Ok(#solved)
        }
    } else {
        let checks = left.iter().zip(right).enumerate().map(|(k, (l, r))| {
            let coordinate = names.variables.name(Var::coord(k));
            let pivot = match crate::program::pivot_divisor(n, k) {
                Some(j) => {
                    let divisor = &left[j];
                    quote!(#l / #divisor)
                }
                None => quote!(#l),
            };
            quote! {
                if !#private::PartialOrd::gt(&#l, &(#resolution * #r)) {
                    return #private::Err(#private::pivot_error(#q, #qd, #tau, #k, #coordinate, #pivot));
                }
            }
        });
        quote! {
            let #resolution: T = #private::pivot_resolution::<T>(#n);
            #(#checks)*
            let #solved = #value;
            if !#finite {
                return #private::Err(#private::non_finite_error(#q, #qd, #tau, &#solved));
            }
            #private::Ok(#solved)
        }
    };
    block(prefix, statements, tail)
}

/// The inputs of forward dynamics (q, q̇, τ) whose finiteness its result does not show, for [`forward_body`].
pub(crate) fn unchecked_inputs(program: &crate::program::Program, solved: &[NodeId], n: usize) -> Vec<Var> {
    let inputs: Vec<Var> = (0..n).flat_map(|i| [Var::coord(i), Var::vel(i), Var::force(i)]).collect();
    crate::program::finiteness::uncovered(program, solved, &inputs)
}

/// The body of the lane forward dynamics (`ForwardLanes::forward_dynamics_lanes` of the runtime's `lanes`): the
/// statements of [`forward_body`] on four lanes, and instead of its branches, the same tests per lane joined into
/// one mask beside the four results. Every program the mechanical macros emit has one: the smooth functions, the
/// non-smooth ones (`abs`, `signum`, `min`, `max`, `clamp`), `atan2`, `asin`, `acos`, `powf` and the piecewise
/// `if`; `None` only for a statement of a form the emission does not write (see [`lane_statements`]).
///
/// The statements are the scalar ones in the lanes `L` of the function's generic parameter ([`lane_statements`]):
/// every local is `L`, the parameters are widened as they are loaded, the constants are made in `L`, each call
/// goes to the runtime's `LaneMath`, which applies the scalar code's function on each lane, and each selection
/// `if d > 0 { a } else { b }` becomes the runtime's `Lanes::select_gt(d, 0, a, b)`, which picks `a` or `b` per
/// lane. The scalar code computes both branches before its `if` (each is a statement of its own), so the lanes
/// compute what it computes: a branch a lane does not select may be NaN or infinite there without reaching that
/// lane's result, and the finiteness test sees only the results, as the scalar one does.
pub(crate) fn forward_lanes_body(
    private: &TokenStream,
    n: usize,
    prefix: TokenStream,
    statements: TokenStream,
    values: &[Ident],
    unchecked: &[Var],
) -> Option<Group> {
    let statements = lane_statements(private, statements)?;
    let (x, rest) = values.split_at(n);
    let (left, right) = rest.split_at(n);
    let (q, qd, tau) = (arg("q"), arg("qd"), arg("tau"));
    let resolution = Local::Resolution.ident();
    let tests = left.iter().zip(right).map(|(l, r)| quote!(#private::Lanes::gt(#l, #resolution * #r)));
    let unchecked = unchecked.iter().filter_map(|v| match *v {
        Var::Coord(i) => Some((&q, usize::from(i))),
        Var::Vel(i) => Some((&qd, usize::from(i))),
        Var::Force(i) => Some((&tau, usize::from(i))),
        _ => None,
    });
    let unchecked = unchecked.map(|(v, i)| quote!(#v[#i]));
    let finite = quote!(#private::lanes_all_finite::<L, _>([#(#x,)* #(#unchecked,)*]));
    let tail = quote! {
        let #resolution: L = <L as #private::Lanes>::splat(#private::pivot_resolution::<f64>(#n));
        #private::LaneForward {
            accelerations: #private::SVector::<L, #n>::from_array_storage(#private::ArrayStorage([[#(#x,)*]])),
            ok: #(#tests &)* #finite,
        }
    };
    Some(block(prefix, statements, tail))
}

/// The scalar statements of a function as lane statements in `L`: the scalar type `T` becomes `L` (in typed
/// constants and a long body's grouped declarations), each parameter load `self.p` becomes `Lanes::splat(self.p)`,
/// `__private::constant::<T>(c)` becomes `__private::lanes_constant::<L>(c)`, each call of
/// `__private::ComplexField::f` or `__private::RealField::f` becomes `__private::LaneMath::f` (of one, two or three
/// arguments), each of the runtime's `__private::sin_cos`, `sin` and `cos` becomes
/// `__private::LaneMath::runtime_sin_cos` (and so on), and each selection `if d > c { a } else { b }` (or `>=`)
/// becomes `__private::Lanes::select_gt(d, c, a, b)` (or `select_ge`) ([`selection`]).
///
/// `None` for an `if` of another shape than the selection's, which the emission does not write.
fn lane_statements(private: &TokenStream, statements: TokenStream) -> Option<TokenStream> {
    use proc_macro2::{Punct, Spacing, TokenTree};
    let tokens: Vec<TokenTree> = statements.into_iter().collect();
    let mut out: Vec<TokenTree> = Vec::with_capacity(tokens.len());
    let is_punct = |t: Option<&TokenTree>, c: char| matches!(t, Some(TokenTree::Punct(p)) if p.as_char() == c);
    let path = |out: &mut Vec<TokenTree>| {
        out.push(TokenTree::Punct(Punct::new(':', Spacing::Joint)));
        out.push(TokenTree::Punct(Punct::new(':', Spacing::Alone)));
    };
    let mut i = 0;
    while i < tokens.len() {
        match &tokens[i] {
            TokenTree::Ident(word) if word == "if" => {
                let (select, used) = selection(private, &tokens[i..])?;
                out.extend(select);
                i += used;
                continue;
            }
            TokenTree::Ident(word) if word == "T" => out.push(TokenTree::Ident(Ident::new("L", word.span()))),
            TokenTree::Group(g) => {
                let mut group = Group::new(g.delimiter(), lane_statements(private, g.stream())?);
                group.set_span(g.span());
                out.push(TokenTree::Group(group));
            }
            // `self . p`, a parameter's load: widened to every lane.
            TokenTree::Ident(word) if word == "self" && is_punct(tokens.get(i + 1), '.') => {
                let field = tokens.get(i + 2)?;
                let load: TokenStream = [tokens[i].clone(), tokens[i + 1].clone(), field.clone()].into_iter().collect();
                out.extend(quote!(<L as #private::Lanes>::splat(#load)));
                i += 3;
                continue;
            }
            // `__private :: name`: the path of every call generated code makes into the runtime.
            TokenTree::Ident(word)
                if word == "__private" && is_punct(tokens.get(i + 1), ':') && is_punct(tokens.get(i + 2), ':') =>
            {
                out.extend(tokens[i..i + 3].iter().cloned());
                i += 3;
                let Some(TokenTree::Ident(name)) = tokens.get(i) else { continue };
                let span = name.span();
                let name_str = name.to_string();
                match name_str.as_str() {
                    "ComplexField" | "RealField" => out.push(TokenTree::Ident(Ident::new("LaneMath", span))),
                    "sin_cos" | "sin" | "cos" => {
                        out.push(TokenTree::Ident(Ident::new("LaneMath", span)));
                        path(&mut out);
                        out.push(TokenTree::Ident(Ident::new(&format!("runtime_{name_str}"), span)));
                    }
                    "constant" => out.push(TokenTree::Ident(Ident::new("lanes_constant", span))),
                    _ => out.push(TokenTree::Ident(name.clone())),
                }
            }
            other => out.push(other.clone()),
        }
        i += 1;
    }
    Some(out.into_iter().collect())
}

/// The selection `if d > c { a } else { b }` (or `>=`) at the start of `tokens`, as the program's `Select` writes
/// it, as the lane call `__private::Lanes::select_gt(d, c, a, b)` (or `select_ge`) with each part in lanes, and
/// the number of tokens it took; `None` for an `if` of another shape.
///
/// The condition's left side is the local of the difference, one token, so the first `>` is the comparison (the
/// right side, a constant, has `>` of its own in `constant::<T>`).
fn selection(private: &TokenStream, tokens: &[proc_macro2::TokenTree]) -> Option<(TokenStream, usize)> {
    use proc_macro2::{Delimiter, Spacing, TokenTree};
    let brace = |t: Option<&TokenTree>| match t {
        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Brace => Some(g.stream()),
        _ => None,
    };
    let then_at = tokens.iter().position(|t| brace(Some(t)).is_some())?;
    let condition = &tokens[1..then_at];
    let then = brace(tokens.get(then_at))?;
    if !matches!(tokens.get(then_at + 1), Some(TokenTree::Ident(e)) if e == "else") {
        return None;
    }
    let otherwise = brace(tokens.get(then_at + 2))?;
    let op = condition.iter().position(|t| matches!(t, TokenTree::Punct(p) if p.as_char() == '>'))?;
    let or_equal = matches!(&condition[op], TokenTree::Punct(p) if p.spacing() == Spacing::Joint)
        && matches!(condition.get(op + 1), Some(TokenTree::Punct(p)) if p.as_char() == '=');
    let right_at = if or_equal { op + 2 } else { op + 1 };
    let lanes = |part: &[TokenTree]| lane_statements(private, part.iter().cloned().collect());
    let (d, c) = (lanes(&condition[..op])?, lanes(&condition[right_at..])?);
    let (a, b) = (lane_statements(private, then)?, lane_statements(private, otherwise)?);
    let select = if or_equal { quote!(select_ge) } else { quote!(select_gt) };
    Some((quote!(#private::Lanes::#select(#d, #c, #a, #b)), then_at + 3))
}

/// `impl ActuatedLanes<N, 2N, NU> for Name<f64>`: the generalized force Q(q, q̇, u) of a time-invariant system on
/// four lanes, its `statements` (those of `Actuated::generalized_force`) rewritten by [`lane_statements`], the
/// vector of `values` its result; `None` only where [`lane_statements`] is.
///
/// A declaration's non-smooth functions are in its forces (the energies must be twice differentiable), so this is
/// what gives a system with Coulomb friction, a saturated spring or walls its whole dynamics on lanes.
pub(crate) fn actuated_lanes(
    private: &TokenStream,
    name: &Ident,
    (n, nu): (usize, usize),
    statements: TokenStream,
    values: &[Ident],
) -> Option<TokenStream> {
    let statements = lane_statements(private, statements)?;
    let (q, qd, u) = (arg("q"), arg("qd"), arg("u"));
    let nx = 2 * n;
    let lanes = |k: usize| quote!(#private::SVector<L, #k>);
    let (vn, vu) = (lanes(n), lanes(nu));
    // The statements are those of the scalar generalized force, whose literals are linted there already.
    Some(quote! {
        #[allow(clippy::approx_constant, clippy::excessive_precision)]
        impl #private::ActuatedLanes<#n, #nx, #nu> for #name<f64> {
            #[cfg_attr(debug_assertions, inline)]
            #[cfg_attr(not(debug_assertions), inline(always))]
            fn generalized_force_lanes<L: #private::Lanes>(&self, #q: &#vn, #qd: &#vn, #u: &#vu) -> #vn {
                let _ = (#q, #qd, #u);
                #statements
                #private::SVector::<L, #n>::from_array_storage(#private::ArrayStorage([[#(#values,)*]]))
            }
        }
    })
}
