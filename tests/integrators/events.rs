//! Events in the integrators, against closed forms: the zeros of cos t located to the tolerance on Dormand-Prince's
//! dense output, and with the order of the method (4 for RK4, 1 for Euler) on the Hermite interpolant of the fixed
//! steps; directions, terminal events, ties within a step, backward integration, a zero at the start, and the
//! invariance of the trajectory itself (the same steps and evaluations as without events).

use std::f64::consts::{FRAC_PI_2, PI};

use lagrange::controller::ZeroInput;
use lagrange::error::DynamicsError;
use lagrange::integrate::{Direction, EventSolution};
use lagrange::integrate::{Event, EventIntegrator};
use lagrange::nalgebra::{SVector, Vector2};
use lagrange::prelude::*;

/// The harmonic oscillator ẍ = −x as (x, v); from (1, 0) the solution is x = cos t, v = −sin t.
struct Oscillator;

impl FirstOrderSystem<2, 0> for Oscillator {
    type Scalar = f64;
    const STATES: [&'static str; 2] = ["x", "v"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &Vector2<f64>, _u: &SVector<f64, 0>) -> Result<Vector2<f64>, DynamicsError> {
        Ok(Vector2::new(x[1], -x[0]))
    }
}

/// Exponential decay ẋ = −x; from 1 it falls through 1/2 at t = ln 2. Its Euler solution (1 − h)ⁿ has an error
/// of order h in value, hence in the crossing time (unlike the oscillator, whose Euler phase error is O(h²)).
struct Decay;

