//! Batch simulation (feature `batch`): many members of one system over every core, the bare rollout, the lanes of
//! smooth and kinked systems, and the Panda and the double pendulum against MuJoCo's recorded mass matrices and
//! accelerations.
//!
//! One test binary for the area, each former test crate a module of it.

mod actuated;
mod lanes;
mod members;
mod mujoco;
mod nonsmooth_lanes;
mod systems;
