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
/// one mask beside the four results; `None` when the program selects with `if`, which has no lane form.
///
/// The statements are the scalar ones with their calls renamed to the runtime's `LaneMath` ([`lane_statements`]),
/// under `type T = f64`: parameters and constants stay `f64`, everything that reads q, q̇ or τ becomes lanes by
/// the mixed arithmetic of `F64x4`, and a long body's grouped declarations leave their types to inference.
pub(crate) fn forward_lanes_body(
    private: &TokenStream,
    n: usize,
    prefix: TokenStream,
    statements: TokenStream,
    values: &[Ident],
    unchecked: &[Var],
) -> Option<Group> {
    let statements = lane_statements(statements)?;
    let (x, rest) = values.split_at(n);
    let (left, right) = rest.split_at(n);
    let (q, qd, tau) = (arg("q"), arg("qd"), arg("tau"));
    let resolution = Local::Resolution.ident();
    let tests = left.iter().zip(right).map(|(l, r)| quote!(#private::lanes_gt(#l, #resolution * #r)));
    let unchecked = unchecked.iter().filter_map(|v| match *v {
        Var::Coord(i) => Some((&q, usize::from(i))),
        Var::Vel(i) => Some((&qd, usize::from(i))),
        Var::Force(i) => Some((&tau, usize::from(i))),
        _ => None,
    });
    let unchecked = unchecked.map(|(v, i)| quote!(#v[#i]));
    let lanes = x.iter().map(|x| quote!(#private::IntoLanes::lanes(#x)));
    let finite = quote!(#private::lanes_all_finite([#(#lanes,)* #(#unchecked,)*]));
    let lanes = x.iter().map(|x| quote!(#private::IntoLanes::lanes(#x)));
    let tail = quote! {
        let #resolution: T = #private::pivot_resolution::<T>(#n);
        #private::LaneForward {
            accelerations: #private::SVector::<#private::F64x4, #n>::from_array_storage(
                #private::ArrayStorage([[#(#lanes,)*]]),
            ),
            ok: #(#tests &)* #finite,
        }
    };
    let mut opening = quote!(
        #[allow(dead_code)]
        type T = f64;
    );
    opening.extend(prefix);
    Some(block(opening, statements, tail))
}

/// The scalar statements of a function as lane statements: each call of `__private::ComplexField::f`,
/// `__private::RealField::f` becomes `__private::LaneMath::f` and each of the runtime's `__private::sin_cos`,
/// `sin` and `cos` becomes `__private::LaneMath::runtime_sin_cos` (and so on), the functions the scalar code calls
/// applied on each lane; a long body's grouped declarations `let (a, b, …): (T, T, …);` lose their types, which
/// are `f64` or lanes by what each local is assigned. `None` when a statement branches (`if`), as a selection does.
fn lane_statements(statements: TokenStream) -> Option<TokenStream> {
    use proc_macro2::{Delimiter, Spacing, TokenTree};
    let tokens: Vec<TokenTree> = statements.into_iter().collect();
    let mut out: Vec<TokenTree> = Vec::with_capacity(tokens.len());
    let is_punct = |t: Option<&TokenTree>, c: char| matches!(t, Some(TokenTree::Punct(p)) if p.as_char() == c);
    let mut i = 0;
    while i < tokens.len() {
        let token = &tokens[i];
        match token {
            TokenTree::Ident(word) if word == "if" => return None,
            TokenTree::Group(g) => {
                let inner = lane_statements(g.stream())?;
                let mut group = Group::new(g.delimiter(), inner);
                group.set_span(g.span());
                out.push(TokenTree::Group(group));
            }
            // `__private :: name`: the path of every call generated code makes into the runtime.
            TokenTree::Ident(word)
                if word == "__private" && is_punct(tokens.get(i + 1), ':') && is_punct(tokens.get(i + 2), ':') =>
            {
                out.extend(tokens[i..i + 3].iter().cloned());
                i += 3;
                let Some(TokenTree::Ident(name)) = tokens.get(i) else { continue };
                let span = name.span();
                let lane_math = TokenTree::Ident(Ident::new("LaneMath", span));
                let name_str = name.to_string();
                match name_str.as_str() {
                    "ComplexField" | "RealField" => out.push(lane_math),
                    "sin_cos" | "sin" | "cos" => {
                        out.push(lane_math);
                        out.push(TokenTree::Punct(proc_macro2::Punct::new(':', Spacing::Joint)));
                        out.push(TokenTree::Punct(proc_macro2::Punct::new(':', Spacing::Alone)));
                        out.push(TokenTree::Ident(Ident::new(&format!("runtime_{name_str}"), span)));
                    }
                    _ => out.push(TokenTree::Ident(name.clone())),
                }
            }
            // `let ( … ) : ( T , … ) ;`, a grouped declaration: its type is dropped.
            TokenTree::Ident(word)
                if word == "let"
                    && matches!(tokens.get(i + 1), Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Parenthesis)
                    && is_punct(tokens.get(i + 2), ':')
                    && matches!(tokens.get(i + 3), Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Parenthesis) =>
            {
                out.extend(tokens[i..i + 2].iter().cloned());
                i += 4;
                continue;
            }
            other => out.push(other.clone()),
        }
        i += 1;
    }
    Some(out.into_iter().collect())
}
