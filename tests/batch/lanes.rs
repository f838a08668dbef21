//! Four states per call: the lane forward dynamics of the Panda (`robot!`) and the double pendulum (`lagrangian!`)
//! against their scalar forward dynamics, lane by lane and bit for bit, with a lane that fails among lanes that
//! succeed, and the lane rollout against the scalar one, failures included.

use lagrange::batch::{Ensemble, MemberError, Progress, Rollout};
use lagrange::error::DynamicsError;
use lagrange::lanes::{ForwardLanes, LANES, gather};
use lagrange::prelude::*;
use nalgebra::SVector;

use crate::systems::{DoublePendulum, Panda};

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
}

/// Every lane of `lanes` (from one call on four states) against the scalar forward dynamics of its own state, bit
/// for bit: the results where the scalar one succeeds, the error itself where it fails.
fn check_lanes<S: ForwardLanes<N>, const N: usize>(
    system: &S,
    q: &[SVector<f64, N>; LANES],
    qd: &[SVector<f64, N>; LANES],
    tau: &[SVector<f64, N>; LANES],
) -> [bool; LANES] {
    let lanes = system.forward_dynamics_lanes(&gather(q), &gather(qd), &gather(tau));
    let each = system.forward_dynamics_each(q, qd, tau);
    core::array::from_fn(|l| {
        let scalar = system.forward_dynamics(&q[l], &qd[l], &tau[l]);
        assert_eq!(lanes.ok.lane(l), scalar.is_ok(), "lane {l}: the lane test and the scalar outcome differ");
        if let Ok(a) = &scalar {
            for i in 0..N {
                let lane = lanes.accelerations[i].lane(l);
                assert_eq!(lane.to_bits(), a[i].to_bits(), "lane {l}, q̈{i}: {lane} against {}", a[i]);
            }
        }
        // Compared as text, in which a NaN the error carries equals itself.
        assert_eq!(format!("{:?}", each[l]), format!("{scalar:?}"), "lane {l}: forward_dynamics_each differs");
        scalar.is_ok()
    })
}

/// Many random states of the Panda: every lane bit for bit equal to the scalar forward dynamics.
#[test]
fn panda_lanes_equal_the_scalar_forward_dynamics_bit_for_bit() {
    let panda = Panda::new();
    let mut spread = Spread(7);
    for _ in 0..200 {
        let q = core::array::from_fn(|_| spread.vector::<7>(3.0));
        let qd = core::array::from_fn(|_| spread.vector::<7>(4.0));
        let tau = core::array::from_fn(|_| spread.vector::<7>(20.0));
        assert_eq!(check_lanes(&panda, &q, &qd, &tau), [true; LANES]);
    }
}

/// The double pendulum over a grid that reaches far angles (the trigonometry's slow reduction) and large speeds.
#[test]
fn double_pendulum_lanes_equal_the_scalar_forward_dynamics_bit_for_bit() {
    let pendulum = DoublePendulum::new();
    let mut spread = Spread(11);
    for k in 0..500 {
        let scale = if k % 10 == 0 { 1e6 } else { 4.0 };
        let q = core::array::from_fn(|_| spread.vector::<2>(scale));
        let qd = core::array::from_fn(|_| spread.vector::<2>(10.0));
        let tau = core::array::from_fn(|_| spread.vector::<2>(5.0));
        assert_eq!(check_lanes(&pendulum, &q, &qd, &tau), [true; LANES]);
    }
}

