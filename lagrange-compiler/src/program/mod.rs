//! Straight-line programs: the derived series as a hash-consed DAG of scalar operations, ready for emission.
//!
//! The rooms: this file, the DAG itself ([`Program`], [`Node`], [`NodeId`], operation counts); `builder.rs`, the
//! [`Builder`] from the symbolic normal form with factoring and the choice of trigonometry; `solve.rs`, the inverse
//! and forward dynamics the program owns (unrolled LDLᵀ, Cramer's rule); `nonsmooth.rs`, the Rust of the
//! non-smooth nodes; `finiteness.rs`, which inputs' finiteness the outputs show; `substitute.rs`, the same
//! outputs with variables read as other nodes; `forward.rs`, directional derivatives of outputs as new nodes.
//!
//! Invariants: a node's operands are created before it (the node list is in topological order); equal nodes are
//! one node, with the operands of `+` and `×` in a fixed order, so every common subexpression across all outputs
//! of one function is computed once. Sums are factored greedily (a multivariate Horner scheme: the factor shared
//! by the most terms first), and `cos(k·q)`, `sin(k·q)` are built from one `sin_cos` per coordinate by the
//! angle-addition formulas instead of a trigonometric call per combination.

mod builder;
pub(crate) mod finiteness;
mod forward;
mod nonsmooth;
mod solve;
mod substitute;

pub use builder::Builder;
pub(crate) use forward::tangent;
pub(crate) use nonsmooth::nonsmooth_expression;
pub(crate) use solve::{
    forward_dynamics, forward_sensitivities, input_sensitivities, inverse_dynamics, ldl_solve, pivot_divisor,
};
pub(crate) use substitute::substitute;

use crate::hash::FxHashMap;
use crate::symbolic::Var;

/// The id of a node in a [`Program`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeId(u32);

impl NodeId {
    /// The index of the node in topological order.
    #[must_use]
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id of the node at an index of a program's topological order.
    #[must_use]
    pub fn from_index(index: usize) -> NodeId {
        NodeId(u32::try_from(index).expect("fewer than 2^32 nodes"))
    }
}

/// One scalar operation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A variable: a coordinate, velocity, parameter, time or input.
    Var(Var),
    /// A constant, by its bits.
    Const(u64),
    /// `a + b`.
    Add(NodeId, NodeId),
    /// `a − b`.
    Sub(NodeId, NodeId),
    /// `a · b`.
    Mul(NodeId, NodeId),
    /// `a / b`.
    Div(NodeId, NodeId),
    /// `−a`.
    Neg(NodeId),
    /// `sin a`.
    Sin(NodeId),
    /// `cos a`.
    Cos(NodeId),
    /// `tan a`.
    Tan(NodeId),
    /// `exp a`.
    Exp(NodeId),
    /// `ln a`.
    Ln(NodeId),
    /// `√a`.
    Sqrt(NodeId),
    /// `aⁿ`.
    Powi(NodeId, i32),
    /// `a^b`.
    Powf(NodeId, NodeId),
    /// `|a|`.
    Abs(NodeId),
    /// The sign of `a`, as `f64::signum`.
    Signum(NodeId),
    /// `asin a`.
    Asin(NodeId),
    /// `acos a`.
    Acos(NodeId),
    /// `atan2(y, x)`.
    Atan2(NodeId, NodeId),
    /// The smaller of `a` and `b`.
    Min(NodeId, NodeId),
    /// The larger of `a` and `b`.
    Max(NodeId, NodeId),
    /// `x` clamped to `[lo, hi]`.
    Clamp(NodeId, NodeId, NodeId),
    /// `if d > 0 { a } else { b }`, or `d ≥ 0` when not strict. Both branches are computed before the choice, so
    /// a branch that is not taken (a root of a negative number, say) is computed and discarded, never propagated.
    Select {
        /// Whether the comparison is `>` rather than `≥`.
        strict: bool,
        /// The compared value.
        d: NodeId,
        /// The value where the comparison holds.
        then: NodeId,
        /// The value where it does not.
        otherwise: NodeId,
    },
}

/// A straight-line program.
#[derive(Debug, Default)]
pub struct Program {
    nodes: Vec<Node>,
    ids: FxHashMap<Node, NodeId>,
}

