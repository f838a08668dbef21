//! Batch simulation (`lagrange::batch`, feature `batch`): results the same bit for bit on one thread and on two,
//! each member what it would be alone, closed forms for the oscillator under every path (the semi-implicit Euler
//! map, RK4's order, constant forces), and failures and panics that stay with their member.

use std::collections::HashSet;
use std::sync::Mutex;

use lagrange::batch::{Batch, BatchError, Ensemble, Member, MemberError, OutputGrid, Progress, Rollout};
use lagrange::error::{DynamicsError, IntegrationError};
use lagrange::prelude::*;
use nalgebra::{Matrix2, SVector, Vector1, Vector2, Vector4};

lagrangian! {
    /// Planar double pendulum with point masses, absolute angles: chaotic from a high start.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x2 = l1 * sin(th1) + l2 * sin(th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
    }
}

lagrangian! {
    /// A mass on a spring, x(t) = x₀ cos(ω t) + v₀/ω sin(ω t) with ω = √(k/m).
    pub struct Spring {
        coordinates: [x],
        parameters: [m = 1.0, k = 1.0],
        kinetic: m / 2.0 * dot(x).powi(2),
        potential: k / 2.0 * x.powi(2),
    }
}

lagrangian! {
    /// A mass whose inertia 1 − q² vanishes at |q| = 1, pushed outwards by an inverted spring: its forward dynamics
    /// fail (M not positive definite) once it gets there.
    pub struct Brittle {
        coordinates: [q],
        kinetic: (1.0 - q.powi(2)) / 2.0 * dot(q).powi(2),
        potential: -q.powi(2) / 2.0,
    }
}

/// A first-order oscillator ẋ = v, v̇ = u − x that fails from `fail_after` on (a non-finite result) and panics
/// from `panic_after` on.
struct Fragile {
    fail_after: f64,
    panic_after: f64,
}

