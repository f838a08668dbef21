//! Lagrangian mechanics from `lagrangian!` and `planar_chain!`: closed forms, forces, constraints, linearisation, Hamiltonian and variational structure, scalar types and robustness.
//!
//! One test binary for the area, each former test crate a module of it: a handful of binaries link far faster
//! than one per file.

#[path = "../common/mod.rs"]
mod common;
#[path = "../support/dual.rs"]
mod dual;

mod body_validation;
mod chain_oracle;
mod closed_forms;
mod euler_lagrange_residual;
mod explicit_time;
mod forces;
mod forward_derivatives;
mod furuta;
mod gimbal_gyroscope;
mod hamiltonian;
mod handwritten_reference;
mod holonomic;
mod hyperbolic;
mod linearization;
mod nonholonomic;
mod nonsmooth;
mod robustness;
mod scalar_types;
mod seed_double_pendulum;
mod stress;
mod structure;
mod symplectic_order;
