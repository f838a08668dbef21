//! Readable text of series, for documentation, diagnostics and the inspection tool.
//!
//! The factors of a term are printed in a fixed reading order, shared with the LaTeX printer of `latex.rs`:
//! parameters (and other factors free of coordinates and velocities) first, then functions of the coordinates,
//! then velocities, so that `l1^2*m2*dot(th1)^2` reads like the textbook's m₂ l₁² θ̇₁². Within each group plain
//! variables come first, ordered by name with digit runs compared as numbers (`l2` before `l10`), then compound
//! factors (roots, functions) and finally the Fourier factor `cos(…)` or `sin(…)`.

use std::borrow::Cow;
use std::cmp::Ordering;
use std::fmt::{self, Write};

use super::{Atom, AtomId, Coeff, Func, MonoId, Pool, Series, Trig, TrigKind, Var};

/// Names variables when printing.
pub trait Names {
    /// The name of a variable, for example `th1`, `dot(th1)` or `m1`.
    fn name(&self, v: Var) -> String;

    /// [`Names::name`], borrowed where the names are stored: the printers sort and write every factor by its
    /// name, and a copy of the name per factor was most of their allocations.
    fn name_cow(&self, v: Var) -> Cow<'_, str> {
        Cow::Owned(self.name(v))
    }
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
            Var::Acc(i) => format!("ddot(q{i})"),
            Var::Force(i) => format!("tau{i}"),
        }
    }
}

impl<F: Fn(Var) -> String> Names for F {
    fn name(&self, v: Var) -> String {
        self(v)
    }
}

/// One factor of a monomial, in the order the printers show them.
pub(super) enum Factor<'a> {
    /// An atom and its exponent, which is never zero.
    Atom(AtomId, i32),
    /// The monomial's Fourier factor.
    Trig(&'a Trig),
}

/// What a factor depends on, the primary key of the reading order.
#[derive(Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Group {
    /// Neither coordinates nor velocities: parameters and constants.
    Parameters,
    /// Coordinates (or time), but no velocity.
    Coordinates,
    /// A velocity.
    Velocities,
}

/// The reading-order key of a factor: its group, its kind, the name of a variable, and its atom.
type SortKey<'n> = (Group, u8, Cow<'n, str>, AtomId);

fn group_of(vars: impl IntoIterator<Item = Var>) -> Group {
    let mut group = Group::Parameters;
    for v in vars {
        let g = match v {
            Var::Param(_) => Group::Parameters,
            Var::Coord(_) | Var::Time | Var::Input(_) | Var::Acc(_) | Var::Force(_) => Group::Coordinates,
            Var::Vel(_) => Group::Velocities,
        };
        group = group.max(g);
    }
    group
}

/// Compares names so that runs of digits count as numbers: `l2` < `l10`, `m` < `m1`.
pub(super) fn natural_cmp(a: &str, b: &str) -> Ordering {
    let (mut a, mut b) = (a, b);
    loop {
        match (a.chars().next(), b.chars().next()) {
            (None, None) => return Ordering::Equal,
            (None, Some(_)) => return Ordering::Less,
            (Some(_), None) => return Ordering::Greater,
            (Some(x), Some(y)) if x.is_ascii_digit() && y.is_ascii_digit() => {
                let split = |s: &str| s.find(|c: char| !c.is_ascii_digit()).unwrap_or(s.len());
                let (da, ra) = a.split_at(split(a));
                let (db, rb) = b.split_at(split(b));
                let (na, nb) = (da.trim_start_matches('0'), db.trim_start_matches('0'));
                let order = na.len().cmp(&nb.len()).then_with(|| na.cmp(nb)).then_with(|| da.len().cmp(&db.len()));
                if order != Ordering::Equal {
                    return order;
                }
                (a, b) = (ra, rb);
            }
            (Some(x), Some(y)) => {
                if x != y {
                    return x.cmp(&y);
                }
                (a, b) = (&a[x.len_utf8()..], &b[y.len_utf8()..]);
            }
        }
    }
}

impl Pool {
    /// The text of a series, such as `l1*l2*m2*cos(th1 - th2) + 1/2*l1^2*m1`.
    #[must_use]
    pub fn to_text(&self, s: &Series, names: &dyn Names) -> String {
        let mut out = String::new();
        self.write_series(&mut out, s, names).expect("writing to a String cannot fail");
        out
    }

    /// The factors of a monomial in reading order (see the module documentation); `names` orders the variables.
    pub(super) fn ordered_factors(&self, m: MonoId, names: &dyn Names) -> Vec<Factor<'_>> {
        let mono = self.mono(m);
        // The sort key: group, kind (0 a variable, 1 a compound atom, 2 the Fourier factor), then the name of a
        // variable or the id of a compound atom, so the order is total and does not depend on interning order
        // except between compound atoms.
        let mut keyed: Vec<(SortKey<'_>, Factor<'_>)> = mono
            .factors
            .iter()
            .map(|&(atom, e)| {
                let group = group_of(self.atom_vars(atom).iter().copied());
                let key = match *self.atom(atom) {
                    Atom::Var(v) => (group, 0, names.name_cow(v), atom),
                    _ => (group, 1, Cow::Borrowed(""), atom),
                };
                (key, Factor::Atom(atom, e))
            })
            .collect();
        if let Some(trig) = &mono.trig {
            let group = group_of(trig.freq.iter().map(|(v, _)| *v));
            keyed.push(((group, 2, Cow::Borrowed(""), AtomId(u32::MAX)), Factor::Trig(trig)));
        }
        keyed.sort_by(|(a, _), (b, _)| {
            (a.0, a.1).cmp(&(b.0, b.1)).then_with(|| natural_cmp(&a.2, &b.2)).then_with(|| a.3.cmp(&b.3))
        });
        keyed.into_iter().map(|(_, f)| f).collect()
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
        let mut numerator = Vec::new();
        let mut denominator = Vec::new();
        if !c.is_one() || m == MonoId::ONE {
            numerator.push(c.to_string());
        }
        for factor in self.ordered_factors(m, names) {
            match factor {
                Factor::Atom(atom, e) => {
                    let text = self.atom_text(atom, names);
                    let power = |e: i32| if e == 1 { text.clone() } else { format!("{text}^{e}") };
                    if e > 0 { numerator.push(power(e)) } else { denominator.push(power(-e)) }
                }
                Factor::Trig(trig) => {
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
                        arg.push_str(&names.name_cow(v));
                    }
                    numerator.push(format!("{f}({arg})"));
                }
            }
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
                let text = |id| self.to_text(self.series(id), names);
                let f = match func {
                    Func::Sin => "sin",
                    Func::Cos => "cos",
                    Func::Tan => "tan",
                    Func::Exp => "exp",
                    Func::Ln => "ln",
                    Func::Abs => "abs",
                    Func::Signum => "signum",
                    Func::Asin => "asin",
                    Func::Acos => "acos",
                    Func::Atan2 { x } => return format!("atan2({}, {})", text(arg), text(x)),
                    Func::Min { other } => return format!("min({}, {})", text(arg), text(other)),
                    Func::Max { other } => return format!("max({}, {})", text(arg), text(other)),
                    Func::Clamp { lo, hi } => return format!("clamp({}, {}, {})", text(arg), text(lo), text(hi)),
                    Func::Select { strict, then, otherwise } => {
                        let op = if strict { ">" } else { ">=" };
                        return format!(
                            "(if {} {op} 0 {{ {} }} else {{ {} }})",
                            text(arg),
                            text(then),
                            text(otherwise)
                        );
                    }
                };
                format!("{f}({})", text(arg))
            }
        }
    }
}
