//! Step derivatives (issue 23): the Jacobian of one step of explicit Euler, semi-implicit Euler and RK4 against
//! central differences of the step itself, and the steps against the runtime's own integrators.
//!
//! The systems: a `lagrangian!` cart-pole with damping and time-independent forces (through [`Mechanical`], its
//! symbolic A and B), a `control_system!` car (through [`Kinematic`]), and the same cart-pole through
//! [`FiniteDifferences`] of its right-hand side.

use lagrange::controller::ConstantInput;
use lagrange::nalgebra::{SMatrix, SVector, Vector2, Vector4};
use lagrange::optimal::{
    ContinuousModel, DiscreteModel, ExplicitEuler, FiniteDifferences, Kinematic, Mechanical, PhaseSpace, Rk4,
    SemiImplicitEuler,
};
use lagrange::prelude::*;

lagrangian! {
    /// A cart-pole with a driven cart and a torque at the pole's pivot, and viscous damping on both.
    pub struct CartPole {
        coordinates: [x, theta],
        inputs: [f, tau],
        parameters: [mc = 1.0, mp = 0.3, l = 0.7, g = 9.81, b = 0.2],
        let px = x + l * sin(theta);
        let pz = l * cos(theta);
        kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(pz).powi(2)),
        potential: mp * g * pz,
        dissipation: b / 2.0 * (dot(x).powi(2) + dot(theta).powi(2)),
        forces: [f, tau],
    }
}

control_system! {
    /// A kinematic car: position, heading and steering angle; speed and steering rate as inputs.
    pub struct Car {
        states: [x, y, theta, phi],
        inputs: [v, omega],
        parameters: [wheelbase = 0.8],
        dynamics: [v * cos(theta), v * sin(theta), v * tan(phi) / wheelbase, omega],
    }
}

/// The largest entry of `a − b` relative to the largest of `b` (at least 1).
fn relative<const R: usize, const C: usize>(a: &SMatrix<f64, R, C>, b: &SMatrix<f64, R, C>) -> f64 {
    (a - b).amax() / b.amax().max(1.0)
}

/// Checks a step's Jacobians against central differences of its `step` to 1e-9 (measured worst 2.3e-11), with the
/// perturbation 1e-5 (truncation
/// error h²·|F'''| ≈ 1e-10, rounding ε/h ≈ 1e-11).
fn check_step_jacobians<D, const NX: usize, const NU: usize>(
    name: &str,
    model: &D,
    x: SVector<f64, NX>,
    u: SVector<f64, NU>,
) where
    D: DiscreteModel<NX, NU, Scalar = f64>,
{
    let h = 1e-5;
    for k in [0, 3] {
        let exact = model.step_jacobians(k, &x, &u).expect("a step");
        let next = model.step(k, &x, &u).expect("a step");
        assert!(relative(&exact.next, &next) < 1e-15, "{name}: step_jacobians' next differs from step");
        let mut fx = SMatrix::<f64, NX, NX>::zeros();
        for j in 0..NX {
            let (mut plus, mut minus) = (x, x);
            plus[j] += h;
            minus[j] -= h;
            let column =
                (model.step(k, &plus, &u).expect("a step") - model.step(k, &minus, &u).expect("a step")) / (2.0 * h);
            fx.set_column(j, &column);
        }
        let mut fu = SMatrix::<f64, NX, NU>::zeros();
        for j in 0..NU {
            let (mut plus, mut minus) = (u, u);
            plus[j] += h;
            minus[j] -= h;
            let column =
                (model.step(k, &x, &plus).expect("a step") - model.step(k, &x, &minus).expect("a step")) / (2.0 * h);
            fu.set_column(j, &column);
        }
        let (ex, eu) = (relative(&exact.fx, &fx), relative(&exact.fu, &fu));
        println!("{name}, knot {k}: Fx within {ex:.1e}, Fu within {eu:.1e} of central differences");
        assert!(ex < 1e-9 && eu < 1e-9, "{name}: Fx {ex:e}, Fu {eu:e}");
    }
}

fn cart_pole_point() -> (SVector<f64, 4>, SVector<f64, 2>) {
    (Vector4::new(0.3, 2.1, -0.8, 1.7), Vector2::new(1.3, -0.4))
}

fn car_point() -> (SVector<f64, 4>, SVector<f64, 2>) {
    (Vector4::new(0.5, -1.0, 0.7, 0.3), Vector2::new(1.2, -0.6))
}

#[test]
fn explicit_euler_jacobians_match_differences() {
    let (x, u) = cart_pole_point();
    check_step_jacobians(
        "explicit Euler, lagrangian!",
        &ExplicitEuler::new(Mechanical::new(CartPole::new()), 0.05),
        x,
        u,
    );
    let (x, u) = car_point();
    check_step_jacobians(
        "explicit Euler, control_system!",
        &ExplicitEuler::new(Kinematic::new(Car::new()), 0.05),
        x,
        u,
    );
}

