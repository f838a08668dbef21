//! Readable text of series, for documentation, diagnostics and the inspection tool.

use std::fmt::{self, Write};

use super::{Atom, AtomId, Coeff, Func, MonoId, Pool, Series, TrigKind, Var};

/// Names variables when printing.
pub trait Names {
    /// The name of a variable, for example `th1`, `dot(th1)` or `m1`.
    fn name(&self, v: Var) -> String;
}

/// The default names: `q0`, `dot(q0)`, `p0`, `t`, `u0`.
impl Names for () {
    fn name(&self, v: Var) -> String {
        match v {
            Var::Coord(i) => format!("q{i}"),
            Var::Vel(i) => format!("dot(q{i})"),
            Var::Param(i) => format!("p{i}"),
            Var::Time => "t".to_owned(),
            Var::Input(i) => format!("u{i}"),
        }
    }
}

impl<F: Fn(Var) -> String> Names for F {
    fn name(&self, v: Var) -> String {
        self(v)
    }
}

impl Pool {
    /// The text of a series, such as `m2*l1*l2*cos(th1 - th2) + 1/2*m1*l1^2`.
    #[must_use]
    pub fn to_text(&self, s: &Series, names: &dyn Names) -> String {
        let mut out = String::new();
        self.write_series(&mut out, s, names).expect("writing to a String cannot fail");
        out
    }

    fn write_series(&self, out: &mut String, s: &Series, names: &dyn Names) -> fmt::Result {
        if s.is_zero() {
            return out.write_str("0");
        }
        for (i, &(m, c)) in s.terms().iter().enumerate() {
            let magnitude = c.abs();
            match (i, c.is_negative()) {
                (0, true) => out.write_str("-")?,
                (0, false) => {}
                (_, true) => out.write_str(" - ")?,
                (_, false) => out.write_str(" + ")?,
            }
            self.write_term(out, m, magnitude, names)?;
        }
        Ok(())
    }

    fn write_term(&self, out: &mut String, m: MonoId, c: Coeff, names: &dyn Names) -> fmt::Result {
        let mono = self.mono(m);
        let mut numerator = Vec::new();
        let mut denominator = Vec::new();
        if !c.is_one() || m == MonoId::ONE {
            numerator.push(c.to_string());
        }
        for &(atom, e) in &*mono.factors {
            let text = self.atom_text(atom, names);
            let power = |e: i32| if e == 1 { text.clone() } else { format!("{text}^{e}") };
            if e > 0 { numerator.push(power(e)) } else { denominator.push(power(-e)) }
        }
        if let Some(trig) = &mono.trig {
            let f = match trig.kind {
                TrigKind::Cos => "cos",
                TrigKind::Sin => "sin",
            };
            let mut arg = String::new();
            for (i, &(v, k)) in trig.freq.iter().enumerate() {
                let sign = if k < 0 { "-" } else { "+" };
                if i > 0 {
                    write!(arg, " {sign} ")?;
                } else if k < 0 {
                    arg.push('-');
                }
                if k.abs() != 1 {
                    write!(arg, "{}*", k.abs())?;
                }
                arg.push_str(&names.name(v));
            }
            numerator.push(format!("{f}({arg})"));
        }
        if numerator.is_empty() {
            numerator.push("1".to_owned());
        }
        out.write_str(&numerator.join("*"))?;
        match denominator.len() {
            0 => Ok(()),
            1 => write!(out, "/{}", denominator[0]),
            _ => write!(out, "/({})", denominator.join("*")),
        }
    }

    fn atom_text(&self, atom: AtomId, names: &dyn Names) -> String {
        match *self.atom(atom) {
            Atom::Var(v) => names.name(v),
            Atom::Root { base, den } => {
                let inner = self.to_text(self.series(base), names);
                match den {
                    1 => format!("({inner})"),
                    2 => format!("sqrt({inner})"),
                    n => format!("({inner})^(1/{n})"),
                }
            }
            Atom::Func { func, arg } => {
                let f = match func {
                    Func::Sin => "sin",
                    Func::Cos => "cos",
                    Func::Tan => "tan",
                    Func::Exp => "exp",
                    Func::Ln => "ln",
                };
                format!("{f}({})", self.to_text(self.series(arg), names))
            }
        }
    }
}
