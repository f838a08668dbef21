//! Test and benchmark support for the lagrange workspace, not published: oracles and checks that are not API.
//!
//! - [`PlanarChain`]: planar n-link chains by recursive Newton-Euler, written from the physics of the links, the
//!   independent oracle of the generated chains (`tests/mechanics/chain_oracle.rs`, `lagrange-runtime/tests/chain.rs`) and
//!   the hand-written baseline they are benchmarked against (`benches/chain.rs`).
//! - [`module_graph`]: the module graph of a crate read from its sources and the import cycles in it, which
//!   `tests/module_graph.rs` of the facade requires to be absent from the workspace's crates.
//!
//! The facade and `lagrange-runtime` take this crate as a path dev-dependency, so nothing here reaches a user.

pub mod chain;
pub mod module_graph;

pub use chain::PlanarChain;
