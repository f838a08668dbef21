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
/// one mask beside the four results; `None` when the program selects with `if` or calls a function of two or
/// three arguments (`powf`, `atan2`, `min`, `max`, `clamp`), which have no lane form.
///
/// The statements are the scalar ones in the lanes `L` of the function's generic parameter ([`lane_statements`]):
/// every local is `L`, the parameters are widened as they are loaded, the constants are made in `L`, and each call
/// goes to the runtime's `LaneMath`, which applies the scalar code's function on each lane.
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
/// `__private::ComplexField::f` or `__private::RealField::f` becomes `__private::LaneMath::f` and each of the
/// runtime's `__private::sin_cos`, `sin` and `cos` becomes `__private::LaneMath::runtime_sin_cos` (and so on).
/// `None` when a statement branches (`if`), as a selection does, or calls a function of several arguments.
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
            TokenTree::Ident(word) if word == "if" => return None,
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
                    "ComplexField" | "RealField" => {
                        let several = ["powf", "atan2", "min", "max", "clamp"];
                        if matches!(tokens.get(i + 3), Some(TokenTree::Ident(f)) if several.iter().any(|s| f == s)) {
                            return None;
                        }
                        out.push(TokenTree::Ident(Ident::new("LaneMath", span)));
                    }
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
