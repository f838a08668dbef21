//! The forward dynamics compiled for the CPU it runs on: a copy for AVX2 and FMA, chosen at run time where the CPU
//! has them, beside the build's own.
//!
//! Rust's default x86-64 target has SSE2 only, whose two-operand arithmetic copies every reused value before
//! overwriting it. A robot's generated forward dynamics, thousands of operations of straight-line code, is then a
//! third larger than with AVX's three-operand forms (the Panda's: 34 KB against 26 KB), larger than the 32 KB
//! instruction cache of current x86 cores, and its speed moves with where the linker places it and its callers:
//! the same Panda body took 650 ns in one build of a user crate and 1,150 ns in the next, after a change elsewhere.
//!
//! Invariants: both copies are the same source, [`Lagrangian::forward_dynamics_inline`], and Rust contracts no
//! `a * b + c` into a fused multiply-add with FMA enabled either, so the two give the same bits and a result does
//! not depend on the CPU; a build whose target already has AVX2 and FMA (`-C target-cpu=native`,
//! `x86-64-v3`) compiles one copy and tests nothing; without `std` (no run-time detection) the build's copy runs.

use nalgebra::SVector;

use crate::error::DynamicsError;
use crate::mechanics::system::Lagrangian;

/// `system`'s forward dynamics by the copy for this CPU: the one compiled for AVX2 and FMA where the CPU has them
/// and the build's target does not, else the build's own; the same bits either way.
///
/// The mechanical macros call it from the `forward_dynamics` of a system whose body is long (more than a thousand
/// operations): for a short one the copy would cost more than the call it replaces, and the body is better
/// inlined into its caller.
///
/// # Errors
/// As [`Lagrangian::forward_dynamics`].
#[inline(always)]
pub fn forward_dynamics_for_cpu<S: Lagrangian<N>, const N: usize>(
    system: &S,
    q: &SVector<S::Scalar, N>,
    qd: &SVector<S::Scalar, N>,
    tau: &SVector<S::Scalar, N>,
) -> Result<SVector<S::Scalar, N>, DynamicsError> {
    if let Some(result) = on_avx2(system, q, qd, tau) {
        return result;
    }
    system.forward_dynamics_inline(q, qd, tau)
}

/// The AVX2 and FMA copy's result where it runs: on x86-64 with `std`, when the build's target lacks them and the
/// CPU has them.
#[cfg(all(target_arch = "x86_64", feature = "std", not(all(target_feature = "avx2", target_feature = "fma"))))]
#[inline(always)]
fn on_avx2<S: Lagrangian<N>, const N: usize>(
    system: &S,
    q: &SVector<S::Scalar, N>,
    qd: &SVector<S::Scalar, N>,
    tau: &SVector<S::Scalar, N>,
) -> Option<Result<SVector<S::Scalar, N>, DynamicsError>> {
    #[allow(unsafe_code)]
    // SAFETY: `avx2_fma` found AVX2 and FMA on this CPU, all that `forward_dynamics_avx2` requires of its caller.
    avx2_fma().then(|| unsafe { forward_dynamics_avx2(system, q, qd, tau) })
}

/// Elsewhere no copy is compiled: the build's target has the features already, or nothing detects them.
#[cfg(not(all(target_arch = "x86_64", feature = "std", not(all(target_feature = "avx2", target_feature = "fma")))))]
#[inline(always)]
fn on_avx2<S: Lagrangian<N>, const N: usize>(
    _: &S,
    _: &SVector<S::Scalar, N>,
    _: &SVector<S::Scalar, N>,
    _: &SVector<S::Scalar, N>,
) -> Option<Result<SVector<S::Scalar, N>, DynamicsError>> {
    None
}

/// Whether this CPU has AVX2 and FMA (std caches the answer, so a test is one load).
#[cfg(all(target_arch = "x86_64", feature = "std", not(all(target_feature = "avx2", target_feature = "fma"))))]
#[inline(always)]
fn avx2_fma() -> bool {
    std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma")
}

/// `system`'s forward dynamics compiled for AVX2 and FMA: a generated system's
/// [`forward_dynamics_inline`](Lagrangian::forward_dynamics_inline) is `#[inline(always)]` in release builds, so
/// its whole body is compiled here once more with these features; a system whose `forward_dynamics_inline` is the
/// trait's default calls its `forward_dynamics` as built. The batch rollout's AVX2 loop calls it too.
#[cfg(all(target_arch = "x86_64", feature = "std"))]
// Unused in a build whose target has AVX2 and FMA already and that has no batch rollout.
#[cfg_attr(all(target_feature = "avx2", target_feature = "fma", not(feature = "batch")), allow(dead_code))]
#[target_feature(enable = "avx2,fma")]
#[inline]
pub(crate) fn forward_dynamics_avx2<S: Lagrangian<N>, const N: usize>(
    system: &S,
    q: &SVector<S::Scalar, N>,
    qd: &SVector<S::Scalar, N>,
    tau: &SVector<S::Scalar, N>,
) -> Result<SVector<S::Scalar, N>, DynamicsError> {
    system.forward_dynamics_inline(q, qd, tau)
}
