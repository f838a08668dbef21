//! LaTeX of series, for rendered documentation, the runtime's equations and the inspection tool.
//!
//! The output is meant to be read: rational coefficients as fractions (`\tfrac{1}{2}`), powers as superscripts,
//! `\sin`/`\cos` with their arguments, velocities with a dot (`\dot{\theta}_{1}`), roots as `\sqrt{…}`, factors
//! separated by thin spaces `\,` and ordered as in the text printer: parameters, then functions of the coordinates,
//! then velocities.
//!
//! Variables are named by [`identifier`], a fixed mapping from the names written in a declaration:
//!
//! - a name is split into a base and a subscript, at its first `_` (`x_cart` is x with subscript "cart") or else
//!   before its trailing digits (`th1` is th with subscript 1); further `_` in the subscript separate its parts with
//!   commas (`x_cart_1` is `x_{\mathrm{cart},1}`);
//! - a base that spells a Greek letter becomes that letter (`theta` is `\theta`, `Omega` is `\Omega`; the
//!   upper-case letters that look Latin, such as `Alpha`, have no command and stay names), and so does `th`, the
//!   usual abbreviation of theta; a one-letter base stays as it is; any other base is an italic name
//!   (`mc` is `\mathit{mc}`: write `m_c` for m with subscript c);
//! - a subscript part is digits as they are, a Greek letter, a single letter, or an upright label (`\mathrm{cart}`);
//! - the velocity of a coordinate puts the dot on the base only: `dot(th1)` is `\dot{\theta}_{1}`.

use std::fmt::Write;

use super::print::{Factor, Names};
use super::{Atom, AtomId, Coeff, Func, MonoId, Pool, Series, SeriesId, Trig, TrigKind, Var};

/// Names variables in LaTeX. The plain names of the supertrait order the factors, so LaTeX and text agree.
pub trait LatexNames: Names {
    /// The LaTeX of a variable, for example `\theta_{1}`, `\dot{\theta}_{1}` or `m_{1}`.
    fn latex(&self, v: Var) -> String;

    /// [`LatexNames::latex`], borrowed where the names are stored, so that writing a factor copies nothing.
    fn latex_cow(&self, v: Var) -> std::borrow::Cow<'_, str> {
        std::borrow::Cow::Owned(self.latex(v))
    }
}

/// The default names: `q_{0}`, `\dot{q}_{0}`, `p_{0}`, `t`, `u_{0}`.
impl LatexNames for () {
    fn latex(&self, v: Var) -> String {
        match v {
            Var::Coord(i) => format!("q_{{{i}}}"),
            Var::Vel(i) => format!("\\dot{{q}}_{{{i}}}"),
            Var::Param(i) => format!("p_{{{i}}}"),
            Var::Time => "t".to_owned(),
            Var::Input(i) => format!("u_{{{i}}}"),
            Var::Acc(i) => format!("\\ddot{{q}}_{{{i}}}"),
            Var::Force(i) => format!("\\tau_{{{i}}}"),
        }
    }
}

/// The Greek letters LaTeX has commands for, by name; `th` is the usual abbreviation of theta.
const GREEK: [&str; 34] = [
    "alpha", "beta", "gamma", "delta", "epsilon", "zeta", "eta", "theta", "iota", "kappa", "lambda", "mu", "nu", "xi",
    "pi", "rho", "sigma", "tau", "upsilon", "phi", "chi", "psi", "omega", "Gamma", "Delta", "Theta", "Lambda", "Xi",
    "Pi", "Sigma", "Upsilon", "Phi", "Psi", "Omega",
];

fn greek(name: &str) -> Option<String> {
    match name {
        "th" => Some("\\theta".to_owned()),
        _ => GREEK.contains(&name).then(|| format!("\\{name}")),
    }
}

/// Escapes the characters of an identifier that LaTeX treats specially (only `_` can occur in a Rust identifier).
fn escape(name: &str) -> String {
    name.replace('_', "\\_")
}

