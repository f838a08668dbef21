//! A one-legged hopper (the spring-loaded inverted pendulum with a thrust): a point-mass body on a massless spring
//! leg of stiffness k and rest length L. Flight is ballistic; touchdown is the foot reaching the ground with the leg
//! at the angle the controller sets; stance is the spring-mass dynamics about the pinned foot, split at maximum
//! compression (ṙ = 0), where the controller lengthens the spring's rest length by δ = K (h* − h), proportional to
//! the apex-height error; liftoff is the leg back at its (new) rest length, after which the massless leg resets to L.
//!
//! Checked against closed forms, in vertical hopping: the touchdown, bottom and liftoff times of every hop (free
//! fall and the harmonic stance motion y − y_e = A cos(ωt + φ) about y_e = L − g/ω²), every apex height against
//! the energy balance m g h' = m g h + ½k((r − L − δ)² − (r − L)²), the energy constant in flight and in each
//! passive stance arc, and the controller's steady state: the apex settles on h* with zero thrust, the error
//! shrinking by the linearized ratio 1 − K k c*/(m g), c* the compression at the bottom of the hop at h*. A forward
//! hop with a slanted leg keeps its energy in flight and stance too.

use crate::hopper;

use hopper::{COMPRESSION, FLIGHT, Machine, leg_length, machine, tight};
use lagrange::controller::ZeroInput;
use lagrange::nalgebra::SVector;

/// The closed form of one vertical hop from the apex `h`: the touchdown time after the apex, the compression
/// time, the bottom height, and, for a thrust δ, the decompression time and the next apex.
struct VerticalHop {
    fall: f64,
    compression: f64,
    bottom: f64,
}

impl Machine {
    fn vertical_hop(&self, h: f64) -> VerticalHop {
        let (l, g) = (self.rest, self.g);
        let omega = (self.k / self.m).sqrt();
        let v = (2.0 * g * (h - l)).sqrt();
        let sag = g / (omega * omega);
        let amplitude = (sag * sag + (v / omega).powi(2)).sqrt();
        let phase = (v / omega).atan2(sag);
        VerticalHop { fall: v / g, compression: (std::f64::consts::PI - phase) / omega, bottom: l - sag - amplitude }
    }

    /// From rest at the bottom `bottom` with the rest length L + δ: the time to liftoff at y = L + δ and the apex.
    fn vertical_rise(&self, bottom: f64, delta: f64) -> (f64, f64) {
        let (l, g) = (self.rest, self.g);
        let omega = (self.k / self.m).sqrt();
        let sag = g / (omega * omega);
        let amplitude = l + delta - sag - bottom;
        let time = (-sag / amplitude).acos() / omega;
        let speed = omega * (amplitude * amplitude - sag * sag).sqrt();
        (time, l + delta + speed * speed / (2.0 * g))
    }
}

