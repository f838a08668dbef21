//! A plastic impact onto a lasting contact: a point mass dropped onto a frictionless fixed cylinder of radius R
//! (a circle in the vertical plane) lands with restitution 0, slides on it held by the contact as a constraint, and
//! flies off when the contact force would pull. Three modes: free flight, a contact φ = |p| − R ≥ 0 whose impact is
//! derived from the mass matrix; held on the circle, a mode declared with `constraints: [x² + y² − R²]` whose
//! multiplier λ gives the contact force 2λ p (outward for λ > 0); and free again, entered when λ falls through
//! zero. Against closed forms: the impact time and the post-impact velocity (the tangential part of the fall),
//! the normal force N = m g cos θ − m v²/R along the slide, the lift-off angle cos θ* = (2 cos θ₀ + v₀²/(g R))/3 of
//! the textbook, and the lift-off time from the quadrature t = ∫ R dθ / v(θ) of the energy equation.

use lagrange::constrained::Constrained;
use lagrange::controller::ZeroInput;
use lagrange::error::DynamicsError;
use lagrange::hybrid::Identity;
use lagrange::hybrid::{HybridSystem, Impact, Transition};
use lagrange::integrate::Event;
use lagrange::integrate::Tolerances;
use lagrange::nalgebra::{SVector, Vector2, Vector4};
use lagrange::prelude::*;

