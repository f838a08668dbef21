//! lagrange: compile-time Lagrangian mechanics for Rust.
