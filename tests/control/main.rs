//! Kinematic control systems and differential games from `control_system!`: brackets, parking, reachable sets, the unicycle, pursuit and the homicidal chauffeur.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;

mod game_chauffeur;
mod game_pursuit;
mod game_value;
mod kinematic_brackets;
mod kinematic_parking;
mod kinematic_reachable;
mod kinematic_unicycle;