lagrangian! {
    /// A point mass `m` at (`x`, `y`) under gravity, with the cylinder of radius `r` at the origin as its contact.
    pub struct Free {
        coordinates: [x, y],
        parameters: [m = 1.0, g = 9.81, r = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        contacts: [sqrt(x.powi(2) + y.powi(2)) - r],
    }
}

lagrangian! {
    /// The point mass held on the cylinder: the contact as a holonomic constraint.
    pub struct Held {
        coordinates: [x, y],
        parameters: [m = 1.0, g = 9.81, r = 1.0],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
        constraints: [x.powi(2) + y.powi(2) - r.powi(2)],
    }
}

/// The modes: the same state (x, y, ẋ, ẏ), two flows.
#[derive(Clone, Copy, Debug)]
enum Mode {
    Flying(Free),
    Sliding(Held),
}

impl FirstOrderSystem<4, 2> for Mode {
    type Scalar = f64;
    const STATES: [&'static str; 4] = <Free as FirstOrderSystem<4, 2>>::STATES;
    const INPUTS: [&'static str; 2] = <Free as FirstOrderSystem<4, 2>>::INPUTS;

    fn rhs(&self, t: f64, x: &Vector4<f64>, u: &Vector2<f64>) -> Result<Vector4<f64>, DynamicsError> {
        match self {
            Self::Flying(free) => free.rhs(t, x, u),
            Self::Sliding(held) => held.rhs(t, x, u),
        }
    }
}

const FLYING: usize = 0;
const SLIDING: usize = 1;
const FLOWN_OFF: usize = 2;

/// The contact's multiplier λ on the circle at state `x`; the contact force is 2λ (x, y).
fn multiplier(held: &Held, x: &SVector<f64, 4>) -> f64 {
    let (q, qd) = Held::split_state(x);
    // The solve fails only where the flow's own does (a non-finite state, or J = 0 at the centre), and there the
    // integration stops with that error; the NaN only keeps this guard from counting a crossing meanwhile.
    held.constrained_dynamics(0.0, &q, &qd, &Vector2::zeros()).map_or(f64::NAN, |a| a.lambda[0])
}

/// The angle θ from the top of the circle (clockwise, towards +x) and the speed at state `x`.
fn angle_and_speed(x: &SVector<f64, 4>) -> (f64, f64) {
    (x[0].atan2(x[1]), x[2].hypot(x[3]))
}

/// ∫ f over [a, b] by composite Simpson with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, a: f64, b: f64, n: usize) -> f64 {
    let h = (b - a) / n as f64;
    let inner: f64 = (1..n).map(|i| f(a + i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 }).sum();
    h / 3.0 * (f(a) + f(b) + inner)
}

#[test]
fn a_mass_lands_on_a_cylinder_slides_and_flies_off_at_the_closed_form_angle() {
    let (free, held) = (Free::new(), Held::new());
    let (g, radius, m) = (free.g, free.r, free.m);
    let impact = Impact::new(&free, free, 0.0).unwrap();
    let release = Event::new(|_t, x: &SVector<f64, 4>| multiplier(&held, x)).falling().named("contact force zero");
    let system = HybridSystem::new([Mode::Flying(free), Mode::Sliding(held), Mode::Flying(free)])
        .transition(Transition::new(FLYING, SLIDING, impact.guard(0), &impact))
        .transition(Transition::new(SLIDING, FLOWN_OFF, release, Identity));

    // Dropped from rest above the circle's point at angle θ₀ from the top, a height `drop` above it.
    let (theta0, drop) = (0.3_f64, 0.3);
    let contact_point = radius * Vector2::new(theta0.sin(), theta0.cos());
    let x0 = Vector4::new(contact_point[0], contact_point[1] + drop, 0.0, 0.0);
    // A free fall is a parabola, which the method integrates exactly in one long step; the gap of the circle is
    // not monotone along it (it would fall through and come out below), so the steps are limited to 10 ms to see
    // the sign change of the guard.
    let dp = DormandPrince::from(Tolerances::new(1e-12, 1e-12).with_max_step(0.01));
    let solution = system.integrate(&dp, (0.0, 1.2), FLYING, x0, ZeroInput).unwrap();
    assert_eq!(solution.mode_sequence(), [FLYING, SLIDING, FLOWN_OFF]);

    // The impact: at t = √(2 drop / g), the velocity keeps its tangential part v sin θ₀ along (cos θ₀, −sin θ₀).
    let landing = &solution.jumps[0];
    let (t_impact, v) = ((2.0 * drop / g).sqrt(), (2.0 * g * drop).sqrt());
    assert!((landing.t - t_impact).abs() < 1e-13, "{} vs {t_impact}", landing.t);
    let v0 = v * theta0.sin();
    let after = Vector2::new(landing.after[2], landing.after[3]);
    let exact = v0 * Vector2::new(theta0.cos(), -theta0.sin());
    println!("post-impact velocity {after:?}, closed form {exact:?}");
    assert!((after - exact).norm() < 1e-12, "{after} vs {exact}");
    let lost = 0.5 * m * (v * v - v0 * v0);
    let (q, qd) = Free::split_state(&landing.before);
    let (_, qd_after) = Free::split_state(&landing.after);
    assert!((free.kinetic_energy(&q, &qd) - free.kinetic_energy(&q, &qd_after) - lost).abs() < 1e-12);

    // Sliding: held on the circle, energy kept, the contact force the textbook's N = m g cos θ − m v²/R.
    let slide = &solution.segments[1].trajectory;
    let (mut worst_force, mut worst_drift, mut worst_energy) = (0.0_f64, 0.0_f64, 0.0_f64);
    let e0 = {
        let (q, qd) = Held::split_state(&slide.states[0]);
        Lagrangian::total_energy(&held, &q, &qd)
    };
    for x in &slide.states {
        let (theta, speed) = angle_and_speed(x);
        let normal = m * g * theta.cos() - m * speed * speed / radius;
        worst_force = worst_force.max((2.0 * multiplier(&held, x) * radius - normal).abs());
        worst_drift = worst_drift.max((x[0].hypot(x[1]) - radius).abs());
        let (q, qd) = Held::split_state(x);
        worst_energy = worst_energy.max((Lagrangian::total_energy(&held, &q, &qd) - e0).abs());
    }
    println!(
        "sliding: contact force error {worst_force:e} N, off the circle {worst_drift:e} m, energy {worst_energy:e} J"
    );
    assert!(worst_force < 1e-10 && worst_drift < 1e-11 && worst_energy < 1e-10);

    // Lift-off where N = 0: cos θ* = (2 cos θ₀ + v₀²/(g R))/3, at the time of the energy equation's quadrature.
    let flight = &solution.jumps[1];
    let (theta_off, speed_off) = angle_and_speed(&flight.before);
    let theta_star = ((2.0 * theta0.cos() + v0 * v0 / (g * radius)) / 3.0).acos();
    let speed = |theta: f64| (v0 * v0 + 2.0 * g * radius * (theta0.cos() - theta.cos())).sqrt();
    let t_star = t_impact + simpson(|theta| radius / speed(theta), theta0, theta_star, 4000);
    println!(
        "lift-off at θ = {theta_off:.12} rad (error {:.1e}), t = {:.12} s (error {:.1e} against the quadrature)",
        theta_off - theta_star,
        flight.t,
        flight.t - t_star
    );
    assert!((theta_off - theta_star).abs() < 1e-11, "{theta_off} vs {theta_star}");
    assert!((flight.t - t_star).abs() < 1e-11, "{} vs {t_star}", flight.t);
    assert!((speed_off - speed(theta_star)).abs() < 1e-11);
    assert_eq!(flight.before, flight.after, "releasing the contact changes no state");

    // Then a free parabola that leaves the circle for good: no further impact, the gap growing.
    let end = solution.last().unwrap().2;
    assert_eq!(solution.jumps.len(), 2);
    assert!(end[0].hypot(end[1]) > radius + 0.1, "{end}");
}
