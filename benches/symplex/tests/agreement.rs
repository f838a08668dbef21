//! symplex's generated M, C, g and C q̇ + g against lagrange's, at random states and parameters, for the double
//! pendulum and the chains n = 2..10 in both variants (parameters as arguments and fields, and folded into
//! literals), so that the benchmark compares equal work and each side is an oracle for the other; forward dynamics
//! of both and the careful hand-written double pendulum as well.

use lagrange::nalgebra::{SMatrix, SVector, Vector2};
use lagrange::prelude::*;
use lagrange_vs_symplex::lagrange_common::DoublePendulum;
use lagrange_vs_symplex::{
    SymplexSystem, folded_parameters, handwritten, lagrange_systems as ls, symplex_generated as sg,
};

/// The bound on every difference, relative to the largest entry of the compared quantity.
const RELATIVE: f64 = 1e-10;
/// Random states per system and variant.
const CASES: usize = 50;

/// SplitMix64: a seeded generator, so a failure is reproduced by rerunning the test.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }

    fn vector<const N: usize>(&mut self, lo: f64, hi: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| self.uniform(lo, hi))
    }

    /// `[m1…mn, l1…ln, g]`: masses in [0.5, 2], lengths in [0.5, 1.5], gravity in [5, 15].
    fn parameters<const P: usize>(&mut self) -> [f64; P] {
        let n = (P - 1) / 2;
        std::array::from_fn(|k| {
            if k < n {
                self.uniform(0.5, 2.0)
            } else if k < 2 * n {
                self.uniform(0.5, 1.5)
            } else {
                self.uniform(5.0, 15.0)
            }
        })
    }
}

/// The largest difference of `a` and `b` relative to the largest entry of `b` (1 when `b` is zero).
fn relative<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax().max(f64::MIN_POSITIVE)
}

/// Asserts that `a` and `b` agree to [`RELATIVE`], naming the system, the function and the state.
fn agree<const R: usize, const C: usize>(what: &str, a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>, state: &str) {
    let error = relative(a, b);
    assert!(error <= RELATIVE, "{what}: relative difference {error:e} at {state}\nsymplex {a}lagrange {b}");
}

/// M, C, g and C q̇ + g of symplex against lagrange at one random state, and forward dynamics: symplex's M and
/// C q̇ + g with nalgebra's Cholesky (and Cramer's rule for n = 2) against lagrange's `forward_dynamics`.
fn compare<L, S, const N: usize>(name: &str, lagrange: &L, symplex: &S, rng: &mut Rng)
where
    L: Lagrangian<N, Scalar = f64>,
    S: SymplexSystem<N>,
{
    let (q, qd, tau) = (rng.vector::<N>(-3.2, 3.2), rng.vector::<N>(-2.0, 2.0), rng.vector::<N>(-1.0, 1.0));
    let state = format!("q = {q:?}, qd = {qd:?}");
    agree(&format!("{name} M"), &symplex.mass(&q), &lagrange.mass_matrix(&q), &state);
    agree(&format!("{name} C"), &symplex.coriolis(&q, &qd), &lagrange.coriolis_matrix(&q, &qd), &state);
    agree(&format!("{name} g"), &symplex.gravity(&q), &lagrange.gravity(&q), &state);
    let bias = lagrange.coriolis_matrix(&q, &qd) * qd + lagrange.gravity(&q);
    agree(&format!("{name} C q̇ + g"), &symplex.bias(&q, &qd), &bias, &state);
    // The solve multiplies the differences by the condition number of M, so symplex's q̈ is checked by its residual
    // in lagrange's equation, M q̈ + C q̇ + g − τ, relative to the size of its terms (a backward error).
    let symplex_qdd =
        lagrange_vs_symplex::forward_dynamics_cholesky(symplex, &q, &qd, &tau).expect("M is positive definite");
    let m = lagrange.mass_matrix(&q);
    let residual = (m * symplex_qdd + bias - tau).amax();
    let size = m.amax() * symplex_qdd.amax() + bias.amax() + tau.amax();
    assert!(residual <= RELATIVE * size, "{name} q̈: residual {residual:e} against terms of size {size:e} at {state}");
    let lagrange_qdd = lagrange.forward_dynamics(&q, &qd, &tau).expect("a chain's M is positive definite");
    let residual = (m * lagrange_qdd + bias - tau).amax();
    assert!(residual <= RELATIVE * size, "{name} lagrange q̈: residual {residual:e} at {state}");
}

