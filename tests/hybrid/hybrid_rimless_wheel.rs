//! The rimless wheel rolling down a slope (McGeer 1990; Coleman, Chatterjee and Ruina 1997): a point mass hub on
//! massless spokes of length l, 2α apart, on a slope of angle γ. Its stance phase is an inverted pendulum in the
//! angle θ of the stance spoke from the vertical; when the next spoke strikes the slope, at θ = γ + α, a plastic
//! impact pivots the wheel onto it, θ⁺ = θ⁻ − 2α. The impact is derived, not written: the hub is a free point mass,
//! the new spoke a contact along its direction, and [`impact_velocity`] on the generated mass matrix removes the
//! hub's velocity along it, which leaves θ̇⁺ = cos(2α) θ̇⁻. The steady rolling speed just before each impact is the
//! closed form θ̇* = √(4 (g/l) sin γ sin α) / sin 2α, and the gait converges to it without a false Zeno error.

use std::f64::consts::FRAC_PI_8;

use lagrange::controller::ZeroInput;
use lagrange::error::DynamicsError;
use lagrange::hybrid::impact_velocity;
use lagrange::hybrid::{HybridSystem, ResetMap, Transition, contact};
use lagrange::integrate::Event;
use lagrange::nalgebra::{Matrix1x2, SVector, Vector1, Vector2};
use lagrange::prelude::*;

lagrangian! {
    /// The stance phase: the hub, a point mass `m`, on a spoke of length `l` at angle `theta` from the vertical.
    pub struct Stance {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        kinetic: m / 2.0 * (l * dot(theta)).powi(2),
        potential: m * g * l * cos(theta),
    }
}

lagrangian! {
    /// The hub as a free point mass in the plane, for the impact.
    pub struct Hub {
        coordinates: [x, y],
        parameters: [m = 1.0, g = 9.81],
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: m * g * y,
    }
}

const ALPHA: f64 = FRAC_PI_8;
const GAMMA: f64 = 0.08;

/// Heel strike: the hub's velocity loses its component along the new stance spoke in a plastic impact.
struct HeelStrike {
    hub: Hub,
    l: f64,
}

impl ResetMap<f64, 2> for HeelStrike {
    fn reset(&self, _t: f64, x: &Vector2<f64>) -> Result<Vector2<f64>, DynamicsError> {
        let (theta, omega) = (x[0], x[1]);
        let after = theta - 2.0 * ALPHA;
        // The hub relative to the new foot is l (sin θ⁺, cos θ⁺): the spoke's length is the contact.
        let foot = -self.l * Vector2::new(after.sin(), after.cos());
        let spoke = contact(
            move |q: &Vector2<f64>| Vector1::new((q - foot).norm() - self.l),
            move |q: &Vector2<f64>| {
                let u = (q - foot).normalize();
                Matrix1x2::new(u[0], u[1])
            },
        );
        let velocity = self.l * omega * Vector2::new(theta.cos(), -theta.sin());
        let qd = impact_velocity(&self.hub, &spoke, 0.0, &Vector2::zeros(), &velocity)?.qd;
        Ok(Vector2::new(after, qd.dot(&Vector2::new(after.cos(), -after.sin())) / self.l))
    }
}

#[test]
fn the_rimless_wheel_rolls_at_the_closed_form_speed() {
    let stance = Stance::new();
    let strike = HeelStrike { hub: Hub::new(), l: stance.l };
    let guard = Event::new(|_t, x: &SVector<f64, 2>| x[0] - (GAMMA + ALPHA)).rising().named("heel strike");
    let wheel = HybridSystem::new([stance]).transition(Transition::new(0, 0, guard, strike));
    let x0 = Vector2::new(GAMMA - ALPHA, 1.3);
    let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
    let solution = wheel.integrate(&dp, (0.0, 50.0), 0, x0, ZeroInput).unwrap();
    let exact = (4.0 * stance.g / stance.l * GAMMA.sin() * ALPHA.sin()).sqrt() / (2.0 * ALPHA).sin();
    let jumps = &solution.jumps;
    assert!(jumps.len() > 40, "{} steps", jumps.len());
    for jump in jumps {
        // The derived impact is the textbook one: θ̇⁺ = cos(2α) θ̇⁻.
        assert!((jump.after[1] - (2.0 * ALPHA).cos() * jump.before[1]).abs() < 1e-13);
        assert!((jump.after[0] - (jump.before[0] - 2.0 * ALPHA)).abs() < 1e-15);
    }
    let last = jumps.last().unwrap().before[1];
    println!("{} steps; speed before the last impact {last}, closed form {exact}", jumps.len());
    assert!((last - exact).abs() < 1e-10 * exact, "{last} vs {exact}");
    // The steps settle to a constant duration.
    let times = solution.jump_times();
    let (a, b) = (times[times.len() - 1] - times[times.len() - 2], times[times.len() - 2] - times[times.len() - 3]);
    assert!((a - b).abs() < 1e-10, "{a} vs {b}");
}
