//! The systems that many tests and benchmarks need, declared once: the double pendulum in absolute and in relative
//! angles, the cart-pole, and the stiff elastic pendulum.
//!
//! Parameters default to unit masses and lengths (the cart-pole's are those of the classic benchmark, the elastic
//! pendulum's spring is 10⁶ times stiffer than gravity); a test that needs others sets the fields,
//! `DoublePendulum { m2: 1.5, ..DoublePendulum::new() }`. A test that checks a declaration form on purpose declares
//! its own: `closed_forms.rs` (both angle conventions and the cart-pole next to their closed forms),
//! `seed_double_pendulum.rs` (the seed's form), `linearization.rs` (a cart-pole driven by a force on the cart only,
//! whose input matrix it checks). `benches/double_pendulum.rs` and `benches/integrators.rs` include this file by
//! path.

// Every test uses only some of the systems.
#![allow(dead_code, unreachable_pub)]

use lagrange::lagrangian;

lagrangian! {
    /// The double pendulum with absolute angles: both measured from the downward vertical.
    pub struct DoublePendulum {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
        let x1 = l1 * sin(th1);
        let y1 = -l1 * cos(th1);
        let x2 = x1 + l2 * sin(th2);
        let y2 = y1 - l2 * cos(th2);
        kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: g * (m1 * y1 + m2 * y2),
    }
}

lagrangian! {
    /// The double pendulum with `th2` relative to link 1, and viscous damping `b` at both joints (none by default).
    pub struct DoublePendulumRelative {
        coordinates: [th1, th2],
        parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81, b = 0.0],
        let x2 = l1 * sin(th1) + l2 * sin(th1 + th2);
        let y2 = -l1 * cos(th1) - l2 * cos(th1 + th2);
        kinetic: m1 / 2.0 * (l1 * dot(th1)).powi(2) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
        potential: -m1 * g * l1 * cos(th1) + m2 * g * y2,
        dissipation: b / 2.0 * (dot(th1).powi(2) + dot(th2).powi(2)),
    }
}

lagrangian! {
    /// A cart with a pendulum measured from upright, a generalized force on each coordinate, and friction `b` on the
    /// cart (none by default).
    pub struct CartPole {
        coordinates: [x, theta],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81, b = 0.0],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
        dissipation: b / 2.0 * dot(x).powi(2),
    }
}

lagrangian! {
    /// A pendulum on a damped spring: k·l0/(m·g) = 10⁶, damping ratio 0.1 on the spring.
    pub struct ElasticPendulum {
        coordinates: [r, theta],
        parameters: [m = 1.0, l0 = 1.0, g = 9.81, k = 9.81e6, c = 626.4],
        kinetic: m / 2.0 * (dot(r).powi(2) + r.powi(2) * dot(theta).powi(2)),
        potential: -m * g * r * cos(theta) + k / 2.0 * (r - l0).powi(2),
        dissipation: c / 2.0 * dot(r).powi(2),
    }
}
