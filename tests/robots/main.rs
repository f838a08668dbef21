//! `robot!` from URDF files against Pinocchio: dynamics, frames, derivatives, and the recorded data itself.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/dual.rs"]
mod dual;
#[path = "../common/pinocchio.rs"]
mod pinocchio;

mod floating;
mod floating_derivatives;
mod models;
mod pinocchio_reference;
mod robot_derivatives;
mod robot_urdf;
mod robots_pinocchio;