impl FirstOrderSystem<1, 0> for Decay {
    type Scalar = f64;
    const STATES: [&'static str; 1] = ["x"];
    const INPUTS: [&'static str; 0] = [];
    fn rhs(&self, _t: f64, x: &SVector<f64, 1>, _u: &SVector<f64, 0>) -> Result<SVector<f64, 1>, DynamicsError> {
        Ok(-x)
    }
}

const START: Vector2<f64> = Vector2::new(1.0, 0.0);

fn position<'a>() -> Event<'a, f64, 2> {
    Event::new(|_t, x: &Vector2<f64>| x[0]).named("x = 0")
}

fn run<I: EventIntegrator<f64>>(method: &I, span: (f64, f64), events: &[Event<'_, f64, 2>]) -> EventSolution<f64, 2> {
    method.integrate_with_events(&Oscillator, span, START, ZeroInput, events).unwrap()
}

fn tight() -> DormandPrince<f64> {
    DormandPrince::with_tolerances(1e-12, 1e-12)
}

/// The least-squares slope of log(y) against log(x).
fn slope(xs: &[f64], ys: &[f64]) -> f64 {
    let (lx, ly): (Vec<f64>, Vec<f64>) = xs.iter().zip(ys).map(|(x, y)| (x.ln(), y.ln())).unzip();
    let n = lx.len() as f64;
    let (mx, my) = (lx.iter().sum::<f64>() / n, ly.iter().sum::<f64>() / n);
    let cov: f64 = lx.iter().zip(&ly).map(|(x, y)| (x - mx) * (y - my)).sum();
    cov / lx.iter().map(|x| (x - mx).powi(2)).sum::<f64>()
}

#[test]
fn dormand_prince_locates_every_zero_of_cos_t() {
    let solution = run(&tight(), (0.0, 10.0), &[position()]);
    let times: Vec<f64> = solution.crossings.iter().map(|c| c.t).collect();
    let exact = [FRAC_PI_2, 3.0 * FRAC_PI_2, 5.0 * FRAC_PI_2];
    assert_eq!(times.len(), 3, "{times:?}");
    for (k, (c, t)) in solution.crossings.iter().zip(exact).enumerate() {
        assert!((c.t - t).abs() < 1e-10, "zero {k}: {} vs {t}", c.t);
        // The state is interpolated at the root, so the event function vanishes there to rounding.
        assert!(c.x[0].abs() < 1e-14, "x({}) = {}", c.t, c.x[0]);
        assert!((c.x[1] + t.sin()).abs() < 1e-10);
        assert_eq!(c.rising, k % 2 == 1, "cos t falls through π/2, rises through 3π/2");
        assert_eq!(c.event, 0);
    }
    assert_eq!(solution.stopped_by, None);
    assert_eq!(solution.trajectory.last().unwrap().0, 10.0);
}

#[test]
fn directions_filter_the_crossings() {
    let times = |direction| {
        let event = match direction {
            Direction::Rising => position().rising(),
            Direction::Falling => position().falling(),
            Direction::Either => position(),
        };
        run(&tight(), (0.0, 10.0), &[event]).crossings.iter().map(|c| c.t).collect::<Vec<f64>>()
    };
    let rising = times(Direction::Rising);
    let falling = times(Direction::Falling);
    assert_eq!(rising.len(), 1);
    assert!((rising[0] - 3.0 * FRAC_PI_2).abs() < 1e-10);
    assert_eq!(falling.len(), 2);
    assert!((falling[0] - FRAC_PI_2).abs() < 1e-10 && (falling[1] - 5.0 * FRAC_PI_2).abs() < 1e-10);
}

#[test]
fn a_terminal_event_ends_the_trajectory_at_its_crossing() {
    let free = tight().integrate_free(&Oscillator, (0.0, 10.0), START).unwrap();
    let solution = run(&tight(), (0.0, 10.0), &[position().falling().terminal()]);
    let crossing = solution.terminal_crossing().unwrap();
    assert_eq!(solution.stopped_by, Some(0));
    assert_eq!(solution.crossings.len(), 1);
    assert!((crossing.t - FRAC_PI_2).abs() < 1e-10);
    assert_eq!(solution.trajectory.last(), Some((crossing.t, &crossing.x)));
    // The steps before the event are those of the free integration.
    let n = solution.trajectory.len();
    assert!(n < free.len());
    assert_eq!(solution.trajectory.times[..n - 1], free.times[..n - 1]);
    assert!(free.times[n - 1] > crossing.t, "the event is inside the last step");
}

#[test]
fn crossings_within_one_step_are_ordered_and_a_terminal_one_cuts_the_rest() {
    // One RK4 step of 2.5 holds both x = 0 near π/2 and t = 2; the clock is terminal, so the zero near 3π/2 is
    // never reached.
    let clock = Event::new(|t, _x: &Vector2<f64>| t - 2.0).terminal().named("t = 2");
    let events = [clock, position()];
    let solution = run(&Rk4::new(2.5), (0.0, 10.0), &events);
    let order: Vec<usize> = solution.crossings.iter().map(|c| c.event).collect();
    assert_eq!(order, [1, 0], "x = 0 near π/2 comes before t = 2");
    assert!((solution.crossings[0].t - FRAC_PI_2).abs() < 0.1, "{:?}", solution.crossings);
    assert_eq!(solution.trajectory.times, [0.0, 2.0]);
    assert!((solution.crossings[1].t - 2.0).abs() < 1e-14, "a linear event function is solved exactly");
    assert_eq!(solution.stopped_by, Some(0));
    assert_eq!(solution.first(0).map(|c| c.t), solution.trajectory.last().map(|(t, _)| t));
    assert_eq!(events[0].name, "t = 2");
}

#[test]
fn events_do_not_change_the_steps() {
    // Recording events are observers: the same steps, the same evaluations for Dormand-Prince; for RK4 one extra
    // evaluation per step in which a function changed sign (the derivative at the step's end for the Hermite
    // interpolant).
    let dp = tight();
    let plain = dp.integrate_free(&Oscillator, (0.0, 10.0), START).unwrap();
    let with = run(&dp, (0.0, 10.0), &[position()]);
    assert_eq!(with.trajectory, plain);
    let rk4 = Rk4::new(0.01);
    let plain = rk4.integrate_free(&Oscillator, (0.0, 10.0), START).unwrap();
    let with = run(&rk4, (0.0, 10.0), &[position()]);
    assert_eq!(with.trajectory.states, plain.states);
    assert_eq!(with.trajectory.stats.rhs_evaluations, plain.stats.rhs_evaluations + with.crossings.len());
    // No events at all is the plain integration.
    assert_eq!(run(&dp, (0.0, 10.0), &[]).trajectory, dp.integrate_free(&Oscillator, (0.0, 10.0), START).unwrap());
}

#[test]
fn fixed_steps_locate_events_with_the_order_of_the_method() {
    let steps = [0.1, 0.05, 0.025, 0.0125];
    let half = || Event::new(|_t, x: &SVector<f64, 1>| x[0] - 0.5).terminal();
    let error = |solution: EventSolution<f64, 1>| (solution.terminal_crossing().unwrap().t - 2f64.ln()).abs();
    let located = |method: &dyn Fn(f64) -> EventSolution<f64, 1>| -> Vec<f64> {
        steps.iter().map(|&h| error(method(h))).collect()
    };
    let x0 = SVector::<f64, 1>::new(1.0);
    let rk4 = located(&|h| Rk4::new(h).integrate_with_events(&Decay, (0.0, 3.0), x0, ZeroInput, &[half()]).unwrap());
    let euler =
        located(&|h| Euler::new(h).integrate_with_events(&Decay, (0.0, 3.0), x0, ZeroInput, &[half()]).unwrap());
    let (p_rk4, p_euler) = (slope(&steps, &rk4), slope(&steps, &euler));
    assert!((3.6..4.4).contains(&p_rk4), "RK4 event order {p_rk4}: {rk4:?}");
    assert!((0.8..1.2).contains(&p_euler), "Euler event order {p_euler}: {euler:?}");
    // Far better than the first grid point past the crossing, which is up to a step late.
    assert!(rk4[0] < 1e-5, "{rk4:?}");
    // On the oscillator too, and the located state satisfies the event to rounding whatever the method's error.
    let solution = run(&Rk4::new(0.05), (0.0, 3.0), &[position().terminal()]);
    assert!((solution.terminal_crossing().unwrap().t - FRAC_PI_2).abs() < 1e-6);
    let solution = run(&Euler::new(0.1), (0.0, 3.0), &[position().terminal()]);
    assert!(solution.trajectory.final_state().unwrap()[0].abs() < 1e-15);
}

#[test]
fn backward_integration_orders_signs_along_the_integration() {
    // From t = 3 back to 0, x = cos t runs from cos 3 < 0 up to 1: a rising crossing at π/2.
    let x3 = Vector2::new(3f64.cos(), -3f64.sin());
    let solution = tight().integrate_with_events(&Oscillator, (3.0, 0.0), x3, ZeroInput, &[position()]).unwrap();
    assert_eq!(solution.crossings.len(), 1);
    let c = &solution.crossings[0];
    assert!((c.t - FRAC_PI_2).abs() < 1e-10 && c.rising, "{c:?}");
    let falling =
        tight().integrate_with_events(&Oscillator, (3.0, 0.0), x3, ZeroInput, &[position().falling()]).unwrap();
    assert!(falling.crossings.is_empty());
}

#[test]
fn a_zero_at_the_start_is_not_a_crossing() {
    // v = −sin t is zero at t = 0; its first crossing is at π, rising.
    let velocity = Event::new(|_t, x: &Vector2<f64>| x[1]);
    for solution in [
        run(&tight(), (0.0, 4.0), &[velocity]),
        run(&Rk4::new(0.01), (0.0, 4.0), &[Event::new(|_t, x: &Vector2<f64>| x[1])]),
    ] {
        assert_eq!(solution.crossings.len(), 1, "{:?}", solution.crossings);
        assert!((solution.crossings[0].t - PI).abs() < 1e-8 && solution.crossings[0].rising);
    }
}
