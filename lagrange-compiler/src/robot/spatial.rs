//! Symbolic 3D vector algebra over the straight-line program: scalars are program nodes, constants fold as they
//! are combined, so a robot's fixed geometry costs nothing at run time.
//!
//! Invariants: an operation on constants is a constant (computed in f64 exactly as the generated code would);
//! additions of zero and multiplications by zero or one produce no node ([`Program::push`] folds them); equal
//! subexpressions are one node, so a quantity used by several functions or several links is computed once.

use crate::program::{Node, NodeId, Program};
use crate::symbolic::Var;

/// A 3-vector of nodes.
pub(crate) type V3 = [NodeId; 3];
/// A 3×3 matrix of nodes, by rows.
pub(crate) type M3 = [[NodeId; 3]; 3];

/// The program being built, with constant folding.
#[derive(Default)]
pub(crate) struct Graph {
    /// The program.
    pub(crate) program: Program,
}

impl Graph {
    /// The value of a constant node.
    pub(crate) fn value(&self, a: NodeId) -> Option<f64> {
        match self.program.node(a) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// A constant.
    pub(crate) fn c(&mut self, x: f64) -> NodeId {
        self.program.constant(x)
    }

    /// A variable.
    pub(crate) fn var(&mut self, v: Var) -> NodeId {
        self.program.push(Node::Var(v))
    }

    fn fold2(&mut self, a: NodeId, b: NodeId, f: fn(f64, f64) -> f64, node: Node) -> NodeId {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.c(f(x, y)),
            _ => self.program.push(node),
        }
    }

    /// `a + b`.
    pub(crate) fn add(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.fold2(a, b, |x, y| x + y, Node::Add(a, b))
    }

    /// `a − b`.
    pub(crate) fn sub(&mut self, a: NodeId, b: NodeId) -> NodeId {
        if a == b {
            return self.c(0.0);
        }
        self.fold2(a, b, |x, y| x - y, Node::Sub(a, b))
    }

    /// `a · b`, with `−1 · b` a negation.
    pub(crate) fn mul(&mut self, a: NodeId, b: NodeId) -> NodeId {
        match (self.value(a), self.value(b)) {
            (Some(x), Some(y)) => self.c(x * y),
            (Some(-1.0), None) => self.neg(b),
            (None, Some(-1.0)) => self.neg(a),
            _ => self.program.push(Node::Mul(a, b)),
        }
    }

    /// `a / b`.
    pub(crate) fn div(&mut self, a: NodeId, b: NodeId) -> NodeId {
        self.fold2(a, b, |x, y| x / y, Node::Div(a, b))
    }

    /// `−a`.
    pub(crate) fn neg(&mut self, a: NodeId) -> NodeId {
        match self.value(a) {
            Some(x) => self.c(-x),
            None => self.program.push(Node::Neg(a)),
        }
    }

    /// `sin a`.
    pub(crate) fn sin(&mut self, a: NodeId) -> NodeId {
        match self.value(a) {
            Some(x) => self.c(x.sin()),
            None => self.program.push(Node::Sin(a)),
        }
    }

    /// `cos a`.
    pub(crate) fn cos(&mut self, a: NodeId) -> NodeId {
        match self.value(a) {
            Some(x) => self.c(x.cos()),
            None => self.program.push(Node::Cos(a)),
        }
    }

    /// The sum of several nodes.
    pub(crate) fn sum(&mut self, items: impl IntoIterator<Item = NodeId>) -> NodeId {
        let zero = self.c(0.0);
        items.into_iter().fold(zero, |acc, x| self.add(acc, x))
    }

    /// A constant vector.
    pub(crate) fn cv(&mut self, v: [f64; 3]) -> V3 {
        v.map(|x| self.c(x))
    }

    /// A constant matrix.
    pub(crate) fn cm(&mut self, m: [[f64; 3]; 3]) -> M3 {
        m.map(|row| row.map(|x| self.c(x)))
    }

