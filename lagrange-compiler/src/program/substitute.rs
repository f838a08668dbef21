//! Substitution in a program: the same outputs with some variables replaced by other nodes of the program, as the
//! accelerations of the residual's Jacobians become the forward dynamics' q̈ in one function.
//!
//! Invariants: only the nodes the outputs reach are rebuilt, in the program's topological order, each through
//! [`Program::push`], so the rebuilt nodes are hash-consed with the rest and a node that reads no replaced
//! variable is itself, unchanged; a replacement node must not read the variable it replaces (it is not
//! substituted again).

use super::{Node, NodeId, Program, operands};
use crate::symbolic::Var;

/// The outputs with every variable `v` for which `replace(v)` is `Some(node)` read as that node.
pub(crate) fn substitute(
    program: &mut Program,
    outputs: &[NodeId],
    replace: &dyn Fn(Var) -> Option<NodeId>,
) -> Vec<NodeId> {
    let live = program.reachable(outputs);
    let mut image: Vec<NodeId> = (0..live.len()).map(NodeId::from_index).collect();
    for i in 0..live.len() {
        if !live[i] {
            continue;
        }
        let node = program.node(NodeId::from_index(i));
        if let Node::Var(v) = node {
            if let Some(to) = replace(v) {
                image[i] = to;
            }
            continue;
        }
        let changed = operands(node).into_iter().any(|o| image[o.index()] != o);
        if changed {
            image[i] = program.push(with_operands(node, &|o| image[o.index()]));
        }
    }
    outputs.iter().map(|o| image[o.index()]).collect()
}

/// The node with each operand `o` replaced by `f(o)`.
fn with_operands(node: Node, f: &dyn Fn(NodeId) -> NodeId) -> Node {
    match node {
        Node::Var(_) | Node::Const(_) => node,
        Node::Add(a, b) => Node::Add(f(a), f(b)),
        Node::Sub(a, b) => Node::Sub(f(a), f(b)),
        Node::Mul(a, b) => Node::Mul(f(a), f(b)),
        Node::Div(a, b) => Node::Div(f(a), f(b)),
        Node::Powf(a, b) => Node::Powf(f(a), f(b)),
        Node::Atan2(a, b) => Node::Atan2(f(a), f(b)),
        Node::Min(a, b) => Node::Min(f(a), f(b)),
        Node::Max(a, b) => Node::Max(f(a), f(b)),
        Node::Neg(a) => Node::Neg(f(a)),
        Node::Sin(a) => Node::Sin(f(a)),
        Node::Cos(a) => Node::Cos(f(a)),
        Node::Tan(a) => Node::Tan(f(a)),
        Node::Exp(a) => Node::Exp(f(a)),
        Node::Ln(a) => Node::Ln(f(a)),
        Node::Sqrt(a) => Node::Sqrt(f(a)),
        Node::Powi(a, k) => Node::Powi(f(a), k),
        Node::Abs(a) => Node::Abs(f(a)),
        Node::Signum(a) => Node::Signum(f(a)),
        Node::Asin(a) => Node::Asin(f(a)),
        Node::Acos(a) => Node::Acos(f(a)),
        Node::Clamp(a, b, c) => Node::Clamp(f(a), f(b), f(c)),
        Node::Select { strict, d, then, otherwise } => {
            Node::Select { strict, d: f(d), then: f(then), otherwise: f(otherwise) }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x·a + a with a replaced by y + 1 evaluates as x·(y + 1) + (y + 1), and a node without a is left as it is.
    #[test]
    fn replaces_a_variable_by_a_node() {
        let mut p = Program::default();
        let (x, y, a) =
            (p.push(Node::Var(Var::coord(0))), p.push(Node::Var(Var::coord(1))), p.push(Node::Var(Var::acc(0))));
        let xa = p.push(Node::Mul(x, a));
        let out = p.push(Node::Add(xa, a));
        let sin_x = p.push(Node::Sin(x));
        let one = p.constant(1.0);
        let y1 = p.push(Node::Add(y, one));
        let replaced = substitute(&mut p, &[out, sin_x], &|v| (v == Var::acc(0)).then_some(y1));
        assert_eq!(replaced[1], sin_x);
        let env = |v: Var| {
            if v == Var::coord(0) {
                2.0
            } else if v == Var::coord(1) {
                3.0
            } else {
                f64::NAN
            }
        };
        assert_eq!(p.eval(&replaced[..1], &env), vec![2.0 * 4.0 + 4.0]);
    }
}
