//! Test and benchmark support for the lagrange workspace, not published: oracles and checks that are not API.
//!
//! - [`PlanarChain`]: planar n-link chains by recursive Newton-Euler, written from the physics of the links, the
//!   independent oracle of the generated chains (`tests/chain_oracle.rs`, `lagrange-runtime/tests/chain.rs`) and
//!   the hand-written baseline they are benchmarked against (`benches/chain.rs`).
//!
//! The facade and `lagrange-runtime` take this crate as a path dev-dependency, so nothing here reaches a user.

mod chain;

pub use chain::PlanarChain;