    /// `a + b`.
    pub(crate) fn vadd(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| self.add(a[i], b[i]))
    }

    /// `a − b`.
    pub(crate) fn vsub(&mut self, a: V3, b: V3) -> V3 {
        [0, 1, 2].map(|i| self.sub(a[i], b[i]))
    }

    /// `k · a`.
    pub(crate) fn vscale(&mut self, k: NodeId, a: V3) -> V3 {
        a.map(|x| self.mul(k, x))
    }

    /// `a · b`.
    pub(crate) fn dot(&mut self, a: V3, b: V3) -> NodeId {
        let terms = [0, 1, 2].map(|i| self.mul(a[i], b[i]));
        self.sum(terms)
    }

    /// `a × b`.
    pub(crate) fn cross(&mut self, a: V3, b: V3) -> V3 {
        let mut entry = |i: usize, j: usize| {
            let (x, y) = (self.mul(a[i], b[j]), self.mul(a[j], b[i]));
            self.sub(x, y)
        };
        [entry(1, 2), entry(2, 0), entry(0, 1)]
    }

    /// `m v`.
    pub(crate) fn mv(&mut self, m: &M3, v: V3) -> V3 {
        [0, 1, 2].map(|i| self.dot(m[i], v))
    }

    /// `a b`.
    pub(crate) fn mm(&mut self, a: &M3, b: &M3) -> M3 {
        let bt = transpose(b);
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.dot(a[i], bt[j])))
    }

    /// `a + b` of matrices.
    pub(crate) fn madd(&mut self, a: &M3, b: &M3) -> M3 {
        [0, 1, 2].map(|i| [0, 1, 2].map(|j| self.add(a[i][j], b[i][j])))
    }

    /// R S Rᵀ for a symmetric S, computed on its upper triangle and mirrored.
    pub(crate) fn congruence(&mut self, r: &M3, s: &M3) -> M3 {
        let rs = self.mm(r, s);
        let mut out = [[self.c(0.0); 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                out[i][j] = self.dot(rs[i], r[j]);
                out[j][i] = out[i][j];
            }
        }
        out
    }

    /// The rotation by `angle` (a node) about the unit axis `k` (constants), by Rodrigues' formula, with the
    /// axis-aligned cases as the elementary rotations.
    pub(crate) fn axis_rotation(&mut self, k: [f64; 3], angle: NodeId) -> M3 {
        let (c, s) = (self.cos(angle), self.sin(angle));
        let one = self.c(1.0);
        let versine = self.sub(one, c);
        let mut m = [[self.c(0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                // k kᵀ (1 − c) + c I + s [k]×; on the diagonal of an axis-aligned turn (k_i² = 1) that is
                // (1 − c) + c, exactly 1.
                let outer = self.c(k[i] * k[j]);
                let mut e = self.mul(outer, versine);
                if i == j && k[i] * k[i] == 1.0 {
                    e = one;
                } else if i == j {
                    e = self.add(e, c);
                }
                let skew = match (i, j) {
                    (0, 1) => -k[2],
                    (0, 2) => k[1],
                    (1, 0) => k[2],
                    (1, 2) => -k[0],
                    (2, 0) => -k[1],
                    (2, 1) => k[0],
                    _ => 0.0,
                };
                let skew = self.c(skew);
                let ss = self.mul(skew, s);
                m[i][j] = self.add(e, ss);
            }
        }
        m
    }
}

/// The transpose.
pub(crate) fn transpose(m: &M3) -> M3 {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[j][i]))
}

/// The rotation of URDF's roll-pitch-yaw, Rz(yaw) Ry(pitch) Rx(roll), with the rounding error of a quarter turn
/// (cos(π/2) = 6e-17 in f64) snapped to zero so that the frames of a file written with quarter turns stay sparse.
pub(crate) fn rpy_matrix(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let snap = |x: f64| if x.abs() < 1e-15 { 0.0 } else { x };
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let (sr, cr, sp, cp, sy, cy) = (snap(sr), snap(cr), snap(sp), snap(cp), snap(sy), snap(cy));
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}