/// Every check of one chain: random parameters for the symbols variant, the folded numbers for the other, and the
/// folded symplex code against lagrange's chain with the folded numbers as fields too.
macro_rules! chain {
    ($test:ident, $n:literal, $symbols:ident, $numbers:ident, $ctor:ident, $lagrange_numbers:ident) => {
        #[test]
        fn $test() {
            let mut rng = Rng(0x5eed + $n);
            for _ in 0..CASES {
                let p = rng.parameters();
                compare::<_, _, $n>(
                    concat!("chain ", $n, ", parameters"),
                    &ls::$ctor(&p),
                    &sg::$symbols::System { p },
                    &mut rng,
                );
                compare::<_, _, $n>(
                    concat!("chain ", $n, ", numbers"),
                    &ls::$lagrange_numbers::new(),
                    &sg::$numbers::System,
                    &mut rng,
                );
                compare::<_, _, $n>(
                    concat!("chain ", $n, ", numbers against fields"),
                    &ls::$ctor(&folded_parameters()),
                    &sg::$numbers::System,
                    &mut rng,
                );
            }
        }
    };
}

chain!(chain_02, 2, chain02_symbols, chain02_numbers, chain02, Chain02Numbers);
chain!(chain_03, 3, chain03_symbols, chain03_numbers, chain03, Chain03Numbers);
chain!(chain_04, 4, chain04_symbols, chain04_numbers, chain04, Chain04Numbers);
chain!(chain_05, 5, chain05_symbols, chain05_numbers, chain05, Chain05Numbers);
chain!(chain_06, 6, chain06_symbols, chain06_numbers, chain06, Chain06Numbers);
chain!(chain_07, 7, chain07_symbols, chain07_numbers, chain07, Chain07Numbers);
chain!(chain_08, 8, chain08_symbols, chain08_numbers, chain08, Chain08Numbers);
chain!(chain_09, 9, chain09_symbols, chain09_numbers, chain09, Chain09Numbers);
chain!(chain_10, 10, chain10_symbols, chain10_numbers, chain10, Chain10Numbers);

/// The double pendulum of lagrange's tests against symplex's, both against the careful hand-written version, and
/// symplex's Cramer solve against lagrange's forward dynamics.
#[test]
fn double_pendulum() {
    let mut rng = Rng(0xd0b1e);
    for _ in 0..CASES {
        let p = rng.parameters::<5>();
        let lagrange = DoublePendulum { m1: p[0], m2: p[1], l1: p[2], l2: p[3], g: p[4] };
        let symplex = sg::dp_symbols::System { p };
        let hand = handwritten::Params { m1: p[0], m2: p[1], l1: p[2], l2: p[3], g: p[4] };
        compare("double pendulum, parameters", &lagrange, &symplex, &mut rng);
        compare("double pendulum, numbers", &ls::DoublePendulumNumbers::new(), &sg::dp_numbers::System, &mut rng);

        let (q, qd, tau) = (rng.vector::<2>(-3.2, 3.2), rng.vector::<2>(-2.0, 2.0), rng.vector::<2>(-1.0, 1.0));
        let state = format!("q = {q:?}, qd = {qd:?}");
        agree("hand-written M", &symplex.mass(&q), &handwritten::mass_matrix(&hand, &q), &state);
        agree("hand-written C", &symplex.coriolis(&q, &qd), &handwritten::coriolis_matrix(&hand, &q, &qd), &state);
        agree("hand-written g", &symplex.gravity(&q), &handwritten::gravity(&hand, &q), &state);
        let by_hand = handwritten::forward_dynamics(&hand, &q, &qd, &tau);
        let cramer: Vector2<f64> =
            lagrange_vs_symplex::forward_dynamics_cramer(&symplex, &q, &qd, &tau).expect("M is positive definite");
        agree("Cramer q̈ against hand-written", &cramer, &by_hand, &state);
        agree("lagrange q̈ against hand-written", &lagrange.forward_dynamics(&q, &qd, &tau).unwrap(), &by_hand, &state);
    }
}
