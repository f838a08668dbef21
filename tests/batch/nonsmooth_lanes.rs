//! Four states per call for systems whose dynamics selects and kinks: a Coulomb-friction cart (`signum`), a pendulum
//! with a clamped spring torque and piecewise walls (`clamp`, `if` with both `>` and `<=`, a branch that is NaN where
//! it is not chosen), a particle with `atan2` in its potential and its forces, a `powf` stiffness and a dead zone
//! (`min`, `max`). The non-smooth functions are in the forces (the energies must be twice differentiable), so each
//! lane is checked against the scalar code bit for bit twice: the forward dynamics, and the forced dynamics q̈ =
//! M⁻¹ (Q(q, q̇, u) − b) of `ActuatedLanes`; on random states and on states at, just before and just after every
//! kink (both zeros included), with failing lanes among passing ones; and the lane rollout (AVX2 where the CPU has
//! it) against the scalar rollout.

use lagrange::actuated::Actuated;
use lagrange::batch::{Ensemble, MemberError, Progress, Rollout};
use lagrange::error::DynamicsError;
use lagrange::lanes::{ActuatedLanes, ForwardLanes, LANES, gather};
use lagrange::prelude::*;
use nalgebra::SVector;

lagrangian! {
    /// A cart on a rough floor: Coulomb friction μ m g against the sign of its velocity, viscous damping, a push.
    pub struct CoulombCart {
        coordinates: [x],
        inputs: [u],
        parameters: [m = 1.5, mu = 0.4, g = 9.81, c = 0.1],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: 0.0,
        forces: [-mu * m * g * signum(dot(x)) - c * dot(x) + u],
    }
}

lagrangian! {
    /// A pendulum driven by a saturated spring torque, with stiff walls past ±`limit` (`>` on one side, `<=` on the
    /// other) and a square-root damping whose unchosen branch is the root of a negative number, NaN.
    pub struct LimitedPendulum {
        coordinates: [theta],
        inputs: [u],
        parameters: [m = 1.0, l = 0.8, g = 9.81, k = 5.0, t_max = 2.0, limit = 1.0, wall = 50.0, b = 0.3],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: -m * g * l * cos(theta),
        forces: [
            clamp(-k * theta, -t_max, t_max)
                + if theta > limit { -wall * (theta - limit) } else if theta <= -limit { -wall * (theta + limit) } else { 0.0 }
                + if dot(theta) >= 0.0 { -b * sqrt(dot(theta)) } else { b * sqrt(-dot(theta)) }
                + u,
        ],
    }
}

lagrangian! {
    /// A particle in a well whose potential holds the polar angle `atan2(y, x)` (its jump of 2π across the negative
    /// x axis included), pushed along the heading of its velocity, `atan2(ẏ, ẋ)`.
    pub struct AngleWell {
        coordinates: [x, y],
        parameters: [m = 1.0, k = 2.0, e = 0.25, c = 0.5],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: k / 2.0 * (x.powi(2) + y.powi(2)) + e * atan2(y, x).powi(2),
        forces: [-c * atan2(dot(y), dot(x)), c * dot(y).atan2(1.0 + x.powi(2))],
    }
}

lagrangian! {
    /// A hardening spring V = k (1 + x²)ᵖ and a damping |ẋ|ᵖ sign(ẋ) with a fractional power `p`.
    pub struct PowerSpring {
        coordinates: [x],
        parameters: [m = 1.0, k = 3.0, p = 1.5, c = 0.7],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k * (1.0 + x.powi(2)).powf(p),
        forces: [-c * abs(dot(x)).powf(p) * signum(dot(x))],
    }
}

