//! Multibody systems whose configuration and velocity differ in size (a floating base, ball joints): their
//! dynamics, configuration space, point contacts and tangent-space linearisation, gathered under one path.
//!
//! - [`Multibody`] and [`tangent_jacobians`] (`floating.rs`): M(q), the bias, gravity, energies, forward and inverse
//!   dynamics over (q, v), and their linearisation in the tangent space; [`MultibodyDerivatives`] and
//!   [`analytic_tangent_jacobians`]: the Coriolis matrix and the dynamics' partial derivatives in the tangent space,
//!   generated with `derivatives: true`;
//! - [`ConfigurationSpace`] (`configuration.rs`): q ⊕ v, q₁ ⊖ q₀, q̇ and the unit quaternions' checks;
//! - [`PointContacts`] (`contacts.rs`): contact-constrained dynamics, plastic impacts and the friction cone.
//!
//! `robot!` with `base: floating` implements the traits; the Lie-group integrators are in
//! [`integrate`](crate::integrate) and the legged simulation on flat ground in [`hybrid`](crate::hybrid).

pub use super::configuration::{ConfigurationError, ConfigurationSpace, JointSpace};
pub use super::contacts::{ContactAcceleration, ContactImpulse, ContactSet, ContactViolation, PointContacts};
pub use super::floating::{
    InverseDerivatives, Multibody, MultibodyDerivatives, TangentJacobians, analytic_tangent_jacobians,
    tangent_jacobians,
};
