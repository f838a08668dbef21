//! Lie brackets and the rank test for the systems of the chapter: the free particle, the kinematic car, the
//! differential drive, the unicycle with a trailer, holonomic systems and a system with drift.
//!
//! Oracles: brackets in closed form by hand, and every generated bracket recomputed by name from the generated
//! input fields with directional finite differences, [X, Y](x) ≈ (Y(x + hX) − Y(x − hX))/2h − (X(x + hY) −
//! X(x − hY))/2h, nested for iterated brackets; Jacobians by central differences of f.

use crate::common;

use common::Rng;
use lagrange::kinematic::Controllability;
use lagrange::kinematic::{ControlAffine, ControlSystem, LieBrackets};
use lagrange::nalgebra::{SMatrix, SVector, Vector2, Vector3, Vector4};
use lagrange::prelude::*;

control_system! {
    /// A free particle in the plane driven by its velocity.
    pub struct Particle {
        states: [x, y],
        inputs: [u1, u2],
        dynamics: [u1, u2],
        brackets: 2,
    }
}

control_system! {
    /// The kinematic car, rear axle reference, wheelbase `l`, with the steering angle `phi` as a state driven by
    /// its rate `omega`: so the model is control-affine and the steering cannot jump.
    pub struct Car {
        states: [x, y, theta, phi],
        inputs: [v, omega],
        parameters: [l = 2.5],
        dynamics: [v * cos(theta), v * sin(theta), v / l * tan(phi), omega],
        brackets: 3,
    }
}

control_system! {
    /// The same car with brackets up to length 2 only.
    pub struct ShortCar {
        states: [x, y, theta, phi],
        inputs: [v, omega],
        parameters: [l = 2.5],
        dynamics: [v * cos(theta), v * sin(theta), v / l * tan(phi), omega],
        brackets: 2,
    }
}

control_system! {
    /// The car with the steering angle as an input: not control-affine, so it declares no brackets.
    pub struct SteeredCar {
        states: [x, y, theta],
        inputs: [v, phi],
        parameters: [l = 2.5],
        dynamics: [v * cos(theta), v * sin(theta), v / l * tan(phi)],
    }
}

control_system! {
    /// A differential-drive robot: wheel speeds as inputs, wheel radius `r`, track width `b`.
    pub struct DiffDrive {
        states: [x, y, theta],
        inputs: [wl, wr],
        parameters: [r = 0.1, b = 0.5],
        let v = r * (wl + wr) / 2.0;
        let w = r * (wr - wl) / b;
        dynamics: [v * cos(theta), v * sin(theta), w],
        brackets: 2,
    }
}

control_system! {
    /// A unicycle pulling one trailer hitched at its axle, `psi` the trailer's heading, `d` the hitch length.
    pub struct Trailer {
        states: [x, y, theta, psi],
        inputs: [v, omega],
        parameters: [d = 1.5],
        dynamics: [v * cos(theta), v * sin(theta), omega, v / d * sin(theta - psi)],
        brackets: 3,
    }
}

control_system! {
    /// The trailer with brackets up to length 2 only.
    pub struct ShortTrailer {
        states: [x, y, theta, psi],
        inputs: [v, omega],
        parameters: [d = 1.5],
        dynamics: [v * cos(theta), v * sin(theta), omega, v / d * sin(theta - psi)],
        brackets: 2,
    }
}

control_system! {
    /// Holonomic: two commuting fields spanning a plane of R³.
    pub struct Planar {
        states: [x, y, z],
        inputs: [u1, u2],
        dynamics: [u1, u2, 0.0],
        brackets: 3,
    }
}

control_system! {
    /// Holonomic in disguise: two rotations of R³, whose brackets are rotations again; the orbits are spheres.
    pub struct Rotations {
        states: [x, y, z],
        inputs: [a, b],
        dynamics: [-y * a, x * a - z * b, y * b],
        brackets: 3,
    }
}

control_system! {
    /// A damped double integrator: drift, one input, friction `c` without a default.
    pub struct DoubleIntegrator {
        states: [p, q],
        inputs: [u],
        parameters: [c],
        dynamics: [q, -c * q + u],
        brackets: 2,
    }
}

/// Splits `[A, B]` at its top-level comma.
fn split(name: &str) -> (&str, &str) {
    let inner = &name[1..name.len() - 1];
    let mut depth = 0;
    for (i, ch) in inner.char_indices() {
        match ch {
            '[' => depth += 1,
            ']' => depth -= 1,
            ',' if depth == 0 => return (&inner[..i], inner[i + 1..].trim_start()),
            _ => {}
        }
    }
    panic!("not a bracket: {name}")
}

