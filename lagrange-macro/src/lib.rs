//! Procedural macros of lagrange.
