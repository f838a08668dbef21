//! Control systems: what `control_system!` generates against, kinematic systems ẋ = f(x, u) with their Jacobians,
//! control-affine structure and Lie brackets ([`kinematic`]), and differential games whose inputs are shared out
//! among players ([`game`]).
//!
//! Invariants:
//!
//! - Every trait here extends [`FirstOrderSystem`](crate::FirstOrderSystem), so a control system integrates and
//!   is analysed like any other; the required methods are generated code, the default methods are the runtime's.
//! - This room sits above the integrators and the pictures: [`integrate_piecewise`](kinematic::integrate_piecewise)
//!   drives an integrator and [`CaptureRegion::chart`](game::CaptureRegion) draws with `plot`. The inputs the
//!   integrators evaluate, [`Controller`](crate::controller::Controller) and its kin, are therefore not here but in
//!   `controller`, below the integrators: a controller inside this room would close the circle
//!   integrate → control → integrate.

pub mod game;
pub mod kinematic;