lagrangian! {
    /// Three coupled masses with dead-zone springs (`max`, `min` against 0 on either side of a gap), a one-sided
    /// spring at 0 and a saturated damping, `min` and `max` as functions and as methods.
    pub struct DeadZone {
        coordinates: [x, y, z],
        parameters: [m = 1.0, mc = 0.5, k = 40.0, gap = 0.3, s = 0.8],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2) + dot(z).powi(2)) + mc / 2.0 * (dot(x) + dot(y) + dot(z)).powi(2),
        potential: s / 2.0 * ((x - y).powi(2) + (y - z).powi(2)),
        forces: [
            -k * max(x - gap, 0.0) - k * min(x + gap, 0.0),
            -k * y.min(0.0) - s * dot(y).max(-1.0).min(1.0),
            -k * max(z, 0.0) * min(dot(z), 0.0),
        ],
    }
}

/// A reproducible spread of values in (−scale, scale): a linear congruential generator, enough for test states.
struct Spread(u64);

impl Spread {
    fn next(&mut self, scale: f64) -> f64 {
        self.0 = self.0.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
    }

    fn vector<const N: usize>(&mut self, scale: f64) -> SVector<f64, N> {
        SVector::from_fn(|_, _| self.next(scale))
    }

    /// A number below `n`.
    fn index(&mut self, n: usize) -> usize {
        ((self.next(1.0) + 1.0) / 2.0 * n as f64) as usize % n
    }
}

/// Values at and around a kink at `at`: the kink itself, the neighbouring floats, a little either side; around 0
/// both zeros, the smallest subnormals of either sign.
fn around(at: f64) -> Vec<f64> {
    let next = |x: f64, up: bool| {
        if x == 0.0 {
            if up { 5e-324 } else { -5e-324 }
        } else if (x > 0.0) == up {
            f64::from_bits(x.to_bits() + 1)
        } else {
            f64::from_bits(x.to_bits() - 1)
        }
    };
    let mut values = vec![at, next(at, true), next(at, false), at + 1e-9, at - 1e-9, at + 1e-3, at - 1e-3];
    if at == 0.0 {
        values.extend([-0.0, 2.2e-308, -2.2e-308]);
    }
    values
}

/// Every lane of one call on four states against the scalar code of its own state, bit for bit, twice: the forward
/// dynamics under `tau` (where the energies' `atan2` and `powf` are), and the forced dynamics under the input `u =
/// tau` (where the forces' non-smooth functions are), against `forward_dynamics(q, q̇, generalized_force(q, q̇, u))`.
/// The accelerations where the scalar code succeeds, the lane test where it fails, and `forward_dynamics_each` and
/// `forced_dynamics_each` as the scalar results themselves, errors included. Returns which lanes of the forced
/// dynamics succeeded.
fn check_lanes<S: ActuatedLanes<N, NX, N>, const N: usize, const NX: usize>(
    system: &S,
    q: &[SVector<f64, N>; LANES],
    qd: &[SVector<f64, N>; LANES],
    tau: &[SVector<f64, N>; LANES],
) -> [bool; LANES] {
    let forward = system.forward_dynamics_lanes(&gather(q), &gather(qd), &gather(tau));
    let forward_each = system.forward_dynamics_each(q, qd, tau);
    let forced = system.forced_dynamics_lanes(&gather(q), &gather(qd), &gather(tau));
    let forced_each = system.forced_dynamics_each(q, qd, tau);
    core::array::from_fn(|l| {
        let force = Actuated::generalized_force(system, 0.0, &q[l], &qd[l], &tau[l]);
        let cases = [
            ("forward", &forward, &forward_each, system.forward_dynamics(&q[l], &qd[l], &tau[l])),
            ("forced", &forced, &forced_each, system.forward_dynamics(&q[l], &qd[l], &force)),
        ];
        for (what, lanes, each, scalar) in cases {
            assert_eq!(lanes.ok.lane(l), scalar.is_ok(), "{what}, lane {l} at q {:?}, q̇ {:?}: {scalar:?}", q[l], qd[l]);
            if let Ok(a) = &scalar {
                for i in 0..N {
                    let lane = lanes.accelerations[i].lane(l);
                    assert_eq!(
                        lane.to_bits(),
                        a[i].to_bits(),
                        "{what}, lane {l}, q̈{i} at q {:?}, q̇ {:?}: {lane:e} against {:e}",
                        q[l],
                        qd[l],
                        a[i]
                    );
                }
            }
            // Compared as text, in which a NaN the error carries equals itself.
            assert_eq!(format!("{:?}", each[l]), format!("{scalar:?}"), "{what}, lane {l}: the `_each` result differs");
        }
        forced.ok.lane(l)
    })
}