/// The vector field of a bracket by its name, from the generated drift and input fields alone.
fn oracle<S, const N: usize, const M: usize>(system: &S, name: &str, x: &SVector<f64, N>, h: f64) -> SVector<f64, N>
where
    S: ControlAffine<N, M, Scalar = f64>,
{
    match name {
        "f" => system.drift(x),
        g if !g.starts_with('[') => system.input_field(g[1..].parse::<usize>().unwrap() - 1, x),
        _ => {
            let (a, b) = split(name);
            // Inner brackets are differentiated with a smaller step than the outer ones.
            let inner = h / 10.0;
            let (xa, xb) = (oracle::<S, N, M>(system, a, x, inner), oracle::<S, N, M>(system, b, x, inner));
            let db_xa = (oracle::<S, N, M>(system, b, &(x + xa * h), inner)
                - oracle::<S, N, M>(system, b, &(x - xa * h), inner))
                / (2.0 * h);
            let da_xb = (oracle::<S, N, M>(system, a, &(x + xb * h), inner)
                - oracle::<S, N, M>(system, a, &(x - xb * h), inner))
                / (2.0 * h);
            db_xa - da_xb
        }
    }
}

/// Every generated bracket agrees with the finite-difference oracle at `x`.
#[track_caller]
fn check_brackets<S, const N: usize, const M: usize, const B: usize>(system: &S, x: &SVector<f64, N>)
where
    S: LieBrackets<N, M, B, Scalar = f64>,
{
    let generated = system.brackets(x);
    for (j, name) in S::BRACKETS.iter().enumerate() {
        let h = if S::LENGTHS[j] > 2 { 1e-4 } else { 1e-5 };
        let want = oracle::<S, N, M>(system, name, x, h);
        let got = generated.column(j).into_owned();
        let tol = if S::LENGTHS[j] > 2 { 1e-6 } else { 1e-8 };
        assert!((got - want).amax() <= tol * want.amax().max(1.0), "{name} at {x}: {got} vs {want}");
    }
}

/// ∂f/∂x and ∂f/∂u agree with central differences of f at (x, u).
#[track_caller]
fn check_jacobians<S, const N: usize, const M: usize>(system: &S, x: &SVector<f64, N>, u: &SVector<f64, M>)
where
    S: ControlSystem<N, M, Scalar = f64>,
{
    let h = 1e-6;
    let a: SMatrix<f64, N, N> = system.state_jacobian(x, u);
    let b: SMatrix<f64, N, M> = system.input_jacobian(x, u);
    for j in 0..N {
        let mut e = SVector::<f64, N>::zeros();
        e[j] = h;
        let d = (system.dynamics(&(x + e), u) - system.dynamics(&(x - e), u)) / (2.0 * h);
        assert!((a.column(j) - d).amax() < 1e-7 * d.amax().max(1.0), "∂f/∂x{j}: {a} vs {d}");
    }
    for k in 0..M {
        let mut e = SVector::<f64, M>::zeros();
        e[k] = h;
        let d = (system.dynamics(x, &(u + e)) - system.dynamics(x, &(u - e))) / (2.0 * h);
        assert!((b.column(k) - d).amax() < 1e-7 * d.amax().max(1.0), "∂f/∂u{k}: {b} vs {d}");
    }
}

/// For a control-affine system: f = f₀ + G u, and G = ∂f/∂u.
#[track_caller]
fn check_affine<S, const N: usize, const M: usize>(system: &S, x: &SVector<f64, N>, u: &SVector<f64, M>)
where
    S: ControlAffine<N, M, Scalar = f64>,
{
    let g = system.input_fields(x);
    assert_eq!(g, system.input_jacobian(x, u));
    let f = system.dynamics(x, u);
    assert!((system.drift(x) + g * u - f).amax() <= 1e-14 * f.amax().max(1.0));
}

fn car_state(rng: &mut Rng) -> Vector4<f64> {
    Vector4::new(rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), rng.uniform(-3.1, 3.1), rng.uniform(-1.0, 1.0))
}

#[test]
fn the_free_particle_is_controllable_with_its_fields_alone() {
    let system = Particle::new();
    let mut rng = Rng::new(1);
    let x: Vector2<f64> = rng.vector(-1.0, 1.0);
    assert_eq!(system.brackets(&x), SMatrix::<f64, 2, 3>::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0));
    let report = system.lie_algebra_rank(&x);
    assert_eq!((report.rank, report.rank_by_length.clone()), (2, vec![2, 2]));
    assert_eq!(report.spanning_names, ["g1", "g2"]);
    assert!(report.is_stlc());
    check_jacobians(&system, &x, &rng.vector(-1.0, 1.0));
}

