//! The planar chain (and the double pendulum, its two-link case) as a symplex user derives it: T in closed form
//! and V from the heights of the point masses, `manipulator_equation`, and `to_rust_fn` for M, C, g and the
//! bias C q̇ + g. Shared by `build.rs`, which writes the code, and the derivation bench, which times the same steps.

// The sums index q, q̇ and the lengths by the same link numbers, as the formulas do (the workspace allows this lint
// for the same reason).
#![allow(clippy::needless_range_loop)]

use symplex::dynamics::manipulator_equation;
use symplex::matrix::Matrix;
use symplex::prelude::*;

use crate::numbers::{GRAVITY_HUNDREDTHS, length_hundredths, mass_hundredths};

/// How the masses, lengths and gravity enter the derivation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parameters {
    /// Symbols `m1…mn`, `l1…ln`, `g`, which become arguments of the generated functions.
    Symbols,
    /// The numbers of `crate::numbers` as exact rationals, folded
    /// into the generated code's literals.
    Numbers,
}

/// The Rust source of the generated functions of one system, each a complete `pub fn`.
#[derive(Clone, Debug)]
pub struct Generated {
    /// `mass(q…, [params…]) -> [f64; n²]`, M row by row.
    pub mass: String,
    /// `coriolis(q…, qd…, [params…]) -> [f64; n²]`, C row by row.
    pub coriolis: String,
    /// `gravity(q…, [params…]) -> [f64; n]`.
    pub gravity: String,
    /// `bias(q…, qd…, [params…]) -> [f64; n]`, C q̇ + g.
    pub bias: String,
}

/// Derives M, C, g and C q̇ + g of the `n`-link chain whose angles are named `{coordinate}1…{coordinate}n` and
/// writes each as a Rust function.
///
/// # Errors
/// When symplex's derivation or code generation fails.
pub fn derive_chain(n: usize, coordinate: &str, parameters: Parameters) -> Result<Generated, SymplexError> {
    derive(n, coordinate, parameters, true)
}

/// [`derive_chain`] without the bias function: `manipulator_equation` and the code of M, C and g only, the work
/// that the derivation bench times.
///
/// # Errors
/// When symplex's derivation or code generation fails.
pub fn derive_chain_mcg(n: usize, coordinate: &str, parameters: Parameters) -> Result<Generated, SymplexError> {
    derive(n, coordinate, parameters, false)
}

fn derive(n: usize, coordinate: &str, parameters: Parameters, bias: bool) -> Result<Generated, SymplexError> {
    let ctx = Context::new();
    let q_names: Vec<String> = (1..=n).map(|i| format!("{coordinate}{i}")).collect();
    let qd_names: Vec<String> = (1..=n).map(|i| format!("{coordinate}d{i}")).collect();
    let m_names: Vec<String> = (1..=n).map(|i| format!("m{i}")).collect();
    let l_names: Vec<String> = (1..=n).map(|i| format!("l{i}")).collect();
    let q: Vec<Ex> = q_names.iter().map(|s| ctx.symbol(s)).collect();
    let qd: Vec<Ex> = qd_names.iter().map(|s| ctx.symbol(s)).collect();
    let (m, l, g): (Vec<Ex>, Vec<Ex>, Ex) = match parameters {
        Parameters::Symbols => (
            m_names.iter().map(|s| ctx.symbol(s)).collect(),
            l_names.iter().map(|s| ctx.symbol(s)).collect(),
            ctx.symbol("g"),
        ),
        Parameters::Numbers => (
            (1..=n).map(|i| ctx.rational(mass_hundredths(i), 100)).collect(),
            (1..=n).map(|i| ctx.rational(length_hundredths(i), 100)).collect(),
            ctx.rational(GRAVITY_HUNDREDTHS, 100),
        ),
    };
    // T in the closed form a symplex user writes (as symplex's `examples/dynamics.rs` does for the double
    // pendulum): |v_i|² = Σ_{j,k ≤ i} l_j l_k q̇_j q̇_k cos(q_j − q_k). Derived from the positions by
    // `total_time_derivative` instead, symplex does not reduce sin² + cos² and emits M₁₁ of the double pendulum as
    // (cos²θ₁ l₁² + sin²θ₁ l₁²)(m₁ + m₂). V from the heights y_i = −Σ_{j ≤ i} l_j cos q_j.
    let half = ctx.rational(1, 2);
    let two = ctx.int(2);
    let mut y = ctx.int(0);
    let (mut kinetic, mut potential) = (ctx.int(0), ctx.int(0));
    for i in 0..n {
        y = &y - &(&l[i] * &q[i].cos());
        potential = &potential + &(&(&g * &m[i]) * &y);
        let mut speed2 = ctx.int(0);
        for j in 0..=i {
            speed2 = &speed2 + &(&l[j].powi(2) * &qd[j].powi(2));
            for k in j + 1..=i {
                let cross = &(&(&two * &l[j]) * &l[k]) * &(&qd[j] * &qd[k]);
                speed2 = &speed2 + &(&cross * &(&q[j] - &q[k]).cos());
            }
        }
        kinetic = &kinetic + &(&(&half * &m[i]) * &speed2);
    }

    let q_refs: Vec<&Ex> = q.iter().collect();
    let qd_refs: Vec<&Ex> = qd.iter().collect();
    let eq = manipulator_equation(&kinetic, &potential, &q_refs, &qd_refs)?;

    let params: Vec<&str> = match parameters {
        Parameters::Symbols => m_names.iter().chain(&l_names).map(String::as_str).chain(["g"]).collect(),
        Parameters::Numbers => Vec::new(),
    };
    let q_args: Vec<&str> = q_names.iter().map(String::as_str).chain(params.iter().copied()).collect();
    let qqd_args: Vec<&str> =
        q_names.iter().chain(&qd_names).map(String::as_str).chain(params.iter().copied()).collect();

    let gravity = Matrix::new(eq.gravity.iter().map(|e| vec![e.clone()]).collect())?;
    let bias = if bias {
        let rows = (0..n)
            .map(|i| {
                let mut b = eq.gravity[i].clone();
                for j in 0..n {
                    b = &b + &(eq.coriolis.get(i, j) * &qd[j]);
                }
                vec![b.eval()]
            })
            .collect();
        Matrix::new(rows)?.to_rust_fn("bias", &qqd_args)?
    } else {
        String::new()
    };
    Ok(Generated {
        mass: eq.mass.to_rust_fn("mass", &q_args)?,
        coriolis: eq.coriolis.to_rust_fn("coriolis", &qqd_args)?,
        gravity: gravity.to_rust_fn("gravity", &q_args)?,
        bias,
    })
}
