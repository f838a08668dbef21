//! Butcher tableaux of the explicit Runge-Kutta methods, kept as data next to their literature sources.
//!
//! The coefficients are exact rationals written as `f64` quotients, so each is the correctly rounded value. The
//! integrators convert them to their scalar type once per integration.

/// The coefficients of an explicit Runge-Kutta method with `S` stages.
///
/// Stage `i` evaluates the dynamics at `t + c[i]·h` and `x + h·Σⱼ a[i][j]·kⱼ` (with `j < i`: `a` is strictly lower
/// triangular), and the step is `x + h·Σᵢ b[i]·kᵢ`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ButcherTableau<const S: usize> {
    /// The method's usual name.
    pub name: &'static str,
    /// The order of the solution `b`.
    pub order: usize,
    /// The stage coefficients, strictly lower triangular.
    pub a: [[f64; S]; S],
    /// The weights of the solution.
    pub b: [f64; S],
    /// The nodes: the stage times as fractions of the step.
    pub c: [f64; S],
}

/// An explicit Runge-Kutta pair: a method and an embedded method of lower order sharing its stages.
///
/// The difference of the two solutions, `h·Σᵢ e[i]·kᵢ`, estimates the local error of the lower-order one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EmbeddedTableau<const S: usize> {
    /// The method whose solution is propagated.
    pub method: ButcherTableau<S>,
    /// The weights of the embedded solution.
    pub b_embedded: [f64; S],
    /// The order of the embedded solution.
    pub embedded_order: usize,
    /// The error weights e = b − b_embedded, as exact rationals rather than rounded differences.
    pub e: [f64; S],
    /// First same as last: the last stage is evaluated at the new solution, so it is the first stage of the next
    /// step.
    pub fsal: bool,
}

/// Explicit Euler: one stage, order 1.
///
/// L. Euler, *Institutionum calculi integralis* (1768); Hairer, Nørsett & Wanner, *Solving Ordinary Differential
/// Equations I*, 2nd ed. (Springer, 1993), Sec. I.7.
pub const EXPLICIT_EULER: ButcherTableau<1> =
    ButcherTableau { name: "explicit Euler", order: 1, a: [[0.0]], b: [1.0], c: [0.0] };

