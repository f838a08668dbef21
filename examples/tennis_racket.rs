//! The tennis-racket theorem: a free rigid body spun about its intermediate axis flips over and over, while its
//! energy and its angular momentum in space stay fixed. The flip time is checked against the closed form 2K(k)/λ of
//! the Jacobi elliptic solution of Euler's equations (Landau and Lifshitz, Mechanics §37).
//!
//! Run with `cargo run --release --features plot --example tennis_racket` for the picture of ω(t) (written to
//! `target/pictures/tennis_racket.png`); without the feature it prints the numbers only.

#[cfg(feature = "plot")]
use lagrange::integrate::Trajectory;
use lagrange::prelude::*;
use nalgebra::{Matrix3, SVector, Vector3};

lagrangian! {
    /// A free rigid body in z-y-x (yaw, pitch, roll) angles with principal moments `ixx` < `izz` < `iyy`: z is the
    /// intermediate axis, and a spin about it along the space z axis keeps the pitch far from gimbal lock.
    pub struct Racket {
        coordinates: [yaw, pitch, roll],
        parameters: [ixx = 1.0, iyy = 3.0, izz = 2.0],
        let r = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        bodies: [Body { mass: 1.0, position: [0.0, 0.0, 0.0], rotation: r, inertia: diag(ixx, iyy, izz) }],
        outputs: [omega = body_angular_velocity(r), attitude = r],
    }
}

/// K(k) = π / (2 AGM(1, √(1 − k²))).
fn elliptic_k(k2: f64) -> f64 {
    let (mut a, mut b) = (1.0_f64, (1.0 - k2).sqrt());
    for _ in 0..60 {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let body = Racket::new();
    let moments = Vector3::new(body.ixx, body.iyy, body.izz);
    let inertia = Matrix3::from_diagonal(&moments);
    // 5 rad/s about the intermediate axis z, perturbed by 0.01 rad/s about y; at η = 0, (ψ̇, θ̇, φ̇) = (ω_z, ω_y, ω_x).
    let w0 = Vector3::new(0.0, 0.01, 5.0);
    let x0 = Racket::state(Vector3::zeros(), Vector3::new(w0[2], w0[1], w0[0]));

    // The closed form, with I₁ = ixx < I₂ = izz < I₃ = iyy and the branch L² > 2E I₂.
    let (i1, i2, i3) = (body.ixx, body.izz, body.iyy);
    let (e2, l2) = (w0.dot(&moments.component_mul(&w0)), moments.component_mul(&w0).norm_squared());
    let lambda = ((i3 - i2) * (l2 - e2 * i1) / (i1 * i2 * i3)).sqrt();
    let k2 = (i2 - i1) * (e2 * i3 - l2) / ((i3 - i2) * (l2 - e2 * i1));
    let flip = 2.0 * elliptic_k(k2) / lambda;
    println!("spin ω₀ = {w0:?} rad/s about the intermediate axis; k² = {k2:.12}");
    println!("closed-form flip time 2K(k)/λ = {flip:.10} s");

    let duration = 30.0;
    let trajectory = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&body, (0.0, duration), x0)?;
    let split = |x: &SVector<f64, 6>| Racket::split_state(x);
    let (q0, qd0) = split(&x0);
    let (l0, e0) = (body.attitude(&q0) * inertia * body.omega(&q0, &qd0), body.total_energy(&q0, &qd0));
    let (mut dl, mut de, mut pitch) = (0.0_f64, 0.0_f64, 0.0_f64);
    let mut crossings = Vec::new();
    let mut previous: Option<(f64, f64)> = None;
    for (t, x) in trajectory.iter() {
        let (q, qd) = split(x);
        let w = body.omega(&q, &qd);
        dl = dl.max((body.attitude(&q) * inertia * w - l0).norm() / l0.norm());
        de = de.max((body.total_energy(&q, &qd) - e0).abs() / e0);
        pitch = pitch.max(q[1].abs());
        // Sign changes of ω_z, located by linear interpolation between the adaptive steps.
        if let Some((tp, wp)) = previous
            && wp * w[2] < 0.0
        {
            crossings.push(tp + (t - tp) * wp / (wp - w[2]));
        }
        previous = Some((t, w[2]));
    }
    println!(
        "{} accepted steps over {duration} s; largest drifts |ΔL|/|L| = {dl:.2e}, |ΔE|/E = {de:.2e}; |pitch| ≤ {pitch:.3} rad",
        trajectory.stats.accepted_steps
    );
    println!("\n  flip  t [s]        interval [s]   against 2K/λ");
    for (n, pair) in crossings.windows(2).enumerate() {
        let interval = pair[1] - pair[0];
        println!("  {:>4}  {:>10.5}  {interval:>12.7}   {:+.2e}", n + 1, pair[1], (interval - flip) / flip);
    }
    println!("  (interpolated between adaptive steps; tests/bodies/tennis_racket.rs refines the crossings to 1e-9)");

    #[cfg(feature = "plot")]
    picture(&body, &trajectory)?;
    #[cfg(not(feature = "plot"))]
    println!("\nno picture: run with `--features plot` to draw ω(t)");
    Ok(())
}

/// ω(t) in body axes: ω_z swings between ±5 rad/s at every flip while ω_x and ω_y pulse.
#[cfg(feature = "plot")]
fn picture(body: &Racket, trajectory: &Trajectory<f64, 6>) -> Result<(), Box<dyn std::error::Error>> {
    use lagrange::phase::TimeSeries;
    use lagrange::plot::Chart;
    let labels = ["ω_x (smallest axis)", "ω_y (largest axis)", "ω_z (intermediate axis)"];
    let series: Vec<TimeSeries> = (0..3)
        .map(|k| {
            TimeSeries::from_fn(trajectory, labels[k], |_, x| {
                let (q, qd) = Racket::split_state(x);
                body.omega(&q, &qd)[k]
            })
        })
        .collect();
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("target").join("pictures");
    std::fs::create_dir_all(&dir)?;
    let path = dir.join("tennis_racket.png");
    Chart::time_series("Tennis-racket flips: body angular velocity", "t (s)", "ω (rad/s)", &series)
        .save(&path, (1200, 700))?;
    println!("\npicture: {}", path.display());
    Ok(())
}
