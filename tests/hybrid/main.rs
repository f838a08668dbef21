//! Hybrid systems: guards, resets, impacts, Zeno, the walkers and the hopper, and runs that must not tunnel.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/compass_gait.rs"]
mod compass_gait;
#[path = "../support/hopper.rs"]
mod hopper;

mod hybrid_bouncing_ball;
mod hybrid_compass_gait;
mod hybrid_errors;
mod hybrid_hopper;
mod hybrid_impacts;
mod hybrid_lasting_contact;
mod hybrid_paddle;
mod hybrid_rimless_wheel;
