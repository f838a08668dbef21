//! Rigid bodies in 3D declared with `bodies:`: two boxes on ball joints, the free body, the tennis racket, the quadrotor and the spatial arm against hand-written Newton-Euler.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;
#[path = "../../benches/support/rigid_bodies.rs"]
mod rigid_body_models;

mod ball_joints;
mod quadrotor;
mod rigid_bodies;
mod spatial_arm;
mod tennis_racket;
mod tree_bodies;
