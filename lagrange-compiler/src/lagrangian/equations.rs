//! The derived equations of a system as named text and LaTeX, for the struct's rustdoc, its generated
//! `equations()` and the inspection tool.
//!
//! The list is, in order: T, V, R (when there is a dissipation function), h (when it differs from T + V, that is
//! when T has parts of degree 1 or 0 in q̇), the upper triangle of M, the nonzero entries of C, C q̇, g and ∂R/∂q̇
//! (when there is a dissipation function). Text names use the code's 0-based indices (`M[0][1]` is
//! `mass_matrix(q)[(0, 1)]`); LaTeX symbols use the mathematical 1-based ones (`M_{12}`).
//!
//! [`system_equations`] continues the list for the newer sections, each group only when it applies: ∂²L/∂q̇∂t when
//! the energies depend on time; the generalized forces Q and the nonzero entries of B when the declaration has
//! inputs, forces or a power; φ, ψ, the nonzero entries of J and γ when it has constraints. A declaration without
//! those sections has exactly the equations it had before they existed.
//!
//! What the generated docs and `equations()` hold is limited to [`MAX_SHOWN_TERMS`] terms an equation, so that a
//! long chain does not embed megabytes of text; [`crate::expand::report`] and the inspection tool have them whole.

use std::fmt;

use super::mechanics::Derived;
use super::system::System;
use crate::front::variables::Variables;
use crate::symbolic::{LatexNames, Pool, Series};

/// One derived equation: a named quantity and its value.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Equation {
    /// The quantity as text, such as `T`, `M[0][1]` or `(C qd)[1]`.
    pub name: String,
    /// The quantity in LaTeX, such as `T`, `M_{12}` or `(C\dot{q})_{2}`.
    pub symbol: String,
    /// The value as text, in the syntax of the declarations: `1/2*l^2*m*dot(theta)^2`.
    pub text: String,
    /// The value in LaTeX: `\tfrac{1}{2}\,l^{2}\,m\,\dot{\theta}^{2}`.
    pub latex: String,
}

impl Equation {
    /// The equation in LaTeX, `symbol = value`.
    #[must_use]
    pub fn to_latex(&self) -> String {
        format!("{} = {}", self.symbol, self.latex)
    }
}

impl fmt::Display for Equation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.name, self.text)
    }
}

/// The derived equations of one system.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Equations {
    /// The equations, in the order of the module documentation.
    pub equations: Vec<Equation>,
}

impl Equations {
    /// The equations as a LaTeX `align*` environment, one equation a line, aligned at `=`.
    #[must_use]
    pub fn to_latex(&self) -> String {
        self.environment("align*")
    }

    /// The equations as a LaTeX `aligned` environment, for a display-math block such as a Markdown `math` fence.
    #[must_use]
    pub fn to_aligned(&self) -> String {
        self.environment("aligned")
    }

    fn environment(&self, name: &str) -> String {
        let lines: Vec<String> = self.equations.iter().map(|e| format!("{} &= {}", e.symbol, e.latex)).collect();
        format!("\\begin{{{name}}}\n{}\n\\end{{{name}}}", lines.join(" \\\\\n"))
    }
}

impl fmt::Display for Equations {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, e) in self.equations.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{e}")?;
        }
        Ok(())
    }
}

/// The most terms of one equation that the generated docs and `equations()` show; a longer one is cut after them,
/// `… (N terms, M shown)` in text and `\dots` in LaTeX. The double pendulum's longest equation has 7 terms, a
/// planar chain of ten links' about a hundred.
pub const MAX_SHOWN_TERMS: usize = 200;

/// A 1-based LaTeX subscript of matrix indices: `12` for (0, 1), `10,11` beyond nine coordinates.
fn subscript(n: usize, indices: &[usize]) -> String {
    let parts: Vec<String> = indices.iter().map(|i| (i + 1).to_string()).collect();
    parts.join(if n > 9 { "," } else { "" })
}

