//! The lagrange compiler.
