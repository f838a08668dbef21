//! The pictures (feature `plot`): phase portraits, kinematic and game pictures, the guide's figures.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;

mod game_pictures;
mod guide_pictures;
mod kinematic_pictures;
mod phase_portraits;