/// A name split into its base and its subscript, both in LaTeX (see the module documentation).
fn split(name: &str) -> (String, Option<String>) {
    let (base, subscript) = match name.split_once('_') {
        Some((base, rest)) if !base.is_empty() && !rest.is_empty() => (base, Some(rest)),
        _ => {
            let digits = name.len() - name.trim_end_matches(|c: char| c.is_ascii_digit()).len();
            if digits > 0 && digits < name.len() {
                let (base, digits) = name.split_at(name.len() - digits);
                (base, Some(digits))
            } else {
                (name, None)
            }
        }
    };
    let base = greek(base).unwrap_or_else(|| {
        if base.chars().count() == 1 { base.to_owned() } else { format!("\\mathit{{{}}}", escape(base)) }
    });
    let subscript = subscript.map(|s| {
        s.split('_')
            .filter(|part| !part.is_empty())
            .map(|part| {
                if part.chars().all(|c| c.is_ascii_digit()) || part.chars().count() == 1 {
                    part.to_owned()
                } else {
                    greek(part).unwrap_or_else(|| format!("\\mathrm{{{part}}}"))
                }
            })
            .collect::<Vec<_>>()
            .join(",")
    });
    (base, subscript)
}

fn with_subscript(base: String, subscript: Option<String>) -> String {
    match subscript {
        Some(s) => format!("{base}_{{{s}}}"),
        None => base,
    }
}

/// The LaTeX of a name written in a declaration: `th1` is `\theta_{1}`, `m_cart` is `m_{\mathrm{cart}}`.
#[must_use]
pub(crate) fn identifier(name: &str) -> String {
    let (base, subscript) = split(name);
    with_subscript(base, subscript)
}

/// The LaTeX of the velocity of a coordinate: `th1` gives `\dot{\theta}_{1}`.
#[must_use]
pub(crate) fn dotted(name: &str) -> String {
    let (base, subscript) = split(name);
    with_subscript(format!("\\dot{{{base}}}"), subscript)
}

/// The LaTeX of a coefficient's magnitude: `2`, `\tfrac{1}{2}`, `0.25` or `1.5 \times 10^{-20}`.
fn coefficient(c: Coeff) -> String {
    match c {
        Coeff::Rational { num, den: 1 } => num.to_string(),
        Coeff::Rational { num, den } => format!("\\tfrac{{{num}}}{{{den}}}"),
        Coeff::Float(x) => float(x),
    }
}

fn float(x: f64) -> String {
    let text = format!("{x:?}");
    match text.split_once('e') {
        Some((mantissa, exponent)) => format!("{mantissa} \\times 10^{{{exponent}}}"),
        None if x.is_infinite() => if x > 0.0 { "\\infty" } else { "-\\infty" }.to_owned(),
        None => text,
    }
}

/// The separator of the factors of a product: a thin space.
const THIN: &str = "\\,";

impl Pool {
    /// The LaTeX of a series, such as `l_{1}\,l_{2}\,m_{2}\,\cos \theta_{2} + \tfrac{1}{2}\,l_{1}^{2}\,m_{1}`.
    #[must_use]
    pub fn to_latex(&self, s: &Series, names: &dyn LatexNames) -> String {
        if s.is_zero() {
            return "0".to_owned();
        }
        let mut out = String::new();
        for (i, &(m, c)) in s.terms().iter().enumerate() {
            out.push_str(match (i, c.is_negative()) {
                (0, true) => "-",
                (0, false) => "",
                (_, true) => " - ",
                (_, false) => " + ",
            });
            out.push_str(&self.term_latex(m, c.abs(), names));
        }
        out
    }

