//! Numeric evaluation of series in `f64`, the reference semantics that tests compare generated code against.

use std::collections::HashMap;

use super::{Atom, AtomId, Func, MonoId, Pool, Series, TrigKind, Var};

impl Pool {
    /// Evaluates a series with the variables' values given by `env`.
    pub fn eval(&self, s: &Series, env: &dyn Fn(Var) -> f64) -> f64 {
        let mut memo = HashMap::new();
        self.eval_series(s, env, &mut memo)
    }

    fn eval_series(&self, s: &Series, env: &dyn Fn(Var) -> f64, memo: &mut HashMap<AtomId, f64>) -> f64 {
        s.terms().iter().map(|&(m, c)| c.to_f64() * self.eval_mono(m, env, memo)).sum()
    }

    fn eval_mono(&self, m: MonoId, env: &dyn Fn(Var) -> f64, memo: &mut HashMap<AtomId, f64>) -> f64 {
        let mono = self.mono(m);
        let mut value = 1.0;
        for &(atom, e) in &*mono.factors {
            value *= self.eval_atom_power(atom, e, env, memo);
        }
        if let Some(trig) = &mono.trig {
            let arg: f64 = trig.freq.iter().map(|&(v, k)| f64::from(k) * env(v)).sum();
            value *= match trig.kind {
                TrigKind::Cos => arg.cos(),
                TrigKind::Sin => arg.sin(),
            };
        }
        value
    }

    fn eval_atom_power(&self, atom: AtomId, e: i32, env: &dyn Fn(Var) -> f64, memo: &mut HashMap<AtomId, f64>) -> f64 {
        match *self.atom(atom) {
            Atom::Var(v) => env(v).powi(e),
            Atom::Root { base, den } => {
                let x = self.eval_series(self.series(base), env, memo);
                match den {
                    1 => x.powi(e),
                    2 => x.sqrt().powi(e),
                    _ => x.powf(f64::from(e) / f64::from(den)),
                }
            }
            Atom::Func { func, arg } => {
                let x = match memo.get(&atom) {
                    Some(&x) => x,
                    None => {
                        let y = self.eval_series(self.series(arg), env, memo);
                        let mut operand = |id| self.eval_series(self.series(id), env, memo);
                        let x = match func {
                            Func::Sin => y.sin(),
                            Func::Cos => y.cos(),
                            Func::Tan => y.tan(),
                            Func::Exp => y.exp(),
                            Func::Ln => y.ln(),
                            Func::Abs => y.abs(),
                            Func::Signum => y.signum(),
                            Func::Asin => y.asin(),
                            Func::Acos => y.acos(),
                            Func::Atan2 { x } => y.atan2(operand(x)),
                            Func::Min { other } => y.min(operand(other)),
                            Func::Max { other } => y.max(operand(other)),
                            Func::Clamp { lo, hi } => clamp(y, operand(lo), operand(hi)),
                            Func::Select { strict, then, otherwise } => {
                                let holds = if strict { y > 0.0 } else { y >= 0.0 };
                                operand(if holds { then } else { otherwise })
                            }
                        };
                        memo.insert(atom, x);
                        x
                    }
                };
                x.powi(e)
            }
        }
    }
}

/// Clamping as simba's `RealField::clamp` does it, which generated code calls: no panic when `lo > hi`.
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}