/// The equations of a derived system whose variables are named by `symbols`, each cut after `max_terms` terms
/// (`usize::MAX` for all of them, [`MAX_SHOWN_TERMS`] for what the generated code embeds).
#[must_use]
pub(crate) fn equations(pool: &Pool, derived: &Derived, symbols: &Variables, max_terms: usize) -> Equations {
    let n = derived.n;
    let mut list = Vec::new();
    let mut pool = pool.display_copy();
    let mut push = |name: String, symbol: String, s: &Series| {
        list.push(equation(&mut pool, name, symbol, s, symbols, max_terms));
    };
    let dissipative = !derived.dissipation.is_zero();
    push("T".to_owned(), "T".to_owned(), &derived.kinetic);
    push("V".to_owned(), "V".to_owned(), &derived.potential);
    if dissipative {
        push("R".to_owned(), "R".to_owned(), &derived.dissipation);
    }
    if !derived.kinetic_parts[1].is_zero() || !derived.kinetic_parts[2].is_zero() {
        push("h".to_owned(), "h".to_owned(), &derived.energy_function);
    }
    for i in 0..n {
        for j in i..n {
            push(format!("M[{i}][{j}]"), format!("M_{{{}}}", subscript(n, &[i, j])), &derived.mass[i][j]);
        }
    }
    for i in 0..n {
        for j in 0..n {
            if !derived.coriolis[i][j].is_zero() {
                push(format!("C[{i}][{j}]"), format!("C_{{{}}}", subscript(n, &[i, j])), &derived.coriolis[i][j]);
            }
        }
    }
    for i in 0..n {
        push(format!("(C qd)[{i}]"), format!("(C\\dot{{q}})_{{{}}}", i + 1), &derived.coriolis_vector[i]);
    }
    for i in 0..n {
        push(format!("g[{i}]"), format!("g_{{{}}}", i + 1), &derived.gravity[i]);
    }
    if dissipative {
        for i in 0..n {
            let symbol = format!("\\frac{{\\partial R}}{{\\partial \\dot{{q}}_{{{}}}}}", i + 1);
            push(format!("(dR/dqd)[{i}]"), symbol, &derived.dissipation_gradient[i]);
        }
    }
    Equations { equations: list }
}

/// One equation in textbook form ([`Pool::textbook`]), its value cut after `max_terms` terms. The pool is a copy
/// of the derivation's, so that the display atoms of the textbook form stay out of it.
fn equation(
    pool: &mut Pool,
    name: String,
    symbol: String,
    s: &Series,
    names: &dyn LatexNames,
    max_terms: usize,
) -> Equation {
    let s = &pool.textbook(s);
    if s.len() > max_terms {
        let shown: Vec<Series> = s.terms()[..max_terms].iter().map(|&(m, c)| Series::from_term(m, c)).collect();
        let shown = pool.sum(&shown);
        let (all, text) = (s.len(), pool.to_text(&shown, names));
        let latex = pool.to_latex(&shown, names);
        Equation {
            name,
            symbol,
            text: format!("{text} + … ({all} terms, {max_terms} shown)"),
            latex: format!("{latex} + \\dots"),
        }
    } else {
        Equation { name, symbol, text: pool.to_text(s, names), latex: pool.to_latex(s, names) }
    }
}