#[test]
fn the_kinematic_car_needs_brackets_of_length_three() {
    let (car, short) = (Car::new(), ShortCar::new());
    assert_eq!(Car::BRACKETS, ["g1", "g2", "[g1, g2]", "[g1, [g1, g2]]", "[g2, [g1, g2]]"]);
    let mut rng = Rng::new(2);
    for _ in 0..50 {
        let x = car_state(&mut rng);
        let (s, c) = x[2].sin_cos();
        let (t, l) = (x[3].tan(), car.l);
        let sec2 = 1.0 + t * t;
        let b = car.brackets(&x);
        // [g1, g2] = −∂g1/∂φ: the heading turns; [g1, [g1, g2]] slides sideways; [g2, [g1, g2]] = ∂[g1, g2]/∂φ.
        let closed = [
            Vector4::new(0.0, 0.0, -sec2 / l, 0.0),
            Vector4::new(-sec2 * s / l, sec2 * c / l, 0.0, 0.0),
            Vector4::new(0.0, 0.0, -2.0 * t * sec2 / l, 0.0),
        ];
        for (j, want) in closed.iter().enumerate() {
            assert!((b.column(2 + j) - want).amax() < 1e-13 * want.amax().max(1.0), "{}: {b}", Car::BRACKETS[2 + j]);
        }
        check_brackets(&car, &x);
        check_jacobians(&car, &x, &rng.vector(-2.0, 2.0));
        check_affine(&car, &x, &rng.vector(-2.0, 2.0));
        let report = car.lie_algebra_rank(&x);
        assert_eq!(report.rank_by_length, [2, 3, 4]);
        assert_eq!(report.spanning_names, ["g1", "g2", "[g1, g2]", "[g1, [g1, g2]]"]);
        assert!(report.is_stlc(), "{report}");
        // With brackets of length 2 the rank is 3, and the test cannot decide: longer brackets add directions.
        let report = short.lie_algebra_rank(&x);
        assert_eq!((report.rank, report.verdict), (3, Controllability::Inconclusive));
    }
}

#[test]
fn the_car_steered_by_its_angle_is_not_control_affine_but_has_jacobians() {
    let car = SteeredCar::new();
    let mut rng = Rng::new(3);
    for _ in 0..20 {
        let x: Vector3<f64> = rng.vector(-2.0, 2.0);
        let u = Vector2::new(rng.uniform(-2.0, 2.0), rng.uniform(-1.2, 1.2));
        check_jacobians(&car, &x, &u);
        let b = car.input_jacobian(&x, &u);
        // ∂θ̇/∂φ = v sec²φ / l depends on the inputs: the system is not affine in them.
        assert!((b[(2, 1)] - u[0] * (1.0 + u[1].tan().powi(2)) / car.l).abs() < 1e-14 * b[(2, 1)].abs().max(1.0));
    }
}

#[test]
fn the_differential_drive_has_the_unicycle_bracket_scaled() {
    let system = DiffDrive::new();
    let (r, w) = (system.r, system.b);
    let mut rng = Rng::new(4);
    for _ in 0..50 {
        let x: Vector3<f64> = rng.vector(-3.0, 3.0);
        let (s, c) = x[2].sin_cos();
        let b = system.brackets(&x);
        assert!((b.column(0) - Vector3::new(r / 2.0 * c, r / 2.0 * s, -r / w)).amax() < 1e-15);
        assert!((b.column(1) - Vector3::new(r / 2.0 * c, r / 2.0 * s, r / w)).amax() < 1e-15);
        // [g_l, g_r] = (r²/b)(sin θ, −cos θ, 0).
        assert!((b.column(2) - Vector3::new(s, -c, 0.0) * (r * r / w)).amax() < 1e-15, "{b}");
        check_brackets(&system, &x);
        check_jacobians(&system, &x, &rng.vector(-5.0, 5.0));
        check_affine(&system, &x, &rng.vector(-5.0, 5.0));
        assert!(system.lie_algebra_rank(&x).is_stlc());
    }
}

