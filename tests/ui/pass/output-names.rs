//! Outputs named like a `let` they output, or like a method of no implemented trait, compile.
use lagrange::lagrangian;
use lagrange::nalgebra::Vector1;

lagrangian! {
    /// A pendulum.
    pub struct Pendulum {
        coordinates: [theta],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let tip = [l * sin(theta), -l * cos(theta), 0.0];
        kinetic: m / 2.0 * dot(tip).norm_squared(),
        potential: m * g * tip.y,
        outputs: [tip = tip, mass = m * tip.x],
    }
}

fn main() {
    use lagrange::Lagrangian;
    let p = Pendulum::new();
    let q = Vector1::new(0.5);
    assert!((p.tip(&q).x - 0.5_f64.sin()).abs() < 1e-15);
    assert!((p.mass_matrix(&q)[(0, 0)] - 1.0).abs() < 1e-15);
    let _ = p.mass(&q);
}