#[test]
fn semi_implicit_euler_jacobians_match_differences() {
    let (x, u) = cart_pole_point();
    check_step_jacobians(
        "semi-implicit Euler, lagrangian!",
        &SemiImplicitEuler::new(Mechanical::new(CartPole::new()), 0.05),
        x,
        u,
    );
    check_step_jacobians(
        "semi-implicit Euler, finite differences",
        &SemiImplicitEuler::new(PhaseSpace { model: FiniteDifferences::new(CartPole::new()) }, 0.05),
        x,
        u,
    );
}

#[test]
fn rk4_jacobians_match_differences() {
    let (x, u) = cart_pole_point();
    check_step_jacobians("RK4, lagrangian!", &Rk4::new(Mechanical::new(CartPole::new()), 0.05), x, u);
    let (x, u) = car_point();
    check_step_jacobians("RK4, control_system!", &Rk4::new(Kinematic::new(Car::new()), 0.05), x, u);
}

#[test]
fn finite_difference_model_agrees_with_the_symbolic_jacobians() {
    let (x, u) = cart_pole_point();
    let symbolic = Mechanical::new(CartPole::new()).derivatives(0.0, &x, &u).expect("derivatives");
    let differences = FiniteDifferences::new(CartPole::new()).derivatives(0.0, &x, &u).expect("derivatives");
    assert!(relative(&differences.a, &symbolic.a) < 1e-8, "A: {:e}", relative(&differences.a, &symbolic.a));
    assert!(relative(&differences.b, &symbolic.b) < 1e-8, "B: {:e}", relative(&differences.b, &symbolic.b));
}

#[test]
fn explicit_euler_and_rk4_steps_are_the_runtime_integrators_steps() {
    let (x, u) = cart_pole_point();
    let dt = 0.05;
    for k in [0_usize, 7] {
        let t = k as f64 * dt;
        let ours = ExplicitEuler::new(Mechanical::new(CartPole::new()), dt).step(k, &x, &u).expect("a step");
        let runtime = Euler::new(dt).integrate(&CartPole::new(), (t, t + dt), x, ConstantInput(u)).expect("integrates");
        let theirs = *runtime.final_state().expect("a state");
        assert!(relative(&ours, &theirs) < 1e-15, "Euler: {ours:?} vs {theirs:?}");
        let ours = Rk4::new(Kinematic::new(Car::new()), dt).step(k, &car_point().0, &car_point().1).expect("a step");
        let runtime = lagrange::integrate::Rk4::new(dt).integrate(
            &Car::new(),
            (t, t + dt),
            car_point().0,
            ConstantInput(car_point().1),
        );
        let theirs = *runtime.expect("integrates").final_state().expect("a state");
        assert!(relative(&ours, &theirs) < 1e-14, "RK4: {ours:?} vs {theirs:?}");
    }
}

#[test]
fn semi_implicit_euler_is_first_order_against_a_tight_reference() {
    // The local error of a first-order step is O(h²): halving h quarters it. The reference is Dormand-Prince at
    // tolerance 1e-13, whose own error is far below the steps' 1e-4 to 1e-6.
    let (x, u) = cart_pole_point();
    let reference = DormandPrince::with_tolerances(1e-13, 1e-13);
    let error = |dt: f64| {
        let ours = SemiImplicitEuler::new(Mechanical::new(CartPole::new()), dt).step(0, &x, &u).expect("a step");
        let exact = *reference
            .integrate(&CartPole::new(), (0.0, dt), x, ConstantInput(u))
            .expect("integrates")
            .final_state()
            .expect("a state");
        (ours - exact).norm()
    };
    let (e1, e2, e3) = (error(0.02), error(0.01), error(0.005));
    println!("semi-implicit Euler local errors: {e1:.3e}, {e2:.3e}, {e3:.3e}; ratios {:.3}, {:.3}", e1 / e2, e2 / e3);
    assert!((e1 / e2 - 4.0).abs() < 0.3 && (e2 / e3 - 4.0).abs() < 0.2, "not second-order local error");
    // And it is the velocity-first composition: the position moves with the new velocity.
    let dt = 0.01;
    let f = CartPole::new().rhs(0.0, &x, &u).expect("finite");
    let step = SemiImplicitEuler::new(Mechanical::new(CartPole::new()), dt).step(0, &x, &u).expect("a step");
    let v = Vector2::new(x[2] + dt * f[2], x[3] + dt * f[3]);
    assert!((step[0] - (x[0] + dt * v[0])).abs() < 1e-15 && (step[1] - (x[1] + dt * v[1])).abs() < 1e-15);
}