/// The states a system is checked at: `random` random states of coordinates within `q_scale` and velocities within
/// `qd_scale`, then each kink value of `kinks` (a coordinate or velocity index into the phase state, and where it
/// kinks) around it, the other components random. Each group of four mixes kinked and random states, so that one
/// call takes different branches in different lanes.
fn states<const N: usize>(
    spread: &mut Spread,
    random: usize,
    q_scale: f64,
    qd_scale: f64,
    kinks: &[(usize, f64)],
) -> Vec<(SVector<f64, N>, SVector<f64, N>)> {
    let mut out: Vec<(SVector<f64, N>, SVector<f64, N>)> =
        (0..random).map(|_| (spread.vector(q_scale), spread.vector(qd_scale))).collect();
    for &(component, at) in kinks {
        for value in around(at) {
            let (mut q, mut qd): (SVector<f64, N>, SVector<f64, N>) = (spread.vector(q_scale), spread.vector(qd_scale));
            if component < N {
                q[component] = value;
            } else {
                qd[component - N] = value;
            }
            // Among random states, at a place of its own in the list.
            let at = spread.index(out.len() + 1);
            out.insert(at, (q, qd));
        }
    }
    out
}

/// Every state of `states`, four per call with random torques and inputs (zero in one call of eight, so that nothing
/// but the kinked terms sets q̈), against the scalar code ([`check_lanes`]); returns how many states succeeded.
fn check_states<S: ActuatedLanes<N, NX, N>, const N: usize, const NX: usize>(
    system: &S,
    spread: &mut Spread,
    states: &[(SVector<f64, N>, SVector<f64, N>)],
) -> usize {
    let mut passed = 0;
    for (k, group) in states.chunks(LANES).enumerate() {
        let pick = |l: usize| group[l % group.len()];
        let q = core::array::from_fn(|l| pick(l).0);
        let qd = core::array::from_fn(|l| pick(l).1);
        let tau = core::array::from_fn(|_| if k % 8 == 0 { SVector::zeros() } else { spread.vector(3.0) });
        passed += check_lanes(system, &q, &qd, &tau).iter().filter(|&&ok| ok).count();
    }
    passed
}

/// The Coulomb cart: random velocities and velocities at and around the kink of `signum` at ẋ = 0, ±0 included.
#[test]
fn coulomb_friction_lanes_equal_the_scalar_forward_dynamics_bit_for_bit() {
    let cart = CoulombCart::new();
    let mut spread = Spread(21);
    let states = states::<1>(&mut spread, 400, 5.0, 3.0, &[(1, 0.0)]);
    assert_eq!(check_states(&cart, &mut spread, &states), states.len().div_ceil(LANES) * LANES);
    // At rest with no push, +0 and −0 give friction of opposite signs: the lanes keep the zero's sign.
    let q = [SVector::from([0.0]); LANES];
    let qd = [SVector::from([0.0]), SVector::from([-0.0]), SVector::from([5e-324]), SVector::from([-5e-324])];
    let tau = [SVector::zeros(); LANES];
    check_lanes(&cart, &q, &qd, &tau);
    let lanes = cart.forced_dynamics_lanes(&gather(&q), &gather(&qd), &gather(&tau));
    let g = 0.4 * 9.81;
    let expected = [-g, g, -g, g];
    for l in 0..LANES {
        assert!((lanes.accelerations[0].lane(l) - expected[l]).abs() < 1e-12, "lane {l}: {:?}", lanes.accelerations);
    }
}

