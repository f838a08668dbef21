//! The hyperbolic functions of the expression language, derived through the exponential, against `f64`'s own
//! `sinh`, `cosh` and `tanh` and their closed-form derivatives.

use lagrange::nalgebra::Vector2;
use lagrange::prelude::*;

lagrangian! {
    /// A particle in the potential a cosh x + b tanh y + c sinh(x y).
    pub struct Hyperbolic {
        coordinates: [x, y],
        parameters: [a = 1.5, b = -0.7, c = 0.3],
        kinetic: 0.5 * (dot(x).powi(2) + dot(y).powi(2)),
        potential: a * cosh(x) + b * y.tanh() + c * sinh(x * y),
    }
}

#[test]
fn hyperbolic_potential_and_force_match_the_closed_forms() {
    let s = Hyperbolic::new();
    for (x, y) in [(0.3_f64, -1.2_f64), (1.7, 0.4), (-2.5, 2.0)] {
        let q = Vector2::new(x, y);
        let v = s.a * x.cosh() + s.b * y.tanh() + s.c * (x * y).sinh();
        assert!((s.potential_energy(&q) - v).abs() < 1e-13 * v.abs().max(1.0));
        // g = ∂V/∂q: a sinh x + c y cosh(x y), b (1 − tanh² y) + c x cosh(x y).
        let g = Vector2::new(
            s.a * x.sinh() + s.c * y * (x * y).cosh(),
            s.b * (1.0 - y.tanh().powi(2)) + s.c * x * (x * y).cosh(),
        );
        assert!((s.gravity(&q) - g).norm() < 1e-12 * g.norm().max(1.0), "{} vs {g}", s.gravity(&q));
    }
}
