//! The choice of instructions at run time: code compiled for the build's target, or a copy compiled for AVX2 and
//! FMA where the CPU has them, as `is_x86_feature_detected!` finds.

#[cfg(target_arch = "x86_64")]
use nalgebra::ArrayStorage;
use nalgebra::SVector;

#[cfg(target_arch = "x86_64")]
use crate::lanes::Lanes;
use crate::lanes::{F64x4, ForwardLanes, LaneForward};

/// The instructions a rollout runs with, chosen at run time: the default x86-64 target has SSE2 only, whose
/// 128-bit registers hold two lanes and whose two-operand arithmetic copies every reused value first; AVX2 holds the
/// four lanes in one register with three-operand forms.
///
/// Generated lane code is `#[inline(always)]` and generic over the lanes, so each of the two functions below
/// compiles its own copy of it, one for the build's target on the portable [`F64x4`] and one for AVX2 and FMA on
/// AVX registers; the scalar episode loop has its two copies in `rollout.rs`. The choice is made once per run, by
/// `is_x86_feature_detected!`. FMA is enabled for the encoding only: Rust contracts no `a * b + c` into a fused
/// multiply-add, so both copies round alike, and their results are the same bits.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Level {
    /// The build's own target features.
    Build,
    /// AVX2 and FMA, which the CPU was found to have.
    #[cfg(target_arch = "x86_64")]
    Avx2,
}

impl Level {
    /// AVX2 with FMA where the CPU has them, else the build's own target. A build that already assumes AVX2
    /// (`-C target-cpu=native`) takes the AVX2 functions too: their features are then the build's, and the lanes
    /// still need the AVX register type there, which the portable array does not become.
    pub(crate) fn detect() -> Level {
        #[cfg(target_arch = "x86_64")]
        {
            if std::is_x86_feature_detected!("avx2") && std::is_x86_feature_detected!("fma") {
                return Level::Avx2;
            }
        }
        Level::Build
    }

    /// `system`'s lane forward dynamics at this level.
    #[inline(always)]
    pub(crate) fn forward_dynamics_lanes<S: ForwardLanes<N>, const N: usize>(
        self,
        system: &S,
        q: &SVector<F64x4, N>,
        qd: &SVector<F64x4, N>,
        tau: &SVector<F64x4, N>,
    ) -> LaneForward<F64x4, N> {
        match self {
            Level::Build => forward_dynamics_lanes_build(system, q, qd, tau),
            // A function compiled for target features is unsafe to call where the compiler cannot see them.
            #[cfg(target_arch = "x86_64")]
            #[allow(unsafe_code)]
            // SAFETY: `Level::Avx2` is made only by `detect`, after `is_x86_feature_detected!` found both AVX2 and
            // FMA on this CPU, which is all that `forward_dynamics_lanes_avx2` requires of its caller.
            Level::Avx2 => unsafe { forward_dynamics_lanes_avx2(system, q, qd, tau) },
        }
    }
}

/// The lane forward dynamics compiled for the build's target on the portable [`F64x4`]: out of line, so that each
/// RK4 stage calls one copy.
#[inline(never)]
fn forward_dynamics_lanes_build<S: ForwardLanes<N>, const N: usize>(
    system: &S,
    q: &SVector<F64x4, N>,
    qd: &SVector<F64x4, N>,
    tau: &SVector<F64x4, N>,
) -> LaneForward<F64x4, N> {
    system.forward_dynamics_lanes::<F64x4>(q, qd, tau)
}

/// The lane forward dynamics compiled for AVX2 and FMA on AVX registers
/// ([`F64x4Avx`](crate::lanes::avx::F64x4Avx)): the generated code, `#[inline(always)]` and generic over the
/// lanes, is compiled here again with those features and that type, the state converted on the way in and out.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline(never)]
fn forward_dynamics_lanes_avx2<S: ForwardLanes<N>, const N: usize>(
    system: &S,
    q: &SVector<F64x4, N>,
    qd: &SVector<F64x4, N>,
    tau: &SVector<F64x4, N>,
) -> LaneForward<F64x4, N> {
    use crate::lanes::avx::F64x4Avx;
    let wide = |v: &SVector<F64x4, N>| -> SVector<F64x4Avx, N> { vector(|i| F64x4Avx::from_array(v[i].0)) };
    let result = system.forward_dynamics_lanes::<F64x4Avx>(&wide(q), &wide(qd), &wide(tau));
    LaneForward { accelerations: vector(|i| F64x4(result.accelerations[i].to_array())), ok: result.ok }
}

/// A vector from its components.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn vector<L, const N: usize>(f: impl FnMut(usize) -> L) -> SVector<L, N> {
    SVector::from_array_storage(ArrayStorage([core::array::from_fn(f)]))
}
