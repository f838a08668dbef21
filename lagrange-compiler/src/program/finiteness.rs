//! Which variables of a straight-line program make its outputs non-finite whenever they are non-finite: the static
//! half of the finiteness test of generated forward dynamics.

use super::{Node, NodeId, Program};
use crate::symbolic::Var;

/// Whether every variable in `vars` is one whose NaN or infinity makes at least one of `outputs` NaN or infinite,
/// whatever the other variables are; returns the variables that are not, which a caller must test itself.
///
/// Invariant: a variable is taken as covered only along a path to an output through operations whose result is
/// non-finite whenever that operand is, with any other operands: `+`, `−`, `×` (∞ · 0 is NaN), negation, the
/// numerator of `/`, `sin`, `cos`, `tan`, `√`, `ln`, `|·|` and positive integer powers. Everything else can hide a
/// non-finite operand and ends the path: the divisor of `/` (1/∞ = 0), `exp` (e^−∞ = 0), other powers, `signum`,
/// the inverse trigonometric functions, `min`, `max` and `clamp` (which skip a NaN) and the branches of a
/// selection. So a non-finite covered variable always reaches an output as a non-finite value, and testing the
/// outputs tests it.
#[must_use]
pub(crate) fn uncovered(program: &Program, outputs: &[NodeId], vars: &[Var]) -> Vec<Var> {
    let mut reaches = vec![false; program.len()];
    for o in outputs {
        reaches[o.index()] = true;
    }
    // Operands come before the nodes that use them, so one backward sweep finds every strict path.
    for i in (0..program.len()).rev() {
        if !reaches[i] {
            continue;
        }
        match program.node(NodeId::from_index(i)) {
            Node::Add(a, b) | Node::Sub(a, b) | Node::Mul(a, b) => {
                reaches[a.index()] = true;
                reaches[b.index()] = true;
            }
            Node::Div(a, _)
            | Node::Neg(a)
            | Node::Sin(a)
            | Node::Cos(a)
            | Node::Tan(a)
            | Node::Sqrt(a)
            | Node::Ln(a)
            | Node::Abs(a) => reaches[a.index()] = true,
            Node::Powi(a, k) if k > 0 => reaches[a.index()] = true,
            Node::Var(_)
            | Node::Const(_)
            | Node::Powi(..)
            | Node::Exp(_)
            | Node::Powf(..)
            | Node::Signum(_)
            | Node::Asin(_)
            | Node::Acos(_)
            | Node::Atan2(..)
            | Node::Min(..)
            | Node::Max(..)
            | Node::Clamp(..)
            | Node::Select { .. } => {}
        }
    }
    let covered: Vec<Var> = (0..program.len())
        .filter(|&i| reaches[i])
        .filter_map(|i| match program.node(NodeId::from_index(i)) {
            Node::Var(v) => Some(v),
            _ => None,
        })
        .collect();
    vars.iter().copied().filter(|v| !covered.contains(v)).collect()
}

#[cfg(test)]
mod tests {
    use super::uncovered;
    use crate::program::{Node, Program};
    use crate::symbolic::Var;

    /// Each operation against f64 itself: for every operand position the analysis calls strict, a NaN or an
    /// infinity there gives a non-finite result for every finite or non-finite other operand; for the positions it
    /// does not, some value hides it.
    #[test]
    fn strictness_agrees_with_f64() {
        let specials = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        let others = [0.0, -0.0, 1.0, -2.5, 1e308, 1e-310, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        type Binary = (&'static str, fn(f64, f64) -> f64, fn(u32, u32) -> Node);
        let binary: [Binary; 4] = [
            ("+", |a, b| a + b, |a, b| Node::Add(id(a), id(b))),
            ("-", |a, b| a - b, |a, b| Node::Sub(id(a), id(b))),
            ("*", |a, b| a * b, |a, b| Node::Mul(id(a), id(b))),
            ("/", |a, b| a / b, |a, b| Node::Div(id(a), id(b))),
        ];
        for (name, f, node) in binary {
            let mut program = Program::default();
            let x = program.push(Node::Var(Var::Coord(0)));
            let y = program.push(Node::Var(Var::Coord(1)));
            let out = program.push(node(x.index() as u32, y.index() as u32));
            let open = uncovered(&program, &[out], &[Var::Coord(0), Var::Coord(1)]);
            for (position, var) in [Var::Coord(0), Var::Coord(1)].into_iter().enumerate() {
                let strict = !open.contains(&var);
                let hides = specials.iter().any(|&s| {
                    others.iter().any(|&o| {
                        let value = if position == 0 { f(s, o) } else { f(o, s) };
                        value.is_finite()
                    })
                });
                assert_eq!(strict, !hides, "`{name}` operand {position}");
            }
        }
        type Unary = (&'static str, fn(f64) -> f64, fn(u32) -> Node);
        let unary: [Unary; 9] = [
            ("neg", |a| -a, |a| Node::Neg(id(a))),
            ("sin", f64::sin, |a| Node::Sin(id(a))),
            ("cos", f64::cos, |a| Node::Cos(id(a))),
            ("tan", f64::tan, |a| Node::Tan(id(a))),
            ("sqrt", f64::sqrt, |a| Node::Sqrt(id(a))),
            ("ln", f64::ln, |a| Node::Ln(id(a))),
            ("abs", f64::abs, |a| Node::Abs(id(a))),
            ("exp", f64::exp, |a| Node::Exp(id(a))),
            ("powi -2", |a| a.powi(-2), |a| Node::Powi(id(a), -2)),
        ];
        for (name, f, node) in unary {
            let mut program = Program::default();
            let x = program.push(Node::Var(Var::Coord(0)));
            let out = program.push(node(x.index() as u32));
            let strict = uncovered(&program, &[out], &[Var::Coord(0)]).is_empty();
            let hides = specials.iter().any(|&s| f(s).is_finite());
            assert_eq!(strict, !hides, "`{name}`");
        }
    }

    /// A variable that reaches the outputs only through a divisor, or not at all, is left for the caller.
    #[test]
    fn paths_through_a_divisor_or_nowhere_are_not_covered() {
        let mut program = Program::default();
        let (q, qd, tau) = (Var::Coord(0), Var::Vel(0), Var::Force(0));
        let a = program.push(Node::Var(q));
        let b = program.push(Node::Var(tau));
        let _unused = program.push(Node::Var(qd));
        let s = program.push(Node::Sin(a));
        let quotient = program.push(Node::Div(b, s));
        assert_eq!(uncovered(&program, &[quotient], &[q, qd, tau]), vec![q, qd]);
    }

    fn id(index: u32) -> crate::program::NodeId {
        crate::program::NodeId::from_index(index as usize)
    }
}
