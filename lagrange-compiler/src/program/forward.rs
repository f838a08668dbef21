//! Forward-mode differentiation in a program: the directional derivative of some outputs, given the derivative of
//! each variable, as new nodes of the same program.
//!
//! Invariants: only the nodes the outputs reach are differentiated, in topological order, each derivative built
//! through [`Program::push`] (so structural zeros fold away and equal derivatives are one node); a node whose
//! operands have zero derivative has zero derivative, and no node is built for it. A non-smooth node is
//! differentiated by its branch (`|a|′ = sign(a) a′`, the derivative of a selection is the selection of the
//! derivatives), as the symbolic engine does.

use super::{Node, NodeId, Program, operands};
use crate::symbolic::Var;

/// The derivatives of `outputs` along the direction in which each variable `v` changes at the rate `seed(v)`
/// (`None`: the variable is held fixed).
pub(crate) fn tangent(program: &mut Program, outputs: &[NodeId], seed: &dyn Fn(Var) -> Option<NodeId>) -> Vec<NodeId> {
    let live = program.reachable(outputs);
    let mut rate: Vec<Option<NodeId>> = vec![None; live.len()];
    for i in 0..live.len() {
        if !live[i] {
            continue;
        }
        let id = NodeId::from_index(i);
        let node = program.node(id);
        if let Node::Var(v) = node {
            rate[i] = seed(v);
            continue;
        }
        if operands(node).into_iter().all(|o| rate[o.index()].is_none()) {
            continue;
        }
        rate[i] = Some(derivative(program, id, node, &|o: NodeId| rate[o.index()]));
    }
    let zero = program.constant(0.0);
    outputs.iter().map(|o| rate[o.index()].unwrap_or(zero)).collect()
}

