//! The integrators on mechanical systems: explicit, stiff (Radau IIA with dense output), variational and RATTLE, and events.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;

mod events;
mod integration;
mod radau_dense;
mod rattle;
mod stiff_mechanics;
mod variational;