#[test]
fn vertical_hops_follow_the_closed_form_and_settle_on_the_target_apex() {
    let hopper = machine(0.0);
    let h0 = 1.2;
    let x0 = SVector::<f64, 6>::from([0.0, h0, 0.0, 0.0, 0.0, hopper.rest]);
    let solution = hopper.automaton().integrate(&tight(), (0.0, 8.0), FLIGHT, x0, ZeroInput).unwrap();
    let modes = solution.mode_sequence();
    println!("{} jumps; modes {:?}…", solution.jumps.len(), &modes[..7]);
    assert!(modes.iter().enumerate().all(|(i, &m)| m == i % 3), "flight, compression, decompression in turn");
    assert!(solution.jumps.len() >= 3 * 12, "{} jumps", solution.jumps.len());

    // Hop by hop against the closed form: each hop starts at an apex (the first at rest at h0).
    let mut apexes = vec![h0];
    apexes.extend(solution.observations_of(0).map(|o| o.crossing.x[1]));
    let times = solution.jump_times();
    let mut apex_time = 0.0;
    let apex_times: Vec<f64> = solution.observations_of(0).map(|o| o.crossing.t).collect();
    let (mut worst_time, mut worst_apex) = (0.0_f64, 0.0_f64);
    for hop in 0..12 {
        let h = apexes[hop];
        let closed = hopper.vertical_hop(h);
        let (touchdown, bottom, liftoff) = (times[3 * hop], times[3 * hop + 1], times[3 * hop + 2]);
        let thrust = solution.jumps[3 * hop + 1].after[5] - hopper.rest;
        let expected_thrust = (hopper.control.gain * (hopper.control.target - h)).clamp(0.0, hopper.control.max_thrust);
        assert!((thrust - expected_thrust).abs() < 1e-9, "hop {hop}: thrust {thrust} vs {expected_thrust}");
        let (rise, next_apex) = hopper.vertical_rise(closed.bottom, thrust);
        for (got, want) in [
            (touchdown, apex_time + closed.fall),
            (bottom, apex_time + closed.fall + closed.compression),
            (liftoff, apex_time + closed.fall + closed.compression + rise),
        ] {
            worst_time = worst_time.max((got - want).abs());
            assert!((got - want).abs() < 1e-11, "hop {hop}: {got} vs {want}");
        }
        assert!((solution.jumps[3 * hop + 1].before[1] - closed.bottom).abs() < 1e-9);
        // The apex from the closed form, and from the energy balance of the thrust at the bottom.
        let at_bottom = &solution.jumps[3 * hop + 1];
        let (r, l) = (leg_length(&at_bottom.before), hopper.rest);
        let injected = hopper.k / 2.0 * ((r - l - thrust).powi(2) - (r - l).powi(2));
        let balance = h + injected / (hopper.m * hopper.g);
        worst_apex = worst_apex.max((apexes[hop + 1] - next_apex).abs()).max((apexes[hop + 1] - balance).abs());
        assert!((apexes[hop + 1] - next_apex).abs() < 1e-10, "hop {hop}: apex {} vs {next_apex}", apexes[hop + 1]);
        assert!((apexes[hop + 1] - balance).abs() < 1e-10, "hop {hop}: apex {} vs {balance}", apexes[hop + 1]);
        apex_time = apex_times[hop];
    }
    println!("apex heights {:?}", &apexes[..13]);
    println!("largest error of a jump time {worst_time:e} s, of an apex height {worst_apex:e} m");

    // The steady state: the apex settles on the target (no loss, so no thrust is needed there) at the rate of the
    // linearized error map e' = (1 − K k c*/(m g)) e.
    let target = hopper.control.target;
    let errors: Vec<f64> = apexes.iter().map(|h| target - h).collect();
    let last = errors[12];
    assert!(errors.windows(2).all(|w| w[1] < w[0] && w[1] >= 0.0), "monotone approach from below: {errors:?}");
    assert!(last.abs() < 1e-3 * errors[0], "apex {} after 12 hops, target {target}", apexes[12]);
    let compression = hopper.rest - hopper.vertical_hop(target).bottom;
    let ratio = 1.0 - hopper.control.gain * hopper.k * compression / (hopper.m * hopper.g);
    let measured = errors[12] / errors[11];
    println!("error ratio per hop {measured:.6}, linearized closed form {ratio:.6}");
    assert!((measured - ratio).abs() < 1e-4, "{measured} vs {ratio}");
}

#[test]
fn energy_is_conserved_in_flight_and_passive_stance_forward_hopping_too() {
    for (angle, forward) in [(0.0, 0.0), (0.08, 0.5)] {
        let hopper = machine(angle);
        let x0 = SVector::<f64, 6>::from([0.0, 1.2, forward, 0.0, 0.0, hopper.rest]);
        let solution = hopper.automaton().integrate(&tight(), (0.0, 3.0), FLIGHT, x0, ZeroInput).unwrap();
        assert!(solution.jumps.len() >= 9, "{} jumps at leg angle {angle}", solution.jumps.len());
        let mut worst = 0.0_f64;
        for segment in &solution.segments {
            let mode = hopper.mode(segment.mode);
            let e0 = mode.energy(&segment.trajectory.states[0]);
            for s in &segment.trajectory.states {
                worst = worst.max((mode.energy(s) - e0).abs() / e0);
            }
        }
        println!("leg angle {angle}: largest relative energy drift within an arc {worst:e}");
        assert!(worst < 1e-10, "{worst:e}");
        // Touchdown and liftoff change nothing but the mode (the massless leg), the spring's energy is zero there.
        for jump in solution.jumps.iter().filter(|j| j.from != COMPRESSION) {
            let (before, after) =
                (hopper.mode(jump.from).energy(&jump.before), hopper.mode(jump.to).energy(&jump.after));
            assert!((before - after).abs() < 1e-9 * before, "{} → {}: {before} vs {after}", jump.from, jump.to);
        }
        // The foot lands where the controller puts it: L sin(angle) ahead of the body.
        let touchdown = &solution.jumps[0];
        assert!((touchdown.after[4] - touchdown.before[0] - hopper.rest * angle.sin()).abs() < 1e-15);
        assert!((touchdown.before[1] - hopper.rest * angle.cos()).abs() < 1e-9);
    }
}
