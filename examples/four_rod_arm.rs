//! A planar arm of four uniform rods with relative joint angles: the rods' centres in `let`s, their rotational
//! energy m l²/24 (ω₁² + … + ω₄²) beside the translational, and five seconds of the free fall from horizontal.
//!
//! Its derived equations are long enough to exercise the documentation's LaTeX (see `scripts/check-katex.sh`).

use lagrange::nalgebra::Vector4;
use lagrange::prelude::*;

lagrangian! {
    /// Four uniform rods of mass `m` and length `l` in a vertical plane; `q2`, `q3` and `q4` are relative angles.
    pub struct FourRodArm {
        coordinates: [q1, q2, q3, q4],
        parameters: [m = 1.0, l = 1.0, g = 9.81],
        let x1 = l / 2.0 * sin(q1);
        let y1 = -l / 2.0 * cos(q1);
        let x2 = l * sin(q1) + l / 2.0 * sin(q1 + q2);
        let y2 = -l * cos(q1) - l / 2.0 * cos(q1 + q2);
        let x3 = l * sin(q1) + l * sin(q1 + q2) + l / 2.0 * sin(q1 + q2 + q3);
        let y3 = -l * cos(q1) - l * cos(q1 + q2) - l / 2.0 * cos(q1 + q2 + q3);
        let x4 = l * sin(q1) + l * sin(q1 + q2) + l * sin(q1 + q2 + q3) + l / 2.0 * sin(q1 + q2 + q3 + q4);
        let y4 = -l * cos(q1) - l * cos(q1 + q2) - l * cos(q1 + q2 + q3) - l / 2.0 * cos(q1 + q2 + q3 + q4);
        kinetic: m / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2) + dot(x2).powi(2) + dot(y2).powi(2)
            + dot(x3).powi(2) + dot(y3).powi(2) + dot(x4).powi(2) + dot(y4).powi(2))
            + m * l.powi(2) / 24.0 * (dot(q1).powi(2) + (dot(q1) + dot(q2)).powi(2) + (dot(q1) + dot(q2) + dot(q3)).powi(2)
                + (dot(q1) + dot(q2) + dot(q3) + dot(q4)).powi(2)),
        potential: m * g * (y1 + y2 + y3 + y4),
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arm = FourRodArm::new();
    let (q, qd) = (Vector4::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0), Vector4::zeros());
    // Straight, the arm about the shoulder is one rod of mass 4m and length 4l about its end, 4m(4l)²/3 = 64/3 m l²;
    // the last rod alone about its joint is m l²/3.
    let m = arm.mass_matrix(&q);
    println!("M at the horizontal pose:\n{m}");
    let ml2 = arm.m * arm.l * arm.l;
    assert!((m[(0, 0)] - 64.0 / 3.0 * ml2).abs() < 1e-12 && (m[(3, 3)] - ml2 / 3.0).abs() < 1e-12);
    let x0 = FourRodArm::state(q, qd);
    let trajectory = DormandPrince::with_tolerances(1e-10, 1e-10).integrate_free(&arm, (0.0, 5.0), x0)?;
    let (q1, qd1) = FourRodArm::split_state(trajectory.final_state().ok_or("an empty trajectory")?);
    let drift = (arm.total_energy(&q1, &qd1) - arm.total_energy(&q, &qd)).abs();
    println!("{} steps; energy drift over 5 s: {drift:.2e} J", trajectory.stats.accepted_steps);
    assert!(drift < 1e-7, "energy drifted by {drift}");
    Ok(())
}