/// The limited pendulum at and around each of its kinks (the clamp's two corners at θ = ±t_max / k, the walls at
/// ±limit, the damping's root at θ̇ = 0), where the unchosen root is NaN on every lane that does not take it.
#[test]
fn clamped_and_piecewise_torques_equal_the_scalar_forward_dynamics_bit_for_bit() {
    let pendulum = LimitedPendulum::new();
    let mut spread = Spread(22);
    let kinks = [(0, 0.4), (0, -0.4), (0, 1.0), (0, -1.0), (1, 0.0), (0, 0.0)];
    let states = states::<1>(&mut spread, 400, 2.0, 4.0, &kinks);
    assert_eq!(check_states(&pendulum, &mut spread, &states), states.len().div_ceil(LANES) * LANES);
    // Lanes on either side of every kink in one call: the NaN of the root not taken stays out of each result.
    let q = [
        SVector::from([1.0]),
        SVector::from([f64::from_bits(1.0f64.to_bits() + 1)]),
        SVector::from([-1.0]),
        SVector::from([0.0]),
    ];
    let qd = [SVector::from([2.0]), SVector::from([-2.0]), SVector::from([-0.0]), SVector::from([0.0])];
    assert_eq!(check_lanes(&pendulum, &q, &qd, &[SVector::zeros(); LANES]), [true; LANES]);
}

/// The particle with `atan2`: random states, and states on the negative x axis with y = ±0 (where atan2 jumps by
/// 2π with the zero's sign), at the origin and with velocities along the axes.
#[test]
fn atan2_in_the_potential_and_the_forces_equals_the_scalar_forward_dynamics_bit_for_bit() {
    let particle = AngleWell::new();
    let mut spread = Spread(23);
    let kinks = [(1, 0.0), (0, 0.0), (3, 0.0), (2, 0.0)];
    let states = states::<2>(&mut spread, 400, 3.0, 3.0, &kinks);
    assert_eq!(check_states(&particle, &mut spread, &states), states.len().div_ceil(LANES) * LANES);
    let q = [
        SVector::from([-1.0, 0.0]),
        SVector::from([-1.0, -0.0]),
        SVector::from([0.5, -0.0]),
        SVector::from([-2.0, 1e-300]),
    ];
    let qd = [
        SVector::from([-1.0, 0.0]),
        SVector::from([-1.0, -0.0]),
        SVector::from([0.0, 0.0]),
        SVector::from([-0.0, -0.0]),
    ];
    assert_eq!(check_lanes(&particle, &q, &qd, &[SVector::zeros(); LANES]), [true; LANES]);
    // Across the cut the potential's angle changes sign, so do the accelerations' terms of it.
    let lanes = particle.forced_dynamics_lanes(&gather(&q), &gather(&qd), &gather(&[SVector::zeros(); LANES]));
    assert_ne!(lanes.accelerations[0].lane(0).to_bits(), lanes.accelerations[0].lane(1).to_bits());
}

/// The `powf` spring: random states, velocities around 0 (where |ẋ|ᵖ sign ẋ is ±0) and far ones.
#[test]
fn a_powf_stiffness_equals_the_scalar_forward_dynamics_bit_for_bit() {
    let spring = PowerSpring::new();
    let mut spread = Spread(24);
    let states = states::<1>(&mut spread, 400, 3.0, 5.0, &[(1, 0.0), (0, 0.0), (0, 40.0)]);
    assert_eq!(check_states(&spring, &mut spread, &states), states.len().div_ceil(LANES) * LANES);
    // Another exponent in every lane: the parameter is widened, not folded into the code.
    let stiff = PowerSpring { p: 2.7, ..PowerSpring::new() };
    assert_eq!(check_states(&stiff, &mut spread, &states), states.len().div_ceil(LANES) * LANES);
}