    fn term_latex(&self, m: MonoId, c: Coeff, names: &dyn LatexNames) -> String {
        let mut numerator = Vec::new();
        // Each factor of the denominator, wrapped so it can be multiplied, and bare, for when it stands alone.
        let mut denominator: Vec<(String, String)> = Vec::new();
        for factor in self.ordered_factors(m, names) {
            match factor {
                Factor::Atom(atom, e) if e > 0 => numerator.push(self.power_latex(atom, e, names)),
                Factor::Atom(atom, e) => {
                    let bare = match *self.atom(atom) {
                        Atom::Root { base, den: 1 } if e == -1 => self.to_latex(self.series(base), names),
                        _ => self.power_latex(atom, -e, names),
                    };
                    denominator.push((self.power_latex(atom, -e, names), bare));
                }
                Factor::Trig(trig) => numerator.push(trig_latex(trig, names)),
            }
        }
        if denominator.is_empty() {
            if !c.is_one() || numerator.is_empty() {
                numerator.insert(0, coefficient(c));
            }
            return numerator.join(THIN);
        }
        // A rational coefficient joins the fraction: ½ m / l is \frac{m}{2\,l}.
        let (prefix, num, den) = match c {
            Coeff::Rational { num, den } => (None, num, den),
            Coeff::Float(x) => (Some(float(x)), 1, 1),
        };
        if num != 1 || numerator.is_empty() {
            numerator.insert(0, num.to_string());
        }
        let denominator = if den == 1 && denominator.len() == 1 {
            denominator.swap_remove(0).1
        } else {
            let mut parts: Vec<String> = denominator.into_iter().map(|(wrapped, _)| wrapped).collect();
            if den != 1 {
                parts.insert(0, den.to_string());
            }
            parts.join(THIN)
        };
        let fraction = format!("\\frac{{{}}}{{{denominator}}}", numerator.join(THIN));
        match prefix {
            Some(p) => format!("{p}{THIN}{fraction}"),
            None => fraction,
        }
    }

    /// An atom raised to a positive power, ready to be a factor of a product.
    fn power_latex(&self, atom: AtomId, e: i32, names: &dyn LatexNames) -> String {
        let power = |base: String| if e == 1 { base } else { format!("{base}^{{{e}}}") };
        match *self.atom(atom) {
            Atom::Var(v) => power(names.latex(v)),
            Atom::Root { base, den } => {
                let inner = self.to_latex(self.series(base), names);
                let root = match den {
                    1 => return power(format!("\\left({inner}\\right)")),
                    2 => format!("\\sqrt{{{inner}}}"),
                    n => format!("\\sqrt[{n}]{{{inner}}}"),
                };
                if e == 1 { root } else { format!("\\left({root}\\right)^{{{e}}}") }
            }
            Atom::Func { func, arg: id } => {
                let arg = self.to_latex(self.series(id), names);
                // A function whose notation encloses its arguments: bars, a brace of cases, a list.
                let enclosed = |body: String| if e == 1 { body } else { format!("\\left({body}\\right)^{{{e}}}") };
                let list = |ids: &[SeriesId]| {
                    let mut parts = vec![arg.clone()];
                    parts.extend(ids.iter().map(|&i| self.to_latex(self.series(i), names)));
                    parts.join(", ")
                };
                let f = match func {
                    Func::Sin => "\\sin",
                    Func::Cos => "\\cos",
                    Func::Tan => "\\tan",
                    Func::Ln => "\\ln",
                    Func::Asin => "\\arcsin",
                    Func::Acos => "\\arccos",
                    Func::Signum => "\\operatorname{sgn}",
                    Func::Abs => return enclosed(format!("\\left|{arg}\\right|")),
                    Func::Atan2 { x } => {
                        return enclosed(format!("\\operatorname{{atan2}}\\left({}\\right)", list(&[x])));
                    }
                    Func::Min { other } => return enclosed(format!("\\min\\left({}\\right)", list(&[other]))),
                    Func::Max { other } => return enclosed(format!("\\max\\left({}\\right)", list(&[other]))),
                    Func::Clamp { lo, hi } => {
                        return enclosed(format!("\\operatorname{{clamp}}\\left({}\\right)", list(&[lo, hi])));
                    }
                    Func::Select { strict, then, otherwise } => {
                        let op = if strict { ">" } else { "\\geq" };
                        let (a, b) =
                            (self.to_latex(self.series(then), names), self.to_latex(self.series(otherwise), names));
                        return enclosed(format!(
                            "\\begin{{cases}} {a} & {arg} {op} 0 \\\\ {b} & \\text{{otherwise}} \\end{{cases}}"
                        ));
                    }
                    Func::Exp => {
                        let exp = format!("e^{{{arg}}}");
                        return if e == 1 { exp } else { format!("\\left({exp}\\right)^{{{e}}}") };
                    }
                };
                let f = if e == 1 { f.to_owned() } else { format!("{f}^{{{e}}}") };
                format!("{f}\\left({arg}\\right)")
            }
        }
    }
}

