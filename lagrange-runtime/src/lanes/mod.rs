//! Four states per call: the forward dynamics of a generated system evaluated on four `f64` lanes at once
//! ([`F64x4`]), its tests made per lane ([`Mask4`]) and its errors reported per lane.
//!
//! Every mechanical macro (`lagrangian!`, `planar_chain!`, `robot!`) whose forward dynamics is the unrolled solve
//! (up to 16 coordinates, time-invariant) implements [`ForwardLanes`] for its `f64` system beside [`Lagrangian`],
//! whatever functions its program calls: the non-smooth `abs`, `signum`, `min`, `max`, `clamp` and the piecewise
//! `if` as well as `powf`, `atan2`, `asin` and `acos`. The lane function is the same straight-line program as the
//! scalar one, generic over the lanes' implementation ([`Lanes`]: the portable [`F64x4`], or the AVX registers the
//! batch rollout uses where the CPU has AVX2): each parameter and constant is widened to every lane, and each
//! function is called on each lane ([`LaneMath`]). Where the scalar code branches (each pivot test of its
//! factorization, the finiteness of its result) the lane code evaluates the same test on every lane into one
//! [`Mask4`], and [`LaneForward`] carries it with the four results. A piecewise `if`, whose two branches the scalar
//! code computes before it chooses, is a choice per lane ([`Lanes::select_gt`]).
//!
//! # Invariants
//!
//! - **Lane by lane equal to the scalar code, bit for bit**: every operation of the lane code is the scalar
//!   operation on each lane, in the same order, with the same functions (libm's `sincos` for the runtime's
//!   trigonometry, its reduction and kernels computed on the four lanes together, in libm's order, by
//!   `lanes/trig.rs`), and Rust forms no fused multiply-add of its own, so lane `l` of a result is the scalar result
//!   of lane `l`'s inputs. `tests/batch/lanes.rs` checks it on the Panda and the double pendulum,
//!   `tests/batch/nonsmooth_lanes.rs` on systems with each non-smooth function, at and across their kinks.
//! - **The forces too**: a `lagrangian!` system's generalized force, where its non-smooth functions are, has a
//!   lane form of the same kind ([`ActuatedLanes`]), and so its whole dynamics evaluates four states per call.
//! - **Errors per lane, with the scalar error's data**: a lane whose test fails is evaluated again by the scalar
//!   [`Lagrangian::forward_dynamics`], whose error is that lane's ([`ForwardLanes::forward_dynamics_each`]); the
//!   other lanes keep their results. The failure path is the scalar one, so it needs no lane code of its own.

#[cfg(target_arch = "x86_64")]
pub(crate) mod avx;
mod f64x4;
mod functions;
mod mask;
mod math;
mod trig;

pub use f64x4::F64x4;
pub use functions::LaneMath;
pub use mask::{LANES, Mask4};
pub use math::{Lanes, lanes_all_finite, lanes_constant};

use nalgebra::SVector;

use crate::error::DynamicsError;
use crate::mechanics::actuated::Actuated;
use crate::mechanics::system::{FirstOrderSystem, Lagrangian};

/// The forward dynamics of four states at once, as generated code evaluates it: the four accelerations and, per
/// lane, whether every test of the scalar code passed.
#[derive(Clone, Copy, Debug)]
pub struct LaneForward<L, const N: usize> {
    /// q̈ of each lane; meaningful only in the lanes that [`ok`](Self::ok) sets.
    pub accelerations: SVector<L, N>,
    /// Per lane, whether the pivots and the result passed the tests of the scalar code.
    pub ok: Mask4,
}

/// A system whose forward dynamics evaluates four states per call; the mechanical macros implement it.
///
/// The lane function is the scalar [`Lagrangian::forward_dynamics`] computed on [`F64x4`], lane by lane bit for
/// bit equal to it where its tests pass (see the [module](self) documentation).
pub trait ForwardLanes<const N: usize>: Lagrangian<N, Scalar = f64> {
    /// q̈ = M(q)⁻¹ (τ − b(q, q̇)) for the four states whose lanes `q`, `qd` and `tau` hold, with the outcome of
    /// the scalar code's tests per lane, on any implementation of the lanes: [`F64x4`] portably.
    fn forward_dynamics_lanes<L: Lanes>(
        &self,
        q: &SVector<L, N>,
        qd: &SVector<L, N>,
        tau: &SVector<L, N>,
    ) -> LaneForward<L, N>;