/// The dead zone: random states and states at and around ±gap, 0 (±0) and the saturation of the damping.
#[test]
fn min_and_max_equal_the_scalar_forward_dynamics_bit_for_bit() {
    let zone = DeadZone::new();
    let mut spread = Spread(25);
    let kinks = [(0, 0.3), (0, -0.3), (1, 0.0), (2, 0.0), (4, 1.0), (4, -1.0), (5, 0.0)];
    let states = states::<3>(&mut spread, 400, 1.0, 2.0, &kinks);
    assert_eq!(check_states(&zone, &mut spread, &states), states.len().div_ceil(LANES) * LANES);
    // min(y, 0) and max(z, 0) of both zeros, with everything else at rest: the only terms are those zeros.
    let q = [
        SVector::from([0.0, -0.0, 0.0]),
        SVector::from([0.0, 0.0, -0.0]),
        SVector::from([-0.0; 3]),
        SVector::from([0.3, 0.0, 0.0]),
    ];
    let qd =
        [SVector::from([0.0, 0.0, -0.0]), SVector::from([0.0; 3]), SVector::from([-0.0; 3]), SVector::from([0.0; 3])];
    assert_eq!(check_lanes(&zone, &q, &qd, &[SVector::zeros(); LANES]), [true; LANES]);
}

/// Failing lanes among passing ones: a NaN coordinate that no term of the cart's dynamics reads (so that only the
/// input test catches it), a NaN coordinate and velocity into `min`, `clamp`, the piecewise `if`, `signum`, `atan2`
/// and `powf`, an infinite torque; each failing lane has the scalar error, naming the input, and the others their
/// results.
#[test]
fn a_failing_lane_of_a_kinked_system_reports_the_scalar_error() {
    let cart = CoulombCart::new();
    let q = [SVector::from([0.5]), SVector::from([f64::NAN]), SVector::from([-0.0]), SVector::from([1e300])];
    let qd = [SVector::from([0.0]); LANES];
    assert_eq!(check_lanes(&cart, &q, &qd, &[SVector::zeros(); LANES]), [true, false, true, true]);
    let each = cart.forced_dynamics_each(&q, &qd, &[SVector::zeros(); LANES]);
    assert!(matches!(each[1], Err(DynamicsError::NonFiniteInput { argument: "q", index: 0, .. })), "{:?}", each[1]);

    let mut spread = Spread(26);
    let zone = DeadZone::new();
    let mut q: [SVector<f64, 3>; LANES] = core::array::from_fn(|_| spread.vector(1.0));
    let qd: [SVector<f64, 3>; LANES] = core::array::from_fn(|_| spread.vector(1.0));
    q[1][1] = f64::NAN;
    assert_eq!(check_lanes(&zone, &q, &qd, &[SVector::zeros(); LANES]), [true, false, true, true]);
    let each = zone.forced_dynamics_each(&q, &qd, &[SVector::zeros(); LANES]);
    assert!(matches!(each[1], Err(DynamicsError::NonFiniteInput { argument: "q", index: 1, .. })), "{:?}", each[1]);

    let pendulum = LimitedPendulum::new();
    let q = [SVector::from([f64::NAN]), SVector::from([0.2]), SVector::from([1.5]), SVector::from([-1.5])];
    let qd = [SVector::from([0.1]), SVector::from([f64::NAN]), SVector::from([-0.3]), SVector::from([0.0])];
    let tau = [SVector::zeros(), SVector::zeros(), SVector::from([f64::INFINITY]), SVector::zeros()];
    assert_eq!(check_lanes(&pendulum, &q, &qd, &tau), [false, false, false, true]);

    let qd =
        [SVector::from([1.0]), SVector::from([f64::NAN]), SVector::from([-0.0]), SVector::from([f64::NEG_INFINITY])];
    assert_eq!(
        check_lanes(&cart, &[SVector::zeros(); LANES], &qd, &[SVector::zeros(); LANES]),
        [true, false, true, false]
    );

    let particle = AngleWell::new();
    let q = [
        SVector::from([1.0, 0.0]),
        SVector::from([-1.0, 0.0]),
        SVector::from([1.0, f64::NAN]),
        SVector::from([0.0, 1.0]),
    ];
    let qd = [
        SVector::from([f64::NAN, 0.0]),
        SVector::from([0.0, 1.0]),
        SVector::from([0.0, 0.0]),
        SVector::from([1.0, 1.0]),
    ];
    assert_eq!(check_lanes(&particle, &q, &qd, &[SVector::zeros(); LANES]), [false, true, false, true]);

    let spring = PowerSpring::new();
    let q = [SVector::from([1.0]), SVector::from([f64::INFINITY]), SVector::from([0.0]), SVector::from([0.5])];
    let qd = [SVector::from([0.0]), SVector::from([0.0]), SVector::from([f64::NAN]), SVector::from([-1e-300])];
    assert_eq!(check_lanes(&spring, &q, &qd, &[SVector::zeros(); LANES]), [true, false, false, true]);
}

