//! The non-smooth functions of the expression language in generated code: each function's value against `f64`'s own
//! function written directly, its symbolic derivative (through the residual Jacobians `lagrangian!` generates)
//! against central differences of that direct oracle away from kinks, and the stick-slip block on a moving belt
//! (Coulomb friction `signum(dot(x) - v)`) against its closed-form limit cycle.
//!
//! The stick phase is a hybrid mode. The generated right-hand side with `signum` has no state in which the block
//! moves with the belt: on ẋ = v the friction flips sign at every evaluation (it chatters, a sliding motion in
//! Filippov's sense), Dormand-Prince's steps collapse there (see [`signum_alone_chatters_where_the_block_sticks`]),
//! and its kinetic coefficient alone cannot hold the static limit μ_s m g. So the block slips in mode 0 (the
//! generated system) and sticks in mode 1 (the same system with no spring and no friction, ẍ = 0, since static
//! friction balances the spring exactly), with guards at ẋ = v and at k x = μ_s m g.
//!
//! The guard of sticking fires [`EARLY`] before ẋ reaches v: a step that straddles ẋ = v sees the friction flip
//! inside it and is rejected, and the steps that are accepted end just below v (they reproduce the sliding motion)
//! so a guard exactly at v would never see a crossing. Firing EARLY = 10⁻¹⁰ m/s before it, where the flow is still
//! smooth, and resetting ẋ to v moves the jump by EARLY/ẍ ≈ 5·10⁻¹¹ s, within the bounds checked.

use crate::dual;
use lagrange::actuated::Actuated;
use lagrange::linearize::Linearize;

use dual::Dual;
use lagrange::controller::ZeroInput;
use lagrange::error::IntegrationError;
use lagrange::hybrid::Identity;
use lagrange::hybrid::{HybridSystem, Transition};
use lagrange::integrate::Event;
use lagrange::nalgebra::{SVector, Vector1, Vector2};
use lagrange::prelude::*;

lagrangian! {
    /// A unit point in six coordinates whose generalized forces use every non-smooth function.
    pub struct Kinks {
        coordinates: [x1, x2, x3, x4, x5, x6],
        kinetic: 0.5 * (dot(x1).powi(2) + dot(x2).powi(2) + dot(x3).powi(2) + dot(x4).powi(2) + dot(x5).powi(2)
            + dot(x6).powi(2)),
        potential: 0.0,
        forces: [
            abs(x1 - 0.3 * x2) + x3.abs() * dot(x1),
            signum(x2) * x1 + x3.signum(),
            min(x3, x1 * x2) + x3.max(dot(x1)),
            clamp(x4, -0.5, x1) + (x4 * x2).clamp(x3, 2.0),
            atan2(x5, x1) + x2.atan2(dot(x5)) + asin(x2 / 3.0) + (x3 / 2.0).acos(),
            if x6 > x1 { x6 * x6 } else if x6 <= -x1 { sin(x6) } else { x1 * x6 }
                + if dot(x6) < x5 { 2.0 * x5 } else { -dot(x6) },
        ],
    }
}

/// Clamping as the scalar trait does it (`if x < lo { lo } else if x > hi { hi } else { x }`), which does not
/// panic when `lo > hi`, unlike `f64::clamp`.
fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// The forces of [`Kinks`], written directly with `f64`'s functions.
fn oracle(q: &SVector<f64, 6>, qd: &SVector<f64, 6>) -> SVector<f64, 6> {
    let [x1, x2, x3, x4, x5, x6] = [q[0], q[1], q[2], q[3], q[4], q[5]];
    let piecewise = if x6 > x1 {
        x6 * x6
    } else if x6 <= -x1 {
        x6.sin()
    } else {
        x1 * x6
    };
    let second = if qd[5] < x5 { 2.0 * x5 } else { -qd[5] };
    SVector::<f64, 6>::from([
        (x1 - 0.3 * x2).abs() + x3.abs() * qd[0],
        x2.signum() * x1 + x3.signum(),
        x3.min(x1 * x2) + x3.max(qd[0]),
        clamp(x4, -0.5, x1) + clamp(x4 * x2, x3, 2.0),
        x5.atan2(x1) + x2.atan2(qd[4]) + (x2 / 3.0).asin() + (x3 / 2.0).acos(),
        piecewise + second,
    ])
}

