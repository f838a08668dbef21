//! Hybrid systems: modes with their own flows, guards located as events, reset maps x⁺ = Δ(x⁻), impacts derived
//! from the mass matrix, and Zeno detection.
//!
//! - `automaton.rs`: [`HybridSystem`], the modes (one [`FirstOrderSystem`](crate::FirstOrderSystem) each) and their
//!   [`Transition`]s, each a guard [`Event`](crate::integrate::Event) and a [`ResetMap`]; [`HybridSystem::integrate`]
//!   integrates through any number of jumps with any [`EventIntegrator`](crate::integrate::EventIntegrator), locating every
//!   guard crossing on the method's continuous extension.
//! - `reset.rs`: the [`ResetMap`] trait, implemented by closures, by [`Identity`] and by [`Impact`].
//! - `impact.rs`: a [`Contact`] φ(q) ≥ 0 with its Jacobian, and the [`Impact`] map M (q̇⁺ − q̇⁻) = JᵀΛ,
//!   J q̇⁺ = −e J q̇⁻ of any [`Lagrangian`](crate::Lagrangian) system.
//! - `legged.rs`: [`GroundContact`], legged robots on flat ground: stance and flight of each foot as modes,
//!   touchdown as a located plastic impact, liftoff when a foot would pull, steps on the Lie group; its result is
//!   also a [`HybridTrajectory`] ([`LeggedTrajectory::hybrid`]), an arc per stance set.
//! - `zeno.rs`: [`ZenoDetection`], which turns jumps accumulating in finite time into
//!   [`IntegrationError::Zeno`](crate::error::IntegrationError::Zeno) with the estimated accumulation time.
//! - `trajectory.rs`: the [`HybridTrajectory`] (arcs, jumps, observed crossings) and the [`HybridFailure`].
//!
//! Invariants: a hybrid integration always ends (at the end of the span, or with an error: Zeno, the jump limit, a
//! failed reset, a failed arc), and the failure keeps the hybrid trajectory up to it. This room uses the
//! integrators' event location and the mechanics, never the other way round.

mod automaton;
mod impact;
mod legged;
mod reset;
mod trajectory;
mod zeno;

pub use automaton::{DEFAULT_GUARD_SAMPLES, DEFAULT_MAX_JUMPS, HybridSystem, Transition};
pub use impact::{Contact, ContactFn, Impact, ImpactVelocity, contact, impact_velocity};
pub use legged::{ContactEvent, ContactEventKind, GroundContact, LeggedFailure, LeggedTrajectory};
pub use reset::{Identity, ResetMap};
pub use trajectory::{HybridFailure, HybridTrajectory, Jump, Observation, Segment};
pub use zeno::ZenoDetection;