/// The derivative of the node `id` (which is `node`) from the derivatives of its operands (`None`: zero).
fn derivative(p: &mut Program, id: NodeId, node: Node, d: &dyn Fn(NodeId) -> Option<NodeId>) -> NodeId {
    let zero = p.constant(0.0);
    let dz = |o: NodeId| d(o).unwrap_or(zero);
    // `k · a′` for the local slope `k`.
    let chain = |p: &mut Program, slope: NodeId, a: NodeId| p.push(Node::Mul(slope, dz(a)));
    match node {
        Node::Var(_) | Node::Const(_) => zero,
        Node::Add(a, b) => p.push(Node::Add(dz(a), dz(b))),
        Node::Sub(a, b) => p.push(Node::Sub(dz(a), dz(b))),
        Node::Neg(a) => p.push(Node::Neg(dz(a))),
        Node::Mul(a, b) => {
            let (x, y) = (p.push(Node::Mul(dz(a), b)), p.push(Node::Mul(a, dz(b))));
            p.push(Node::Add(x, y))
        }
        // (a / b)′ = (a′ − (a / b) b′) / b.
        Node::Div(a, b) => {
            let t = p.push(Node::Mul(id, dz(b)));
            let num = p.push(Node::Sub(dz(a), t));
            p.push(Node::Div(num, b))
        }
        Node::Sin(a) => {
            let c = p.push(Node::Cos(a));
            chain(p, c, a)
        }
        Node::Cos(a) => {
            let s = p.push(Node::Sin(a));
            let t = chain(p, s, a);
            p.push(Node::Neg(t))
        }
        // tan′ = 1 + tan².
        Node::Tan(a) => {
            let (one, sq) = (p.constant(1.0), p.push(Node::Mul(id, id)));
            let slope = p.push(Node::Add(one, sq));
            chain(p, slope, a)
        }
        Node::Exp(a) => chain(p, id, a),
        Node::Ln(a) => p.push(Node::Div(dz(a), a)),
        // √a′ = a′ / (2 √a).
        Node::Sqrt(a) => {
            let two = p.constant(2.0);
            let den = p.push(Node::Mul(two, id));
            p.push(Node::Div(dz(a), den))
        }
        Node::Powi(a, k) => {
            let lower = if k == 2 { a } else { p.push(Node::Powi(a, k - 1)) };
            let kc = p.constant(f64::from(k));
            let slope = p.push(Node::Mul(kc, lower));
            chain(p, slope, a)
        }
        // (a^b)′ = a^b (b′ ln a + b a′ / a).
        Node::Powf(a, b) => {
            let ln = p.push(Node::Ln(a));
            let x = p.push(Node::Mul(dz(b), ln));
            let ratio = p.push(Node::Div(dz(a), a));
            let y = p.push(Node::Mul(b, ratio));
            let sum = p.push(Node::Add(x, y));
            p.push(Node::Mul(id, sum))
        }
        Node::Abs(a) => {
            let s = p.push(Node::Signum(a));
            chain(p, s, a)
        }
        Node::Signum(_) => zero,
        // asin′ = 1 / √(1 − a²), acos′ its negative.
        Node::Asin(a) | Node::Acos(a) => {
            let (one, sq) = (p.constant(1.0), p.push(Node::Mul(a, a)));
            let rest = p.push(Node::Sub(one, sq));
            let root = p.push(Node::Sqrt(rest));
            let t = p.push(Node::Div(dz(a), root));
            if matches!(node, Node::Acos(_)) { p.push(Node::Neg(t)) } else { t }
        }
        // atan2(y, x)′ = (x y′ − y x′) / (x² + y²).
        Node::Atan2(y, x) => {
            let (a, b) = (p.push(Node::Mul(x, dz(y))), p.push(Node::Mul(y, dz(x))));
            let num = p.push(Node::Sub(a, b));
            let (xx, yy) = (p.push(Node::Mul(x, x)), p.push(Node::Mul(y, y)));
            let den = p.push(Node::Add(xx, yy));
            p.push(Node::Div(num, den))
        }
        // min(a, b) = a where b − a ≥ 0, and max(a, b) = a where a − b ≥ 0.
        Node::Min(a, b) | Node::Max(a, b) => {
            let gap = if matches!(node, Node::Min(..)) { p.push(Node::Sub(b, a)) } else { p.push(Node::Sub(a, b)) };
            p.push(Node::Select { strict: false, d: gap, then: dz(a), otherwise: dz(b) })
        }
        // clamp(x, lo, hi): lo′ below, hi′ above, x′ between.
        Node::Clamp(x, lo, hi) => {
            let (below, above) = (p.push(Node::Sub(lo, x)), p.push(Node::Sub(x, hi)));
            let inner = p.push(Node::Select { strict: true, d: above, then: dz(hi), otherwise: dz(x) });
            p.push(Node::Select { strict: true, d: below, then: dz(lo), otherwise: inner })
        }
        Node::Select { strict, d: test, then, otherwise } => {
            p.push(Node::Select { strict, d: test, then: dz(then), otherwise: dz(otherwise) })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The derivative of f(x, y) = sin(x y) / (1 + x²) + √y · atan2(y, x) + y³ along (1, 2) agrees with a
    /// central difference of the evaluated program.
    #[test]
    fn matches_a_central_difference() {
        let mut p = Program::default();
        let (x, y) = (p.push(Node::Var(Var::coord(0))), p.push(Node::Var(Var::coord(1))));
        let xy = p.push(Node::Mul(x, y));
        let s = p.push(Node::Sin(xy));
        let one = p.constant(1.0);
        let xx = p.push(Node::Powi(x, 2));
        let den = p.push(Node::Add(one, xx));
        let q = p.push(Node::Div(s, den));
        let r = p.push(Node::Sqrt(y));
        let a = p.push(Node::Atan2(y, x));
        let ra = p.push(Node::Mul(r, a));
        let y3 = p.push(Node::Powi(y, 3));
        let sum = p.push(Node::Add(q, ra));
        let f = p.push(Node::Add(sum, y3));
        let (dx, dy) = (p.constant(1.0), p.constant(2.0));
        let df = tangent(&mut p, &[f], &|v| match v {
            Var::Coord(0) => Some(dx),
            Var::Coord(1) => Some(dy),
            _ => None,
        });
        let at = |t: f64| {
            move |v: Var| match v {
                Var::Coord(0) => 0.7 + t,
                Var::Coord(1) => 1.3 + 2.0 * t,
                _ => f64::NAN,
            }
        };
        let h = 1e-5;
        let numeric = (p.eval(&[f], &at(h))[0] - p.eval(&[f], &at(-h))[0]) / (2.0 * h);
        let exact = p.eval(&df, &at(0.0))[0];
        assert!((numeric - exact).abs() < 1e-8, "{numeric} against {exact}");
    }

    /// A variable held fixed has no derivative, and an output that reads only it has derivative zero.
    #[test]
    fn a_fixed_variable_has_no_derivative() {
        let mut p = Program::default();
        let x = p.push(Node::Var(Var::coord(0)));
        let s = p.push(Node::Cos(x));
        let before = p.len();
        let d = tangent(&mut p, &[s], &|_| None);
        assert_eq!(p.node(d[0]), Node::Const(0.0f64.to_bits()));
        assert!(p.len() <= before + 1);
    }
}
