//! The Rust of the non-smooth and inverse trigonometric nodes, through the scalar traits of the runtime's path.

use super::{Node, NodeId};

/// The Rust expression of a node of the non-smooth or inverse trigonometric functions, calling the scalar trait
/// through the runtime's `private` path, with the locals of its operands given by `operand`; `None` for the
/// other nodes, which the emission writes itself.
pub(crate) fn nonsmooth_expression(
    node: Node,
    private: &proc_macro2::TokenStream,
    operand: &dyn Fn(NodeId) -> proc_macro2::Ident,
) -> Option<proc_macro2::TokenStream> {
    use quote::quote;
    let o = operand;
    Some(match node {
        Node::Abs(a) => {
            let a = o(a);
            quote!(#private::ComplexField::abs(#a))
        }
        Node::Signum(a) => {
            let a = o(a);
            quote!(#private::ComplexField::signum(#a))
        }
        Node::Asin(a) => {
            let a = o(a);
            quote!(#private::ComplexField::asin(#a))
        }
        Node::Acos(a) => {
            let a = o(a);
            quote!(#private::ComplexField::acos(#a))
        }
        Node::Atan2(y, x) => {
            let (y, x) = (o(y), o(x));
            quote!(#private::RealField::atan2(#y, #x))
        }
        Node::Min(a, b) => {
            let (a, b) = (o(a), o(b));
            quote!(#private::RealField::min(#a, #b))
        }
        Node::Max(a, b) => {
            let (a, b) = (o(a), o(b));
            quote!(#private::RealField::max(#a, #b))
        }
        Node::Clamp(x, lo, hi) => {
            let (x, lo, hi) = (o(x), o(lo), o(hi));
            quote!(#private::RealField::clamp(#x, #lo, #hi))
        }
        Node::Select { strict, d, then, otherwise } => {
            // The generated code is generic over the scalar `T`, which is `PartialOrd` as every `RealField` is.
            let (d, a, b) = (o(d), o(then), o(otherwise));
            let zero = quote!(#private::constant::<T>(0.0));
            if strict { quote!(if #d > #zero { #a } else { #b }) } else { quote!(if #d >= #zero { #a } else { #b }) }
        }
        _ => return None,
    })
}