    /// The forward dynamics of four states, each lane's result or error: the lanes whose tests pass from one lane
    /// call, each other lane from the scalar [`Lagrangian::forward_dynamics`], whose error names its cause (a
    /// non-finite input, the failing pivot, a non-finite result) with the scalar error's data.
    ///
    /// # Errors
    /// Per lane, as [`Lagrangian::forward_dynamics`].
    fn forward_dynamics_each(
        &self,
        q: &[SVector<f64, N>; LANES],
        qd: &[SVector<f64, N>; LANES],
        tau: &[SVector<f64, N>; LANES],
    ) -> [Result<SVector<f64, N>, DynamicsError>; LANES] {
        let lanes = self.forward_dynamics_lanes::<F64x4>(&gather(q), &gather(qd), &gather(tau));
        core::array::from_fn(|l| {
            if lanes.ok.lane(l) {
                Ok(lane(&lanes.accelerations, l))
            } else {
                self.forward_dynamics(&q[l], &qd[l], &tau[l])
            }
        })
    }
}

/// A system whose generalized force Q(q, q̇, u) (its `forces`, its dissipation and its inputs) evaluates four
/// states per call too, so that its whole dynamics q̈ = M⁻¹ (Q − b) does; `lagrangian!` implements it for every
/// time-invariant, unconstrained system that implements [`ForwardLanes`].
///
/// The forces are where a declaration's non-smooth functions live (Coulomb friction with `signum`, a saturated
/// spring with `clamp`, a dead zone with `min` and `max`, walls with a piecewise `if`), since the energies must be
/// twice differentiable; their lane forms are those of [`LaneMath`] and [`Lanes::select_gt`], each lane bit for
/// bit the scalar function of that lane.
pub trait ActuatedLanes<const N: usize, const NX: usize, const NU: usize>:
    ForwardLanes<N> + Actuated<N, NX, NU> + FirstOrderSystem<NX, NU, Scalar = f64>
{
    /// `Actuated::generalized_force` of the four states in the lanes of `q`, `qd` and `u` (the system is
    /// time-invariant, so its time is not an argument).
    fn generalized_force_lanes<L: Lanes>(
        &self,
        q: &SVector<L, N>,
        qd: &SVector<L, N>,
        u: &SVector<L, NU>,
    ) -> SVector<L, N>;

    /// q̈ = M(q)⁻¹ (Q(q, q̇, u) − b(q, q̇)) for the four states, with the outcome of the scalar code's tests per
    /// lane: the forward dynamics of [`ForwardLanes`] under the lanes' generalized force, lane by lane bit for bit
    /// `Lagrangian::forward_dynamics(q, qd, &Actuated::generalized_force(t, q, qd, u))`.
    #[inline(always)]
    fn forced_dynamics_lanes<L: Lanes>(
        &self,
        q: &SVector<L, N>,
        qd: &SVector<L, N>,
        u: &SVector<L, NU>,
    ) -> LaneForward<L, N> {
        let tau = self.generalized_force_lanes(q, qd, u);
        self.forward_dynamics_lanes(q, qd, &tau)
    }

    /// The forced dynamics of four states, each lane's result or error: the lanes whose tests pass from one lane
    /// call, each other lane from the scalar forward dynamics under the scalar generalized force, whose error is
    /// that lane's.
    ///
    /// # Errors
    /// Per lane, as `Lagrangian::forward_dynamics` under `Actuated::generalized_force`.
    fn forced_dynamics_each(
        &self,
        q: &[SVector<f64, N>; LANES],
        qd: &[SVector<f64, N>; LANES],
        u: &[SVector<f64, NU>; LANES],
    ) -> [Result<SVector<f64, N>, DynamicsError>; LANES] {
        let lanes = self.forced_dynamics_lanes::<F64x4>(&gather(q), &gather(qd), &gather(u));
        core::array::from_fn(|l| {
            if lanes.ok.lane(l) {
                Ok(lane(&lanes.accelerations, l))
            } else {
                let tau = Actuated::generalized_force(self, 0.0, &q[l], &qd[l], &u[l]);
                self.forward_dynamics(&q[l], &qd[l], &tau)
            }
        })
    }
}

/// The four vectors `vectors` as one vector of lanes: component `i` of lane `l` is `vectors[l][i]`.
#[inline(always)]
#[must_use]
pub fn gather<const N: usize>(vectors: &[SVector<f64, N>; LANES]) -> SVector<F64x4, N> {
    SVector::from_array_storage(nalgebra::ArrayStorage([core::array::from_fn(|i| {
        F64x4(core::array::from_fn(|l| vectors[l][i]))
    })]))
}

/// Lane `l` of a vector of lanes, as an `f64` vector.
#[inline(always)]
#[must_use]
pub fn lane<const N: usize>(lanes: &SVector<F64x4, N>, l: usize) -> SVector<f64, N> {
    SVector::from_array_storage(nalgebra::ArrayStorage([core::array::from_fn(|i| lanes[i].lane(l))]))
}