/// A lane with a non-finite input, and for the pendulum a lane whose mass matrix is singular, among lanes that
/// succeed: each failing lane has the scalar error (its cause and data), the others their results.
#[test]
fn a_failing_lane_reports_its_own_error_and_the_others_their_results() {
    let panda = Panda::new();
    let mut spread = Spread(3);
    let mut q: [SVector<f64, 7>; LANES] = core::array::from_fn(|_| spread.vector(2.0));
    let qd: [SVector<f64, 7>; LANES] = core::array::from_fn(|_| spread.vector(2.0));
    let mut tau: [SVector<f64, 7>; LANES] = core::array::from_fn(|_| spread.vector(2.0));
    q[2][4] = f64::NAN;
    tau[0][6] = f64::INFINITY;
    assert_eq!(check_lanes(&panda, &q, &qd, &tau), [false, true, false, true]);
    let each = panda.forward_dynamics_each(&q, &qd, &tau);
    assert!(
        matches!(each[2], Err(DynamicsError::NonFiniteInput { argument: "q", index: 4, value }) if value.is_nan()),
        "{:?}",
        each[2]
    );
    assert!(matches!(each[0], Err(DynamicsError::NonFiniteInput { argument: "tau", index: 6, .. })), "{:?}", each[0]);

    // A massless first link with a zero second length: M = m2 l1² [1 0; 0 0] in every state, singular.
    let singular = DoublePendulum { m1: 0.0, l2: 0.0, ..DoublePendulum::new() };
    let healthy = DoublePendulum::new();
    let q = [SVector::from([0.3, -0.2]); LANES];
    let qd = [SVector::from([0.1, 0.5]); LANES];
    let tau = [SVector::zeros(); LANES];
    assert_eq!(check_lanes(&singular, &q, &qd, &tau), [false; LANES]);
    let each = singular.forward_dynamics_each(&q, &qd, &tau);
    assert!(matches!(each[1], Err(DynamicsError::MassMatrixNotPositiveDefinite { pivot: 1, .. })), "{:?}", each[1]);
    // One lane at a state whose velocity overflows q̈ (NonFiniteOutput), the others fine.
    let mut qd = [SVector::from([0.1, 0.5]); LANES];
    qd[3] = SVector::from([1e200, 1e200]);
    assert_eq!(check_lanes(&healthy, &q, &qd, &tau), [true, true, true, false]);
    let each = healthy.forward_dynamics_each(&q, &qd, &tau);
    assert!(matches!(each[3], Err(DynamicsError::NonFiniteOutput { .. })), "{:?}", each[3]);
}

/// Every value of an ensemble as its bits, NaN included.
fn bits<const NX: usize>(e: &Ensemble<f64, NX>) -> Vec<u64> {
    e.as_slice().iter().map(|v| v.to_bits()).collect()
}

/// The lane rollout against the scalar one: the same bits, samples, work and failures, member by member.
fn same_ensembles<const NX: usize>(lanes: &Ensemble<f64, NX>, scalar: &Ensemble<f64, NX>) {
    assert_eq!(lanes.members(), scalar.members());
    assert!(bits(lanes) == bits(scalar), "the lane rollout's states differ from the scalar rollout's");
    for m in 0..scalar.members() {
        assert_eq!(lanes.completed(m), scalar.completed(m), "member {m}");
        assert_eq!(lanes.stats(m), scalar.stats(m), "member {m}");
    }
    assert_eq!(format!("{:?}", lanes.failures()), format!("{:?}", scalar.failures()));
}

/// Eleven Panda members (two groups of four and three alone), under open-loop torques, by both methods: member 1's
/// initial state is NaN, member 5's torque turns NaN at step 300 (a failure in the middle of a group), member 6's
/// torque is so large that its state overflows; the lane rollout is the scalar one bit for bit, failures included.
#[test]
fn the_panda_lane_rollout_is_the_scalar_rollout_bit_for_bit() {
    let panda = Panda::new();
    let mut spread = Spread(5);
    let steps = 400;
    let mut initial: Vec<SVector<f64, 14>> = (0..11).map(|_| spread.vector(1.0)).collect();
    initial[1][3] = f64::NAN;
    let mut controls: Vec<f64> = (0..11 * steps * 7).map(|_| spread.next(5.0)).collect();
    controls[(5 * steps + 300) * 7 + 2] = f64::NAN;
    for k in 0..steps {
        controls[(6 * steps + k) * 7] = 1e306;
    }
    for rollout in [Rollout::semi_implicit_euler(2e-3, steps), Rollout::rk4(2e-3, steps)] {
        let rollout = rollout.with_progress(Progress::Hidden).recording_every(7);
        let scalar = rollout.run(&panda, &initial, Some(&controls)).unwrap();
        let lanes = rollout.run_lanes(&panda, &initial, Some(&controls)).unwrap();
        same_ensembles(&lanes, &scalar);
        let failed: Vec<usize> = scalar.failures().iter().map(MemberError::member).collect();
        assert_eq!(failed, [1, 5, 6], "{:?}", scalar.failures());
    }
}

