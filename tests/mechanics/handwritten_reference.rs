//! The benchmark's hand-written double pendulum (benches/support/handwritten.rs) agrees with the generated one, so
//! the benchmark compares two implementations of the same dynamics.

use crate::common;
#[path = "../../benches/support/handwritten.rs"]
mod handwritten;

use common::systems::DoublePendulum;
use lagrange::nalgebra::Vector2;
use lagrange::prelude::*;

#[test]
fn the_hand_written_reference_matches_the_generated_system() {
    let p = handwritten::Params { m1: 1.3, m2: 0.7, l1: 0.9, l2: 1.2, g: 9.81 };
    let generated = DoublePendulum { m1: p.m1, m2: p.m2, l1: p.l1, l2: p.l2, g: p.g };
    for i in 0..50 {
        let t = f64::from(i);
        let (q, qd, tau) =
            (Vector2::new(0.3 * t, -0.7 * t), Vector2::new(0.1 * t - 2.0, 1.5 - 0.05 * t), Vector2::new(0.2, -0.1 * t));
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()));
        let m = (generated.mass_matrix(&q), handwritten::mass_matrix(&p, &q));
        assert!(m.0.iter().zip(m.1.iter()).all(|(a, b)| close(*a, *b)), "M at {q}");
        let c = (generated.coriolis_matrix(&q, &qd), handwritten::coriolis_matrix(&p, &q, &qd));
        assert!(c.0.iter().zip(c.1.iter()).all(|(a, b)| close(*a, *b)), "C at {q}");
        let g = (generated.gravity(&q), handwritten::gravity(&p, &q));
        assert!(g.0.iter().zip(g.1.iter()).all(|(a, b)| close(*a, *b)), "g at {q}");
        let f = generated.forward_dynamics(&q, &qd, &tau).unwrap();
        for hand in [
            handwritten::forward_dynamics(&p, &q, &qd, &tau),
            handwritten::forward_dynamics_nalgebra(&p, &q, &qd, &tau),
        ] {
            assert!(
                f.iter().zip(hand.iter()).all(|(a, b)| (a - b).abs() <= 1e-10 * (1.0 + a.abs())),
                "q̈ at {q}: {f} vs {hand}"
            );
        }
    }
}