/// The classical fourth-order Runge-Kutta method.
///
/// W. Kutta, "Beitrag zur näherungsweisen Integration totaler Differentialgleichungen", *Z. Math. Phys.* 46 (1901)
/// 435–453; Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, Sec. II.1, Table 1.2 (left).
pub const CLASSICAL_RK4: ButcherTableau<4> = ButcherTableau {
    name: "classical Runge-Kutta",
    order: 4,
    a: [[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

/// The Dormand-Prince 5(4) pair, DOPRI5: seven stages, FSAL, fifth-order solution, fourth-order error estimate.
///
/// J. R. Dormand and P. J. Prince, "A family of embedded Runge-Kutta formulae", *J. Comput. Appl. Math.* 6(1)
/// (1980) 19–26; Hairer, Nørsett & Wanner, *Solving Ordinary Differential Equations I*, Sec. II.5, Table 5.2. The
/// error weights are those of Hairer's code `DOPRI5`.
pub const DORMAND_PRINCE_54: EmbeddedTableau<7> = EmbeddedTableau {
    method: ButcherTableau {
        name: "Dormand-Prince 5(4)",
        order: 5,
        a: [
            [0.0; 7],
            [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0, 0.0],
            [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0, 0.0, 0.0, 0.0],
            [9017.0 / 3168.0, -355.0 / 33.0, 46732.0 / 5247.0, 49.0 / 176.0, -5103.0 / 18656.0, 0.0, 0.0],
            [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
        ],
        b: [35.0 / 384.0, 0.0, 500.0 / 1113.0, 125.0 / 192.0, -2187.0 / 6784.0, 11.0 / 84.0, 0.0],
        c: [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0],
    },
    b_embedded: [
        5179.0 / 57600.0,
        0.0,
        7571.0 / 16695.0,
        393.0 / 640.0,
        -92097.0 / 339200.0,
        187.0 / 2100.0,
        1.0 / 40.0,
    ],
    embedded_order: 4,
    e: [71.0 / 57600.0, 0.0, -71.0 / 16695.0, 71.0 / 1920.0, -17253.0 / 339200.0, 22.0 / 525.0, -1.0 / 40.0],
    fsal: true,
};

/// The coefficients `d` of the fourth-order continuous extension of [`DORMAND_PRINCE_54`].
///
/// With θ = (t − t₀)/h, θ₁ = 1 − θ and Δ = x₁ − x₀, the dense output is
/// x₀ + θ(Δ + θ₁(h·k₁ − Δ + θ(Δ − h·k₇ − (h·k₁ − Δ) + θ₁·h·Σᵢ dᵢkᵢ))).
/// L. F. Shampine, "Some practical Runge-Kutta formulas", *Math. Comp.* 46 (1986) 135–150; Hairer, Nørsett &
/// Wanner, *Solving Ordinary Differential Equations I*, Sec. II.6, and the routine `CONTD5` of their code `DOPRI5`.
pub const DORMAND_PRINCE_54_DENSE: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

#[cfg(test)]
mod tests {
    use super::*;

    /// The order conditions of Butcher's rooted trees up to order 5, as (Σ bᵢΦᵢ(t), 1/γ(t)) pairs.
    fn order_conditions<const S: usize>(a: &[[f64; S]; S], b: &[f64; S], c: &[f64; S]) -> Vec<(usize, f64, f64)> {
        let dot = |u: &[f64; S], v: &[f64; S]| u.iter().zip(v).map(|(x, y)| x * y).sum::<f64>();
        let mul = |u: &[f64; S], v: &[f64; S]| std::array::from_fn::<f64, S, _>(|i| u[i] * v[i]);
        let apply = |v: &[f64; S]| std::array::from_fn::<f64, S, _>(|i| dot(&a[i], v));
        let ones = [1.0; S];
        let c2 = mul(c, c);
        let c3 = mul(&c2, c);
        let ac = apply(c);
        let ac2 = apply(&c2);
        let aac = apply(&ac);
        vec![
            (1, dot(b, &ones), 1.0),
            (2, dot(b, c), 1.0 / 2.0),
            (3, dot(b, &c2), 1.0 / 3.0),
            (3, dot(b, &ac), 1.0 / 6.0),
            (4, dot(b, &c3), 1.0 / 4.0),
            (4, dot(b, &mul(c, &ac)), 1.0 / 8.0),
            (4, dot(b, &ac2), 1.0 / 12.0),
            (4, dot(b, &aac), 1.0 / 24.0),
            (5, dot(b, &mul(&c3, c)), 1.0 / 5.0),
            (5, dot(b, &mul(&c2, &ac)), 1.0 / 10.0),
            (5, dot(b, &mul(c, &ac2)), 1.0 / 15.0),
            (5, dot(b, &mul(c, &aac)), 1.0 / 30.0),
            (5, dot(b, &mul(&ac, &ac)), 1.0 / 20.0),
            (5, dot(b, &apply(&c3)), 1.0 / 20.0),
            (5, dot(b, &apply(&mul(c, &ac))), 1.0 / 40.0),
            (5, dot(b, &apply(&ac2)), 1.0 / 60.0),
            (5, dot(b, &apply(&aac)), 1.0 / 120.0),
        ]
    }

    /// Checks the row sums and every order condition up to `order`, and that order `order + 1` fails somewhere.
    fn check<const S: usize>(tableau: &ButcherTableau<S>, b: &[f64; S], order: usize) {
        for i in 0..S {
            assert!((tableau.a[i].iter().sum::<f64>() - tableau.c[i]).abs() < 1e-15, "{}: row {i}", tableau.name);
            assert!(tableau.a[i][i..].iter().all(|&v| v == 0.0), "{}: row {i} is not explicit", tableau.name);
        }
        let conditions = order_conditions(&tableau.a, b, &tableau.c);
        for &(p, got, want) in conditions.iter().filter(|(p, ..)| *p <= order) {
            assert!((got - want).abs() < 1e-14, "{}: order {p} condition {got} != {want}", tableau.name);
        }
        if order < 5 {
            let next = conditions.iter().filter(|(p, ..)| *p == order + 1);
            assert!(next.clone().any(|&(_, got, want)| (got - want).abs() > 1e-6), "{}: order > {order}", tableau.name);
        }
    }

    #[test]
    fn euler_and_rk4_satisfy_their_order_conditions() {
        check(&EXPLICIT_EULER, &EXPLICIT_EULER.b, EXPLICIT_EULER.order);
        check(&CLASSICAL_RK4, &CLASSICAL_RK4.b, CLASSICAL_RK4.order);
    }

    #[test]
    fn dormand_prince_pair_has_orders_5_and_4() {
        let pair = &DORMAND_PRINCE_54;
        check(&pair.method, &pair.method.b, 5);
        check(&pair.method, &pair.b_embedded, pair.embedded_order);
        for i in 0..7 {
            assert!((pair.method.b[i] - pair.b_embedded[i] - pair.e[i]).abs() < 1e-16, "e[{i}]");
        }
        // FSAL: the last stage is evaluated at the new solution.
        assert!(pair.fsal);
        assert_eq!(pair.method.a[6], pair.method.b);
        assert_eq!(pair.method.c[6], 1.0);
    }

    #[test]
    fn dense_output_weights_make_a_fourth_order_extension() {
        // At θ = 1/2 the continuous extension's weights bᵢ(θ) must satisfy the order conditions of order ≤ 4 with
        // the right-hand sides θ^ρ(t)/γ(t), scaled here by 1/θ^ρ. The weights come from expanding the formula in
        // the doc of `DORMAND_PRINCE_54_DENSE` in the stage derivatives (Δ = h·Σ bᵢkᵢ).
        let theta: f64 = 0.5;
        let b = DORMAND_PRINCE_54.method.b;
        let d = DORMAND_PRINCE_54_DENSE;
        let t1 = 1.0 - theta;
        let weights: [f64; 7] = std::array::from_fn(|i| {
            let k1 = if i == 0 { 1.0 } else { 0.0 };
            let k7 = if i == 6 { 1.0 } else { 0.0 };
            let bspl = k1 - b[i];
            theta * (b[i] + t1 * (bspl + theta * (b[i] - k7 - bspl + t1 * d[i])))
        });
        let conditions = order_conditions(&DORMAND_PRINCE_54.method.a, &weights, &DORMAND_PRINCE_54.method.c);
        let orders = [1, 2, 3, 3, 4, 4, 4, 4];
        for (&(p, got, want), &rho) in conditions.iter().zip(&orders) {
            assert_eq!(p, rho);
            let want = want * theta.powi(rho as i32);
            assert!((got - want).abs() < 1e-14, "dense order {p}: {got} != {want}");
        }
    }
}