/// The Panda's `forward_dynamics`, long enough to run the copy for this CPU (compiled for AVX2 and FMA where the
/// CPU has them, in a default build), is its `forward_dynamics_inline` compiled into this test as built, bit for
/// bit, errors included: the result does not depend on the CPU.
#[test]
fn the_copy_for_the_cpu_is_the_build_copy_bit_for_bit() {
    let panda = Panda::new();
    let mut spread = Spread(23);
    for k in 0..200 {
        let (q, qd, tau): (SVector<f64, 7>, SVector<f64, 7>, SVector<f64, 7>) =
            (spread.vector(3.0), spread.vector(2.0), spread.vector(20.0));
        let tau = if k == 7 { SVector::from_element(f64::NAN) } else { tau };
        let (dispatched, built) = (panda.forward_dynamics(&q, &qd, &tau), panda.forward_dynamics_inline(&q, &qd, &tau));
        match (dispatched, built) {
            (Ok(a), Ok(b)) => assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "state {k}"),
            (a, b) => assert_eq!(format!("{a:?}"), format!("{b:?}"), "state {k}"),
        }
    }
}

/// The scalar rollout runs the forward dynamics compiled for AVX2 where the CPU has it (`forward_dynamics_inline`
/// inlined into the rollout's AVX2 copy): its states are those of a bare loop over `forward_dynamics` as this
/// crate builds it, bit for bit, for both methods.
#[test]
fn the_panda_scalar_rollout_is_the_bare_loop_bit_for_bit() {
    let panda = Panda::new();
    let mut spread = Spread(17);
    let x0: SVector<f64, 14> = spread.vector(1.0);
    let (h, steps) = (2e-3, 300);
    let a = |q: &SVector<f64, 7>, v: &SVector<f64, 7>| panda.forward_dynamics(q, v, &SVector::zeros()).unwrap();
    for (euler, rollout) in [(true, Rollout::semi_implicit_euler(h, steps)), (false, Rollout::rk4(h, steps))] {
        let ensemble = rollout.with_progress(Progress::Hidden).run(&panda, &[x0], None).unwrap();
        let (mut q, mut v): (SVector<f64, 7>, SVector<f64, 7>) =
            (x0.fixed_rows::<7>(0).into(), x0.fixed_rows::<7>(7).into());
        for _ in 0..steps {
            (q, v) = if euler {
                let v_next = v + a(&q, &v) * h;
                (q + v_next * h, v_next)
            } else {
                let (half, sixth) = (h * 0.5, h / 6.0);
                let a1 = a(&q, &v);
                let (q2, v2) = (q + v * half, v + a1 * half);
                let a2 = a(&q2, &v2);
                let (q3, v3) = (q + v2 * half, v + a2 * half);
                let a3 = a(&q3, &v3);
                let (q4, v4) = (q + v3 * h, v + a3 * h);
                let a4 = a(&q4, &v4);
                (q + (v + (v2 + v3) * 2.0 + v4) * sixth, v + (a1 + (a2 + a3) * 2.0 + a4) * sixth)
            };
        }
        let last = ensemble.state(0, steps).unwrap();
        let bare = q.iter().chain(v.iter()).map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(last.iter().map(|x| x.to_bits()).collect::<Vec<_>>(), bare, "semi-implicit Euler: {euler}");
    }
}

/// The double pendulum from nine random states (two groups of four and one alone), by both methods: member 2's
/// velocity overflows q̈ at once, member 7's is infinite; then a singular pendulum in every lane.
#[test]
fn the_double_pendulum_lane_rollout_is_the_scalar_rollout_bit_for_bit() {
    let pendulum = DoublePendulum::new();
    let mut spread = Spread(9);
    let mut initial: Vec<SVector<f64, 4>> = (0..9).map(|_| spread.vector(3.0)).collect();
    initial[2][2] = 1e200;
    initial[7][3] = f64::INFINITY;
    for rollout in [Rollout::semi_implicit_euler(2e-3, 1000), Rollout::rk4(2e-3, 1000)] {
        let rollout = rollout.with_progress(Progress::Hidden);
        let scalar = rollout.run(&pendulum, &initial, None).unwrap();
        let lanes = rollout.run_lanes(&pendulum, &initial, None).unwrap();
        same_ensembles(&lanes, &scalar);
        let failed: Vec<usize> = scalar.failures().iter().map(MemberError::member).collect();
        assert_eq!(failed, [2, 7], "{:?}", scalar.failures());
    }
    // A singular pendulum in every lane: each member fails at its first evaluation with the failing pivot.
    let singular = DoublePendulum { m1: 0.0, l2: 0.0, ..DoublePendulum::new() };
    let rollout = Rollout::rk4(2e-3, 10).with_progress(Progress::Hidden);
    let lanes = rollout.run_lanes(&singular, &initial[..4], None).unwrap();
    same_ensembles(&lanes, &rollout.run(&singular, &initial[..4], None).unwrap());
    assert!(lanes.failures().iter().all(|f| format!("{f:?}").contains("MassMatrixNotPositiveDefinite")));
}
