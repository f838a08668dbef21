//! The derived equations of a generated system, available at run time as text and as LaTeX.
//!
//! Every struct that `lagrangian!` generates has `Name::equations()`, the equations its documentation shows: T, V,
//! R (when there is a dissipation function), h (when it differs from T + V), the upper triangle of M, the nonzero
//! entries of C, C q̇, g and ∂R/∂q̇. Text names use the code's 0-based indices (`M[0][1]` is
//! `mass_matrix(q)[(0, 1)]`); LaTeX symbols use the mathematical 1-based ones (`M_{12}`).

use core::fmt;

/// One derived equation: a named quantity and its value, as text and as LaTeX.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct Equation {
    /// The quantity as text, such as `T`, `M[0][1]` or `(C qd)[1]`.
    pub name: &'static str,
    /// The quantity in LaTeX, such as `T`, `M_{12}` or `(C\dot{q})_{2}`.
    pub symbol: &'static str,
    /// The value as text, in the syntax of the declarations: `1/2*l^2*m*dot(theta)^2`.
    pub text: &'static str,
    /// The value in LaTeX: `\tfrac{1}{2}\,l^{2}\,m\,\dot{\theta}^{2}`.
    pub latex: &'static str,
}

impl Equation {
    /// An equation from its name and symbol and its value as text and LaTeX; generated code calls this.
    #[must_use]
    pub const fn new(name: &'static str, symbol: &'static str, text: &'static str, latex: &'static str) -> Self {
        Equation { name, symbol, text, latex }
    }

    /// The equation in LaTeX, `symbol = value`.
    #[must_use]
    #[cfg(feature = "std")]
    pub fn to_latex(&self) -> String {
        format!("{} = {}", self.symbol, self.latex)
    }
}

/// `name = text`, such as `M[0][0] = l^2*m`.
impl fmt::Display for Equation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {}", self.name, self.text)
    }
}

/// The derived equations of one system, from `Name::equations()`.
///
/// ```
/// use lagrange_runtime::equations::{Equation, Equations};
///
/// const PENDULUM: &[Equation] = &[
///     Equation::new("T", "T", "1/2*l^2*m*dot(theta)^2", r"\tfrac{1}{2}\,l^{2}\,m\,\dot{\theta}^{2}"),
///     Equation::new("M[0][0]", "M_{11}", "l^2*m", r"l^{2}\,m"),
/// ];
/// let equations = Equations::new("Pendulum", PENDULUM);
/// assert_eq!(equations.to_string(), "T = 1/2*l^2*m*dot(theta)^2\nM[0][0] = l^2*m");
/// assert_eq!(equations.get("M[0][0]").map(|e| e.latex), Some(r"l^{2}\,m"));
/// assert!(equations.to_latex().starts_with("\\begin{align*}\nT &= \\tfrac{1}{2}"));
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Equations {
    system: &'static str,
    equations: &'static [Equation],
}

impl Equations {
    /// The equations of the system named `system`; generated code calls this.
    #[must_use]
    pub const fn new(system: &'static str, equations: &'static [Equation]) -> Self {
        Equations { system, equations }
    }

    /// The name of the system, such as `DoublePendulum`.
    #[must_use]
    pub const fn system(&self) -> &'static str {
        self.system
    }

    /// Every equation, in order.
    #[must_use]
    pub const fn as_slice(&self) -> &'static [Equation] {
        self.equations
    }

    /// The equations in order.
    pub fn iter(&self) -> core::slice::Iter<'static, Equation> {
        self.equations.iter()
    }

    /// The equation of a quantity by its text name, such as `"M[0][1]"` or `"g[1]"`.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&'static Equation> {
        self.equations.iter().find(|e| e.name == name)
    }

    /// The equations as a LaTeX `align*` environment, one a line, aligned at `=`, ready for a LaTeX document.
    #[must_use]
    #[cfg(feature = "std")]
    pub fn to_latex(&self) -> String {
        let lines: Vec<String> = self.equations.iter().map(|e| format!("{} &= {}", e.symbol, e.latex)).collect();
        format!("\\begin{{align*}}\n{}\n\\end{{align*}}", lines.join(" \\\\\n"))
    }
}

/// One equation a line, `name = text`.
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

impl IntoIterator for Equations {
    type Item = &'static Equation;
    type IntoIter = core::slice::Iter<'static, Equation>;

    fn into_iter(self) -> Self::IntoIter {
        self.equations.iter()
    }
}

impl IntoIterator for &Equations {
    type Item = &'static Equation;
    type IntoIter = core::slice::Iter<'static, Equation>;

    fn into_iter(self) -> Self::IntoIter {
        self.equations.iter()
    }
}

#[cfg(test)]
mod tests {
    use super::{Equation, Equations};

    const LIST: &[Equation] = &[
        Equation::new("T", "T", "1/2*m*dot(x)^2", r"\tfrac{1}{2}\,m\,\dot{x}^{2}"),
        Equation::new("V", "V", "1/2*k*x^2", r"\tfrac{1}{2}\,k\,x^{2}"),
    ];
    const SPRING: Equations = Equations::new("Spring", LIST);

    #[test]
    fn text_is_one_equation_a_line() {
        assert_eq!(SPRING.to_string(), "T = 1/2*m*dot(x)^2\nV = 1/2*k*x^2");
        assert_eq!(LIST[1].to_string(), "V = 1/2*k*x^2");
        assert_eq!(SPRING.system(), "Spring");
        assert_eq!(SPRING.iter().count(), 2);
        assert_eq!(SPRING.get("V"), Some(&LIST[1]));
        assert_eq!(SPRING.get("R"), None);
    }

    #[test]
    fn latex_is_an_align_environment() {
        assert_eq!(
            SPRING.to_latex(),
            "\\begin{align*}\nT &= \\tfrac{1}{2}\\,m\\,\\dot{x}^{2} \\\\\nV &= \\tfrac{1}{2}\\,k\\,x^{2}\n\\end{align*}"
        );
        assert_eq!(LIST[0].to_latex(), r"T = \tfrac{1}{2}\,m\,\dot{x}^{2}");
    }
}
