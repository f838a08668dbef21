use lagrange::prelude::*;

lagrangian! {
    /// Every non-smooth function where it is allowed: Coulomb friction on a belt in the dissipation, a joint limit,
    /// a saturated spring and a piecewise stiffness in the forces; atan2, asin and acos even in the potential.
    pub struct Everything {
        coordinates: [x, theta],
        inputs: [u],
        parameters: [m = 1.0, k = 4.0, mu = 0.3, g = 9.81, v_belt = 0.5, limit = 1.0, f_max = 2.0],
        let slip = dot(x) - v_belt;
        kinetic: m / 2.0 * (dot(x).powi(2) + dot(theta).powi(2)),
        potential: k / 2.0 * x.powi(2) - m * g * cos(atan2(sin(theta), cos(theta))) + asin(x / 10.0) + acos(x / 10.0),
        dissipation: mu * m * g * abs(slip),
        forces: [
            -mu * m * g * signum(dot(x) - v_belt) + clamp(-k * x, -f_max, f_max) + u,
            -k * 10.0 * max(theta - limit, 0.0) - k * 10.0 * min(theta + limit, 0.0)
                + if theta > limit { -dot(theta) } else if theta < -limit { -dot(theta) } else { 0.0 }
                + theta.min(x).max(-1.0) + x.abs() + theta.atan2(1.0) + x.clamp(-limit, limit).signum(),
        ],
    }
}

fn main() {
    let s = Everything::new();
    let q = nalgebra::Vector2::new(0.2, 1.5);
    let qd = nalgebra::Vector2::new(0.1, 0.0);
    let qdd = s.forward_dynamics(&q, &qd, &nalgebra::Vector2::zeros()).unwrap();
    assert!(qdd.iter().all(|a| a.is_finite()));
}