/// A Fourier factor: `\cos \theta_{1}` for one variable, `\sin(\theta_{1} - 2\theta_{2})` otherwise.
fn trig_latex(trig: &Trig, names: &dyn LatexNames) -> String {
    let f = match trig.kind {
        TrigKind::Cos => "\\cos",
        TrigKind::Sin => "\\sin",
    };
    if let [(v, 1)] = *trig.freq {
        return format!("{f} {}", names.latex_cow(v));
    }
    let mut arg = String::new();
    for (i, &(v, k)) in trig.freq.iter().enumerate() {
        match (i, k < 0) {
            (0, true) => arg.push('-'),
            (0, false) => {}
            (_, true) => arg.push_str(" - "),
            (_, false) => arg.push_str(" + "),
        }
        if k.abs() != 1 {
            let _ = write!(arg, "{}", k.abs());
        }
        arg.push_str(&names.latex_cow(v));
    }
    format!("{f}({arg})")
}

#[cfg(test)]
mod tests {
    use std::collections::HashSet;

    use super::{dotted, identifier};
    use crate::ctxt::Ctxt;
    use crate::front::lower::lower;
    use crate::front::scope::Scope;
    use crate::front::variables::Variables;
    use crate::symbolic::{Pool, Series};

    const COORDINATES: [&str; 3] = ["th1", "th2", "x"];
    const PARAMETERS: [&str; 6] = ["m1", "m2", "l1", "l2", "g", "mc"];

    fn lowered(pool: &mut Pool, text: &str) -> Series {
        let scope =
            Scope::new(COORDINATES.map(String::from).to_vec(), PARAMETERS.map(String::from).to_vec(), HashSet::new());
        let expr: syn::Expr = syn::parse_str(text).expect("the test's expression parses");
        let cx = Ctxt::new();
        let value = lower(pool, &scope, &expr, &cx);
        cx.check().expect("the test's expression lowers");
        value.expect("no errors means a value").series
    }

    fn symbols() -> Variables {
        Variables::new(&COORDINATES.map(String::from), &PARAMETERS.map(String::from), &[])
    }

    /// Checks the text and the LaTeX of `input` in normal form.
    #[track_caller]
    fn check(input: &str, text: &str, latex: &str) {
        let mut pool = Pool::new();
        let s = lowered(&mut pool, input);
        assert_eq!(pool.to_text(&s, &symbols()), text, "text of {input}");
        assert_eq!(pool.to_latex(&s, &symbols()), latex, "LaTeX of {input}");
    }

    #[test]
    fn names_map_to_symbols() {
        assert_eq!(identifier("th1"), "\\theta_{1}");
        assert_eq!(identifier("theta"), "\\theta");
        assert_eq!(identifier("phi2"), "\\phi_{2}");
        assert_eq!(identifier("Omega"), "\\Omega");
        assert_eq!(identifier("x"), "x");
        assert_eq!(identifier("l10"), "l_{10}");
        assert_eq!(identifier("mc"), "\\mathit{mc}");
        assert_eq!(identifier("m_c"), "m_{c}");
        assert_eq!(identifier("m_cart"), "m_{\\mathrm{cart}}");
        assert_eq!(identifier("x_cart_1"), "x_{\\mathrm{cart},1}");
        assert_eq!(identifier("omega_theta"), "\\omega_{\\theta}");
        assert_eq!(identifier("k_"), "\\mathit{k\\_}");
        assert_eq!(identifier("q2d"), "\\mathit{q2d}");
        assert_eq!(dotted("th1"), "\\dot{\\theta}_{1}");
        assert_eq!(dotted("x_cart"), "\\dot{x}_{\\mathrm{cart}}");
        assert_eq!(dotted("theta"), "\\dot{\\theta}");
    }

