//! The rollout on four lanes: four members per call of the forward dynamics ([`ForwardLanes`]), each lane equal
//! bit for bit to the member's scalar rollout, a failing lane stopped alone.

use nalgebra::{ArrayStorage, SVector};

use crate::batch::dispatch::Level;
use crate::batch::ensemble::Ensemble;
use crate::batch::error::BatchError;
use crate::batch::rollout::{Method, Rollout, run_episode};
use crate::batch::schedule::{self, Block};
use crate::error::IntegrationError;
use crate::integrate::Stats;
use crate::lanes::{F64x4, ForwardLanes, LANES, lane};

impl Rollout<f64> {
    /// [`run`](Self::run) four members per call of the forward dynamics: the members in groups of [`LANES`], each
    /// group on the lanes of one [`F64x4`] state ([`ForwardLanes`]), the last members that fill no group one by
    /// one as `run` steps them.
    ///
    /// The results are those of `run`, bit for bit: each lane computes its member's scalar operations in the same
    /// order, and a lane whose forward dynamics or state fails stops with the scalar error of its own state (at its
    /// time, with its data) while the other lanes of its group go on.
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub fn run_lanes<S, const N: usize, const NX: usize>(
        &self,
        system: &S,
        initial: &[SVector<f64, NX>],
        controls: Option<&[f64]>,
    ) -> Result<Ensemble<f64, NX>, BatchError>
    where
        S: ForwardLanes<N> + Sync,
    {
        let members = initial.len();
        let per_member = self.check::<N, NX>(members, controls)?;
        let level = Level::detect();
        schedule::run_groups(self.schedule, self.times(), members, LANES, |first, blocks: &mut [Block<'_, f64, NX>]| {
            if let Ok(group) = <&mut [Block<'_, f64, NX>; LANES]>::try_from(&mut *blocks) {
                let episode = LaneEpisode {
                    rollout: self,
                    system,
                    level,
                    inputs: core::array::from_fn(|l| {
                        controls.map(|c| &c[(first + l) * per_member..(first + l + 1) * per_member])
                    }),
                };
                let x0 = core::array::from_fn(|l| initial[first + l]);
                episode.run::<N, NX>(&x0, group).into()
            } else {
                let episode = |k: usize| self.episode(system, controls, per_member, first + k);
                blocks
                    .iter_mut()
                    .enumerate()
                    .map(|(k, block)| run_episode(level, &episode(k), &initial[first + k], block))
                    .collect()
            }
        })
    }
}

/// The episodes of four members on the lanes: the rollout's options, the system, the CPU's feature level and each
/// lane's inputs.
struct LaneEpisode<'a, S> {
    rollout: &'a Rollout<f64>,
    system: &'a S,
    level: Level,
    /// τ of each lane over each step, `steps · N` values; `None` for τ = 0.
    inputs: [Option<&'a [f64]>; LANES],
}

/// The lanes still running and the outcome of each: a lane stops at its first error, and from the next step on
/// computes a copy of a running lane, whose results it does not keep.
struct Running {
    running: [bool; LANES],
    outcome: [Result<(), IntegrationError>; LANES],
}

impl Running {
    /// Stops lane `l` with `error`.
    fn stop(&mut self, l: usize, error: IntegrationError) {
        self.running[l] = false;
        self.outcome[l] = Err(error);
    }

    /// The first running lane, `None` when every lane has stopped.
    fn source(&self) -> Option<usize> {
        self.running.iter().position(|&r| r)
    }
}

/// A vector of lanes from its components.
#[inline(always)]
fn vector<L, const N: usize>(f: impl FnMut(usize) -> L) -> SVector<L, N> {
    SVector::from_array_storage(ArrayStorage([core::array::from_fn(f)]))
}

