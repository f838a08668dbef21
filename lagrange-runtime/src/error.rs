//! Errors of the runtime: failures of one dynamics evaluation and failures of an integration.

use thiserror::Error;

/// Why one evaluation of the dynamics failed.
///
/// Every variant carries the offending values as `f64` so that the error type does not depend on the scalar type.
#[derive(Clone, Debug, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// An argument contained NaN or an infinity.
    #[error("non-finite input: `{argument}[{index}]` is {value}")]
    NonFiniteInput {
        /// The argument's name, for example `q`, `qd`, `tau` or `x`.
        argument: &'static str,
        /// The index of the offending component.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// The mass matrix is not positive definite at this configuration, so the accelerations are undefined.
    #[error(
        "mass matrix is not positive definite at this configuration: Cholesky pivot {pivot} is {value} (coordinate `{coordinate}`)"
    )]
    MassMatrixNotPositiveDefinite {
        /// The index of the first pivot that is not positive.
        pivot: usize,
        /// The name of the coordinate of that pivot (empty when unknown).
        coordinate: &'static str,
        /// The value of that pivot (zero, negative or NaN).
        value: f64,
    },
    /// The result of an evaluation contained NaN or an infinity although every input was finite.
    #[error("non-finite result: component {index} is {value}")]
    NonFiniteOutput {
        /// The index of the offending component.
        index: usize,
        /// The offending value.
        value: f64,
    },
}