/// The distance to the nearest kink, jump or branch cut of the oracle's functions.
fn distance_to_kinks(q: &SVector<f64, 6>, qd: &SVector<f64, 6>) -> f64 {
    let [x1, x2, x3, x4, x5, x6] = [q[0], q[1], q[2], q[3], q[4], q[5]];
    let cut = if x1 < 0.0 { x5.abs() } else { f64::INFINITY };
    let cut2 = if qd[4] < 0.0 { x2.abs() } else { f64::INFINITY };
    [
        (x1 - 0.3 * x2).abs(),
        x3.abs(),
        x2.abs(),
        (x3 - x1 * x2).abs(),
        (x3 - qd[0]).abs(),
        (x4 + 0.5).abs(),
        (x4 - x1).abs(),
        (x4 * x2 - x3).abs(),
        (x4 * x2 - 2.0).abs(),
        (x6 - x1).abs(),
        (x6 + x1).abs(),
        (qd[5] - x5).abs(),
        cut,
        cut2,
    ]
    .into_iter()
    .fold(f64::INFINITY, f64::min)
}

/// A small deterministic generator of points in [−1.5, 1.5].
struct Points(u64);

impl Points {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        3.0 * ((self.0 >> 11) as f64 / (1u64 << 53) as f64) - 1.5
    }

    fn vector(&mut self) -> SVector<f64, 6> {
        SVector::<f64, 6>::from_fn(|_, _| self.next())
    }
}

#[test]
fn values_match_f64s_own_functions() {
    let s = Kinks::new();
    let mut points = Points(0x9e37_79b9_7f4a_7c15);
    let zero = SVector::<f64, 6>::zeros();
    for _ in 0..2000 {
        let (q, qd) = (points.vector(), points.vector());
        let generated = s.generalized_force(0.0, &q, &qd, &zero);
        let expected = oracle(&q, &qd);
        for i in 0..6 {
            let tolerance = 4.0 * f64::EPSILON * expected[i].abs().max(1.0);
            assert!(
                (generated[i] - expected[i]).abs() <= tolerance,
                "Q[{i}] at q = {q:?}, qd = {qd:?}: {} vs {}",
                generated[i],
                expected[i]
            );
        }
    }
}