impl<S> LaneEpisode<'_, S> {
    /// Runs the four episodes from `x0`, writing every recorded state of lane `l` into `blocks[l]`.
    fn run<const N: usize, const NX: usize>(
        &self,
        x0: &[SVector<f64, NX>; LANES],
        blocks: &mut [Block<'_, f64, NX>; LANES],
    ) -> [Result<(), IntegrationError>; LANES]
    where
        S: ForwardLanes<N>,
    {
        let Rollout { method, step: h, steps, t0, record_every, .. } = *self.rollout;
        let mut lanes = Running { running: [true; LANES], outcome: core::array::from_fn(|_| Ok(())) };
        for (l, x) in x0.iter().enumerate() {
            if let Some((index, value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                lanes.stop(l, IntegrationError::NonFiniteState { t: t0, index, value: *value });
            } else {
                blocks[l].push(&[x.as_slice()]);
            }
        }
        let mut q: SVector<F64x4, N> = vector(|i| F64x4(core::array::from_fn(|l| x0[l][i])));
        let mut qd: SVector<F64x4, N> = vector(|i| F64x4(core::array::from_fn(|l| x0[l][N + i])));
        let evaluations = match method {
            Method::SemiImplicitEuler => 1,
            Method::Rk4 => 4,
        };
        let mut stats = [Stats::default(); LANES];
        for k in 0..steps {
            let Some(source) = lanes.source() else { break };
            // A stopped lane computes a copy of a running one.
            for l in (0..LANES).filter(|&l| !lanes.running[l]) {
                for i in 0..N {
                    q[i].0[l] = q[i].0[source];
                    qd[i].0[l] = qd[i].0[source];
                }
            }
            let t = t0 + h * k as f64;
            let tau: SVector<F64x4, N> = vector(|i| {
                F64x4(core::array::from_fn(|l| {
                    let from = if lanes.running[l] { l } else { source };
                    self.inputs[from].map_or(0.0, |inputs| inputs[k * N + i])
                }))
            });
            (q, qd) = match method {
                Method::SemiImplicitEuler => self.euler_step(t, h, &q, &qd, &tau, &mut lanes),
                Method::Rk4 => self.rk4_step(t, h, &q, &qd, &tau, &mut lanes),
            };
            let t_next = t0 + h * (k + 1) as f64;
            let record = (k + 1) % record_every == 0 || k + 1 == steps;
            for l in 0..LANES {
                if !lanes.running[l] {
                    continue;
                }
                stats[l].rhs_evaluations += evaluations;
                stats[l].accepted_steps += 1;
                let (ql, qdl) = (lane(&q, l), lane(&qd, l));
                if let Some((index, value)) = ql.iter().chain(qdl.iter()).enumerate().find(|(_, v)| !v.is_finite()) {
                    lanes.stop(l, IntegrationError::NonFiniteState { t: t_next, index, value: *value });
                } else if record {
                    blocks[l].push(&[ql.as_slice(), qdl.as_slice()]);
                }
            }
        }
        for (block, stats) in blocks.iter_mut().zip(stats) {
            block.count(stats);
        }
        lanes.outcome
    }

    /// q̈ of the four lanes at (q, q̇) under τ; a running lane whose tests fail is evaluated by the scalar forward
    /// dynamics, whose error stops it at the stage time `t`.
    #[inline(always)]
    fn acceleration<const N: usize>(
        &self,
        t: f64,
        q: &SVector<F64x4, N>,
        qd: &SVector<F64x4, N>,
        tau: &SVector<F64x4, N>,
        lanes: &mut Running,
    ) -> SVector<F64x4, N>
    where
        S: ForwardLanes<N>,
    {
        let result = self.level.forward_dynamics_lanes(self.system, q, qd, tau);
        if result.ok.all() {
            return result.accelerations;
        }
        self.sort_out(t, q, qd, tau, result.accelerations, result.ok.0, lanes)
    }

    /// The failing lanes of one evaluation, out of line: each running one is evaluated again by the scalar forward
    /// dynamics; its error stops the lane, and a result (which the lane code's equality to the scalar code rules
    /// out) replaces the lane's.
    #[cold]
    #[inline(never)]
    #[allow(clippy::too_many_arguments)]
    fn sort_out<const N: usize>(
        &self,
        t: f64,
        q: &SVector<F64x4, N>,
        qd: &SVector<F64x4, N>,
        tau: &SVector<F64x4, N>,
        mut accelerations: SVector<F64x4, N>,
        ok: [bool; LANES],
        lanes: &mut Running,
    ) -> SVector<F64x4, N>
    where
        S: ForwardLanes<N>,
    {
        let failing = core::array::from_fn::<bool, LANES, _>(|l| lanes.running[l] && !ok[l]);
        for l in (0..LANES).filter(|&l| failing[l]) {
            match self.system.forward_dynamics(&lane(q, l), &lane(qd, l), &lane(tau, l)) {
                Ok(a) => (0..N).for_each(|i| accelerations[i].0[l] = a[i]),
                Err(source) => lanes.stop(l, IntegrationError::Dynamics { t, source }),
            }
        }
        accelerations
    }

    /// One semi-implicit Euler step on the lanes, the operations of the scalar `euler_step`.
    #[inline(always)]
    fn euler_step<const N: usize>(
        &self,
        t: f64,
        h: f64,
        q: &SVector<F64x4, N>,
        qd: &SVector<F64x4, N>,
        tau: &SVector<F64x4, N>,
        lanes: &mut Running,
    ) -> (SVector<F64x4, N>, SVector<F64x4, N>)
    where
        S: ForwardLanes<N>,
    {
        let qdd = self.acceleration(t, q, qd, tau, lanes);
        let qd_next: SVector<F64x4, N> = vector(|i| qd[i] + qdd[i] * h);
        (vector(|i| q[i] + qd_next[i] * h), qd_next)
    }

    /// One classical RK4 step on the lanes, the operations of the scalar `rk4_step` in the same order.
    #[inline(always)]
    fn rk4_step<const N: usize>(
        &self,
        t: f64,
        h: f64,
        q: &SVector<F64x4, N>,
        qd: &SVector<F64x4, N>,
        tau: &SVector<F64x4, N>,
        lanes: &mut Running,
    ) -> (SVector<F64x4, N>, SVector<F64x4, N>)
    where
        S: ForwardLanes<N>,
    {
        let half = h * 0.5;
        let sixth = h / 6.0;
        let two = 2.0;
        // `a + b * c` of vectors, component by component, as nalgebra computes it for `f64`.
        let axpy = |a: &SVector<F64x4, N>, b: &SVector<F64x4, N>, c: f64| vector::<F64x4, N>(|i| a[i] + b[i] * c);
        let a1 = self.acceleration(t, q, qd, tau, lanes);
        let (q2, v2) = (axpy(q, qd, half), axpy(qd, &a1, half));
        let a2 = self.acceleration(t + half, &q2, &v2, tau, lanes);
        let (q3, v3) = (axpy(q, &v2, half), axpy(qd, &a2, half));
        let a3 = self.acceleration(t + half, &q3, &v3, tau, lanes);
        let (q4, v4) = (axpy(q, &v3, h), axpy(qd, &a3, h));
        let a4 = self.acceleration(t + h, &q4, &v4, tau, lanes);
        let q_next = vector(|i| q[i] + (qd[i] + (v2[i] + v3[i]) * two + v4[i]) * sixth);
        let qd_next = vector(|i| qd[i] + (a1[i] + (a2[i] + a3[i]) * two + a4[i]) * sixth);
        (q_next, qd_next)
    }
}