/// The equations of the newer sections (see the module documentation), after those of [`equations`].
#[must_use]
pub(crate) fn system_equations(pool: &Pool, system: &System, names: &Variables, max_terms: usize) -> Vec<Equation> {
    let n = system.derived.n;
    let mut list = Vec::new();
    // The copy of the pool is made at the first equation: a system without these sections has none.
    let mut copy: Option<Pool> = None;
    let mut push = |name: String, symbol: String, s: &Series| {
        let pool = copy.get_or_insert_with(|| pool.display_copy());
        list.push(equation(pool, name, symbol, s, names, max_terms));
    };
    if system.derived.time_varying {
        for i in 0..n {
            let symbol = format!("\\frac{{\\partial^2 L}}{{\\partial \\dot{{q}}_{{{}}}\\,\\partial t}}", i + 1);
            push(format!("(d2L/dqd dt)[{i}]"), symbol, &system.derived.explicit_time[i]);
        }
    }
    let forces = &system.forces;
    if forces.applied || forces.declared_inputs {
        for i in 0..n {
            push(format!("Q[{i}]"), format!("Q_{{{}}}", i + 1), &forces.total[i]);
        }
    }
    if forces.declared_inputs {
        for i in 0..n {
            for k in 0..forces.inputs {
                if !forces.input_matrix[i][k].is_zero() {
                    let symbol = format!("B_{{{}}}", subscript(n.max(forces.inputs), &[i, k]));
                    push(format!("B[{i}][{k}]"), symbol, &forces.input_matrix[i][k]);
                }
            }
        }
    }
    if let Some(c) = &system.constraints {
        let k = c.velocity.len();
        for r in 0..c.holonomic {
            push(format!("phi[{r}]"), format!("\\phi_{{{}}}", r + 1), &c.position[r]);
        }
        for r in 0..k {
            push(format!("psi[{r}]"), format!("\\psi_{{{}}}", r + 1), &c.velocity[r]);
        }
        for r in 0..k {
            for i in 0..n {
                if !c.jacobian[r][i].is_zero() {
                    push(format!("J[{r}][{i}]"), format!("J_{{{}}}", subscript(n.max(k), &[r, i])), &c.jacobian[r][i]);
                }
            }
        }
        for r in 0..k {
            push(format!("gamma[{r}]"), format!("\\gamma_{{{}}}", r + 1), &c.bias[r]);
        }
    }
    list
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use super::{MAX_SHOWN_TERMS, equations};
    use crate::ctxt::Ctxt;
    use crate::front::lower::lower;
    use crate::front::scope::Scope;
    use crate::front::variables::Variables;
    use crate::lagrangian::mechanics::{Energies, derive};
    use crate::symbolic::{Pool, Series};

    /// The equations of a one-coordinate system `x` with parameters `m` and `k`, cut after `max_terms` terms.
    fn derived(kinetic: &str, potential: &str, max_terms: usize) -> super::Equations {
        let names = |list: &[&str]| list.iter().map(|s| (*s).to_owned()).collect::<Vec<_>>();
        let scope = Scope::new(names(&["x"]), names(&["m", "k"]), HashSet::new());
        let mut pool = Pool::new();
        let cx = Ctxt::new();
        let mut series = |text: &str| -> Series {
            let expr: syn::Expr = syn::parse_str(text).expect("the test's expression parses");
            lower(&mut pool, &scope, &expr, &cx).expect("the test's expression lowers").series
        };
        let energies = Energies { kinetic: series(kinetic), potential: series(potential), dissipation: Series::zero() };
        cx.check().expect("no errors");
        let derived = derive(&mut pool, 1, energies).expect("the system derives");
        equations(&pool, &derived, &Variables::new(&names(&["x"]), &names(&["m", "k"]), &[]), max_terms)
    }

    #[test]
    fn every_quantity_is_named() {
        let list = derived("m / 2.0 * dot(x).powi(2)", "k / 2.0 * x.powi(2)", usize::MAX);
        let shown: Vec<String> = list.equations.iter().map(ToString::to_string).collect();
        assert_eq!(shown, ["T = 1/2*m*dot(x)^2", "V = 1/2*k*x^2", "M[0][0] = m", "(C qd)[0] = 0", "g[0] = k*x"]);
        let symbols: Vec<&str> = list.equations.iter().map(|e| e.symbol.as_str()).collect();
        assert_eq!(symbols, ["T", "V", "M_{11}", "(C\\dot{q})_{1}", "g_{1}"]);
        assert_eq!(
            list.to_latex(),
            "\\begin{align*}\nT &= \\tfrac{1}{2}\\,m\\,\\dot{x}^{2} \\\\\nV &= \\tfrac{1}{2}\\,k\\,x^{2} \\\\\nM_{11} &= m \
             \\\\\n(C\\dot{q})_{1} &= 0 \\\\\ng_{1} &= k\\,x\n\\end{align*}"
        );
    }

    #[test]
    fn long_equations_are_cut_for_the_generated_code() {
        let kinetic = "m / 2.0 * dot(x).powi(2) * (1.0 + x).powi(300)";
        let whole = derived(kinetic, "k * x", usize::MAX);
        assert!(!whole.equations[0].text.contains('…'));
        let cut = derived(kinetic, "k * x", MAX_SHOWN_TERMS);
        let t = &cut.equations[0];
        assert!(t.text.ends_with(" + … (301 terms, 200 shown)"), "{}", t.text);
        assert!(t.latex.ends_with(" + \\dots"), "{}", t.latex);
        assert_eq!(t.text.matches(" + ").count(), 200, "{}", t.text);
        assert_eq!(cut.equations[1].text, "V = k*x".trim_start_matches("V = "));
    }
}
