//! The messages of `control_system!` for a derivation that failed: where an input enters non-linearly, too many
//! brackets, expression swell.

use super::check::Model;
use super::lie::LieError;
use super::locate;
use super::sections::MAX_BRACKETS;
use crate::ctxt::Ctxt;
use crate::symbolic::Pool;

/// Reports one derivation error at the token it concerns.
pub(super) fn report(
    model: &Model<'_>,
    pool: &mut Pool,
    scope: &crate::front::scope::Scope,
    exprs: &[syn::Expr],
    e: &LieError,
    cx: &Ctxt,
) {
    let names = |list: &[usize]| -> String {
        let names: Vec<String> = list.iter().map(|&k| model.inputs[k].name.to_string()).collect();
        let plural = if names.len() == 1 { "input" } else { "inputs" };
        format!("{plural} {}", crate::ctxt::name_list(&names))
    };
    match e {
        LieError::NotAffine { state, inputs } => {
            let Some(expr) = exprs.get(*state) else { return };
            let (at, inputs) = locate::locate_nonlinear(pool, scope, model.inputs.len(), expr)
                .map_or_else(|| (expr, inputs.clone()), |(at, found)| (at, found));
            let verb = if inputs.len() == 1 { "enters" } else { "enter" };
            let through = match at {
                syn::Expr::Path(p) => p.path.get_ident().filter(|i| scope.lookup_let(&i.to_string()).is_some()),
                _ => None,
            }
            .map(|binding| format!(" (through `{binding}`)"))
            .unwrap_or_default();
            cx.error_spanned_by(
                at,
                format!(
                    "`brackets` needs dynamics affine in the inputs, ẋ = f₀(x) + Σₖ gₖ(x) uₖ, but the {} {verb} the \
                     derivative of `{}` non-linearly here{through}",
                    names(&inputs),
                    model.states[*state].name
                ),
            );
        }
        LieError::TooManyBrackets(count) => {
            let Some((keyword, length)) = model.brackets else { return };
            cx.error(
                keyword.span(),
                format!(
                    "the brackets up to length {length} number {count}, more than the limit of {MAX_BRACKETS}: \
                     request a shorter length"
                ),
            );
        }
        LieError::Symbolic(e) => cx.error(model.decl.name.span(), format!("the derivation stopped: {e}")),
    }
}