/// Operation counts of the part of a program that some outputs need.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Negations.
    pub neg: usize,
    /// Function calls, counting a `sin`/`cos` pair of one argument as one `sin_cos` call.
    pub calls: usize,
}

impl OpCount {
    /// The number of arithmetic operations: additions, multiplications, divisions and negations.
    #[must_use]
    pub fn arithmetic(&self) -> usize {
        self.add + self.mul + self.div + self.neg
    }

    /// Arithmetic operations plus function calls.
    #[must_use]
    pub fn total(&self) -> usize {
        self.arithmetic() + self.calls
    }
}

/// The counts of two pieces of code run one after the other, such as a function that calls another.
impl std::ops::Add for OpCount {
    type Output = OpCount;

    fn add(self, other: OpCount) -> OpCount {
        OpCount {
            add: self.add + other.add,
            mul: self.mul + other.mul,
            div: self.div + other.div,
            neg: self.neg + other.neg,
            calls: self.calls + other.calls,
        }
    }
}

impl Program {
    /// The node of an id.
    #[must_use]
    pub fn node(&self, id: NodeId) -> Node {
        self.nodes[id.index()]
    }

    /// The number of nodes.
    #[must_use]
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the program has no nodes.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Adds a node, or finds the equal one.
    ///
    /// Structural zeros and ones are folded (`x · 0 = 0`, `x + 0 = x`, `x · 1 = x`), the same algebra the
    /// symbolic normal form uses, so that a solve over a matrix with zero entries does no work on them.
    pub fn push(&mut self, node: Node) -> NodeId {
        let (zero, one) = (Node::Const(0.0f64.to_bits()), Node::Const(1.0f64.to_bits()));
        let is = |id: NodeId, c: Node| self.nodes[id.index()] == c;
        match node {
            Node::Mul(a, b) if is(a, zero) || is(b, zero) => return self.constant(0.0),
            Node::Mul(a, b) if is(a, one) => return b,
            Node::Mul(a, b) | Node::Div(a, b) if is(b, one) => return a,
            Node::Add(a, b) if is(a, zero) => return b,
            Node::Add(a, b) | Node::Sub(a, b) if is(b, zero) => return a,
            Node::Sub(a, b) if is(a, zero) => return self.push(Node::Neg(b)),
            Node::Neg(a) => {
                if let Node::Neg(inner) = self.nodes[a.index()] {
                    return inner;
                }
            }
            // A negated operand becomes the other operation: a − (−b) = a + b, a + (−b) = a − b.
            Node::Sub(a, b) => {
                if let Node::Neg(inner) = self.nodes[b.index()] {
                    return self.push(Node::Add(a, inner));
                }
            }
            Node::Add(a, b) => {
                if let Node::Neg(inner) = self.nodes[b.index()] {
                    return self.push(Node::Sub(a, inner));
                }
                if let Node::Neg(inner) = self.nodes[a.index()] {
                    return self.push(Node::Sub(b, inner));
                }
            }
            _ => {}
        }
        let node = match node {
            Node::Add(a, b) if b < a => Node::Add(b, a),
            Node::Mul(a, b) if b < a => Node::Mul(b, a),
            other => other,
        };
        if let Some(&id) = self.ids.get(&node) {
            return id;
        }
        let id = NodeId(u32::try_from(self.nodes.len()).expect("fewer than 2^32 nodes"));
        self.nodes.push(node);
        self.ids.insert(node, id);
        id
    }

    /// A constant.
    pub fn constant(&mut self, value: f64) -> NodeId {
        self.push(Node::Const(if value == 0.0 { 0.0f64.to_bits() } else { value.to_bits() }))
    }

    /// Marks the nodes `outputs` depend on.
    #[must_use]
    pub fn reachable(&self, outputs: &[NodeId]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for o in outputs {
            live[o.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if live[i] {
                for operand in operands(self.nodes[i]) {
                    live[operand.index()] = true;
                }
            }
        }
        live
    }

    /// The operation counts of what `outputs` need.
    #[must_use]
    pub fn count(&self, outputs: &[NodeId]) -> OpCount {
        let live = self.reachable(outputs);
        let mut count = OpCount::default();
        let has_sin: Vec<NodeId> = self
            .nodes
            .iter()
            .enumerate()
            .filter(|(i, _)| live[*i])
            .filter_map(|(_, n)| match n {
                Node::Sin(a) => Some(*a),
                _ => None,
            })
            .collect();
        for (i, node) in self.nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            match node {
                Node::Var(_) | Node::Const(_) => {}
                Node::Add(..) | Node::Sub(..) => count.add += 1,
                Node::Mul(..) => count.mul += 1,
                Node::Div(..) => count.div += 1,
                Node::Neg(_) => count.neg += 1,
                // A cosine whose sine is also needed comes from the same `sin_cos` call.
                Node::Cos(a) if has_sin.contains(a) => {}
                _ => count.calls += 1,
            }
        }
        count
    }