    #[test]
    fn factors_are_parameters_then_coordinates_then_velocities() {
        check(
            "m2 / 2.0 * (l1 * dot(th1)).powi(2)",
            "1/2*l1^2*m2*dot(th1)^2",
            "\\tfrac{1}{2}\\,l_{1}^{2}\\,m_{2}\\,\\dot{\\theta}_{1}^{2}",
        );
        check(
            "m2 * l1 * l2 * cos(th2) * dot(th1) * dot(th2)",
            "l1*l2*m2*cos(th2)*dot(th1)*dot(th2)",
            "l_{1}\\,l_{2}\\,m_{2}\\,\\cos \\theta_{2}\\,\\dot{\\theta}_{1}\\,\\dot{\\theta}_{2}",
        );
        check("dot(x) * x * mc", "mc*x*dot(x)", "\\mathit{mc}\\,x\\,\\dot{x}");
        check("dot(th2) * dot(th1)", "dot(th1)*dot(th2)", "\\dot{\\theta}_{1}\\,\\dot{\\theta}_{2}");
    }

    #[test]
    fn coefficients_signs_and_fractions() {
        check("-m1 * g * l1 * cos(th1)", "-g*l1*m1*cos(th1)", "-g\\,l_{1}\\,m_{1}\\,\\cos \\theta_{1}");
        check("3.0 / 4.0", "3/4", "\\tfrac{3}{4}");
        check("0.0", "0", "0");
        check("1.0 - x", "1 - x", "1 - x");
        check("m1 * g / (2.0 * l1)", "1/2*g*m1/l1", "\\frac{g\\,m_{1}}{2\\,l_{1}}");
        check("1.0 / (m1 * l2)", "1/(l2*m1)", "\\frac{1}{l_{2}\\,m_{1}}");
        check("m1 / (m1 + m2)", "m1/(m1 + m2)", "\\frac{m_{1}}{m_{1} + m_{2}}");
        check("1e-20 * x", "1e-20*x", "1 \\times 10^{-20}\\,x");
    }

    #[test]
    fn functions_powers_and_roots() {
        check("sin(th1 - th2)", "sin(th1 - th2)", "\\sin(\\theta_{1} - \\theta_{2})");
        check("cos(2.0 * th1 + th2)", "cos(2*th1 + th2)", "\\cos(2\\theta_{1} + \\theta_{2})");
        check("sqrt(l1 + l2)", "sqrt(l1 + l2)", "\\sqrt{l_{1} + l_{2}}");
        check(
            "sqrt(x + l1).powi(3)",
            "x*sqrt(x + l1) + l1*sqrt(x + l1)",
            "x\\,\\sqrt{x + l_{1}} + l_{1}\\,\\sqrt{x + l_{1}}",
        );
        check(
            "(x + l1).powf(-1.5)",
            "1/(sqrt(x + l1)*(x + l1))",
            "\\frac{1}{\\sqrt{x + l_{1}}\\,\\left(x + l_{1}\\right)}",
        );
        check("exp(g * x)", "exp(g*x)", "e^{g\\,x}");
        check("ln(x).powi(2)", "ln(x)^2", "\\ln^{2}\\left(x\\right)");
        check("x.powf(1.0 / 3.0)", "(x)^(1/3)", "\\sqrt[3]{x}");
    }

    #[test]
    fn nonsmooth_functions() {
        check("abs(x - l1)", "abs(x - l1)", "\\left|x - l_{1}\\right|");
        check("abs(x).powi(2)", "abs(x)^2", "\\left(\\left|x\\right|\\right)^{2}");
        check("g * signum(x)", "g*signum(x)", "g\\,\\operatorname{sgn}\\left(x\\right)");
        check(
            "asin(x) + acos(th1)",
            "asin(x) + acos(th1)",
            "\\arcsin\\left(x\\right) + \\arccos\\left(\\theta_{1}\\right)",
        );
        check("atan2(x, l1)", "atan2(x, l1)", "\\operatorname{atan2}\\left(x, l_{1}\\right)");
        check("min(x, g)", "min(x, g)", "\\min\\left(x, g\\right)");
        check("x.clamp(-g, g)", "clamp(x, -g, g)", "\\operatorname{clamp}\\left(x, -g, g\\right)");
        check(
            "if x > l1 { g } else { 0.0 }",
            "(if x - l1 > 0 { g } else { 0 })",
            "\\begin{cases} g & x - l_{1} > 0 \\\\ 0 & \\text{otherwise} \\end{cases}",
        );
    }
}
