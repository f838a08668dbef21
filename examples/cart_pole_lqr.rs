//! Balancing the cart-pole with LQR: the upright equilibrium linearised from the symbolic Jacobians, its
//! eigenvalues, a discrete Riccati iteration for the gain, and the nonlinear cart-pole brought back upright from a
//! 0.3 rad offset by the sampled feedback u = −K x.

use lagrange::controller::ConstantInput;
use lagrange::linearize::Linearize;
use lagrange::linearize::{discrete_lqr, discretize, eigenvalues};
use lagrange::prelude::*;
use nalgebra::{Matrix1, SMatrix, Vector1, Vector2, Vector4};

lagrangian! {
    /// A cart of mass `mc` on a rail, pushed by the force `f`, with a point mass `mp` on a rod of length `l`;
    /// `theta` is measured from upright.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f],
        parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
        let px = x + l * sin(theta);
        let py = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
        potential: mp * g * py,
        forces: [f, 0.0],
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let p = CartPole::new();

    // The upright rest point, found by Newton's method from a guess, linearised and classified.
    let upright = p.find_equilibrium(0.0, &Vector2::new(0.0, 0.1), &Vector1::zeros())?;
    let lin = upright.linearization;
    println!(
        "upright equilibrium q = {:?} ({:?}, {} Newton steps)",
        upright.q.as_slice(),
        upright.stability,
        upright.iterations
    );
    println!("A = ∂f/∂x:{}", lin.a);
    println!("B = ∂f/∂u:{}", lin.b);
    println!(
        "  closed form: A[2][1] = -mp g / mc = {:.6}, A[3][1] = (mc + mp) g / (mc l) = {:.6}",
        -p.mp * p.g / p.mc,
        (p.mc + p.mp) * p.g / (p.mc * p.l)
    );
    println!("               B = (0, 0, 1/mc, -1/(mc l)) = (0, 0, {:.6}, {:.6})", 1.0 / p.mc, -1.0 / (p.mc * p.l));
    let open_loop = upright.eigenvalues;
    println!("open-loop eigenvalues: {}", format_complex(open_loop.as_slice()));

    // LQR on the zero-order-hold model sampled every 10 ms.
    let dt = 0.01;
    let (ad, bd) = discretize(&lin, dt);
    let q = SMatrix::<f64, 4, 4>::from_diagonal(&Vector4::new(1.0, 10.0, 1.0, 1.0));
    let r = Matrix1::new(0.1);
    let lqr = discrete_lqr(&ad, &bd, &q, &r, 1_000_000)?;
    println!("\nLQR gain K = {:?} ({} Riccati iterations)", lqr.gain.as_slice(), lqr.iterations);
    let closed = eigenvalues(&(ad - bd * lqr.gain));
    let radius = closed.iter().map(|z| z.norm()).fold(0.0, f64::max);
    println!(
        "closed-loop eigenvalues of A_d − B_d K: {} (spectral radius {radius:.4})",
        format_complex(closed.as_slice())
    );

    // The nonlinear cart-pole under the sampled feedback, from 0.3 rad at rest.
    let mut x = CartPole::state(Vector2::new(0.0, 0.3), Vector2::zeros());
    let rk4 = Rk4::new(dt / 10.0);
    let (mut largest_force, mut settled) = (0.0_f64, None);
    println!("\n    t [s]    x [m]   theta [rad]   f [N]");
    for step in 0..=600 {
        let t = f64::from(step) * dt;
        let u = -lqr.gain * x;
        largest_force = largest_force.max(u[0].abs());
        if step % 50 == 0 {
            println!("  {t:6.2}  {:8.4}  {:10.5}  {:8.3}", x[0], x[1], u[0]);
        }
        if settled.is_none() && x.norm() < 1e-2 {
            settled = Some(t);
        }
        x = *rk4.integrate(&p, (t, t + dt), x, ConstantInput(u))?.final_state().expect("a step was taken");
    }
    match settled {
        Some(t) => {
            println!("\n|x| < 0.01 after {t:.2} s; largest force {largest_force:.2} N; final |x| = {:.2e}", x.norm())
        }
        None => println!("\nnot settled within 6 s; final |x| = {:.2e}", x.norm()),
    }
    Ok(())
}

fn format_complex(values: &[nalgebra::Complex<f64>]) -> String {
    let parts: Vec<String> = values
        .iter()
        .map(|z| if z.im.abs() < 1e-12 { format!("{:.4}", z.re) } else { format!("{:.4}{:+.4}i", z.re, z.im) })
        .collect();
    parts.join(", ")
}