/// Every value of an ensemble as its bits, NaN included.
fn bits<const NX: usize>(e: &Ensemble<f64, NX>) -> Vec<u64> {
    e.as_slice().iter().map(|v| v.to_bits()).collect()
}

/// The lane rollout of `system` (AVX2 registers where the CPU has them) against its scalar rollout, by both
/// methods: the same bits, work and failures, member by member; returns the failed members.
fn same_rollouts<S: ForwardLanes<N> + Sync, const N: usize, const NX: usize>(
    system: &S,
    initial: &[SVector<f64, NX>],
    controls: Option<&[f64]>,
    steps: usize,
) -> Vec<usize> {
    let mut failed = Vec::new();
    for rollout in [Rollout::semi_implicit_euler(2e-3, steps), Rollout::rk4(2e-3, steps)] {
        let rollout = rollout.with_progress(Progress::Hidden).recording_every(5);
        let scalar = rollout.run(system, initial, controls).unwrap();
        let lanes = rollout.run_lanes(system, initial, controls).unwrap();
        assert!(bits(&lanes) == bits(&scalar), "the lane rollout's states differ from the scalar rollout's");
        for m in 0..scalar.members() {
            assert_eq!(lanes.completed(m), scalar.completed(m), "member {m}");
            assert_eq!(lanes.stats(m), scalar.stats(m), "member {m}");
        }
        assert_eq!(format!("{:?}", lanes.failures()), format!("{:?}", scalar.failures()));
        failed = scalar.failures().iter().map(MemberError::member).collect();
    }
    failed
}

/// The lane rollouts (forward dynamics under open-loop torques, so the energies' `atan2` and `powf`; AVX2 registers
/// where the CPU has AVX2) of the particle circling across the cut of atan2 from y = ±0 and of the `powf` spring,
/// with a NaN member among them: the scalar rollouts bit for bit.
#[test]
fn the_lane_rollouts_of_atan2_and_powf_potentials_are_the_scalar_rollouts_bit_for_bit() {
    let mut spread = Spread(27);
    let steps = 300;
    let mut initial: Vec<SVector<f64, 4>> = (0..9).map(|_| spread.vector(2.0)).collect();
    initial[0] = SVector::from([-1.0, 0.0, 0.0, 1.0]);
    initial[1] = SVector::from([-1.0, -0.0, 0.0, -1.0]);
    initial[5][2] = f64::NAN;
    let controls: Vec<f64> = (0..9 * steps * 2).map(|k| 3.0 * (k as f64 * 0.01).sin()).collect();
    assert_eq!(same_rollouts(&AngleWell::new(), &initial, Some(&controls), steps), [5]);
    let mut initial: Vec<SVector<f64, 2>> = (0..9).map(|_| spread.vector(3.0)).collect();
    initial[6][0] = f64::NAN;
    assert_eq!(same_rollouts(&PowerSpring::new(), &initial, None, steps), [6]);
}
