//! A guide for newcomers: from the energies of a mechanism to its equations of motion, its simulation and its
//! control: the pendulum, the double pendulum and the cart-pole balanced by LQR, then a quadruped from its URDF, a
//! spinning top, a robot arm from its URDF, a ball that bounces, a pendulum swung up by trajectory optimisation and
//! by sampling-based planning, and a sweep of many pendulums at once.
//!
//! Every code block below is a doctest: it compiles and its assertions, which compare what `lagrangian!` derived
//! with the closed forms of the textbook, run with `cargo test --doc` (chapters 9 and 10 with the features `plan`
//! and `batch`: `cargo test --doc --features plan,batch`). The pictures are drawn by
//! `cargo run --release --features plot,plan --example guide_pictures` from the same systems.
//!
//! # The recipe
//!
//! The Lagrangian L(q, q̇) = T(q, q̇) − V(q) holds the whole dynamics in one scalar, and the recipe asks for
//! nothing but energies:
//!
//! 1. **Choose generalized coordinates** q = (q₁, …, qₙ), one per degree of freedom: angles for a pendulum, a
//!    position for a cart. They are the `coordinates` of the declaration.
//! 2. **Write the positions** of the masses in terms of q, each as a `let`: the bob of a pendulum is at
//!    (l sin θ, −l cos θ).
//! 3. **Write the kinetic energy T** from the velocities of those positions: `dot(x)` is the total time derivative
//!    of the expression `x`, Σᵢ ∂x/∂qᵢ q̇ᵢ (plus ∂x/∂t when it depends on time), so T = ½ m (ẋ² + ẏ²) is
//!    `m / 2.0 * (dot(x).powi(2) + dot(y).powi(2))`, and no velocity has to be worked out by hand.
//! 4. **Write the potential energy V(q)**: heights times weights, spring energies.
//! 5. **Let the macro form L = T − V and apply Euler-Lagrange**, d/dt(∂L/∂q̇ᵢ) − ∂L/∂qᵢ = τᵢ. It
//!    differentiates T and V symbolically while the crate compiles and emits the manipulator equation
//!    M(q) q̈ + C(q, q̇) q̇ + g(q) = τ: the mass matrix M = ∂²T/∂q̇², the Coriolis matrix C from the Christoffel
//!    symbols of M, and g = ∂V/∂q, as plain Rust functions of q and q̇.
//!
//! Numbers are exact while the macro derives (`1/2` is one half), and every function it emits is generic over the
//! scalar; the systems below use `f64`.
//!
//! # 1. The pendulum
//!
//! One coordinate, the angle θ from the downward vertical; the bob of mass m at (l sin θ, −l cos θ); V = m g y.
//! The textbook's result is M = m l², g(θ) = m g l sin θ, so θ̈ = −(g/l) sin θ, whose small swings have the
//! period 2π √(l/g).
//!
//! ```
//! use lagrange::nalgebra::Vector1;
//! use lagrange::prelude::*;
//!
//! lagrangian! {
//!     /// A point mass `m` on a massless rod of length `l`; `theta` from the downward vertical.
//!     pub struct Pendulum {
//!         coordinates: [theta],
//!         parameters: [m = 1.0, l = 1.0, g = 9.81],
//!         let x = l * sin(theta);
//!         let y = -l * cos(theta);
//!         kinetic: m / 2.0 * (dot(x).powi(2) + dot(y).powi(2)),
//!         potential: m * g * y,
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let p: Pendulum = Pendulum { m: 0.5, l: 2.0, g: 9.81 };
//!     let (theta, theta_dot) = (0.7_f64, 1.3);
//!     let (q, qd) = (Vector1::new(theta), Vector1::new(theta_dot));
//!     assert!((p.mass_matrix(&q)[0] - p.m * p.l.powi(2)).abs() < 1e-12);
//!     assert!((p.gravity(&q)[0] - p.m * p.g * p.l * theta.sin()).abs() < 1e-12);
//!     assert_eq!(p.coriolis_vector(&q, &qd)[0], 0.0);
//!     let qdd = p.forward_dynamics(&q, &qd, &Vector1::zeros())?;
//!     assert!((qdd[0] + p.g / p.l * theta.sin()).abs() < 1e-12);
//!
//!     // A swing of θ₀ = 0.01 rad is back at θ₀ after one small-angle period 2π/ω, ω = √(g/l), to 10⁻¹¹ rad. It
//!     // is not yet at rest: the true period is longer by the factor 1 + θ₀²/16, and θ = θ₀ cos ω′t with
//!     // ω′ = ω/(1 + θ₀²/16) predicts the velocity left, 8.7·10⁻⁷ rad/s, to 10⁻¹¹.
//!     let (theta0, omega) = (0.01, (p.g / p.l).sqrt());
//!     let x0 = Pendulum::state(Vector1::new(theta0), Vector1::zeros());
//!     let period = std::f64::consts::TAU / omega;
//!     let run = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&p, (0.0, period), x0)?;
//!     let end = run.final_state().unwrap();
//!     let slower = omega / (1.0 + theta0 * theta0 / 16.0);
//!     let left = -theta0 * slower * (slower * period).sin();
//!     assert!((end[0] - theta0).abs() < 1e-10 && (end[1] - left).abs() < 1e-11, "{end} vs {left}");
//!     Ok(())
//! }
//! ```
//!
//! From 0.2 rad (blue) the swing follows the small-angle law θ₀ cos ωt, ω = √(g/l) (dashed); from 2 rad (green)
//! the period is 33 % longer: it is 4 K(sin(θ₀/2)) √(l/g), K the complete elliptic integral of the first kind,
//! 1.329 times 2π √(l/g) at θ₀ = 2:
//!
#![doc = concat!(
    "![The pendulum from 0.2 and 2 rad against θ₀ cos ωt](data:image/png;base64,",
    include_str!("../docs/guide/pendulum.png.b64"),
    ")"
)]
//!
//! # 2. The double pendulum
//!
//! Two coordinates: θ₁ of link 1 from the vertical and θ₂ of link 2 relative to link 1, as in the textbook's
//! derivation. The positions chain: the second bob hangs from the first. The textbook's M, with
//! h = m₂ l₁ l₂ cos θ₂, is
//!
//! ```text
//! M = [ (m₁ + m₂) l₁² + m₂ l₂² + 2h    m₂ l₂² + h ]
//!     [  m₂ l₂² + h                    m₂ l₂²     ]
//! ```
//!
//! with g = ((m₁ + m₂) g l₁ sin θ₁ + m₂ g l₂ sin(θ₁ + θ₂), m₂ g l₂ sin(θ₁ + θ₂)) and, with s = m₂ l₁ l₂ sin θ₂,
//! C q̇ = (−s (2 θ̇₁ θ̇₂ + θ̇₂²), s θ̇₁²). For equal masses and lengths the small oscillations have the two normal
//! modes ω² = (2 ∓ √2) g/l; the slow one moves the absolute angles in the ratio 1 : √2, so θ₂ = (√2 − 1) θ₁.
//!
//! ```
//! use lagrange::nalgebra::Vector2;
//! use lagrange::prelude::*;
//!
//! lagrangian! {
//!     /// Two point masses on massless rods; `th2` is measured relative to link 1.
//!     pub struct DoublePendulum {
//!         coordinates: [th1, th2],
//!         parameters: [m1 = 1.0, m2 = 1.0, l1 = 1.0, l2 = 1.0, g = 9.81],
//!         let x1 = l1 * sin(th1);
//!         let y1 = -l1 * cos(th1);
//!         let x2 = x1 + l2 * sin(th1 + th2);
//!         let y2 = y1 - l2 * cos(th1 + th2);
//!         kinetic: m1 / 2.0 * (dot(x1).powi(2) + dot(y1).powi(2)) + m2 / 2.0 * (dot(x2).powi(2) + dot(y2).powi(2)),
//!         potential: g * (m1 * y1 + m2 * y2),
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let p: DoublePendulum = DoublePendulum { m1: 1.2, m2: 0.7, l1: 0.9, l2: 1.4, g: 9.81 };
//!     let (q, qd) = (Vector2::new(0.4_f64, -1.1), Vector2::new(0.8, 2.3));
//!     let (h, s) = (p.m2 * p.l1 * p.l2 * q[1].cos(), p.m2 * p.l1 * p.l2 * q[1].sin());
//!     let m = p.mass_matrix(&q);
//!     let m22 = p.m2 * p.l2.powi(2);
//!     let want = [(p.m1 + p.m2) * p.l1.powi(2) + m22 + 2.0 * h, m22 + h, m22 + h, m22];
//!     assert!(m.iter().zip(want).all(|(got, want)| (got - want).abs() < 1e-12), "{m}");
//!     let outer = p.m2 * p.g * p.l2 * (q[0] + q[1]).sin();
//!     let g = p.gravity(&q);
//!     assert!((g[0] - (p.m1 + p.m2) * p.g * p.l1 * q[0].sin() - outer).abs() < 1e-12);
//!     assert!((g[1] - outer).abs() < 1e-12);
//!     let c = p.coriolis_vector(&q, &qd);
//!     assert!((c[0] + s * (2.0 * qd[0] * qd[1] + qd[1].powi(2))).abs() < 1e-12);
//!     assert!((c[1] - s * qd[0].powi(2)).abs() < 1e-12);
//!
//!     // The slow normal mode of the equal pendulum returns after one period 2π/ω, ω² = (2 − √2) g/l, up to the
//!     // cubic terms of an amplitude of 10⁻³ rad.
//!     let equal = DoublePendulum::new();
//!     let omega = ((2.0 - 2f64.sqrt()) * equal.g / equal.l1).sqrt();
//!     let x0 = DoublePendulum::state(Vector2::new(1e-3, 1e-3 * (2f64.sqrt() - 1.0)), Vector2::zeros());
//!     let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
//!     let run = dp.integrate_free(&equal, (0.0, std::f64::consts::TAU / omega), x0)?;
//!     assert!((run.final_state().unwrap() - x0).amax() < 1e-8);
//!
//!     // Released from (3, 0.5) the motion is chaotic, and the energy still holds to 10⁻⁸ over ten seconds.
//!     let x0 = DoublePendulum::state(Vector2::new(3.0, 0.5), Vector2::zeros());
//!     let run = DormandPrince::with_tolerances(1e-11, 1e-11).integrate_free(&equal, (0.0, 10.0), x0)?;
//!     let energy = |x| {
//!         let (q, qd) = DoublePendulum::split_state(x);
//!         equal.total_energy(&q, &qd)
//!     };
//!     let (e0, e1) = (energy(&x0), energy(run.final_state().unwrap()));
//!     assert!((e1 - e0).abs() < 1e-8 * e0.abs(), "{e0} → {e1}");
//!     Ok(())
//! }
//! ```
//!
//! Left, the slow mode at 0.05 rad on its closed form (dashed); right, the path of the second bob after the
//! release from (3, 0.5), drawn with equal aspect:
//!
#![doc = concat!(
    "![The slow normal mode and the chaotic release of the double pendulum](data:image/png;base64,",
    include_str!("../docs/guide/double_pendulum.png.b64"),
    ")"
)]
//!
//! # 3. The cart-pole, balanced by LQR
//!
//! A cart at x pushed by the force f, with a pole at θ from upright: two coordinates, one input. `inputs` names u
//! and `forces` gives the generalized force of each coordinate, Q = (f, 0). Upright and at rest is an
//! equilibrium, a saddle, and its linearisation ẋ = A x + B u (state x = (x, θ, ẋ, θ̇)) has, for a point mass m_p on
//! a rod of length l, ∂ẍ/∂θ = −m_p g/m_c, ∂θ̈/∂θ = (m_c + m_p) g/(m_c l), B = (0, 0, 1/m_c, −1/(m_c l)) and the
//! eigenvalues 0, 0, ±√((m_c + m_p) g/(m_c l)). The steps of the design are [`Linearize::find_equilibrium`], which finds
//! the rest point by Newton's method and linearises there from the symbolic Jacobians,
//! [`linearize::discretize`], the zero-order hold of period Δt, and [`linearize::discrete_lqr`], the gain K of
//! uₖ = −K xₖ that minimises Σₖ (xₖᵀQxₖ + uₖᵀRuₖ) over the samples.
//!
//! [`Linearize::find_equilibrium`]: crate::linearize::Linearize::find_equilibrium
//! [`linearize::discretize`]: crate::linearize::discretize
//! [`linearize::discrete_lqr`]: crate::linearize::discrete_lqr
//!
//! ```
//! use lagrange::linearize::{discrete_lqr, discretize, eigenvalues};
//! use lagrange::nalgebra::{Matrix1, Matrix4, Vector1, Vector2, Vector4};
//! use lagrange::prelude::*;
//! use lagrange::controller::ConstantInput;
//! use lagrange::linearize::{Linearize, Stability};
//!
//! lagrangian! {
//!     /// A cart of mass `mc` pushed by `f`, with a point mass `mp` on a rod of length `l`; `theta` from upright.
//!     pub struct CartPole {
//!         coordinates: [x, theta],
//!         inputs: [f],
//!         parameters: [mc = 1.0, mp = 0.1, l = 0.5, g = 9.81],
//!         let px = x + l * sin(theta);
//!         let py = l * cos(theta);
//!         kinetic: mc / 2.0 * dot(x).powi(2) + mp / 2.0 * (dot(px).powi(2) + dot(py).powi(2)),
//!         potential: mp * g * py,
//!         forces: [f, 0.0],
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let p = CartPole::new();
//!     let upright = p.find_equilibrium(0.0, &Vector2::new(0.0, 0.1), &Vector1::zeros())?;
//!     assert!(upright.q.amax() < 1e-12 && upright.stability == Stability::Saddle);
//!     let (a, b) = (upright.linearization.a, upright.linearization.b);
//!     assert!((a[(2, 1)] + p.mp * p.g / p.mc).abs() < 1e-12);
//!     assert!((a[(3, 1)] - (p.mc + p.mp) * p.g / (p.mc * p.l)).abs() < 1e-12);
//!     assert!((b - Vector4::new(0.0, 0.0, 1.0 / p.mc, -1.0 / (p.mc * p.l))).amax() < 1e-12);
//!     let rate = ((p.mc + p.mp) * p.g / (p.mc * p.l)).sqrt();
//!     assert!((upright.eigenvalues[0].re - rate).abs() < 1e-9);
//!
//!     // Sampled every 10 ms, the unstable eigenvalue becomes e^(rate·Δt); the gain makes every closed-loop
//!     // eigenvalue of A_d − B_d K lie inside the unit circle.
//!     let dt = 0.01;
//!     let (ad, bd) = discretize(&upright.linearization, dt);
//!     let largest = eigenvalues(&ad).iter().map(|z| z.norm()).fold(0.0, f64::max);
//!     assert!((largest - (rate * dt).exp()).abs() < 1e-9);
//!     let weights = Matrix4::from_diagonal(&Vector4::new(1.0, 10.0, 1.0, 1.0));
//!     let lqr = discrete_lqr(&ad, &bd, &weights, &Matrix1::new(0.1), 100_000)?;
//!     assert!(eigenvalues(&(ad - bd * lqr.gain)).iter().all(|z| z.norm() < 1.0));
//!
//!     // The nonlinear cart-pole from 0.3 rad at rest, the force held over each sample: within six seconds the
//!     // state (x, θ, ẋ, θ̇) is back within 10⁻² of upright, in its Euclidean norm.
//!     let mut x = CartPole::state(Vector2::new(0.0, 0.3), Vector2::zeros());
//!     for step in 0..600 {
//!         let t = f64::from(step) * dt;
//!         let u = -lqr.gain * x;
//!         x = *Rk4::new(dt / 10.0).integrate(&p, (t, t + dt), x, ConstantInput(u))?.final_state().unwrap();
//!     }
//!     assert!(x.norm() < 1e-2, "{x}");
//!     Ok(())
//! }
//! ```
//!
//! The pole and the cart under the feedback (left) and the force it takes (right): the cart first runs under the
//! pole to catch it, then comes back:
//!
#![doc = concat!(
    "![The cart-pole balanced by LQR from 0.3 rad](data:image/png;base64,",
    include_str!("../docs/guide/cart_pole_lqr.png.b64"),
    ")"
)]
//!
//! # 4. A quadruped from its URDF, dropped onto the ground
//!
//! A legged robot's base is not bolted to the world: `base: floating` gives the file's root link a free flyer,
//! whose configuration is a position and a unit quaternion (x, y, z, qx, qy, qz, qw) and whose velocity is its
//! twist in its own frame, so that q has one coordinate more than v (19 and 18 for Solo-12). The robot then
//! implements [`Multibody`](crate::multibody::Multibody) over (q, v), and `contacts` names the links that touch the
//! ground. [`GroundContact`](crate::hybrid::GroundContact) simulates it on flat ground: each foot is in flight or in
//! stance, a touchdown is located in time and is a plastic impact, the steps stay on the unit sphere. Dropped
//! level from 5 cm with its legs limp, the feet meet the ground after the free fall of that height, √(2h/g):
//!
//! ```
//! use lagrange::hybrid::{ContactEventKind, GroundContact};
//! use lagrange::multibody::{ConfigurationSpace, ContactSet, PointContacts};
//! use lagrange::nalgebra::SVector;
//! use lagrange::prelude::*;
//!
//! robot! {
//!     /// Solo-12 on a floating base, its feet as point contacts.
//!     pub struct Solo12 {
//!         urdf: "robots/solo12/solo12.urdf",
//!         base: floating,
//!         contacts: [FL_FOOT, FR_FOOT, HL_FOOT, HR_FOOT],
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let robot = Solo12::new();
//!     let mut q: SVector<f64, 19> = robot.neutral();
//!     let feet = robot.contact_positions(&q);
//!     q[2] = 0.05 - (0..4).map(|c| feet[3 * c + 2]).fold(f64::INFINITY, f64::min);
//!     let limp = |_: f64, _: &SVector<f64, 19>, _: &SVector<f64, 18>| SVector::<f64, 18>::zeros();
//!     let run = GroundContact::new(1e-3, 1.0).simulate(
//!         &robot, (0.0, 0.15), Solo12::state(q, SVector::zeros()), ContactSet::NONE, limp,
//!     )?;
//!     let landing = run.events.iter().find(|e| e.kind == ContactEventKind::Touchdown).expect("a touchdown");
//!     let fall = (2.0 * 0.05 / 9.81_f64).sqrt();
//!     assert!((landing.t - fall).abs() < 0.01 * fall, "{} against {fall}", landing.t);
//!     Ok(())
//! }
//! ```
//!
//! `cargo run --release --example quadruped_drop` lands it under a joint controller and lets it settle standing,
//! the ground carrying its weight; `examples/quadrotor_hover.rs` flies a quadrotor from its URDF under LQR on the
//! same floating base.
//!
//! # 5. A heavy top: a rigid body in 3D
//!
//! A body in 3D is declared by what it is, not by its energy: `bodies:` takes each body's mass, the position of
//! its centre of mass, its rotation and its inertia tensor about the centre of mass in its own frame, and the
//! macro writes T = ½ m |ṗ|² + ½ ωᵀ I ω (ω the body-frame angular velocity of the rotation, derived) and the
//! weight's V from `gravity`. The heavy symmetric top on a fixed tip, in z-x-z Euler angles (precession φ,
//! nutation θ, spin ψ), has Goldstein's closed form (§5.7): with I₁′ = I₁ + m l² about the tip,
//! M = [[I₁′ sin²θ + I₃ cos²θ, 0, I₃ cos θ], [0, I₁′, 0], [I₃ cos θ, 0, I₃]] and V = m g l cos θ. At a nutation θ₀
//! and a spin ω₃, it precesses steadily at the rates Ω that solve I₁′ Ω² cos θ₀ − I₃ ω₃ Ω + m g l = 0; the slow
//! root is the one a fast top shows:
//!
//! ```
//! use lagrange::nalgebra::{Matrix3, Vector3};
//! use lagrange::prelude::*;
//!
//! lagrangian! {
//!     /// A symmetric top on its tip: centre of mass at `l` along the figure axis, moments `i1`, `i1`, `i3`.
//!     pub struct Top {
//!         coordinates: [phi, theta, psi],
//!         parameters: [m = 0.5, l = 0.1, g = 9.81, i1 = 0.002, i3 = 0.003],
//!         let r = rot_z(phi) * rot_x(theta) * rot_z(psi);
//!         bodies: [Body { mass: m, position: r * [0.0, 0.0, l], rotation: r, inertia: diag(i1, i1, i3) }],
//!         gravity: [0.0, 0.0, -g],
//!         outputs: [figure_axis = r * [0.0, 0.0, 1.0]],
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let top = Top::new();
//!     let (i1, i3) = (top.i1 + top.m * top.l * top.l, top.i3);
//!     let q = Vector3::new(0.3, 0.6_f64, -1.1);
//!     let (s, c) = q[1].sin_cos();
//!     let goldstein = Matrix3::new(i1 * s * s + i3 * c * c, 0.0, i3 * c, 0.0, i1, 0.0, i3 * c, 0.0, i3);
//!     assert!((top.mass_matrix(&q) - goldstein).norm() < 1e-12);
//!
//!     // Spun at ω₃ = 150 rad/s at θ₀ = 0.6 with the slow precession rate, the figure axis keeps its angle with
//!     // the vertical and turns about it at Ω; φ and ψ do not appear in L, so p_φ and p_ψ are conserved.
//!     let (theta0, spin) = (0.6_f64, 150.0);
//!     let (a, b, k) = (i1 * theta0.cos(), -i3 * spin, top.m * top.g * top.l);
//!     let slow = (-b - (b * b - 4.0 * a * k).sqrt()) / (2.0 * a);
//!     let (q0, qd0) = (Vector3::new(0.0, theta0, 0.0), Vector3::new(slow, 0.0, spin - slow * theta0.cos()));
//!     let run = DormandPrince::with_tolerances(1e-12, 1e-12).integrate_free(&top, (0.0, 1.0), Top::state(q0, qd0))?;
//!     let (q1, qd1) = Top::split_state(run.final_state().unwrap());
//!     assert!((top.figure_axis(&q1).z - theta0.cos()).abs() < 1e-8);
//!     assert!((q1[0] - slow).abs() < 1e-6, "precessed {} rad in 1 s against Ω = {slow}", q1[0]);
//!     let (p0, p1) = (top.mass_matrix(&q0) * qd0, top.mass_matrix(&q1) * qd1);
//!     assert!((p1[0] - p0[0]).abs() < 1e-9 && (p1[2] - p0[2]).abs() < 1e-9);
//!     Ok(())
//! }
//! ```
//!
//! Started at the same spin with no precession at all, the top nutates: θ grows by 0.02 rad and comes back while φ
//! advances in cusps, the textbook's figure (right: the tip of the figure axis seen from above, for 1.5 s):
//!
#![doc = concat!(
    "![The heavy top: steady precession and nutation](data:image/png;base64,",
    include_str!("../docs/guide/top.png.b64"),
    ")"
)]
//!
//! `outputs:` names any expression of q, here the figure axis; each output gets its value, its Jacobian
//! (`figure_axis_jacobian`) and its bias J̇ q̇ (`figure_axis_bias`).
//!
//! # 6. A robot arm from its URDF: gravity compensation and the hand's Jacobian
//!
//! `robot!` reads a URDF file while the crate compiles and evaluates the recursive rigid-body algorithms
//! symbolically, so the Panda's seven joints get the same functions as a declared system. Its `gravity(q)` is
//! the torque that holds a pose: applied as the joints' input, the arm does not move, while with no torque it falls.
//! Every link is a frame: `frame_placement(k, q)` is its rotation and origin in the world, and
//! `frame_jacobian(k, q)` the 6 × 7 matrix whose rows 0 to 2 give the origin's velocity J q̇ (its angular rows
//! 3 to 5 the angular velocity), which central differences of the placement confirm:
//!
//! ```
//! use lagrange::controller::{ConstantInput, feedback};
//! use lagrange::nalgebra::SVector;
//! use lagrange::prelude::*;
//!
//! robot! {
//!     /// The Franka Emika Panda, seven revolute joints, from example-robot-data's URDF.
//!     pub struct Panda { urdf: "robots/panda/panda.urdf" }
//! }
//!
//! const HAND: usize = match Panda::frame_index("panda_hand") { Some(k) => k, None => panic!("no hand") };
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let panda = Panda::new();
//!     let q = SVector::<f64, 7>::from([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]);
//!     let hold = feedback(|_t: f64, x: &SVector<f64, 14>| panda.gravity(&Panda::split_state(x).0));
//!     let held = Rk4::new(1e-3).integrate(&panda, (0.0, 0.5), Panda::state(q, SVector::zeros()), hold)?;
//!     let fell = Rk4::new(1e-3).integrate(&panda, (0.0, 0.5), Panda::state(q, SVector::zeros()),
//!         ConstantInput(SVector::zeros()))?;
//!     let moved = |x: &SVector<f64, 14>| (Panda::split_state(x).0 - q).amax();
//!     assert!(moved(held.final_state().unwrap()) < 1e-9);
//!     assert!(moved(fell.final_state().unwrap()) > 0.05);
//!
//!     // The hand's linear rows against central differences of its origin, joint by joint.
//!     let j = panda.frame_jacobian(HAND, &q).unwrap();
//!     for k in 0..7 {
//!         let mut dq = SVector::<f64, 7>::zeros();
//!         dq[k] = 1e-6;
//!         let (_, ahead) = panda.frame_placement(HAND, &(q + dq)).unwrap();
//!         let (_, behind) = panda.frame_placement(HAND, &(q - dq)).unwrap();
//!         let column = (ahead - behind) / 2e-6;
//!         assert!((j.fixed_view::<3, 1>(0, k) - column).norm() < 1e-8, "joint {k}");
//!     }
//!     Ok(())
//! }
//! ```
//!
//! Held and dropped from the ready pose, the hand's height over half a second (left) and the joints of the
//! dropped arm (right):
//!
#![doc = concat!(
    "![The Panda held by gravity compensation and dropped](data:image/png;base64,",
    include_str!("../docs/guide/panda_gravity.png.b64"),
    ")"
)]
//!
//! `tests/robots/` checks every one of these functions against Pinocchio's on the Panda, the UR5 and the Kinova
//! (recorded by `scripts/pinocchio-reference.sh`), and `cargo run --release --example panda` tracks a trajectory
//! under computed torque.
//!
//! # 7. A ball that bounces: a hybrid system
//!
//! Contact makes a system hybrid: it flows by its equations of motion until a guard is crossed, then jumps by a
//! reset map. [`HybridSystem`](crate::hybrid::HybridSystem) holds the modes and transitions, and
//! [`Impact`](crate::hybrid::Impact) is the reset of an impact with restitution e, computed from the mass matrix M
//! and the contact's Jacobian J: the impulse λ with q̇⁺ = q̇⁻ + M⁻¹ Jᵀ λ and J q̇⁺ = −e J q̇⁻. A ball dropped from
//! h₀ bounces first at t₁ = √(2h₀/g), then after each flight of 2 eᵏ v₁/g, and each apex is e² times the one
//! before; the bounces accumulate at t∞ = t₁ + 2 e v₁/(g (1 − e)), which the integration reports as an error with
//! its time instead of running forever:
//!
//! ```
//! use lagrange::controller::ZeroInput;
//! use lagrange::error::IntegrationError;
//! use lagrange::hybrid::{HybridSystem, Impact, Transition, contact};
//! use lagrange::nalgebra::{Matrix1, Vector1, Vector2};
//! use lagrange::prelude::*;
//!
//! lagrangian! {
//!     /// A ball of mass `m` at height `y`.
//!     pub struct Ball {
//!         coordinates: [y],
//!         parameters: [m = 0.5, g = 9.81],
//!         kinetic: m / 2.0 * dot(y).powi(2),
//!         potential: m * g * y,
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let (ball, e, h0, g) = (Ball::new(), 0.8, 1.0, 9.81);
//!     // The ground y = 0: its gap φ(q) = y and its Jacobian J = 1.
//!     let ground = contact(|q: &Vector1<f64>| *q, |_q: &Vector1<f64>| Matrix1::new(1.0));
//!     let impact = Impact::new(&ball, ground, e)?;
//!     let bouncing = HybridSystem::new([ball]).transition(Transition::new(0, 0, impact.guard(0), &impact));
//!     let dp = DormandPrince::with_tolerances(1e-12, 1e-12);
//!     let run = bouncing.integrate(&dp, (0.0, 3.5), 0, Vector2::new(h0, 0.0), ZeroInput)?;
//!     assert_eq!(run.jump_times().len(), 9);
//!
//!     let (t1, v1) = ((2.0 * h0 / g).sqrt(), (2.0 * g * h0).sqrt());
//!     let mut bounce = t1;
//!     for (k, t) in run.jump_times().iter().enumerate() {
//!         assert!((t - bounce).abs() < 1e-10, "bounce {k} at {t} against {bounce}");
//!         bounce += 2.0 * e.powi(k as i32 + 1) * v1 / g;
//!     }
//!     // Each impact keeps the fraction e² of the kinetic energy and leaves the position where it was.
//!     for jump in &run.jumps {
//!         assert_eq!(jump.before[0], jump.after[0]);
//!         assert!((jump.after[1].powi(2) / jump.before[1].powi(2) - e * e).abs() < 1e-12);
//!     }
//!     // Run past the accumulation time, the integration stops there with an error that says when.
//!     let zeno = t1 + 2.0 * e * v1 / (g * (1.0 - e));
//!     let failure = bouncing.integrate(&dp, (0.0, 20.0), 0, Vector2::new(h0, 0.0), ZeroInput).unwrap_err();
//!     let IntegrationError::Zeno { accumulation, .. } = failure.error else { panic!("{}", failure.error) };
//!     assert!((accumulation - zeno).abs() < 1e-6 * zeno, "{accumulation} against {zeno}");
//!     Ok(())
//! }
//! ```
//!
#![doc = concat!(
    "![The bouncing ball and its apexes e²ᵏ h₀](data:image/png;base64,",
    include_str!("../docs/guide/bouncing_ball.png.b64"),
    ")"
)]
//!
//! A declaration can name its contacts instead: `contacts: [y2 + h]` derives the gap φ(q) of the double
//! pendulum's tip above a floor and its Jacobian J = ∂φ/∂q, so the struct itself is the `Contact` of its `Impact`;
//! `tests/hybrid/` has it, with the compass-gait walker and the hopper of `examples/`.
//!
//! # 8. Swinging a pendulum up: trajectory optimisation
//!
//! The derivatives of the dynamics are what optimal control runs on. [`optimal`](crate::optimal) holds DDP and
//! FDDP (Crocoddyl's feasibility-driven variant, which also starts from states that are not a rollout), with box
//! bounds on the controls: a [`Problem`](crate::optimal::Problem) is a discretised model, a running cost summed
//! over the knots and a terminal cost. Here a pendulum whose motor can give at most 3 N m, a third of the
//! 9.81 N m it takes to hold the bob level with the pivot, must swing back and forth to gather energy and end
//! upright at rest after 4 s. What the solver returns is checked by means that share none of its code: the motion is
//! integrated again by hand from the controls, and no small change of the controls within the bounds lowers the
//! cost (the solution is a local minimum):
//!
//! ```
//! use lagrange::nalgebra::{Vector1, Vector2};
//! use lagrange::optimal::{
//!     ControlResidual, CostSum, Mechanical, Problem, ResidualCost, SemiImplicitEuler, Solver, StateResidual,
//! };
//! use lagrange::prelude::*;
//! use std::f64::consts::PI;
//!
//! lagrangian! {
//!     /// A pendulum hanging at θ = 0 with a torque `u` at its pivot.
//!     pub struct Pendulum {
//!         coordinates: [theta],
//!         inputs: [u],
//!         parameters: [m = 1.0, l = 1.0, g = 9.81],
//!         kinetic: m / 2.0 * (l * dot(theta)).powi(2),
//!         potential: -m * g * l * cos(theta),
//!         forces: [u],
//!     }
//! }
//!
//! fn main() -> Result<(), Box<dyn std::error::Error>> {
//!     let (dt, knots, limit) = (0.02, 200, 3.0);
//!     let upright = || StateResidual { reference: Vector2::new(PI, 0.0) };
//!     let running = CostSum::new()
//!         .with("effort", dt * 1e-2, ResidualCost::unit(ControlResidual { reference: Vector1::zeros() }))
//!         .with("goal", dt * 1e-1, ResidualCost::unit(upright()));
//!     let terminal = CostSum::new().with("goal", 1e3, ResidualCost::unit(upright()));
//!     let model = SemiImplicitEuler::new(Mechanical::new(Pendulum::new()), dt);
//!     let problem = Problem::new(model, running, terminal, Vector2::zeros(), knots)
//!         .with_bounds(Vector1::new(-limit), Vector1::new(limit));
//!     // Stopped when the expected improvement is below 1e-14 rather than the default 1e-9 (Crocoddyl's), so that
//!     // the check of optimality below is sharp.
//!     let options = lagrange::optimal::Options { stop_threshold: 1e-14, ..lagrange::optimal::Options::box_fddp() };
//!     let solver = Solver { options: options.with_max_iterations(300) };
//!     let solution = solver.solve(&problem, &lagrange::optimal::Guess::zero(knots))?;
//!     assert!(solution.converged);
//!
//!     // The controls respect the bound, and the motor is used at its limit at some knot.
//!     let largest = solution.us.iter().map(|u| u[0].abs()).fold(0.0, f64::max);
//!     assert!(largest <= limit + 1e-9 && largest > limit - 1e-6, "largest torque {largest}");
//!     // Semi-implicit Euler by hand: θ̈ = (u − m g l sin θ) / (m l²), the rate first, then the angle.
//!     let (mut theta, mut rate) = (0.0_f64, 0.0_f64);
//!     for (k, u) in solution.us.iter().enumerate() {
//!         rate += dt * (u[0] - 9.81 * theta.sin());
//!         theta += dt * rate;
//!         assert!((theta - solution.xs[k + 1][0]).abs() < 1e-9 && (rate - solution.xs[k + 1][1]).abs() < 1e-9);
//!     }
//!     // It ends upright and nearly at rest, having first swung back the other way to gather energy.
//!     assert!((theta - PI).abs() < 0.02 && rate.abs() < 0.1, "ends at θ = {theta}, θ̇ = {rate}");
//!     let back = solution.xs.iter().map(|x| x[0]).fold(f64::INFINITY, f64::min);
//!     assert!(back < -0.5, "it never swung back: the least angle is {back}");
//!     // A local minimum: every small change of the controls that stays within the bounds costs more.
//!     let cost = |us: &[Vector1<f64>]| problem.cost(&problem.rollout(us).unwrap(), us).unwrap();
//!     let best = cost(&solution.us);
//!     assert!((best - solution.cost).abs() < 1e-9 * best);
//!     for k in (0..knots).step_by(7) {
//!         for step in [-1e-3, 1e-3] {
//!             let mut us = solution.us.clone();
//!             us[k][0] = (us[k][0] + step).clamp(-limit, limit);
//!             assert!(cost(&us) >= best - 1e-12 * best, "knot {k}: {} < {best}", cost(&us));
//!         }
//!     }
//!     Ok(())
//! }
//! ```
//!
#![doc = concat!(
    "![The swing-up: the angle, the torque at its bounds, and the cost per iteration](data:image/png;base64,",
    include_str!("../docs/guide/swing_up.png.b64"),
    ")"
)]
//!
//! The torque is at one bound or the other almost all the time (bang-bang, as Pontryagin's principle predicts for
//! a bound that is active): back first, to gather energy, then forward over the top.
//!
//! `examples/ocp_pendubot.rs` and `examples/ocp_panda.rs` solve Crocoddyl's own problems (the pendubot swing-up
//! and the Panda reaching a point with its hand) to the same optimal cost; `examples/ocp_cart_pole_mpc.rs` closes
//! the loop with model-predictive control, and `examples/ocp_lotka_volterra.rs` solves a problem by Pontryagin's
//! principle, its costate equations derived at compile time.
//!
//! # 9. Planning by sampling controls: the swing-up as a tree
//!
//! The textbook's chapter ends on the bridge to sampling-based planning: instead of joining sampled states by
//! straight lines, which a system with dynamics cannot follow, sample a control u, integrate ẋ = f(x, u) forward
//! from a state already in the tree, and keep the motion as a new edge. [`plan`](crate::plan) does this for any
//! system with inputs (feature `plan`): RRT, EST and SST over one [`Problem`](crate::plan::Problem) of state bounds,
//! angles that wrap, control bounds, obstacles and a goal. Here the pendulum's motor gives at most 2 N m, a fifth of
//! the 9.81 N m that holds the bob level, so no single push lifts it: the tree must find the pumping swings. What
//! the planner returns is checked without its code: every edge is integrated again by a Runge-Kutta step written
//! here from θ̈ = (τ − m g l sin θ)/(m l²), and must end where the planner says, and the plan must end upright.
//!
//! ```
//! # #[cfg(feature = "plan")] {
//! use lagrange::nalgebra::Vector2;
//! use lagrange::plan::{Budget, ControlSpace, Goal, Planner, Problem, Propagation, Sst, StateSpace, wrap_angle};
//! use lagrange::prelude::*;
//! use std::f64::consts::PI;
//!
//! lagrangian! {
//!     /// A point mass on a massless rod, `theta` from hanging down, driven by the torque at the pivot (u = τ).
//!     pub struct Pendulum {
//!         coordinates: [theta],
//!         parameters: [m = 1.0, l = 1.0, g = 9.81],
//!         kinetic: m / 2.0 * (l * dot(theta)).powi(2),
//!         potential: -m * g * l * cos(theta),
//!     }
//! }
//!
//! let pendulum = Pendulum::new();
//! // The angle wraps at ±π; rates within ±8 rad/s; the goal within 0.3 of upright at rest.
//! let space = StateSpace::new([-PI, -8.0], [PI, 8.0]).with_angle(0).with_weights([1.0, 0.5]);
//! let propagation = Propagation { step: 0.05, min_steps: 1, max_steps: 10, ..Propagation::default() };
//! let problem = Problem::new(&pendulum, space, ControlSpace::new([-2.0], [2.0]), Vector2::zeros(),
//!     Goal::region(Vector2::new(PI, 0.0), 0.3))
//! .with_propagation(propagation);
//! let plan = problem.solve(&Planner::Sst(Sst::default()), Budget::iterations(20_000), 3).unwrap();
//!
//! // Each edge again, by RK4 at the propagation step: the same end, to rounding.
//! let f = |x: Vector2<f64>, tau: f64| Vector2::new(x[1], tau - 9.81 * x[0].sin());
//! let mut x = plan.start;
//! for segment in &plan.segments {
//!     let tau = segment.control[0];
//!     assert!(tau.abs() <= 2.0, "a control outside the motor's bound: {tau}");
//!     for _ in 0..segment.steps {
//!         let h = plan.step;
//!         let k1 = f(x, tau);
//!         let k2 = f(x + k1 * (h / 2.0), tau);
//!         let k3 = f(x + k2 * (h / 2.0), tau);
//!         let k4 = f(x + k3 * h, tau);
//!         x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (h / 6.0);
//!     }
//!     x[0] = wrap_angle(x[0]);
//!     assert!(wrap_angle(x[0] - segment.end[0]).abs() < 1e-9 && (x[1] - segment.end[1]).abs() < 1e-9);
//! }
//! // Upright at the end, within the goal's 0.3.
//! assert!(wrap_angle(x[0] - PI).hypot(0.5 * x[1]) <= 0.3 + 1e-9, "ends at {x}");
//! // It pumped: the swing reverses more than once before it goes over.
//! let reversals = plan.segments.windows(2).filter(|w| w[0].end[1] * w[1].end[1] < 0.0).count();
//! assert!(reversals >= 2, "{reversals} reversals");
//! // SST kept searching after its first plan, and the plan it returns is shorter.
//! assert!(plan.duration() < plan.stats.first_solution.duration);
//! # }
//! ```
//!
#![doc = concat!(
    "![SST's tree in the phase plane, and the plan through it](data:image/png;base64,",
    include_str!("../docs/guide/plan_swing_up.png.b64"),
    ")"
)]
//!
//! The tree (grey) fills the phase plane between the bounds on the rate; the plan (blue) spirals out from hanging
//! at rest, each swing higher than the last, to the goal (vermilion) at θ = ±π, which are the same point. Each edge
//! is a control held for one to ten steps. SST found a first plan of 11.45 s at its 1,178th iteration and, being
//! asymptotically near-optimal, spent the rest of the budget shortening it, to 7.65 s. The plan is a piecewise-constant torque
//! ([`Plan::controls`](crate::plan::Plan::controls)) that a controller can replay or track. A budget of iterations
//! gives the same plan for the same seed on every machine. `examples/plan_car.rs` plans the kinematic car through
//! a field of boxes, and `examples/plan_benchmark.rs` runs these problems against OMPL's planners.
//!
//! # 10. Many at once: the pendulum's period against its amplitude
//!
//! A single trajectory answers a single question; sweeps over initial states and parameters answer the rest
//! (Monte Carlo, capture regions, data for learning). [`batch`](crate::batch) integrates many members of one system
//! with any integrator over all the cores (feature `batch`), the results in one contiguous array, the same whatever
//! the number of threads. Here 24 pendulums are released at rest from 0.1 to 3 rad. The small-angle law says every
//! one swings with the period 2π √(l/g); the exact period grows with the amplitude θ₀ as
//! T = 4 K(sin(θ₀/2)) √(l/g), with K the complete elliptic integral of the first kind, which the doctest computes by
//! Gauss's arithmetic-geometric mean, K(k) = π / (2 AGM(1, √(1 − k²))). Each member's period is read from its
//! samples, twice the time between its first two passes through θ = 0, and must agree with the closed form:
//!
//! ```
//! # #[cfg(feature = "batch")] {
//! use lagrange::batch::{Batch, OutputGrid};
//! use lagrange::nalgebra::{SVector, Vector1};
//! use lagrange::prelude::*;
//! use std::f64::consts::PI;
//!
//! lagrangian! {
//!     /// A point mass on a massless rod, `theta` from hanging down.
//!     pub struct Pendulum {
//!         coordinates: [theta],
//!         parameters: [m = 1.0, l = 1.0, g = 9.81],
//!         kinetic: m / 2.0 * (l * dot(theta)).powi(2),
//!         potential: -m * g * l * cos(theta),
//!     }
//! }
//!
//! let amplitudes: Vec<f64> = (0..24).map(|i| 0.1 + 2.9 * f64::from(i) / 23.0).collect();
//! let initial: Vec<SVector<f64, 2>> =
//!     amplitudes.iter().map(|&a| Pendulum::state(Vector1::new(a), Vector1::zeros())).collect();
//! // Adaptive Dormand-Prince, sampled every millisecond for 4 s: the slowest passes θ = 0 the second time at 3.9 s.
//! let grid = OutputGrid::uniform(0.0, 4.0, 4000).unwrap();
//! let batch = Batch::new(DormandPrince::with_tolerances(1e-11, 1e-11), grid);
//! let ensemble = batch.initial_states(&Pendulum::new(), &initial).unwrap();
//! assert!(ensemble.all_succeeded() && ensemble.members() == 24);
//!
//! let agm = |mut a: f64, mut b: f64| {
//!     while (a - b).abs() > 1e-15 * a {
//!         (a, b) = ((a + b) / 2.0, (a * b).sqrt());
//!     }
//!     a
//! };
//! let small = 2.0 * PI / 9.81f64.sqrt();
//! let times = ensemble.times();
//! for (m, &amplitude) in amplitudes.iter().enumerate() {
//!     // The passes through θ = 0, by linear interpolation between samples (θ̈ vanishes there, so the error is
//!     // of third order in the sampling interval).
//!     let theta: Vec<f64> = (0..ensemble.samples()).map(|k| ensemble.state(m, k).unwrap()[0]).collect();
//!     let passes: Vec<f64> = (1..theta.len())
//!         .filter(|&k| theta[k - 1] * theta[k] < 0.0)
//!         .map(|k| times[k - 1] + (times[k] - times[k - 1]) * theta[k - 1] / (theta[k - 1] - theta[k]))
//!         .collect();
//!     let period = 2.0 * (passes[1] - passes[0]);
//!     let k = (amplitude / 2.0).sin();
//!     let exact = 4.0 * PI / (2.0 * agm(1.0, (1.0 - k * k).sqrt())) / 9.81f64.sqrt();
//!     assert!((period - exact).abs() < 1e-7 * exact, "θ₀ = {amplitude}: {period} against {exact}");
//!     // From 3 rad the swing takes 1.65 times the small-angle period.
//!     assert!(period >= small * (1.0 - 1e-7) && (amplitude < 2.99 || period > 1.6 * small));
//! }
//! // The same numbers, to the bit, on one thread.
//! let alone = batch.with_threads(1).initial_states(&Pendulum::new(), &initial).unwrap();
//! assert_eq!(alone.as_slice(), ensemble.as_slice());
//! # }
//! ```
//!
//! [`Rollout`](crate::batch::Rollout) is the fixed-step loop for the largest sweeps (semi-implicit Euler or RK4),
//! and its `run_lanes` steps four members per call of the forward dynamics on SIMD lanes, each member's results bit
//! for bit those of `run`. `benches/batch-vs-mujoco.sh` measures it beside MuJoCo's threaded `rollout`.
//!
//! # Where next
//!
//! Damping is a Rayleigh function `dissipation: R`; time-dependent energies and forces use `t`; constraints,
//! symplectic and stiff integrators, kinematic systems and games are in the [crate documentation](crate) and the
//! `examples/` folder. A picture is not part of these doctests: the pictures above are files in `docs/guide/`,
//! each embedded in this page as a data URI, so the page shows them wherever it is read (docs.rs only serves the
//! HTML rustdoc writes, so a link to a file of the package would break there).