#[test]
fn values_on_the_kinks_follow_rust() {
    // On a kink each function takes the value Rust gives it: signum(+0.0) = 1, the `else` branch of a strict
    // comparison that ties, the bound of a clamp that is reached.
    let s = Kinks::new();
    let zero = SVector::<f64, 6>::zeros();
    let q = SVector::<f64, 6>::from([0.6, 0.0, 0.0, -0.5, 0.0, 0.6]);
    let qd = SVector::<f64, 6>::from([0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(s.generalized_force(0.0, &q, &qd, &zero), oracle(&q, &qd));
    assert_eq!(oracle(&q, &qd)[1], 0.6 + 1.0, "signum(+0.0) is 1 in f64");
}

#[test]
fn derivatives_match_central_differences_away_from_kinks() {
    let s = Kinks::new();
    let mut points = Points(0x2545_f491_4f6c_dd1d);
    let zero = SVector::<f64, 6>::zeros();
    let h = 1e-6;
    let mut checked = 0;
    let mut worst = 0.0f64;
    for _ in 0..2000 {
        let (q, qd) = (points.vector(), points.vector());
        // Central differences need both sides of the point on one branch.
        if distance_to_kinks(&q, &qd) < 1e-3 {
            continue;
        }
        checked += 1;
        // With M = I and b = 0 the residual is q̈ − Q, so its Jacobians are −∂Q/∂q and −∂Q/∂q̇.
        let jacobians = s.residual_jacobians(0.0, &q, &qd, &zero, &zero);
        for j in 0..6 {
            let e = SVector::<f64, 6>::from_fn(|i, _| if i == j { h } else { 0.0 });
            let dq = (oracle(&(q + e), &qd) - oracle(&(q - e), &qd)) / (2.0 * h);
            let dqd = (oracle(&q, &(qd + e)) - oracle(&q, &(qd - e))) / (2.0 * h);
            for i in 0..6 {
                for (symbolic, numeric, what) in
                    [(-jacobians.position[(i, j)], dq[i], "q"), (-jacobians.velocity[(i, j)], dqd[i], "qd")]
                {
                    let error = (symbolic - numeric).abs();
                    worst = worst.max(error);
                    assert!(
                        error < 1e-7 * (1.0 + numeric.abs()),
                        "∂Q[{i}]/∂{what}[{j}] at q = {q:?}, qd = {qd:?}: {symbolic} vs {numeric}"
                    );
                }
            }
        }
    }
    assert!(checked > 500, "only {checked} points away from the kinks");
    eprintln!("{checked} points, worst |symbolic − central difference| = {worst:e}");
}

#[test]
fn symbolic_derivatives_match_forward_differentiation_of_the_generated_values() {
    // A second oracle along another path: the generated force code run on dual numbers differentiates itself
    // (forward mode, exact up to rounding), against the separately generated symbolic Jacobians.
    let s = Kinks::<f64>::new();
    let sd = Kinks::<Dual>::default();
    let mut points = Points(0x6a09_e667_f3bc_c909);
    let zero = SVector::<Dual, 6>::zeros();
    let mut checked = 0;
    for _ in 0..500 {
        let (q, qd) = (points.vector(), points.vector());
        if distance_to_kinks(&q, &qd) < 1e-9 {
            continue;
        }
        checked += 1;
        let jacobians = s.residual_jacobians(0.0, &q, &qd, &SVector::zeros(), &SVector::zeros());
        for j in 0..6 {
            let seed = |v: &SVector<f64, 6>, on: bool| {
                SVector::<Dual, 6>::from_fn(|i, _| Dual::new(v[i], if on && i == j { 1.0 } else { 0.0 }))
            };
            let along_q = sd.generalized_force(Dual::new(0.0, 0.0), &seed(&q, true), &seed(&qd, false), &zero);
            let along_qd = sd.generalized_force(Dual::new(0.0, 0.0), &seed(&q, false), &seed(&qd, true), &zero);
            for i in 0..6 {
                let (p, v) = (-jacobians.position[(i, j)], -jacobians.velocity[(i, j)]);
                assert!(
                    (along_q[i].eps - p).abs() <= 1e-12 * (1.0 + p.abs()),
                    "∂Q[{i}]/∂q[{j}]: {} vs {p}",
                    along_q[i].eps
                );
                assert!(
                    (along_qd[i].eps - v).abs() <= 1e-12 * (1.0 + v.abs()),
                    "∂Q[{i}]/∂qd[{j}]: {} vs {v}",
                    along_qd[i].eps
                );
            }
        }
    }
    assert!(checked > 400);
}

#[test]
fn f32_agrees_with_f64() {
    let (s64, s32) = (Kinks::<f64>::new(), Kinks::<f32>::default());
    let mut points = Points(0xbb67_ae85_84ca_a73b);
    for _ in 0..200 {
        let (q, qd) = (points.vector(), points.vector());
        if distance_to_kinks(&q, &qd) < 1e-3 {
            continue;
        }
        let f64s = s64.generalized_force(0.0, &q, &qd, &SVector::zeros());
        let f32s = s32.generalized_force(0.0, &q.cast(), &qd.cast(), &SVector::zeros());
        assert!((f32s.cast::<f64>() - f64s).norm() < 1e-5 * (1.0 + f64s.norm()), "{f32s} vs {f64s}");
    }
}

#[test]
fn signum_derivative_is_zero_and_abs_derivative_is_signum() {
    // The closed forms themselves: ∂|x1 − 0.3 x2|/∂x1 = signum(x1 − 0.3 x2), ∂(signum(x2) x1)/∂x2 = 0.
    let s = Kinks::new();
    let zero = SVector::<f64, 6>::zeros();
    for (x1, x2) in [(0.7, 0.2), (-0.4, 0.9), (0.1, 1.3)] {
        let q = SVector::<f64, 6>::from([x1, x2, 0.4, 0.1, 0.3, 0.2]);
        let j = s.residual_jacobians(0.0, &q, &zero, &zero, &zero);
        let sign = (x1 - 0.3 * x2).signum();
        assert_eq!(-j.position[(0, 0)], sign);
        assert_eq!(-j.position[(0, 1)], -0.3 * sign);
        assert_eq!(j.position[(1, 1)], 0.0);
        // atan2(x5, x1): (x1 dx5 − x5 dx1)/(x1² + x5²).
        let r2 = x1 * x1 + 0.3 * 0.3;
        assert!((-j.position[(4, 0)] - (-0.3 / r2)).abs() < 1e-15);
        assert!((-j.position[(4, 4)] - (x1 / r2)).abs() < 1e-15);
        // asin(x2/3): 1/(3 √(1 − x2²/9)); acos(x3/2): −1/(2 √(1 − x3²/4)).
        let asin = 1.0 / (3.0 * (1.0 - x2 * x2 / 9.0).sqrt());
        let acos = -1.0 / (2.0 * (1.0 - 0.04_f64).sqrt());
        assert!((-j.position[(4, 1)] - asin).abs() < 1e-14, "{} vs {asin}", -j.position[(4, 1)]);
        assert!((-j.position[(4, 2)] - acos).abs() < 1e-14, "{} vs {acos}", -j.position[(4, 2)]);
    }
}

lagrangian! {
    /// A block of mass `m` on a spring `k` (x from the spring's rest position), on a belt moving at `v`, with
    /// Coulomb friction of coefficient `mu` against the belt.
    pub struct BeltBlock {
        coordinates: [x],
        parameters: [m = 1.0, k = 10.0, mu = 0.4, g = 9.81, v = 0.5],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
        forces: [-mu * m * g * signum(dot(x) - v)],
    }
}

/// The static friction coefficient: the block breaks away when the spring pulls harder than μ_s m g.
const MU_STATIC: f64 = 0.6;

/// How far below the belt's speed the guard of sticking fires, in m/s (see the module documentation).
const EARLY: f64 = 1e-10;

/// The closed form of the stick-slip limit cycle.
struct Cycle {
    /// ω = √(k/m).
    omega: f64,
    /// The centre of the slip oscillation, x_k = μ_k m g / k.
    centre: f64,
    /// Δ = (μ_s − μ_k) m g / k: the block sticks from x_k − Δ to the breakaway point x_k + Δ.
    delta: f64,
    /// The amplitude of the slip oscillation, √(Δ² + (v/ω)²).
    amplitude: f64,
    /// The duration of the stick phase, 2Δ/v.
    stick: f64,
    /// The duration of the slip phase, (π + 2 atan2(v/ω, Δ))/ω.
    slip: f64,
}

impl Cycle {
    fn of(s: &BeltBlock) -> Cycle {
        let omega = (s.k / s.m).sqrt();
        let centre = s.mu * s.m * s.g / s.k;
        let delta = (MU_STATIC - s.mu) * s.m * s.g / s.k;
        let amplitude = (delta * delta + (s.v / omega).powi(2)).sqrt();
        // In the plane (x − x_k, ẋ/ω) the slip is a circle travelled clockwise at rate ω, from (Δ, v/ω) the long
        // way round to (−Δ, v/ω), where the block moves with the belt again.
        let slip = (std::f64::consts::PI + 2.0 * (s.v / omega).atan2(delta)) / omega;
        Cycle { omega, centre, delta, amplitude, stick: 2.0 * delta / s.v, slip }
    }

    fn period(&self) -> f64 {
        self.stick + self.slip
    }
}

#[test]
fn friction_force_is_coulombs() {
    let s = BeltBlock::new();
    let q = Vector1::new(0.1);
    for (xd, sign) in [(0.2, 1.0), (0.9, -1.0), (-0.3, 1.0)] {
        let f = s.generalized_force(0.0, &q, &Vector1::new(xd), &Vector1::zeros())[0];
        assert_eq!(f, sign * s.mu * s.m * s.g);
        // ∂Q/∂q̇ = 0 away from ẋ = v: the symbolic derivative of signum.
        let j = s.residual_jacobians(0.0, &q, &Vector1::new(xd), &Vector1::zeros(), &Vector1::zeros());
        assert_eq!(j.velocity[(0, 0)], 0.0);
    }
}

#[test]
fn stick_slip_limit_cycle_matches_the_closed_form() {
    let slipping = BeltBlock::new();
    // While it sticks, static friction balances the spring exactly: the block moves with the belt, ẍ = 0.
    let sticking = BeltBlock { k: 0.0, mu: 0.0, ..slipping };
    let cycle = Cycle::of(&slipping);
    let (k, breakaway, v) = (slipping.k, MU_STATIC * slipping.m * slipping.g, slipping.v);
    // The block sticks again when its speed rises to the belt's; the reset puts it exactly on the belt.
    let on_belt = move |_t: f64, x: &Vector2<f64>| Vector2::new(x[0], v);
    let hybrid = HybridSystem::new([slipping, sticking])
        .transition(Transition::new(0, 1, Event::new(move |_t, x: &Vector2<f64>| x[1] - (v - EARLY)).rising(), on_belt))
        .transition(Transition::new(
            1,
            0,
            Event::new(move |_t, x: &Vector2<f64>| k * x[0] - breakaway).rising(),
            Identity,
        ))
        .observe(Event::new(|_t, x: &Vector2<f64>| x[1]).falling().named("farthest"))
        .observe(Event::new(|_t, x: &Vector2<f64>| x[1]).rising().named("nearest"));
    // Start where the cycle's stick phase starts: at x_k − Δ, moving with the belt.
    let x0 = Vector2::new(cycle.centre - cycle.delta, v);
    let cycles = 5;
    let end = cycles as f64 * cycle.period() + 0.5 * cycle.stick;
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let run = hybrid.integrate(&dp, (0.0, end), 1, x0, ZeroInput).unwrap();
    assert_eq!(run.mode_sequence(), [1, 0].repeat(cycles).into_iter().chain([1]).collect::<Vec<_>>());
    // Each phase's duration against the closed form, and where it ends. The phase of the cycle is neutral (nothing
    // pulls a late cycle back in time), so the small error of each arc adds up in the absolute times: those are
    // checked against n periods with the bound of n arcs.
    let mut worst_time = 0.0f64;
    let mut start = 0.0;
    for (j, jump) in run.jumps.iter().enumerate() {
        let (duration, x) = if j % 2 == 0 {
            (cycle.stick, cycle.centre + cycle.delta) // breakaway at the static limit, x_k + Δ
        } else {
            (cycle.slip, cycle.centre - cycle.delta) // sticking again at x_k − Δ
        };
        let error = (jump.t - start) - duration;
        worst_time = worst_time.max(error.abs());
        assert!(error.abs() < 2e-10, "phase {j}: {} s vs {duration} s", jump.t - start);
        assert!((jump.before[0] - x).abs() < 1e-10, "jump {j} at x = {} vs {x}", jump.before[0]);
        let periods = (j / 2) as f64 + if j % 2 == 1 { 1.0 } else { 0.0 };
        let expected = periods * cycle.period() + if j % 2 == 0 { cycle.stick } else { 0.0 };
        assert!((jump.t - expected).abs() < 2e-10 * (j as f64 + 1.0), "jump {j}: {} vs {expected}", jump.t);
        start = jump.t;
    }
    // The slip oscillation's extremes: x_k ± A, each once per cycle.
    let farthest: Vec<f64> = run.observations_of(0).map(|o| o.crossing.x[0]).collect();
    let nearest: Vec<f64> = run.observations_of(1).map(|o| o.crossing.x[0]).collect();
    assert_eq!((farthest.len(), nearest.len()), (cycles, cycles));
    for (far, near) in farthest.iter().zip(&nearest) {
        assert!((far - (cycle.centre + cycle.amplitude)).abs() < 1e-10, "{far}");
        assert!((near - (cycle.centre - cycle.amplitude)).abs() < 1e-10, "{near}");
    }
    eprintln!(
        "stick-slip: period {:.12} s (stick {:.12} s, slip {:.12} s), amplitude {:.12} m about {:.12} m, ω = {:.6} \
         rad/s; worst jump time error {worst_time:e} s over {cycles} cycles, {} evaluations",
        cycle.period(),
        cycle.stick,
        cycle.slip,
        cycle.amplitude,
        cycle.centre,
        cycle.omega,
        run.stats().rhs_evaluations
    );
}

#[test]
fn signum_alone_chatters_where_the_block_sticks() {
    // The generated system on its own, from the breakaway point of the cycle: it slips correctly, but where the
    // block reaches the belt's speed the friction flips at every step and Dormand-Prince cannot get past it.
    let s = BeltBlock::new();
    let cycle = Cycle::of(&s);
    let x0 = Vector2::new(cycle.centre + cycle.delta, s.v);
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let failure = dp.integrate_free(&s, (0.0, cycle.period()), x0).unwrap_err();
    let IntegrationError::TooManySteps { t, .. } = failure.error else { panic!("{}", failure.error) };
    // Stuck at the end of the slip phase, where the hybrid model sticks.
    assert!((t - cycle.slip).abs() < 1e-6, "stuck at {t} s, the slip ends at {} s", cycle.slip);
    let last = failure.partial.states.last().unwrap();
    assert!((last[1] - s.v).abs() < 1e-9, "speed {} at the end", last[1]);
}