    /// Evaluates `outputs` in `f64` with the variables' values given by `env`.
    #[must_use]
    pub fn eval(&self, outputs: &[NodeId], env: &dyn Fn(Var) -> f64) -> Vec<f64> {
        let mut values: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for node in &self.nodes {
            let v = |id: &NodeId| values[id.index()];
            let x: f64 = match node {
                Node::Var(var) => env(*var),
                Node::Const(bits) => f64::from_bits(*bits),
                Node::Add(a, b) => v(a) + v(b),
                Node::Sub(a, b) => v(a) - v(b),
                Node::Mul(a, b) => v(a) * v(b),
                Node::Div(a, b) => v(a) / v(b),
                Node::Neg(a) => -v(a),
                Node::Sin(a) => v(a).sin(),
                Node::Cos(a) => v(a).cos(),
                Node::Tan(a) => v(a).tan(),
                Node::Exp(a) => v(a).exp(),
                Node::Ln(a) => v(a).ln(),
                Node::Sqrt(a) => v(a).sqrt(),
                Node::Powi(a, n) => v(a).powi(*n),
                Node::Powf(a, b) => v(a).powf(v(b)),
                Node::Abs(a) => v(a).abs(),
                Node::Signum(a) => v(a).signum(),
                Node::Asin(a) => v(a).asin(),
                Node::Acos(a) => v(a).acos(),
                Node::Atan2(y, x) => v(y).atan2(v(x)),
                Node::Min(a, b) => v(a).min(v(b)),
                Node::Max(a, b) => v(a).max(v(b)),
                Node::Clamp(x, lo, hi) => {
                    // As simba's `RealField::clamp`, which the emitted code calls.
                    let (x, lo, hi) = (v(x), v(lo), v(hi));
                    if x < lo {
                        lo
                    } else if x > hi {
                        hi
                    } else {
                        x
                    }
                }
                Node::Select { strict, d, then, otherwise } => {
                    let holds = if *strict { v(d) > 0.0 } else { v(d) >= 0.0 };
                    v(if holds { then } else { otherwise })
                }
            };
            values.push(x);
        }
        outputs.iter().map(|o| values[o.index()]).collect()
    }
}

/// The operands of a node, at most three, in a fixed array: [`Program::reachable`] walks every live node of
/// every function, and a `Vec` per node was a heap allocation per step.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Operands {
    ids: [NodeId; 3],
    len: usize,
}

impl IntoIterator for Operands {
    type Item = NodeId;
    type IntoIter = std::iter::Take<std::array::IntoIter<NodeId, 3>>;

    fn into_iter(self) -> Self::IntoIter {
        self.ids.into_iter().take(self.len)
    }
}

/// The operands of a node.
#[must_use]
pub(crate) fn operands(node: Node) -> Operands {
    let none = NodeId(0);
    let (ids, len) = match node {
        Node::Var(_) | Node::Const(_) => ([none; 3], 0),
        Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) | Node::Div(a, b) | Node::Powf(a, b) => ([a, b, none], 2),
        Node::Neg(a)
        | Node::Sin(a)
        | Node::Cos(a)
        | Node::Tan(a)
        | Node::Exp(a)
        | Node::Ln(a)
        | Node::Sqrt(a)
        | Node::Powi(a, _)
        | Node::Abs(a)
        | Node::Signum(a)
        | Node::Asin(a)
        | Node::Acos(a) => ([a, none, none], 1),
        Node::Atan2(a, b) | Node::Min(a, b) | Node::Max(a, b) => ([a, b, none], 2),
        Node::Clamp(a, b, c) | Node::Select { d: a, then: b, otherwise: c, .. } => ([a, b, c], 3),
    };
    Operands { ids, len }
}