impl FirstOrderSystem<2, 1> for Fragile {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["x", "v"];
    const INPUTS: [&'static str; 1] = ["u"];

    fn rhs(&self, t: f64, x: &Vector2<f64>, u: &Vector1<f64>) -> Result<Vector2<f64>, DynamicsError> {
        if t > self.panic_after {
            panic!("the model breaks at t = {t}");
        }
        if t > self.fail_after {
            return Err(DynamicsError::NonFiniteOutput { index: 1, value: f64::INFINITY });
        }
        Ok(Vector2::new(x[1], u[0] - x[0]))
    }
}

/// The bits of every value, so that two ensembles compare exactly, NaN included.
fn bits<const NX: usize>(e: &Ensemble<f64, NX>) -> Vec<u64> {
    e.as_slice().iter().map(|v| v.to_bits()).collect()
}

/// Sixteen initial states of the double pendulum near the top, where neighbouring states diverge fast.
fn chaotic_states() -> Vec<Vector4<f64>> {
    (0..16).map(|i| DoublePendulum::state(Vector2::new(3.0, 2.5 + 0.01 * f64::from(i)), Vector2::zeros())).collect()
}

#[test]
fn one_thread_and_two_give_the_same_bits() {
    let system = DoublePendulum::new();
    let initial = chaotic_states();
    let grid = OutputGrid::uniform(0.0, 5.0, 50).unwrap();
    let adaptive = Batch::new(DormandPrince::with_tolerances(1e-9, 1e-9), grid.clone()).with_progress(Progress::Hidden);
    let fixed = Batch::new(Rk4::new(1e-3), grid).with_progress(Progress::Hidden);
    let euler = Rollout::semi_implicit_euler(2e-3, 1000).with_progress(Progress::Hidden);
    let rk4 = Rollout::rk4(2e-3, 1000).with_progress(Progress::Hidden);
    for threads in [1, 2] {
        assert_eq!(
            bits(&adaptive.clone().with_threads(threads).initial_states(&system, &initial).unwrap()),
            bits(&adaptive.clone().with_threads(1).initial_states(&system, &initial).unwrap()),
        );
    }
    let one = adaptive.clone().with_threads(1).initial_states(&system, &initial).unwrap();
    let two = adaptive.with_threads(2).initial_states(&system, &initial).unwrap();
    assert_eq!(bits(&one), bits(&two));
    assert!(one.all_succeeded() && one.samples() == 51 && one.members() == 16);
    // The members really differ: the batch is not one state copied.
    let finals: Vec<f64> = (0..16).map(|m| one.final_state(m).unwrap()[1]).collect();
    assert!(finals.windows(2).all(|w| w[0] != w[1]), "{finals:?}");
    let fixed_one = fixed.clone().with_threads(1).initial_states(&system, &initial).unwrap();
    assert_eq!(bits(&fixed_one), bits(&fixed.with_threads(2).initial_states(&system, &initial).unwrap()));
    for rollout in [euler, rk4] {
        let one = rollout.with_threads(1).run(&system, &initial, None).unwrap();
        let two = rollout.with_threads(2).run(&system, &initial, None).unwrap();
        assert_eq!(bits(&one), bits(&two));
        assert_eq!(one.samples(), 1001);
    }
}

#[test]
fn one_thread_runs_on_one_thread_and_two_on_at_most_two() {
    let system = DoublePendulum::new();
    let initial = chaotic_states();
    for threads in [1, 2] {
        let seen = Mutex::new(HashSet::new());
        let batch = Batch::new(Rk4::new(1e-3), OutputGrid::endpoints(0.0, 0.5).unwrap()).with_threads(threads);
        let ensemble = batch
            .run(initial.len(), |m| {
                seen.lock().unwrap().insert(std::thread::current().id());
                Member::free(DoublePendulum::new(), initial[m])
            })
            .unwrap();
        let used = seen.lock().unwrap().len();
        assert!(used >= 1 && used <= threads, "{threads} threads asked, {used} used");
        assert_eq!(
            ensemble.final_state(3),
            Some(Rk4::new(1e-3).integrate_free(&system, (0.0, 0.5), initial[3]).unwrap().states[500])
        );
    }
}

#[test]
fn each_member_is_what_it_would_be_alone() {
    let system = DoublePendulum::new();
    let initial = chaotic_states();
    let times = [0.0, 0.3, 1.0, 1.7, 2.0];
    let method = DormandPrince::with_tolerances(1e-8, 1e-8);
    let ensemble =
        Batch::new(method, OutputGrid::new(times.to_vec()).unwrap()).initial_states(&system, &initial).unwrap();
    for (m, x0) in initial.iter().enumerate() {
        let mut x = *x0;
        let mut evaluations = 0;
        assert_eq!(ensemble.state(m, 0), Some(x));
        for (k, w) in times.windows(2).enumerate() {
            let trajectory = method.integrate_free(&system, (w[0], w[1]), x).unwrap();
            evaluations += trajectory.stats.rhs_evaluations;
            x = *trajectory.final_state().unwrap();
            assert_eq!(ensemble.state(m, k + 1), Some(x), "member {m}, sample {}", k + 1);
        }
        assert_eq!(ensemble.stats(m).unwrap().rhs_evaluations, evaluations);
    }
    assert_eq!(ensemble.times(), times);
    // A grid of its two ends is one integration per member.
    let ends = Batch::new(method, OutputGrid::endpoints(0.0, 2.0).unwrap()).initial_states(&system, &initial).unwrap();
    for (m, x0) in initial.iter().enumerate() {
        let alone = method.integrate_free(&system, (0.0, 2.0), *x0).unwrap();
        assert_eq!(ends.final_state(m).as_ref(), alone.final_state());
    }
}

#[test]
fn parameter_sets_follow_the_closed_form() {
    // Springs of stiffness 1 to 16 from x = 1: x(t) = cos(√k t), v(t) = −√k sin(√k t).
    let systems: Vec<Spring> = (1..=16).map(|k| Spring { m: 1.0, k: f64::from(k) }).collect();
    let grid = OutputGrid::uniform(0.0, 3.0, 30).unwrap();
    let exact = |k: f64, t: f64| Vector2::new((k.sqrt() * t).cos(), -k.sqrt() * (k.sqrt() * t).sin());
    for ensemble in [
        Batch::new(DormandPrince::with_tolerances(1e-12, 1e-12), grid.clone())
            .parameter_sets(&systems, Vector2::new(1.0, 0.0)),
        Batch::new(Radau5::with_tolerances(1e-11, 1e-11), grid.clone())
            .parameter_sets(&systems, Vector2::new(1.0, 0.0)),
        Batch::new(Rk4::new(1e-4), grid.clone()).parameter_sets(&systems, Vector2::new(1.0, 0.0)),
    ] {
        let ensemble = ensemble.unwrap();
        for (m, spring) in systems.iter().enumerate() {
            for (k, &t) in ensemble.times().iter().enumerate() {
                let error = (ensemble.state(m, k).unwrap() - exact(spring.k, t)).amax();
                assert!(error < 1e-8, "k = {}, t = {t}: error {error:e}", spring.k);
            }
        }
    }
}

#[test]
fn members_keep_their_controllers_across_the_grid() {
    // u = −2 v from a controller that counts its calls: the damped oscillator ẍ + 2ẋ + x = 0, x(t) = (1 + t) e^{−t}
    // from (1, 0), and every stage of every interval called the member's own controller.
    let grid = OutputGrid::uniform(0.0, 4.0, 8).unwrap();
    let calls = Mutex::new(vec![0usize; 3]);
    let ensemble = Batch::new(Rk4::new(1e-3), grid)
        .run(3, |m| Member {
            system: Fragile { fail_after: f64::INFINITY, panic_after: f64::INFINITY },
            x0: Vector2::new(1.0, 0.0),
            controller: {
                let calls = &calls;
                move |_t: f64, x: &Vector2<f64>| {
                    calls.lock().unwrap()[m] += 1;
                    Vector1::new(-2.0 * x[1])
                }
            },
        })
        .unwrap();
    for m in 0..3 {
        for (k, &t) in ensemble.times().iter().enumerate() {
            let x = ensemble.state(m, k).unwrap()[0];
            assert!((x - (1.0 + t) * (-t).exp()).abs() < 1e-11, "t = {t}: {x}");
        }
        assert_eq!(calls.lock().unwrap()[m], ensemble.stats(m).unwrap().rhs_evaluations);
        assert_eq!(ensemble.stats(m).unwrap().rhs_evaluations, 4 * 4000);
    }
}

#[test]
fn a_failing_member_keeps_its_samples_and_spares_the_others() {
    let h = 0.01;
    let grid = OutputGrid::uniform(0.0, 2.0, 20).unwrap();
    let batch = Batch::new(Rk4::new(h), grid);
    let ensemble = batch
        .run(4, |m| {
            let fail_after = if m == 2 { 1.234 } else { f64::INFINITY };
            let x0 = if m == 3 { Vector2::new(f64::NAN, 0.0) } else { Vector2::new(1.0, 0.0) };
            Member::free(Fragile { fail_after, panic_after: f64::INFINITY }, x0)
        })
        .unwrap();
    let failures = ensemble.failures();
    assert_eq!(failures.len(), 2);
    // Member 2 fails in the interval [1.2, 1.3], at the first stage time after 1.234 (a half step 1.235).
    let MemberError::Integration { member: 2, samples: 13, source: IntegrationError::Dynamics { t, .. } } = failures[0]
    else {
        panic!("{:?}", failures[0]);
    };
    assert!((t - 1.235).abs() < 1e-12, "failed at {t}");
    assert_eq!(failures[0].time(), Some(t));
    assert_eq!(ensemble.completed(2), 13);
    assert!(ensemble.member(2).unwrap()[..26].iter().all(|v| v.is_finite()));
    assert!(ensemble.member(2).unwrap()[26..].iter().all(|v| v.is_nan()));
    assert!(matches!(
        failures[1],
        MemberError::Integration {
            member: 3,
            samples: 0,
            source: IntegrationError::NonFiniteState { t: 0.0, index: 0, .. }
        }
    ));
    // Members 0 and 1 are as if alone, and member 2 agrees with them up to its failure.
    let alone = Batch::new(Rk4::new(h), OutputGrid::uniform(0.0, 2.0, 20).unwrap())
        .run(1, |_| {
            Member::free(Fragile { fail_after: f64::INFINITY, panic_after: f64::INFINITY }, Vector2::new(1.0, 0.0))
        })
        .unwrap();
    assert_eq!(ensemble.member(0), alone.member(0));
    assert_eq!(ensemble.member(1), alone.member(0));
    assert_eq!(ensemble.member(2).unwrap()[..26], alone.member(0).unwrap()[..26]);
    assert_eq!((ensemble.completed(0), ensemble.completed(1)), (21, 21));
}

#[test]
fn a_panic_is_reported_with_its_member_not_an_abort() {
    let grid = OutputGrid::uniform(0.0, 1.0, 10).unwrap();
    let ensemble = Batch::new(Rk4::new(0.01), grid)
        .with_threads(2)
        .run(5, |m| {
            assert!(m != 1, "no member {m} today");
            let panic_after = if m == 3 { 0.55 } else { f64::INFINITY };
            Member::free(Fragile { fail_after: f64::INFINITY, panic_after }, Vector2::new(1.0, 0.0))
        })
        .unwrap();
    let failures = ensemble.failures();
    assert_eq!(failures.len(), 2, "{failures:?}");
    let MemberError::Panic { member: 1, samples: 0, message } = &failures[0] else { panic!("{:?}", failures[0]) };
    assert!(message.contains("no member 1 today"), "{message}");
    // Member 3 panics in its system's dynamics inside [0.5, 0.6], after six samples.
    let MemberError::Panic { member: 3, samples: 6, message } = &failures[1] else { panic!("{:?}", failures[1]) };
    assert!(message.contains("the model breaks"), "{message}");
    assert_eq!(failures[1].time(), None);
    assert!(ensemble.member(3).unwrap()[12..].iter().all(|v| v.is_nan()));
    assert!(ensemble.member(1).unwrap().iter().all(|v| v.is_nan()));
    for m in [0, 2, 4] {
        assert_eq!(ensemble.completed(m), 11);
        assert!((ensemble.final_state(m).unwrap()[0] - 1.0_f64.cos()).abs() < 1e-9);
    }
}

#[test]
fn semi_implicit_euler_is_the_exact_linear_map_on_the_oscillator() {
    // v ← v − h ω² x, x ← x + h v: the map [[1 − h²ω², h], [−h ω², 1]] on (x, v), applied n times.
    let (h, steps) = (0.05, 400);
    let springs: Vec<Spring> = [1.0, 4.0, 9.0].iter().map(|&k| Spring { m: 1.0, k }).collect();
    let initial = vec![Vector2::new(1.0, 0.0), Vector2::new(0.5, -1.0), Vector2::new(0.0, 2.0)];
    let ensemble = Rollout::semi_implicit_euler(h, steps).run_each(&springs, &initial, None).unwrap();
    for (m, spring) in springs.iter().enumerate() {
        let w2 = spring.k / spring.m;
        let map = Matrix2::new(1.0 - h * h * w2, h, -h * w2, 1.0);
        let mut x = initial[m];
        for k in 0..=steps {
            let got = ensemble.state(m, k).unwrap();
            assert!((got - x).amax() < 1e-12 * (1.0 + x.amax()), "k = {}, step {k}: {got} against {x}", spring.k);
            x = map * x;
        }
        // Symplectic: the modified energy ω² x² + v² − h ω² x v of the map is conserved, to rounding.
        let modified = |s: SVector<f64, 2>| w2 * s[0] * s[0] + s[1] * s[1] - h * w2 * s[0] * s[1];
        let e0 = modified(initial[m]);
        let worst = (0..=steps).map(|k| (modified(ensemble.state(m, k).unwrap()) - e0).abs()).fold(0.0, f64::max);
        assert!(worst < 1e-12 * e0, "k = {}: modified energy moved by {worst:e}", spring.k);
    }
    assert_eq!(ensemble.stats(0).unwrap().rhs_evaluations, steps);
}

#[test]
fn rollout_rk4_has_order_four_and_matches_the_runtimes_rk4() {
    let spring = Spring { m: 2.0, k: 8.0 };
    let x0 = Vector2::new(1.0, 0.0);
    let error = |h: f64, steps: usize| {
        let e = Rollout::rk4(h, steps).run(&spring, &[x0], None).unwrap();
        (e.final_state(0).unwrap()[0] - (2.0 * h * steps as f64).cos()).abs()
    };
    let ratio = error(0.02, 100) / error(0.01, 200);
    assert!((ratio - 16.0).abs() < 0.5, "halving the step divides the error by {ratio}");
    // The runtime's Rk4 on the double pendulum's phase-space dynamics: the same method, another implementation.
    let system = DoublePendulum::new();
    let initial = chaotic_states();
    let rolled = Rollout::rk4(1e-3, 500).run(&system, &initial, None).unwrap();
    for (m, x0) in initial.iter().enumerate() {
        let trajectory = Rk4::new(1e-3).integrate_free(&system, (0.0, 0.5), *x0).unwrap();
        for k in [0, 1, 250, 500] {
            let d = (rolled.state(m, k).unwrap() - trajectory.states[k]).amax();
            assert!(d < 1e-12, "member {m}, step {k}: {d:e}");
        }
    }
    assert_eq!(rolled.times()[500], 0.5);
    assert_eq!(rolled.stats(0).unwrap().rhs_evaluations, 2000);
}

#[test]
fn open_loop_forces_are_held_over_each_step_in_mujocos_layout() {
    // A unit mass (k = 0) pushed by a force that is F over the first half of the steps and 0 after:
    // RK4 is exact on the piecewise-quadratic motion, and semi-implicit Euler gives v_n = h Σ a_k,
    // x_n = h Σ v_k.
    let free = Spring { m: 1.0, k: 0.0 };
    let (h, steps) = (0.1, 10);
    let forces = [2.0, -3.0];
    let controls: Vec<f64> =
        forces.iter().flat_map(|&f| (0..steps).map(move |k| if k < steps / 2 { f } else { 0.0 })).collect();
    let initial = [Vector2::zeros(), Vector2::zeros()];
    let rk4 = Rollout::rk4(h, steps).run(&free, &initial, Some(&controls)).unwrap();
    let euler = Rollout::semi_implicit_euler(h, steps).run(&free, &initial, Some(&controls)).unwrap();
    for (m, &f) in forces.iter().enumerate() {
        let t_off = h * (steps / 2) as f64;
        let (mut v, mut x) = (0.0, 0.0);
        for k in 0..=steps {
            let t = h * k as f64;
            let exact = if t <= t_off { f * t * t / 2.0 } else { f * t_off * t_off / 2.0 + f * t_off * (t - t_off) };
            assert!((rk4.state(m, k).unwrap()[0] - exact).abs() < 1e-13, "RK4, member {m}, step {k}");
            assert!((euler.state(m, k).unwrap() - Vector2::new(x, v)).amax() < 1e-13, "Euler, member {m}, step {k}");
            if k < steps {
                v += h * controls[m * steps + k];
                x += h * v;
            }
        }
    }
}

#[test]
fn recording_every_keeps_the_same_states() {
    let system = DoublePendulum::new();
    let initial = chaotic_states();
    let all = Rollout::rk4(1e-3, 10).run(&system, &initial, None).unwrap();
    let some = Rollout::rk4(1e-3, 10).recording_every(3).run(&system, &initial, None).unwrap();
    assert_eq!(some.samples(), 5);
    for (j, k) in [0, 3, 6, 9, 10].into_iter().enumerate() {
        assert_eq!(some.times()[j], all.times()[k]);
        for m in 0..initial.len() {
            assert_eq!(some.state(m, j), all.state(m, k));
        }
    }
}

#[test]
fn a_rollout_member_stops_where_its_dynamics_fail() {
    // From q = 0.5 the inverted spring drives the brittle mass out to |q| = 1, where its inertia vanishes; from
    // q = 0 it rests.
    let initial = [Vector2::new(0.5, 0.0), Vector2::new(0.0, 0.0), Vector2::new(-0.5, 0.0)];
    let ensemble = Rollout::rk4(1e-3, 5000).run(&Brittle::new(), &initial, None).unwrap();
    assert_eq!(ensemble.failures().len(), 2);
    for (failure, m) in ensemble.failures().iter().zip([0, 2]) {
        let MemberError::Integration { member, samples, source: IntegrationError::Dynamics { t, source } } = failure
        else {
            panic!("{failure:?}")
        };
        assert_eq!(*member, m);
        assert!(
            matches!(
                source,
                DynamicsError::MassMatrixNotPositiveDefinite { .. } | DynamicsError::NonFiniteOutput { .. }
            ),
            "{source:?}"
        );
        assert!(*t > 0.1 && *t < 5.0, "failed at {t}");
        let last = ensemble.state(m, samples - 1).unwrap();
        assert!(last[0].abs() < 1.0 && last[0].abs() > 0.9, "the last good state {last}");
        assert!(ensemble.state(m, *samples).unwrap()[0].is_nan());
    }
    assert_eq!(ensemble.final_state(1), Some(Vector2::zeros()));
}

#[test]
fn bad_arguments_reject_the_whole_batch() {
    let system = Spring::new();
    let initial = [Vector2::new(1.0, 0.0); 2];
    let invalid = |r: Result<Ensemble<f64, 2>, BatchError>| matches!(r, Err(BatchError::InvalidArgument { .. }));
    assert!(invalid(Rollout::rk4(0.0, 10).run(&system, &initial, None)));
    assert!(invalid(Rollout::rk4(f64::NAN, 10).run(&system, &initial, None)));
    assert!(invalid(Rollout::rk4(0.1, 10).recording_every(0).run(&system, &initial, None)));
    assert!(invalid(Rollout::rk4(0.1, 10).starting_at(f64::INFINITY).run(&system, &initial, None)));
    assert!(invalid(Rollout::rk4(0.1, 10).with_threads(0).run(&system, &initial, None)));
    assert!(invalid(
        Batch::new(Rk4::new(0.1), OutputGrid::endpoints(0.0, 1.0).unwrap())
            .with_threads(0)
            .initial_states(&system, &initial)
    ));
    assert_eq!(
        Rollout::rk4(0.1, 10).run(&system, &initial, Some(&[0.0; 19])),
        Err(BatchError::LengthMismatch { argument: "controls", expected: 20, found: 19 })
    );
    assert_eq!(
        Rollout::rk4(0.1, 10).run_each(&[system], &initial, None),
        Err(BatchError::LengthMismatch { argument: "systems", expected: 2, found: 1 })
    );
    // An empty batch is no error, and a bad step of the integrator is every member's own failure.
    let empty: Ensemble<f64, 2> = Rollout::rk4(0.1, 10).run(&system, &[], None).unwrap();
    assert_eq!((empty.members(), empty.as_slice().len()), (0, 0));
    let bad_step =
        Batch::new(Rk4::new(-1.0), OutputGrid::endpoints(0.0, 1.0).unwrap()).initial_states(&system, &initial).unwrap();
    assert!(bad_step.failures().iter().all(|f| matches!(
        f,
        MemberError::Integration { samples: 1, source: IntegrationError::InvalidArgument { .. }, .. }
    )));
    assert_eq!(bad_step.failures().len(), 2);
}
