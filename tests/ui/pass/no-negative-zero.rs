//! A matrix entry that is a negative factor times a zero, C's `-mp l sin(θ) θ̇` of the cart-pole at rest, is +0, so
//! printed matrices show no `-0`.
use lagrange::lagrangian;
use lagrange::nalgebra::Vector2;

lagrangian! {
    /// The cart-pole.
    pub struct CartPole {
        coordinates: [x, theta],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
    }
}

fn main() {
    use lagrange::Lagrangian;
    let system = CartPole::new();
    let (q, qd) = (Vector2::new(0.0, 0.4), Vector2::zeros());
    let c = system.coriolis_matrix(&q, &qd);
    assert!(c.iter().all(|v| *v == 0.0 && v.is_sign_positive()), "{c:?}");
    assert!(!format!("{c}").contains("-0"), "{c}");
    let bias = system.coriolis_vector(&q, &qd);
    assert!(bias.iter().all(|v| v.is_sign_positive()), "{bias:?}");
}