#[test]
fn the_trailer_reaches_full_rank_only_with_brackets_of_length_three() {
    let (trailer, short) = (Trailer::new(), ShortTrailer::new());
    let d = trailer.d;
    let mut rng = Rng::new(5);
    for _ in 0..50 {
        let x: Vector4<f64> = rng.vector(-3.1, 3.1);
        let (s, c) = x[2].sin_cos();
        let b = trailer.brackets(&x);
        let closed = [
            // [g1, g2] = −∂g1/∂θ.
            Vector4::new(s, -c, 0.0, -(x[2] - x[3]).cos() / d),
            // [g1, [g1, g2]] = −(sin² + cos²)(θ − ψ)/d² along ψ.
            Vector4::new(0.0, 0.0, 0.0, -1.0 / (d * d)),
            // [g2, [g1, g2]] = ∂[g1, g2]/∂θ = g1.
            Vector4::new(c, s, 0.0, (x[2] - x[3]).sin() / d),
        ];
        for (j, want) in closed.iter().enumerate() {
            assert!((b.column(2 + j) - want).amax() < 1e-14, "{}: {b}", Trailer::BRACKETS[2 + j]);
        }
        check_brackets(&trailer, &x);
        check_jacobians(&trailer, &x, &rng.vector(-2.0, 2.0));
        check_affine(&trailer, &x, &rng.vector(-2.0, 2.0));
        let report = trailer.lie_algebra_rank(&x);
        assert_eq!(report.rank_by_length, [2, 3, 4]);
        assert!(report.is_stlc(), "{report}");
        let report = short.lie_algebra_rank(&x);
        assert_eq!((report.rank, report.verdict), (3, Controllability::Inconclusive));
    }
}

#[test]
fn commuting_fields_spanning_a_plane_are_not_controllable() {
    let system = Planar::new();
    let mut rng = Rng::new(6);
    let x: Vector3<f64> = rng.vector(-1.0, 1.0);
    let b = system.brackets(&x);
    assert!(b.columns(2, b.ncols() - 2).iter().all(|v| *v == 0.0), "{b}");
    let report = system.lie_algebra_rank(&x);
    assert_eq!((report.rank, report.rank_by_length.clone()), (2, vec![2, 2, 2]));
    assert_eq!(report.verdict, Controllability::NotControllable);
    assert!(!report.full_rank() && !report.is_stlc());
    assert!(report.to_string().contains("not controllable"), "{report}");
}

#[test]
fn rotations_stay_on_spheres() {
    let system = Rotations::new();
    let mut rng = Rng::new(7);
    for _ in 0..20 {
        let x: Vector3<f64> = rng.vector(-1.0, 1.0);
        let b = system.brackets(&x);
        // [g1, g2] = (−z, 0, x): a rotation again, and every bracket is tangent to the sphere through x.
        assert!((b.column(2) - Vector3::new(-x[2], 0.0, x[0])).amax() < 1e-15, "{b}");
        assert!((x.transpose() * b).amax() < 1e-14, "{b}");
        check_brackets(&system, &x);
        let report = system.lie_algebra_rank(&x);
        assert_eq!((report.rank, report.verdict), (2, Controllability::NotControllable), "{report}");
    }
}

#[test]
fn with_drift_the_rank_condition_is_accessibility_and_does_not_decide() {
    let system = DoubleIntegrator { c: 0.5 };
    assert_eq!(DoubleIntegrator::BRACKETS, ["f", "g1", "[f, g1]"]);
    assert_eq!(<DoubleIntegrator as LieBrackets<2, 1, 3>>::LENGTHS, [1, 1, 2]);
    const { assert!(!<DoubleIntegrator as ControlAffine<2, 1>>::DRIFTLESS) };
    let mut rng = Rng::new(8);
    for _ in 0..20 {
        let x: Vector2<f64> = rng.vector(-2.0, 2.0);
        let b = system.brackets(&x);
        assert_eq!(b.column(0).into_owned(), Vector2::new(x[1], -0.5 * x[1]));
        // [f, g1] = (∂g1/∂x) f − (∂f/∂x) g1 = −(1, −c).
        assert_eq!(b.column(2).into_owned(), Vector2::new(-1.0, 0.5));
        check_brackets(&system, &x);
        check_jacobians(&system, &x, &rng.vector(-1.0, 1.0));
        check_affine(&system, &x, &rng.vector(-1.0, 1.0));
        let report = system.lie_algebra_rank(&x);
        assert_eq!(report.verdict, Controllability::DriftUndecided { accessible: true });
        assert!(report.to_string().contains("does not decide"), "{report}");
    }
}

#[test]
fn the_rank_drops_at_a_singular_state_within_the_tolerance() {
    // At the origin the rotations vanish: only a tiny state away, the fields are tiny but still span a plane.
    let system = Rotations::new();
    assert_eq!(system.lie_algebra_rank(&Vector3::zeros()).rank, 0);
    assert_eq!(system.lie_algebra_rank(&Vector3::new(1e-6, 2e-6, -1e-6)).rank, 2);
}
