//! Analysis of systems, in `f64`: the numbers behind phase portraits and time-series pictures ([`phase`]), and
//! linear control design on a linearisation, zero-order-hold discretisation and the discrete LQR ([`lqr`]).
//!
//! Invariants:
//!
//! - Results are plain data with public fields, in `f64`, so that tests can check them and `plot` can draw them;
//!   this is not a hot path, and it allocates freely.
//! - Analysis builds on everything but the pictures and the control systems: it takes any
//!   [`FirstOrderSystem`](crate::FirstOrderSystem), integrates with `integrate` and reads the linearisations of
//!   `mechanics`. Nothing below it depends on it: the stability of an equilibrium, which
//!   [`Linearize::find_equilibrium`](crate::linearize::Linearize::find_equilibrium) computes, is in `mechanics::stability`.

pub(crate) mod lqr;
pub mod phase;
